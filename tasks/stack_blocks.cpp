// stack_blocks
//
// Description: eight 5 cm blocks on the table, four in the variation's colour and four distractors
// sharing one other colour, and a thin green platform. The robot stacks N of the target-coloured
// blocks on the platform, one at a time: above the block, down and grasp it (the gripper turned to
// the block's faces), lift, above the platform at the height of the stack, down and release it
// (2 cm over the stack, so that it drops clear of the fingers).
//
// Randomizations: the task frame F (the platform's centre) at a uniform position with x in
// [0.19, 0.29] and y in [-0.16, 0.16], yaw uniform in [-pi, pi]. Variation v: target colour
// colors[v / 3], N = 2 + v % 3. Per episode: the distractors' colour uniform among the 19 other
// colours; all 8 blocks re-sampled by rejection sampling over 4 spawn boxes in F (the quadrants of
// the square |x|, |y| <= 0.19, a box picked uniformly per block, the next ones tried if it is full),
// yaw uniform in [-pi, pi], centres at least 0.1 m apart and at least 0.125 m from the platform's
// centre (the whole draw is repeated, from the same generator, if a block finds no room).
//
// Success: at least N target blocks overlap the success volume over the platform (its footprint
// shrunk by 5 mm a side, from 2 mm to 0.22 m above its top) ("N target blocks on the platform"), and
// nothing is attached to the gripper ("nothing grasped").
#include <cmath>
#include <numbers>

#include "sim/error.h"
#include "tasks/colors.h"
#include "tasks/scene_util.h"
#include "tasks/spawn.h"

namespace tudp::tasks {
namespace {

struct StackBlocksParams {
  int targets = 4, distractors = 4;
  double block_half = 0.025;  // a 5 cm cube
  double block_mass = 0.1, block_friction = 0.8;
  double platform_half = 0.05, platform_thickness = 0.005;  // the green plate (square, m)
  sim::Rgba platform_color{0.0F, 0.6F, 0.1F, 1.0F};
  // the success volume: the platform's footprint shrunk by `volume_inset` a side, from `volume_lo`
  // to `volume_hi` above the platform's top
  double volume_inset = 0.005, volume_lo = 0.002, volume_hi = 0.22;
  // spawning: 4 boxes, the quadrants of |x|, |y| <= spawn_half in F
  double spawn_half = 0.19;
  double min_distance = 0.1;      // between block centres
  double platform_clear = 0.125;  // block centres from the platform's centre
  double yaw_lo = -kPi, yaw_hi = kPi;
  int sample_failures = 100;  // per block and box (RLBench's give-up count)
  int layout_tries = 50;      // whole re-draws when a block finds no room
  // waypoints (m). The pads span +-9 mm around the TCP: gripping the block's upper part and
  // releasing it `drop_gap` over the stack lets it fall clear of the open fingers, which then leave
  // without touching it
  double grasp_dz = 0.014;     // the TCP over the block's centre at the grasp
  double approach = 0.10;      // the TCP over the grasp before it
  double lift = 0.10;          // the TCP over the grasp after it
  double drop_gap = 0.022;     // the held block's bottom over the stack's top at the release
  double above_stack = 0.07;   // the held block's bottom over the stack's top before the release
  double stack_clear = 0.035;  // the TCP over the stack's top, at least, above the next block
  SpawnSpec spawn{0.19, 0.29, -0.16, 0.16, -kPi, kPi};
};

struct StackBlocksScene : TaskScene {
  std::vector<sim::BodyId> targets, distractors;
  sim::BodyId platform;
  int count = 2;  // N, the blocks to stack
  int distractor_color = 0;
};

// Of two hand yaws, the one whose fingers close (along (-sin yaw, cos yaw)) most nearly at right
// angles to the horizontal direction d; the first on a tie
double across(double a, double b, const Vec3& d) {
  auto along = [&](double yaw) { return std::abs(-std::sin(yaw) * d.x() + std::cos(yaw) * d.y()); };
  return along(b) < along(a) ? b : a;
}

// The hand's yaw to grasp a block: square with its faces, of the two ways (mod pi) the one with the
// fingers closing most nearly at right angles to the platform, so that the long hand stays clear of
// the stack, in (-pi/2, pi/2]
double grasp_yaw(const sim::World& w, sim::BodyId block, sim::BodyId platform) {
  const Pose X_WB = w.body_pose(block);
  const double a = sim::wrap_quarter_turn(yaw_of(X_WB));
  return across(a, a > 0 ? a - kPi / 2 : a + kPi / 2,
                w.body_pose(platform).translation() - X_WB.translation());
}

class StackBlocks : public Task {
 public:
  std::string name() const override { return "stack_blocks"; }
  int variations() const override { return 60; }
  // RLBench's six, in its order; two slots each: the count (a digit, as RLBench writes it), then the
  // colour
  std::vector<std::string> templates() const override {
    return {"stack {} {} blocks",
            "place {} of the {} cubes on top of each other",
            "pick up and set down {} {} blocks on top of each other",
            "build a tall tower out of {} {} cubes",
            "arrange {} {} blocks in a vertical stack on the table top",
            "set {} {} cubes on top of each other"};
  }
  std::vector<std::string> instructions(int v) const override {
    const std::string count = std::to_string(count_of(v));
    const std::string color(colors()[static_cast<size_t>(v / 3)].name);
    std::vector<std::string> out;
    for (std::string t : templates()) {
      t.replace(t.find("{}"), 2, count);
      t.replace(t.find("{}"), 2, color);
      out.push_back(t);
    }
    return out;
  }
  bool single_view() const override { return true; }
  double reference_keyframes() const override { return 14.6; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    const StackBlocksParams& p = params_;
    auto s = std::make_unique<StackBlocksScene>();
    sim::BodySpec plate;
    plate.name = "stack_blocks_platform";
    plate.shapes = {box(Vec3(p.platform_half, p.platform_half, p.platform_thickness / 2),
                        Vec3(0, 0, p.platform_thickness / 2), p.platform_color)};
    plate.X_W = sim::make_pose(Vec3(0, 0, -1.0));  // out of the way until an episode places it
    plate.friction = p.block_friction;
    s->platform = world.add_body(plate);
    for (int i = 0; i < p.targets + p.distractors; ++i) {
      sim::BodySpec b;
      const bool target = i < p.targets;
      b.name =
          target ? "target_block" + std::to_string(i) : "distractor_block" + std::to_string(i - p.targets);
      b.shapes = {box(Vec3::Constant(p.block_half), Vec3::Zero(), sim::Rgba{})};
      b.mass_kg = p.block_mass;
      b.friction = p.block_friction;
      b.graspable = true;
      // parked in a row under the table until an episode places them
      b.X_W = sim::make_pose(Vec3(0.1 * i, 0, 0.2));
      (target ? s->targets : s->distractors).push_back(world.add_body(b));
    }
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int v, const Pose& X_WF, Rng& rng) const override {
    const StackBlocksParams& p = params_;
    auto& s = static_cast<StackBlocksScene&>(scene);
    s.count = count_of(v);
    const int target_color = v / 3;
    s.distractor_color = static_cast<int>(rng.below(19));
    if (s.distractor_color >= target_color) ++s.distractor_color;
    for (sim::BodyId b : s.targets) {
      world.set_part_color(world.body_part(b), colors()[static_cast<size_t>(target_color)].rgba);
    }
    for (sim::BodyId b : s.distractors) {
      world.set_part_color(world.body_part(b), colors()[static_cast<size_t>(s.distractor_color)].rgba);
    }
    world.set_body_pose(s.platform, X_WF);

    // the four spawn boxes: quadrant k has its centre at angle (2k + 1) pi / 4 in F
    const double h = p.spawn_half / 2;
    std::vector<Pose> X_FS;
    for (int k = 0; k < 4; ++k) {
      X_FS.push_back(sim::yaw_pose(Vec3((k == 0 || k == 3) ? h : -h, k < 2 ? h : -h, 0), 0.0));
    }
    const double radius = p.block_half * std::sqrt(2.0);  // the footprint's disc
    std::vector<Placement> placed;                        // in F
    for (int attempt = 0; attempt < p.layout_tries; ++attempt) {
      std::vector<BoundarySampler> boxes(4, BoundarySampler(h, h, p.min_distance));
      for (int k = 0; k < 4; ++k) {
        const Vec3 c = X_FS[static_cast<size_t>(k)].inverse() * Vec3::Zero();
        boxes[static_cast<size_t>(k)].occupy(c, p.platform_clear - radius);
      }
      placed.clear();
      for (int i = 0; i < p.targets + p.distractors; ++i) {
        const int first = static_cast<int>(rng.below(4));
        std::optional<Placement> got;
        for (int j = 0; j < 4 && !got; ++j) {
          const int k = (first + j) % 4;
          got = boxes[static_cast<size_t>(k)].sample(rng, radius, p.yaw_lo, p.yaw_hi, p.sample_failures);
          if (got) got->position = X_FS[static_cast<size_t>(k)] * got->position;
        }
        if (!got) break;
        placed.push_back(*got);
        // every block keeps the others away, across box borders too
        for (int k = 0; k < 4; ++k) {
          const Vec3 c = X_FS[static_cast<size_t>(k)].inverse() * got->position;
          boxes[static_cast<size_t>(k)].occupy(c, radius);
        }
      }
      if (static_cast<int>(placed.size()) == p.targets + p.distractors) break;
    }
    TUDP_DEMAND(static_cast<int>(placed.size()) == p.targets + p.distractors,
                "stack_blocks: no room for the blocks");
    for (size_t i = 0; i < placed.size(); ++i) {
      const sim::BodyId b = i < s.targets.size() ? s.targets[i] : s.distractors[i - s.targets.size()];
      const Vec3 c = placed[i].position + Vec3(0, 0, p.block_half + 1e-4);
      world.set_body_pose(b, X_WF * sim::yaw_pose(c, placed[i].yaw));
    }
  }

  std::vector<Waypoint> waypoints(const sim::World& /*world*/, const TaskScene& scene) const override {
    const auto& s = static_cast<const StackBlocksScene&>(scene);
    const StackBlocksParams& p = params_;
    std::vector<Waypoint> out;
    for (int i = 0; i < s.count; ++i) {
      const sim::BodyId block = s.targets[static_cast<size_t>(i)];
      const std::vector<sim::BodyId> below(s.targets.begin(), s.targets.begin() + i);
      const std::string n = " block " + std::to_string(i + 1);
      // the TCP `dz` over the block where it is now, the fingers across two faces; with `clear`, at
      // least `stack_clear` over the stack's top too, so that the hand leaving the stack does not
      // sink onto the block it released
      auto over_block = [this, block, below, platform = s.platform](double dz, bool clear) {
        return [this, block, below, platform, dz, clear](const sim::World& w) {
          Vec3 p_WT = w.body_pose(block).translation() + Vec3(0, 0, dz);
          if (clear)
            p_WT.z() =
                std::max(p_WT.z(), stack_top(w, platform, below).translation().z() + params_.stack_clear);
          return sim::make_pose(p_WT, sim::Quat(tcp_down(grasp_yaw(w, block, platform))));
        };
      };
      // the TCP `dz` above the block, the hand as it is (holding the block)
      auto lift = [block](double dz) {
        return [block, dz](const sim::World& w) {
          return sim::make_pose(w.body_pose(block).translation() + Vec3(0, 0, dz),
                                sim::Quat(tcp_down(yaw_of(w.tcp_pose()))));
        };
      };
      // the TCP that brings the held block over the stack's top block (the platform's centre for the
      // first), `dz` above its top, level and square with it. `choose_yaw`: of the hand's two ways
      // (mod pi), the one with the fingers closing most nearly at right angles to the way to the
      // next block, so that the hand leaves sideways past the released block (the last block: the
      // way in (-pi/4, pi/4]); else the smallest turn
      const sim::BodyId next = i + 1 < s.count ? s.targets[static_cast<size_t>(i + 1)] : sim::BodyId{};
      auto over_stack = [this, block, next, below, platform = s.platform](double dz, bool choose_yaw) {
        return [this, block, next, below, platform, dz, choose_yaw](const sim::World& w) {
          const StackBlocksParams& q = params_;
          const Pose X_WP = w.body_pose(platform);
          const Pose top = stack_top(w, platform, below);
          const Pose X_WB = w.body_pose(block);
          const Pose X_WT = w.tcp_pose();
          const bool held = w.is_attached(w.body_part(block));
          // the hand's yaw and the held block's offset from the TCP (nominal when it is not held:
          // the placement check at reset)
          const double hand_yaw = held ? yaw_of(X_WT) : grasp_yaw(w, block, platform);
          const Vec3 offset = held ? Vec3(X_WB.translation() - X_WT.translation()) : Vec3(0, 0, -q.grasp_dz);
          double turn = sim::wrap_quarter_turn(yaw_of(top) - yaw_of(X_WB));  // square with the stack
          if (choose_yaw) {
            const double h = sim::wrap_quarter_turn(hand_yaw + turn);
            double yaw = h;
            if (next.value >= 0) {
              const Vec3 d = w.body_pose(next).translation() - X_WP.translation();
              yaw = across(h, h > 0 ? h - kPi / 2 : h + kPi / 2, d);
            }
            turn = yaw - hand_yaw;
          }
          const Vec3 centre = top.translation() + Vec3(0, 0, q.block_half + dz);
          if (!held) {
            return sim::make_pose(centre - Eigen::AngleAxisd(turn, Vec3::UnitZ()) * offset,
                                  sim::Quat(tcp_down(hand_yaw + turn)));
          }
          // the held block level over the stack (the squeeze tilts it a few degrees in the hand, and
          // a tilted block lands on an edge): the hand placed where that puts the block
          const Pose X_WBd = sim::yaw_pose(centre, yaw_of(X_WB) + turn);
          return X_WBd * X_WB.inverse() * X_WT;
        };
      };
      out.push_back(
          {"above" + n, Pose::Identity(), true, false, false, over_block(p.grasp_dz + p.approach, true)});
      out.push_back({"grasp" + n, Pose::Identity(), false, true, true, over_block(p.grasp_dz, false)});
      out.push_back({"lift" + n, Pose::Identity(), false, true, true, lift(p.grasp_dz + p.lift)});
      out.push_back({"above the stack with" + n, Pose::Identity(), false, false, false,
                     over_stack(p.drop_gap + p.above_stack, true)});
      out.push_back({"release" + n + " on the stack", Pose::Identity(), true, true, true,
                     over_stack(p.drop_gap, false)});
    }
    return out;
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const StackBlocksScene&>(scene);
    const Pose X_WV = world.body_pose(s.platform) * sim::make_pose(volume_centre());
    int on = 0;
    for (sim::BodyId b : s.targets) on += body_in_volume(world, b, X_WV, volume_half()) ? 1 : 0;
    const bool stacked = on >= s.count;
    const bool free = world.attachments().empty();
    return {
        stacked && free,
        {{std::to_string(s.count) + " target blocks on the platform", stacked}, {"nothing grasped", free}}};
  }

 private:
  static int count_of(int v) { return 2 + v % 3; }
  // the stack's top: the pose of its highest block in the success volume (else the platform's),
  // moved up to its top face
  Pose stack_top(const sim::World& w, sim::BodyId platform, const std::vector<sim::BodyId>& stacked) const {
    const Pose X_WP = w.body_pose(platform);
    const Pose X_WV = X_WP * sim::make_pose(volume_centre());
    Pose top = X_WP;
    top.translation().z() += params_.platform_thickness;
    for (sim::BodyId b : stacked) {
      const Pose X_WB = w.body_pose(b);
      if (body_in_volume(w, b, X_WV, volume_half()) &&
          X_WB.translation().z() + params_.block_half > top.translation().z()) {
        top = X_WB;
        top.translation().z() += params_.block_half;
      }
    }
    return top;
  }
  Vec3 volume_half() const {
    const StackBlocksParams& p = params_;
    const double xy = p.platform_half - p.volume_inset;
    return Vec3(xy, xy, (p.volume_hi - p.volume_lo) / 2);
  }
  Vec3 volume_centre() const {
    const StackBlocksParams& p = params_;
    return Vec3(0, 0, p.platform_thickness + (p.volume_lo + p.volume_hi) / 2);
  }
  StackBlocksParams params_;
};

}  // namespace

std::unique_ptr<Task> make_stack_blocks() {
  return std::make_unique<StackBlocks>();
}

}  // namespace tudp::tasks
