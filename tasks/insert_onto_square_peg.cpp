// insert_onto_square_peg
//
// Description: a square ring (a square frame of four bars, graspable) lying flat on the table and,
// beside it, a base bar with three upright square spokes in a row (their tops chamfered). The robot
// grasps the ring by one bar (the fingers across it, one inside the ring's hole), lifts it, carries it
// above the spoke of the variation's colour, square with the spoke, lowers it until its bottom is just
// over the spoke's top and releases it, so that it drops over the spoke and slides down to the base.
//
// Randomizations: the task frame F (the middle of the keyposes, on the table) at a uniform position
// with x in [0.10, 0.28] and y in [-0.18, 0.18], yaw uniform in [-pi, pi]; the base's centre line at
// x_F = 0.08 with the spokes at y_F = -0.11, 0, 0.11. Per episode, as RLBench's init_episode does,
// the ring is re-sampled in a boundary beside the base, the box x in [-0.20, 0.00], y in [-0.16,
// 0.16] of F: its footprint disc (radius 0.062 m) inside it, yaw uniform in [-pi, pi]. Variation v:
// a spoke chosen uniformly is coloured colors[v]; the other two get two distinct colours uniform
// among the 19 others. The grasp follows the ring's yaw: over the bar nearest the robot's base unless
// it faces the spokes (then the next nearest), the hand's yaw that of the two (mod pi) in (-pi/2,
// pi/2].
//
// Success: the ring overlaps all 4 success volumes around the chosen spoke at once ("ring on the
// target spoke"). The volumes are thin boxes beside the spoke's four faces, from 1 mm off a face to
// 2 clearances (17 mm) off it, as wide as the face, from the base's top up to 3 cm above it: a ring
// around the spoke, low on it, has a bar in each of them, and nothing else puts a bar in all four.
#include <array>
#include <cmath>
#include <memory>
#include <numbers>

#include "sim/error.h"
#include "tasks/colors.h"
#include "tasks/scene_util.h"
#include "tasks/spawn.h"

namespace tudp::tasks {
namespace {

struct SquarePegParams {
  // the ring (its frame at its centre, at the bars' mid-height): four bars around a square hole. The
  // hole's half size exceeds the spoke's by `hole_half - spoke_half` (8 mm), the clearance that lets
  // a ring released level and within a few mm of the spoke's axis drop over it; and a hand open to
  // 8 cm over a bar puts its inner finger inside the hole, clear of the opposite bar
  double hole_half = 0.030, bar_width = 0.014, bar_height = 0.016;
  double ring_mass = 0.06, ring_friction = 0.4;
  sim::Rgba ring_color{0.85F, 0.55F, 0.15F, 1.0F};
  // the ring's spawn boundary in F (its centre and half sizes)
  Vec3 ring_boundary_at = Vec3(-0.10, 0.0, 0.0);
  double ring_boundary_half_x = 0.10, ring_boundary_half_y = 0.16;
  // the grasp's bar: its distance from the robot's base plus this (m) times how squarely it faces the
  // spokes' base
  double facing_base_penalty = 0.2;
  // the base (a bar along y_F, its centre line at x_F = base_x) and the spokes on it (square
  // columns of half size spoke_half, with a chamfered top that guides a ring a little off-axis)
  double base_x = 0.08, base_half_x = 0.03, base_half_y = 0.15, base_height = 0.01;
  double spoke_spacing = 0.11;  // a ring on a spoke stays 3 cm clear of its neighbours
  double spoke_half = 0.022, spoke_height = 0.10, chamfer_height = 0.008, chamfer_top_half = 0.014;
  double base_friction = 0.4;
  sim::Rgba base_color{0.30F, 0.30F, 0.32F, 1.0F};
  // the success volumes (in the spoke's frame, at its foot on the base's top)
  double volume_gap = 0.001, volume_height = 0.03;
  // waypoints (m). The pads span +-9 mm around the TCP and the finger tips reach 9.6 mm below it
  double grasp_dz = 0.004;    // TCP above the ring's frame (the tips 2.4 mm over the table)
  double approach = 0.08;     // above the grasp before it
  double lift = 0.15;         // above the grasp after it
  double above_spoke = 0.06;  // the ring's bottom over the spoke's top, before lowering
  double drop_gap = 0.012;    // the ring's bottom over the spoke's top at the release
  SpawnSpec spawn{0.10, 0.28, -0.18, 0.18, -kPi, kPi};
};

struct SquarePegScene : TaskScene {
  sim::BodyId ring, base;
  std::array<sim::BodyId, 3> spokes;
  int target = 0;                     // the spoke coloured colors[v]
  std::array<int, 2> other_colors{};  // of the other two spokes, in spoke order
};

// A frustum of a square pyramid (bottom half size `lo`, top half size `hi`, `height`), its bottom
// centre at the origin: one convex piece, faces wound counter-clockwise seen from outside.
std::shared_ptr<const sim::TriMesh> frustum_mesh(double lo, double hi, double height) {
  auto m = std::make_shared<sim::TriMesh>();
  const double s[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};  // counter-clockwise seen from above
  for (const auto& c : s)
    m->vertices.emplace_back(static_cast<float>(c[0] * lo), static_cast<float>(c[1] * lo), 0.0F);
  for (const auto& c : s)
    m->vertices.emplace_back(static_cast<float>(c[0] * hi), static_cast<float>(c[1] * hi),
                             static_cast<float>(height));
  m->triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}};  // bottom (facing down), top (up)
  for (std::uint32_t k = 0; k < 4; ++k) {
    const std::uint32_t n = (k + 1) % 4;
    m->triangles.push_back({k, n, 4 + n});
    m->triangles.push_back({k, 4 + n, 4 + k});
  }
  m->source = "insert_onto_square_peg: spoke chamfer";
  return m;
}

class InsertOntoSquarePeg : public Task {
 public:
  std::string name() const override { return "insert_onto_square_peg"; }
  int variations() const override { return 20; }
  std::vector<std::string> templates() const override {
    return {"put the ring on the {} spoke", "slide the ring onto the {} colored spoke",
            "place the ring onto the {} spoke"};
  }
  std::vector<std::string> instructions(int v) const override {
    return fill_all(templates(), std::string(colors()[static_cast<size_t>(v)].name));
  }
  bool single_view() const override { return false; }
  double reference_keyframes() const override { return 5.0; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    const SquarePegParams& p = params_;
    auto s = std::make_unique<SquarePegScene>();
    // the ring: bars along x of its frame at +-y, and along y at +-x
    sim::BodySpec ring;
    ring.name = "square_ring";
    const double c = p.hole_half + p.bar_width / 2;  // a bar's centre line
    const double len = p.hole_half + p.bar_width;    // a bar's half length (the corners shared)
    const double hw = p.bar_width / 2, hh = p.bar_height / 2;
    ring.shapes = {box(Vec3(len, hw, hh), Vec3(0, c, 0), p.ring_color),
                   box(Vec3(len, hw, hh), Vec3(0, -c, 0), p.ring_color),
                   box(Vec3(hw, p.hole_half, hh), Vec3(c, 0, 0), p.ring_color),
                   box(Vec3(hw, p.hole_half, hh), Vec3(-c, 0, 0), p.ring_color)};
    ring.mass_kg = p.ring_mass;
    ring.friction = p.ring_friction;
    ring.graspable = true;
    ring.X_W = sim::make_pose(Vec3(0.5, 0.5, 0.2));  // parked under the table until an episode places it
    s->ring = world.add_body(ring);

    sim::BodySpec base;
    base.name = "spoke_base";
    base.shapes = {box(Vec3(p.base_half_x, p.base_half_y, p.base_height / 2), Vec3(0, 0, p.base_height / 2),
                       p.base_color)};
    base.friction = p.base_friction;
    base.X_W = sim::make_pose(Vec3(0, 0, -1.0));
    s->base = world.add_body(base);

    // a spoke (its frame at its foot): a square column and its chamfered top, static
    const double column = p.spoke_height - p.chamfer_height;
    const auto chamfer = frustum_mesh(p.spoke_half, p.chamfer_top_half, p.chamfer_height);
    for (int k = 0; k < 3; ++k) {
      sim::BodySpec b;
      b.name = "spoke" + std::to_string(k);
      b.shapes = {box(Vec3(p.spoke_half, p.spoke_half, column / 2), Vec3(0, 0, column / 2), sim::Rgba{}),
                  sim::ShapeInstance{sim::Mesh{chamfer, sim::MeshCollision::kConvexHull},
                                     sim::make_pose(Vec3(0, 0, column)), sim::Rgba{}}};
      b.friction = p.base_friction;
      b.X_W = sim::make_pose(Vec3(0.2 * k, 0, -1.0));
      s->spokes[static_cast<size_t>(k)] = world.add_body(b);
    }
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int v, const Pose& X_WF, Rng& rng) const override {
    const SquarePegParams& p = params_;
    auto& s = static_cast<SquarePegScene&>(scene);
    s.target = static_cast<int>(rng.below(3));
    // two distinct colours among the 19 others
    int a = static_cast<int>(rng.below(19));
    if (a >= v) ++a;
    int b = static_cast<int>(rng.below(18));
    if (b >= std::min(a, v)) ++b;
    if (b >= std::max(a, v)) ++b;
    s.other_colors = {a, b};
    for (int k = 0, o = 0; k < 3; ++k) {
      const int color = k == s.target ? v : s.other_colors[static_cast<size_t>(o++)];
      world.set_part_color(world.body_part(s.spokes[static_cast<size_t>(k)]),
                           colors()[static_cast<size_t>(color)].rgba);
    }
    BoundarySampler sampler(p.ring_boundary_half_x, p.ring_boundary_half_y);
    const double radius = (p.hole_half + p.bar_width) * std::sqrt(2.0);
    const auto q = sampler.sample(rng, radius, -kPi, kPi);
    TUDP_DEMAND(q.has_value(), "insert_onto_square_peg: no room for the ring");
    world.set_body_pose(
        s.ring,
        X_WF * sim::yaw_pose(p.ring_boundary_at + q->position + Vec3(0, 0, p.bar_height / 2 + 1e-4), q->yaw));
    world.set_body_pose(s.base, X_WF * sim::make_pose(Vec3(p.base_x, 0, 0)));
    for (int k = 0; k < 3; ++k) {
      const Vec3 foot(p.base_x, (k - 1) * p.spoke_spacing, p.base_height);
      world.set_body_pose(s.spokes[static_cast<size_t>(k)], X_WF * sim::make_pose(foot));
    }
  }

  std::vector<Waypoint> waypoints(const sim::World& /*world*/, const TaskScene& scene) const override {
    const auto& s = static_cast<const SquarePegScene&>(scene);
    const SquarePegParams& p = params_;
    const sim::BodyId ring = s.ring, base = s.base, spoke = s.spokes[static_cast<size_t>(s.target)];
    // the TCP gripping the ring: over the centre of the bar nearest the robot's base, the fingers
    // across the bar; `dz` above the grasp
    auto grasp = [this, ring, base](double dz) {
      return [this, ring, base, dz](const sim::World& w) { return grasp_pose(w, ring, base, dz); };
    };
    // the TCP `dz` straight above where it is now, the hand as it is (not held, the placement check
    // at reset: above the grasp)
    auto lift = [this, ring, base](double dz) {
      return [this, ring, base, dz](const sim::World& w) {
        if (!w.is_attached(w.body_part(ring))) return grasp_pose(w, ring, base, dz);
        Pose X_WT = w.tcp_pose();
        X_WT.translation().z() += dz;
        return X_WT;
      };
    };
    // the TCP that puts the held ring level and centred over the spoke, square with it (the
    // smallest turn), its bottom `gap` above the spoke's top (the squeeze tilts the ring a little in
    // the hand: the hand goes where that puts the ring level). Not held (the placement check at
    // reset): the ring as the grasp would hold it
    auto over_spoke = [this, ring, base, spoke](double gap) {
      return [this, ring, base, spoke, gap](const sim::World& w) {
        const SquarePegParams& q = params_;
        const Pose X_WR = w.body_pose(ring);
        const Pose X_RT = w.is_attached(w.body_part(ring))
                              ? Pose(X_WR.inverse() * w.tcp_pose())
                              : Pose(X_WR.inverse() * grasp_pose(w, ring, base, 0.0));
        const Pose X_WS = w.body_pose(spoke);
        const double yaw = yaw_of(X_WR) + sim::wrap_quarter_turn(yaw_of(X_WS) - yaw_of(X_WR));
        const Vec3 centre = X_WS.translation() + Vec3(0, 0, q.spoke_height + gap + q.bar_height / 2);
        return Pose(sim::yaw_pose(centre, yaw) * X_RT);
      };
    };
    return {
        {"above the ring", Pose::Identity(), true, false, false, grasp(p.approach)},
        {"grasp the ring", Pose::Identity(), false, true, true, grasp(0.0)},
        {"lift the ring", Pose::Identity(), false, true, true, lift(p.lift)},
        {"above the target spoke", Pose::Identity(), false, false, false, over_spoke(p.above_spoke)},
        {"lower the ring onto the spoke", Pose::Identity(), true, true, true, over_spoke(p.drop_gap)},
    };
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const SquarePegScene&>(scene);
    const SquarePegParams& p = params_;
    const Pose X_WS = world.body_pose(s.spokes[static_cast<size_t>(s.target)]);
    const double depth = 2 * (p.hole_half - p.spoke_half);  // off the face
    const double off = p.spoke_half + p.volume_gap + depth / 2;
    const Vec3 half(depth / 2, p.spoke_half, p.volume_height / 2);
    bool all = true;
    for (int k = 0; k < 4; ++k) {
      const Pose X_SV =
          sim::yaw_pose(Vec3(0, 0, 0), k * kPi / 2) * sim::make_pose(Vec3(off, 0, p.volume_height / 2));
      all = all && body_in_volume(world, s.ring, X_WS * X_SV, half);
    }
    return {all, {{"ring on the target spoke", all}}};
  }

 private:
  // the TCP over the centre of one of the ring's bars, the fingers across it, `dz` above the grasp:
  // the bar nearest the robot's base, unless it faces the spokes' base (the hand, long along the
  // fingers' closing direction, would reach over the spokes)
  Pose grasp_pose(const sim::World& w, sim::BodyId ring, sim::BodyId base, double dz) const {
    const SquarePegParams& p = params_;
    const Pose X_WR = w.body_pose(ring);
    const Vec3 robot = w.robot_config().X_WB.translation();
    const Vec3 to_base = w.body_pose(base).linear().col(0);  // +x_F: the ring lies on the base's -x_F side
    const double c = p.hole_half + p.bar_width / 2;
    Vec3 best = Vec3::Zero();
    double best_d = 1e9, best_a = 0;
    for (int k = 0; k < 4; ++k) {
      const double a = k * kPi / 2;
      const Vec3 normal = X_WR.linear() * Vec3(std::cos(a), std::sin(a), 0);
      const Vec3 bar = X_WR * Vec3(c * std::cos(a), c * std::sin(a), 0);
      const double d =
          (bar - robot).head<2>().norm() + p.facing_base_penalty * std::max(0.0, normal.dot(to_base));
      if (d < best_d - 1e-9) {
        best_d = d;
        best = bar;
        best_a = yaw_of(X_WR) + a;
      }
    }
    // the fingers close along (-sin yaw, cos yaw): along the bar's normal (angle best_a)
    const double yaw = sim::wrap_half_turn(best_a - kPi / 2);
    return sim::make_pose(best + Vec3(0, 0, p.grasp_dz + dz), sim::Quat(tcp_down(yaw)));
  }

  SquarePegParams params_;
};

}  // namespace

std::unique_ptr<Task> make_insert_onto_square_peg() {
  return std::make_unique<InsertOntoSquarePeg>();
}

}  // namespace tudp::tasks
