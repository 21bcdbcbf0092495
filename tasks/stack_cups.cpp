// stack_cups
//
// Description: three tapered cups stand upright on the table, open at the top. Each cup is hollow: a
// bottom disc and a ring of 12 wall staves (boxes tilted with the taper, wider at the rim), so
// that one cup slides into another and rests on its walls, its rim `nest_step` above the other's. The
// base cup (cup 2) has the variation's colour. The robot grasps cup 1 by its wall just below the rim
// (the fingers closing across the middle of a wall piece, on the side facing the robot where the hand
// stays clear of the other cups), lifts it, carries it above the base cup, lowers it in and releases it a
// little above where it rests; then the same with cup 3 onto the stack (10 keyframes).
//
// Randomizations: the task frame F (the centre of the cups' boundary box, on the table) at a uniform
// position with x in [0.12, 0.28] and y in [-0.12, 0.12], yaw uniform in [-pi, pi]. Variation v: the
// base cup is coloured colors[v]; the other two cups get two different colours uniform among the 19
// others. Per episode, the three cups are re-sampled by rejection sampling in the box |x| <= 0.18,
// |y| <= 0.20 of F, footprint discs of radius 0.075 m inside it and apart (room for the open fingers
// beside a rim), centres at least 0.05 m apart (RLBench's), no rotation (square with F).
//
// Keyposes: z down to about 0.842 m against PerAct's 0.87: the grasp is just below the rim of our
// 10 cm cups.
//
// Success: some part of each of both other cups lies in the success volume inside the base cup (a
// box of half size 1.2 x 1.2 cm on its axis, from its bottom to 3 cm over its rim; RLBench's proximity
// sensor detects any part of a cup) ("cups in the base cup"), and nothing is attached to the gripper
// ("nothing grasped").
#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/error.h"
#include "tasks/colors.h"
#include "tasks/scene_util.h"
#include "tasks/spawn.h"

namespace tudp::tasks {
namespace {

struct StackCupsParams {
  // a cup (its frame at its bottom centre, z up): outer radius at the bottom and at the rim, height,
  // the wall's horizontal thickness, the bottom disc's thickness, the wall pieces around
  double bottom_r = 0.028, rim_r = 0.042, height = 0.10;
  double wall = 0.006, bottom_t = 0.006;
  // 12 wall pieces of 30 degrees: the grasp is at the middle of one (a pad, 17.5 mm wide, fits on
  // its 2 cm of arc; across a seam between two thin pieces Bullet pushes the pads out sideways)
  int pieces = 12;
  double cup_mass = 0.1, cup_friction = 0.6;
  // how far a cup resting inside another stands above it: the wall's horizontal thickness over the
  // taper's slope (dr/dz = 0.14) is 4.3 cm; the staves' bottom corners (each stave as wide as the
  // chord at mid-height) stand out a little and hold it 6 mm higher (measured)
  double nest_step = 0.049;
  // spawning: the boundary box in F (half sizes), a footprint disc per cup. The disc keeps the next
  // rim clear of the open outer finger (4 cm + the pad beyond the wall)
  double box_half_x = 0.18, box_half_y = 0.20;
  double footprint = 0.075;
  double min_distance = 0.05;  // between cup centres (RLBench's; the footprints keep them further)
  int sample_failures = 100;
  int layout_tries = 50;
  // the success volume in the base cup's frame (any part of the other cups in it)
  double volume_half_xy = 0.012;
  // up to 3 cm over the base cup's rim: the third cup's bottom rests two nest steps (and a few
  // millimetres of jitter) up, level with the rim
  double volume_top = 0.13;
  // waypoints (m). The grasp: the TCP `grasp_below` under the rim, in the wall's middle (the pads
  // span +-9 mm, their lower edge 2 cm under the rim: 3.7 cm over the rim of the cup below when the
  // held cup is released `drop_gap` over where it rests)
  double grasp_below = 0.011;
  // the hand (fingers and palm, 0.2 m along the fingers' closing) kept clear of the other rims
  double hand_half = 0.11, hand_clear = 0.04;
  double approach = 0.08;      // the TCP over the grasp before it
  double lift_clear = 0.04;    // the held cup's bottom over the highest rim after the lift
  double above_stack = 0.035;  // the held cup's bottom over the stack's top rim before the lowering
  // the held cup's bottom over where it would rest at the release: it drops in (the taper leaves
  // 1.7 mm of radial play there, more than the hand's error; a higher drop rocks the stack)
  double drop_gap = 0.012;
  SpawnSpec spawn{0.12, 0.28, -0.12, 0.12, -kPi, kPi};
};

struct StackCupsScene : TaskScene {
  sim::BodyId cups[3];  // cup 1, the base cup (cup 2), cup 3
  int colors[3] = {0, 0, 0};
};

// a tapered cup: the bottom disc and the ring of wall pieces, its frame at the bottom centre
sim::BodySpec cup_spec(const StackCupsParams& p, int i) {
  sim::BodySpec b;
  b.name = "cup" + std::to_string(i + 1);
  const double step = 2 * kPi / p.pieces;
  // the bottom: a prism under the staves, its edges at the staves' middles
  b.shapes.push_back(sim::ShapeInstance{
      sim::Mesh{prism(p.bottom_r / std::cos(step / 2), 0.0, p.bottom_t, p.pieces, 0.0, b.name + " bottom"),
                sim::MeshCollision::kConvexHull},
      Pose::Identity(),
      {}});
  const double slope = (p.rim_r - p.bottom_r) / p.height;
  const double z0 = p.bottom_t, z1 = p.height;
  const double out0 = p.bottom_r + slope * z0, out1 = p.rim_r;
  const double theta = std::atan(slope);
  const double zm = (z0 + z1) / 2, r_c = (out0 + out1) / 2 - p.wall / 2;
  const Vec3 half(p.wall * std::cos(theta) / 2, (out0 + out1) / 2 * std::tan(step / 2),
                  (z1 - z0) / std::cos(theta) / 2);
  for (int k = 0; k < p.pieces; ++k) {
    const Pose X = sim::yaw_pose(Vec3::Zero(), (k + 0.5) * step) * sim::make_pose(Vec3(r_c, 0, zm)) *
                   sim::make_pose(Vec3::Zero(), sim::Quat(Eigen::AngleAxisd(theta, Vec3::UnitY())));
    b.shapes.push_back(sim::ShapeInstance{sim::Box{half}, X, sim::Rgba{}});
  }
  b.mass_kg = p.cup_mass;
  b.friction = p.cup_friction;
  b.graspable = true;
  b.X_W = sim::make_pose(Vec3(0.2 * i, 0.6, 0.2));  // parked until an episode places it
  return b;
}

class StackCups : public Task {
 public:
  std::string name() const override { return "stack_cups"; }
  int variations() const override { return 20; }
  std::vector<std::string> templates() const override {
    return {"stack the other cups on top of the {} cup",
            "place two of the cups onto the odd cup out",
            "put the remaining two cups on top of the {} cup",
            "pick up and set the cups down into the {} cup",
            "create a stack of cups with the {} cup as its base",
            "keeping the {} cup on the table, stack the other two onto it"};
  }
  std::vector<std::string> instructions(int v) const override {
    return fill_all(templates(), std::string(colors()[static_cast<size_t>(v)].name));
  }
  bool single_view() const override { return false; }
  double reference_keyframes() const override { return 10.0; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    auto s = std::make_unique<StackCupsScene>();
    for (int i = 0; i < 3; ++i) s->cups[i] = world.add_body(cup_spec(params_, i));
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int v, const Pose& X_WF, Rng& rng) const override {
    const StackCupsParams& p = params_;
    auto& s = static_cast<StackCupsScene&>(scene);
    // the base cup's colour, then two different others
    s.colors[1] = v;
    s.colors[0] = static_cast<int>(rng.below(19));
    if (s.colors[0] >= v) ++s.colors[0];
    s.colors[2] = static_cast<int>(rng.below(18));
    for (int c : {std::min(v, s.colors[0]), std::max(v, s.colors[0])}) {
      if (s.colors[2] >= c) ++s.colors[2];
    }
    for (int i = 0; i < 3; ++i) {
      world.set_part_color(world.body_part(s.cups[i]), colors()[static_cast<size_t>(s.colors[i])].rgba);
    }
    std::vector<Placement> placed;
    for (int attempt = 0; attempt < p.layout_tries && placed.size() < 3; ++attempt) {
      BoundarySampler box(p.box_half_x, p.box_half_y, p.min_distance);
      placed.clear();
      for (int i = 0; i < 3; ++i) {
        const auto got = box.sample(rng, p.footprint, 0.0, 0.0, p.sample_failures);
        if (!got) break;
        placed.push_back(*got);
      }
    }
    TUDP_DEMAND(placed.size() == 3, "stack_cups: no room for the cups");
    for (int i = 0; i < 3; ++i) {
      const Vec3 c = placed[static_cast<size_t>(i)].position + Vec3(0, 0, 1e-4);
      world.set_body_pose(s.cups[i], X_WF * sim::make_pose(c));
    }
  }

  std::vector<Waypoint> waypoints(const sim::World& /*world*/, const TaskScene& scene) const override {
    const auto& s = static_cast<const StackCupsScene&>(scene);
    const StackCupsParams& p = params_;
    const double rim_mid = p.rim_r - p.wall / 2 - (p.rim_r - p.bottom_r) / p.height * p.grasp_below;
    const double grip = p.height - p.grasp_below;  // the TCP over the cup's frame at the grasp
    std::vector<Waypoint> out;
    const sim::BodyId moved[2] = {s.cups[0], s.cups[2]};
    for (int i = 0; i < 2; ++i) {
      const sim::BodyId cup = moved[i];
      // the cup it goes into: the base cup, then the first cup (the top of the stack)
      const sim::BodyId below = i == 0 ? s.cups[1] : s.cups[0];
      const sim::BodyId base = s.cups[1];
      const std::string n = " cup " + std::to_string(i == 0 ? 1 : 3);
      // the TCP `dz` over the grasp on the cup where it is now: in the middle of a wall piece, the
      // fingers closing across the wall (radially), so that the hand lies along the radius there
      auto at_wall = [this, cup, s_cups = std::vector<sim::BodyId>(s.cups, s.cups + 3), rim_mid,
                      grip](double dz) {
        return [this, cup, s_cups, rim_mid, grip, dz](const sim::World& w) {
          const Pose X_WC = w.body_pose(cup);
          const Vec3 c = X_WC.translation();
          std::vector<Vec3> others;
          for (sim::BodyId o : s_cups) {
            if (!(o == cup)) others.push_back(w.body_pose(o).translation());
          }
          const double phi =
              grasp_angle(c, yaw_of(X_WC), w.robot_config().X_WB.translation(), others, rim_mid);
          const Vec3 p_WT = c + Vec3(rim_mid * std::cos(phi), rim_mid * std::sin(phi), grip + dz);
          return sim::make_pose(p_WT, sim::Quat(tcp_down(sim::wrap_half_turn(phi + kPi / 2))));
        };
      };
      // the TCP that puts the held cup's bottom `dz` above where it would rest in `below` (its frame
      // moved up one nest step), level, square with `below` (the squeeze may tilt the cup a little
      // in the hand: the hand goes where that puts the cup level); `over_rims`: at least `lift_clear`
      // over the highest rim instead, and straight above where the cup is. Not held (the placement
      // check at reset): the cup at its nominal place in the hand.
      auto place = [this, cup, below, base, at_wall](double dz, bool over_rims) {
        return [this, cup, below, base, at_wall, dz, over_rims](const sim::World& w) {
          const StackCupsParams& q = params_;
          const Pose X_WD = w.body_pose(below);
          Vec3 target = (X_WD * sim::make_pose(Vec3(0, 0, q.nest_step))).translation() + Vec3(0, 0, dz);
          const double yaw = yaw_of(X_WD);
          const Pose X_WC = w.body_pose(cup);
          if (over_rims) {
            const double top =
                std::max(w.body_pose(base).translation().z(), X_WD.translation().z()) + q.height;
            target = Vec3(X_WC.translation().x(), X_WC.translation().y(), top + q.lift_clear);
          }
          if (!w.is_attached(w.body_part(cup))) {
            const Pose X_TC = at_wall(0.0)(w).inverse() * X_WC;  // the cup in the hand at the grasp
            return sim::yaw_pose(target, yaw) * X_TC.inverse();
          }
          return sim::yaw_pose(target, over_rims ? yaw_of(X_WC) : yaw) * X_WC.inverse() * w.tcp_pose();
        };
      };
      out.push_back({"above" + n, Pose::Identity(), true, false, false, at_wall(p.approach)});
      out.push_back({"grasp" + n, Pose::Identity(), false, true, true, at_wall(0.0)});
      out.push_back({"lift" + n, Pose::Identity(), false, true, true, place(0.0, true)});
      out.push_back({"above the stack with" + n, Pose::Identity(), false, false, false,
                     place(p.height + p.above_stack - p.nest_step, false)});
      out.push_back({"lower and release" + n + " into the stack", Pose::Identity(), true, true, true,
                     place(p.drop_gap, false)});
    }
    return out;
  }

  // The grasp's angle about the cup at c (yaw its yaw): the middle of one of its wall pieces. The hand
  // lies along the radius there, `hand_half` each way from the TCP, at the height of the rims: of
  // the pieces whose hand line passes at least `hand_clear` clear of the other cups' rims, the one
  // nearest the way to the robot's base (else the clearest)
  double grasp_angle(const Vec3& c, double yaw, const Vec3& robot, const std::vector<Vec3>& others,
                     double rim_mid) const {
    const StackCupsParams& p = params_;
    const double step = 2 * kPi / p.pieces;
    const Vec3 to_robot = (robot - c).normalized();
    double best = 0, best_score = -1e9, clearest = 0, best_clear = -1e9;
    for (int k = 0; k < p.pieces; ++k) {
      const double phi = yaw + (k + 0.5) * step;
      const Vec3 u(std::cos(phi), std::sin(phi), 0);
      double clear = 1e9;
      for (const Vec3& o : others) {
        const Vec3 d = o - c;
        const double t =
            std::clamp(Vec3(d.x(), d.y(), 0).dot(u), rim_mid - p.hand_half, rim_mid + p.hand_half);
        clear = std::min(clear, (Vec3(d.x(), d.y(), 0) - t * u).norm() - p.rim_r);
      }
      if (clear > best_clear) best_clear = clear, clearest = phi;
      const double score = u.dot(Vec3(to_robot.x(), to_robot.y(), 0));
      if (clear >= p.hand_clear && score > best_score) best_score = score, best = phi;
    }
    return best_score > -1e8 ? best : clearest;
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const StackCupsScene&>(scene);
    const StackCupsParams& p = params_;
    const Pose X_WV = world.body_pose(s.cups[1]) * sim::make_pose(Vec3(0, 0, p.volume_top / 2));
    const Vec3 half(p.volume_half_xy, p.volume_half_xy, p.volume_top / 2);
    bool in = true;
    for (int i : {0, 2}) in = in && body_in_volume(world, s.cups[static_cast<size_t>(i)], X_WV, half);
    const bool free = world.attachments().empty();
    return {in && free, {{"cups in the base cup", in}, {"nothing grasped", free}}};
  }

 private:
  StackCupsParams params_;
};

}  // namespace

std::unique_ptr<Task> make_stack_cups() {
  return std::make_unique<StackCups>();
}

}  // namespace tudp::tasks
