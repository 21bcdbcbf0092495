// place_cups
//
// Description: three mugs stand upright on the table beside a mug tree. A mug is hollow: a bottom
// (a 12-gon prism) and a ring of 12 wall staves (boxes), with a handle on one side, a loop of three
// boxes (a top arm flush with the rim, a bottom arm and an outer bar) around a hole 2.4 cm deep and
// 3.9 cm high. The mug tree is a trunk on a round base with three horizontal spokes (square rods, 1 cm) at
// 120 degrees, 0.45 m above the table. For each of the first N mugs in turn (each to the free spoke nearest
// to it) the robot grasps the rim on the side opposite the handle (the fingers closing across the wall, along
// the mug's radius through the handle), lifts it a little, carries it beside the tip of the spoke with the
// handle's hole on the spoke's axis, slides it along the spoke towards the trunk in a straight line,
// the spoke passing through the hole just under the handle's top arm, the mug tilted about the spoke
// as it will hang, and releases it: the mug drops about 6 mm onto the spoke and hangs from it by its
// handle; the hand backs out along its fingers (6 keyframes per mug).
//
// Randomizations: the task frame F (on the table, the middle of the keyposes) at a uniform position
// with x in [0.10, 0.24] and y in [-0.14, 0.14], yaw uniform in [-pi/2, pi/2]; the tree's trunk at
// (0.05, 0) in F, its spokes at 0, 120 and 240 degrees about z_F. Variation v: N = v + 1 mugs to hang.
// Per episode the three mugs are re-sampled by rejection sampling in a box (half size 0.28 m) about
// F's origin: footprint discs of radius 0.068 m (the mug and its handle) inside the box, clear of
// each other and of the tree's base, centres at least 0.1 m apart (RLBench's), yaw uniform in
// [-pi, pi]; a layout is also rejected when a grasp would not be clean (the outer finger too near
// another mug, the hand too near the trunk, the grasp under 0.18 m from the trunk, where the arm over
// it would reach the spokes, the grasp further from the robot's base than the trunk (by 5 cm), where
// the arm would reach over the tree, or over 0.25 m from F (the planner's workspace is 0.2 m around the spawn
// box: the placement check rejects the rare layouts beyond it).
//
// Success: each of the first N mugs has its handle's top arm in the success volume of a spoke (a box
// along the spoke, from the trunk to the tip, about the rod and a little over it), no two mugs on the
// same spoke, and each such mug clear of the table ("mug i on a spoke"); nothing is attached to the
// gripper ("nothing grasped").
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "sim/error.h"
#include "tasks/scene_util.h"
#include "tasks/spawn.h"  // Placement

namespace tudp::tasks {
namespace {

struct PlaceCupsParams {
  // a mug (its frame at its bottom centre, z up, the handle along +x): outer radius, height, the
  // wall's thickness, the bottom's thickness; 12 wall staves, one centred at +x (the handle's) and
  // one at -x (the grasp's: a pad, 17.5 mm wide, fits on its 1.9 cm face)
  double radius = 0.035, height = 0.10, wall = 0.005, bottom_t = 0.006;
  int pieces = 12;
  double mug_mass = 0.12, mug_friction = 0.6;
  // the handle: its thickness along y, the arms' and bar's thickness, the hole (radial x vertical).
  // The top arm is flush with the rim, so that a hanging mug pivots about its rim there and the
  // fingers, on the opposite rim, are left behind as it swings down
  double handle_half_y = 0.006, handle_bar = 0.006;
  double hole_w = 0.024, hole_h = 0.039;
  double handle_embed = 0.002;  // the arms reach into the wall
  std::array<sim::Rgba, 3> mug_colors = {sim::Rgba{0.85F, 0.85F, 0.82F, 1.0F},
                                         sim::Rgba{0.75F, 0.20F, 0.15F, 1.0F},
                                         sim::Rgba{0.20F, 0.35F, 0.70F, 1.0F}};
  // the tree (its frame at its trunk's foot, on the table): a round base, a trunk, three spokes at
  // 120 degrees, `spoke_z` over the table: a hanging mug (tilted about the spoke, up to 11 cm below
  // its axis) stays over the hand that grasps a mug on the table (its top 27 cm over the table), and
  // the spokes over the hand above a grasp (31 cm)
  Vec3 tree_at = Vec3(0.05, 0.0, 0.0);  // in F
  double base_r = 0.06, base_h = 0.015;
  double trunk_r = 0.012, trunk_h = 0.48;
  double spoke_r = 0.005, spoke_len = 0.11, spoke_z = 0.45;  // half width, length from the trunk's axis
  double spoke_yaw0 = 0.0;
  sim::Rgba tree_color = kLightWood;
  sim::Rgba spoke_color = kWood;
  // the success volume of a spoke (its frame S at the trunk's axis, x along the spoke, z up): from
  // the trunk's surface to the tip along x, the rod's width and `volume_side` each side, from the
  // rod's bottom to `volume_over` over its top (a top arm resting on the rod reaches into it)
  double volume_side = 0.004, volume_over = 0.012;
  double table_clear = 0.02;  // a hanging mug's lowest point over the table
  // spawning (in F): the boundary box's half sizes, the footprint of a mug, the tree base's disc
  double box_half = 0.28, footprint = 0.068, tree_footprint = 0.07;
  double min_distance = 0.1;  // between mug centres (the task's)
  int sample_failures = 200;
  int layout_tries = 100;
  // a layout is rejected when the outer finger at a grasp (0.095 m out from the mug's centre)
  // comes within `finger_clear` of another mug's centre, when the hand over a grasp (the palm and
  // fingers, `hand_half` each way along the closing line, `hand_r` thick) comes within `trunk_clear`
  // of the trunk's axis, or when the grasp lies over `reach` from F
  double finger_out = 0.095, finger_clear = 0.08;
  double hand_half = 0.10, trunk_clear = 0.065;
  double reach = 0.25;
  // the grasp's distance from the trunk's axis: the wrist and forearm over it clear of the spokes and
  // of the mugs hanging from them (within 0.13 m of the axis)
  double tree_clear = 0.18;
  // nor further from the robot's base than the trunk by more than this (the arm does not reach over
  // the tree and the mugs hanging from it)
  double beyond_tree = 0.05;
  // a later grasp's distance from the hanging place (on its spoke, `hang_at` from the trunk) of each
  // mug hung before it: the forearm and wrist over the grasp clear of the mugs already hanging
  double hung_clear = 0.16;
  // waypoints (m). The TCP at a grasp: `grasp_below` under the rim, in the wall's middle (the pads
  // span +-9 mm)
  double grasp_below = 0.011;
  // above the grasp before it (the hand stays under the spokes). The way down from the retreat and
  // the lift's way to the spoke may be planned paths; a path the planner cannot smooth stops at its
  // corners, and such a stop is a spurious keyframe. 5 cm and the 8 cm lift were found by trial to
  // leave it room (the test's 20 demos without one; 4 cm each did not)
  double approach = 0.05;
  double lift = 0.08;  // the grasped mug lifted off the table
  // where a mug's handle goes along its spoke (from the trunk's axis): beyond the tip before the
  // slide (the handle, 12 mm thick, clear of it), and where it hangs (the mug's side 2.3 cm from
  // the trunk, the hand's clear of it)
  double align_at = 0.13, hang_at = 0.08;
  // the hand backs out of a hung mug along its fingers, and up, clear of the mugs hanging there
  double back_out = 0.08, back_up = 0.0;
  // then (before the next mug) the hand turned to point down, and up: far enough that the move is
  // not slow throughout (at 3 cm, mostly a turn, its end merged with the back-out's as one keyframe)
  double retreat_up = 0.08;
  // the spoke's top under the top arm's underside during the slide and at the release (the hole's
  // middle radially: 5 mm from the bar and the wall)
  double hang_gap = 0.005;
  SpawnSpec spawn{0.10, 0.24, -0.14, 0.14, -kPi / 2, kPi / 2};
};

struct PlaceCupsScene : TaskScene {
  std::array<sim::BodyId, 3> mugs;
  sim::BodyId tree;
  int count = 1;  // N
};

// Of the spokes' hanging places `spots`, the nearest in the plane to a mug at c that is not taken
// yet, now taken: where the next mug goes (the arm does not reach round the tree)
int take_nearest_spoke(const std::array<Vec3, 3>& spots, const Vec3& c, std::array<bool, 3>& taken) {
  int k = -1;
  double nearest = 1e9;
  for (int j = 0; j < 3; ++j) {
    const double d = (spots[static_cast<size_t>(j)] - c).head<2>().norm();
    if (!taken[static_cast<size_t>(j)] && d < nearest) nearest = d, k = j;
  }
  taken[static_cast<size_t>(k)] = true;
  return k;
}

class PlaceCups : public Task {
 public:
  std::string name() const override { return "place_cups"; }
  int variations() const override { return 3; }
  // RLBench's two lists: for N > 1 (the count in {}) and, with other words, for one cup
  std::vector<std::string> templates() const override {
    return {"place {} cups on the cup holder", "pick up {} cups and place them on the holder",
            "move {} cups from the table to the mug tree",
            "pick up {} mugs and slide their handles onto the cup holder spokes"};
  }
  std::vector<std::string> variation_templates(int v) const override {
    if (v > 0) return templates();
    return {"place 1 cup on the cup holder", "pick up one cup and put it on the mug tree",
            "move 1 mug from the table to the cup holder",
            "pick up one cup and slide its handle onto a spoke on the mug holder"};
  }
  std::vector<std::string> instructions(int v) const override {
    return fill_all(variation_templates(v), std::to_string(v + 1));
  }
  bool single_view() const override { return false; }
  double reference_keyframes() const override { return 11.5; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    const PlaceCupsParams& p = params_;
    auto s = std::make_unique<PlaceCupsScene>();
    for (int i = 0; i < 3; ++i) s->mugs[static_cast<size_t>(i)] = world.add_body(mug_spec(i));
    sim::BodySpec tree;
    tree.name = "mug_tree";
    tree.shapes.push_back(
        cylinder(p.base_r, p.base_h, sim::make_pose(Vec3(0, 0, p.base_h / 2)), p.tree_color));
    tree.shapes.push_back(cylinder(p.trunk_r, p.trunk_h - p.base_h,
                                   sim::make_pose(Vec3(0, 0, (p.trunk_h + p.base_h) / 2)), p.tree_color));
    for (int k = 0; k < 3; ++k) {
      // a square rod along x of the spoke's frame, from the axis to the tip (Bullet's box-box contact
      // holds a handle's thin arms; a thin cylinder sank halfway into them)
      const Pose X_TS = spoke_frame(k);
      tree.shapes.push_back(sim::ShapeInstance{sim::Box{Vec3(p.spoke_len / 2, p.spoke_r, p.spoke_r)},
                                               X_TS * sim::make_pose(Vec3(p.spoke_len / 2, 0, 0)),
                                               p.spoke_color});
    }
    tree.friction = 0.6;
    tree.X_W = sim::make_pose(Vec3(0.8, -0.6, 0.0));  // parked until an episode places it
    s->tree = world.add_body(tree);
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int v, const Pose& X_WF, Rng& rng) const override {
    const PlaceCupsParams& p = params_;
    auto& s = static_cast<PlaceCupsScene&>(scene);
    s.count = v + 1;
    world.set_body_pose(s.tree, X_WF * sim::make_pose(p.tree_at));
    std::vector<Placement> placed;
    // rejection sampling, mug after mug: a footprint inside the box, clear of the tree's base and
    // of the mugs placed, at least min_distance from them, its grasp clean; a layout that leaves no
    // room for a mug after `sample_failures` tries starts again
    for (int attempt = 0; attempt < p.layout_tries && placed.size() < 3; ++attempt) {
      placed.clear();
      for (int i = 0; i < 3; ++i) {
        bool got = false;
        for (int t = 0; t < p.sample_failures && !got; ++t) {
          const double lim = p.box_half - p.footprint;
          const Placement c{Vec3(rng.uniform(-lim, lim), rng.uniform(-lim, lim), 0), rng.uniform(-kPi, kPi)};
          got = (c.position - p.tree_at).head<2>().norm() >= p.tree_footprint + p.footprint;
          for (const Placement& o : placed) {
            got = got && (c.position - o.position).norm() >= std::max(p.min_distance, 2 * p.footprint);
          }
          if (!got) continue;
          placed.push_back(c);
          got = layout_ok(placed, X_WF.inverse() * world.robot_config().X_WB.translation(), s.count);
          if (!got) placed.pop_back();
        }
        if (!got) break;
      }
      if (placed.size() < 3) placed.clear();
    }
    TUDP_DEMAND(placed.size() == 3, "place_cups: no room for the mugs");
    for (int i = 0; i < 3; ++i) {
      const Placement& m = placed[static_cast<size_t>(i)];
      world.set_body_pose(s.mugs[static_cast<size_t>(i)],
                          X_WF * sim::yaw_pose(m.position + Vec3(0, 0, 1e-4), m.yaw));
    }
  }

  std::vector<Waypoint> waypoints(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const PlaceCupsScene&>(scene);
    const PlaceCupsParams& p = params_;
    std::vector<Waypoint> out;
    std::array<bool, 3> taken = {false, false, false};
    std::array<Vec3, 3> spots;
    for (int j = 0; j < 3; ++j)
      spots[static_cast<size_t>(j)] = spoke_pose(world, s.tree, j) * Vec3(p.hang_at, 0, 0);
    for (int i = 0; i < s.count; ++i) {
      const sim::BodyId mug = s.mugs[static_cast<size_t>(i)];
      // mug i goes to the free spoke whose hanging place is nearest to it
      const int k = take_nearest_spoke(spots, world.body_pose(mug).translation(), taken);
      for (Waypoint& w : mug_waypoints(s, i, k)) out.push_back(std::move(w));
    }
    return out;
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const PlaceCupsScene&>(scene);
    Success out;
    std::array<bool, 3> taken = {false, false, false};
    bool all = true;
    for (int i = 0; i < s.count; ++i) {
      const int k = spoke_of(world, s, i);
      const bool hung = k >= 0 && !taken[static_cast<size_t>(k)] &&
                        clear_of_table(world, s.tree, s.mugs[static_cast<size_t>(i)]);
      if (hung) taken[static_cast<size_t>(k)] = true;
      all = all && hung;
      out.conditions.push_back({"mug " + std::to_string(i + 1) + " on a spoke", hung});
    }
    const bool free = world.attachments().empty();
    out.conditions.push_back({"nothing grasped", free});
    out.success = all && free;
    return out;
  }

 private:
  // mug i's waypoints, to spoke k: above it, grasp, lift, line up, slide on and release, back out, and
  // a retreat before the next mug
  std::vector<Waypoint> mug_waypoints(const PlaceCupsScene& s, int i, int k) const {
    const PlaceCupsParams& p = params_;
    const sim::BodyId mug = s.mugs[static_cast<size_t>(i)], tree = s.tree;
    std::vector<Waypoint> out;
    const std::string n = " mug " + std::to_string(i + 1);
    auto at_grasp = [this, mug, tree, k](double dz) {
      return [this, mug, tree, k, dz](const sim::World& w) { return grasp_pose(w, mug, tree, k, dz); };
    };
    // the TCP `dz` over where it is now, the hand as it is (not held, the placement check at
    // reset: over the grasp)
    auto lift = [this, mug, tree, k](double dz) {
      return [this, mug, tree, k, dz](const sim::World& w) {
        if (!w.is_attached(w.body_part(mug))) return grasp_pose(w, mug, tree, k, dz);
        Pose X_WT = w.tcp_pose();
        X_WT.translation().z() += dz;
        return X_WT;
      };
    };
    // the TCP that puts the held mug upright, its handle's hole on spoke k's axis `along` from the
    // trunk, the spoke's top `hang_gap` under the top arm, the mug on the counter-clockwise side of
    // the spoke (its x axis along -y of the spoke's frame). Not held: the mug as the grasp would hold it
    auto on_spoke = [this, mug, tree, k](double along) {
      return [this, mug, tree, k, along](const sim::World& w) {
        const Pose X_WM = w.body_pose(mug);
        const Pose X_MT = w.is_attached(w.body_part(mug))
                              ? Pose(X_WM.inverse() * w.tcp_pose())
                              : Pose(X_WM.inverse() * grasp_pose(w, mug, tree, k, 0.0));
        return Pose(hung_pose(w, tree, k, along) * X_MT);
      };
    };
    // the TCP backed out `dist` along its pointing axis from where it is (the fingers leave the
    // hanging mug's rim along their length) and `back_up` up. With the mug still on the table (the
    // placement check at reset): from the TCP that would hang it
    auto back_out = [this, mug, tree, on_spoke](double dist) {
      return [this, mug, tree, on_spoke, dist](const sim::World& w) {
        const bool on_table =
            w.body_pose(mug).translation().z() < w.body_pose(tree).translation().z() + params_.table_clear;
        const Pose X_WT = on_table ? on_spoke(params_.hang_at)(w) : w.tcp_pose();
        Pose X = X_WT * sim::make_pose(Vec3(0, 0, -dist));
        X.translation().z() += params_.back_up;
        return X;
      };
    };
    // "above" and "line up": straight where the line is free (no corners to stop at), else planned
    out.push_back({"above" + n, Pose::Identity(), true, false, true, at_grasp(p.approach)});
    out.push_back({"grasp" + n, Pose::Identity(), false, true, true, at_grasp(0.0)});
    out.push_back({"lift" + n, Pose::Identity(), false, true, true, lift(p.lift)});
    out.push_back({"line" + n + " up with spoke " + std::to_string(k + 1), Pose::Identity(), false, false,
                   true, on_spoke(p.align_at)});
    out.push_back({"slide" + n + " onto spoke " + std::to_string(k + 1) + " and release", Pose::Identity(),
                   true, true, true, on_spoke(p.hang_at)});
    out.push_back({"back out of" + n, Pose::Identity(), true, true, true, back_out(p.back_out)});
    // before the next mug: the hand turned to point down (the arm, folded at the release, unfolds)
    // and up, so that the way down to the next grasp starts from a clean pose
    if (i + 1 < s.count) {
      auto retreat = [this, mug, tree, back_out](const sim::World& w) {
        const bool on_table =
            w.body_pose(mug).translation().z() < w.body_pose(tree).translation().z() + params_.table_clear;
        Pose X = on_table ? back_out(params_.back_out)(w) : w.tcp_pose();
        // the hand turned about the TCP to point straight down: the wrist (behind the TCP, towards
        // the robot's base) swings out over it, unfolding the arm (the elbow, folded to reach the
        // spoke, comes away from the arm's base)
        const sim::Quat turn = sim::Quat::FromTwoVectors(X.linear().col(2), -Vec3::UnitZ());
        X.linear() = (turn.toRotationMatrix() * X.linear()).eval();
        X.translation().z() += params_.retreat_up;
        return X;
      };
      out.push_back({"retreat from" + n, Pose::Identity(), true, true, true, retreat});
    }
    return out;
  }

  // spoke k's frame S in the tree's frame: at the trunk's axis at the spoke's height, x along the spoke
  Pose spoke_frame(int k) const {
    const PlaceCupsParams& p = params_;
    return sim::yaw_pose(Vec3(0, 0, p.spoke_z), p.spoke_yaw0 + k * 2 * kPi / 3);
  }

  // the shapes of a mug: [0] the bottom, [1 .. pieces] the staves, then the top arm, bottom arm, bar
  int top_arm_index() const { return params_.pieces + 1; }

  sim::BodySpec mug_spec(int i) const {
    const PlaceCupsParams& p = params_;
    sim::BodySpec b;
    b.name = "mug" + std::to_string(i + 1);
    const sim::Rgba c = p.mug_colors[static_cast<size_t>(i)];
    const double step = 2 * kPi / p.pieces;
    // the bottom: a prism inside the staves, its edges at the staves' inner faces
    b.shapes.push_back(sim::ShapeInstance{sim::Mesh{prism((p.radius - p.wall) / std::cos(step / 2), 0.0,
                                                          p.bottom_t, p.pieces, step / 2, b.name + " bottom"),
                                                    sim::MeshCollision::kConvexHull},
                                          Pose::Identity(), c});
    // the staves: the outer faces on the 12-gon of apothem `radius`, stave 0 centred on +x
    const double z0 = p.bottom_t * 0.0, zh = p.height;
    const Vec3 half(p.wall / 2, p.radius * std::tan(step / 2), (zh - z0) / 2);
    for (int k = 0; k < p.pieces; ++k) {
      const Pose X = sim::yaw_pose(Vec3::Zero(), k * step) *
                     sim::make_pose(Vec3(p.radius - p.wall / 2, 0, (z0 + zh) / 2));
      b.shapes.push_back(sim::ShapeInstance{sim::Box{half}, X, c});
    }
    // the handle on +x: the arms from inside the wall out to the bar, the bar outside the hole
    const double x0 = p.radius - p.handle_embed, x1 = p.radius + p.hole_w + p.handle_bar;
    const double top = p.height, hole_top = top - p.handle_bar, hole_bottom = hole_top - p.hole_h;
    const double arm_half_x = (x1 - x0) / 2, arm_x = (x0 + x1) / 2;
    b.shapes.push_back(
        box(Vec3(arm_half_x, p.handle_half_y, p.handle_bar / 2), Vec3(arm_x, 0, top - p.handle_bar / 2), c));
    b.shapes.push_back(box(Vec3(arm_half_x, p.handle_half_y, p.handle_bar / 2),
                           Vec3(arm_x, 0, hole_bottom - p.handle_bar / 2), c));
    b.shapes.push_back(box(Vec3(p.handle_bar / 2, p.handle_half_y, p.hole_h / 2),
                           Vec3(x1 - p.handle_bar / 2, 0, (hole_top + hole_bottom) / 2), c));
    b.mass_kg = p.mug_mass;
    b.friction = p.mug_friction;
    b.graspable = true;
    b.X_W = sim::make_pose(Vec3(0.2 * i, 0.8, 0.2));  // parked until an episode places it
    return b;
  }

  // Is a sampled layout (in F) clean to grasp from? The outer finger of each grasp clear of the other
  // mugs, the hand over each grasp clear of the trunk, each grasp within reach of F
  bool layout_ok(const std::vector<Placement>& placed, const Vec3& robot_F, int count) const {
    const PlaceCupsParams& p = params_;
    const double rim_mid = p.radius - p.wall / 2;
    const Vec3 trunk(p.tree_at.x(), p.tree_at.y(), 0);
    // the hanging places of the first `count` mugs, in turn, each to the free spoke nearest to it (as
    // the waypoints choose); a later grasp is clear of the places taken before it
    std::array<bool, 3> taken = {false, false, false};
    std::array<Vec3, 3> spoke_spots;
    for (int j = 0; j < 3; ++j)
      spoke_spots[static_cast<size_t>(j)] = p.tree_at + Vec3(spoke_frame(j).linear() * Vec3(p.hang_at, 0, 0));
    std::vector<Vec3> spots;
    for (size_t i = 0; i < placed.size() && static_cast<int>(i) < count; ++i) {
      const Vec3 c = placed[i].position;
      const Vec3 u(std::cos(placed[i].yaw), std::sin(placed[i].yaw), 0);
      const Vec3 tcp = c - rim_mid * u;
      for (const Vec3& spot : spots) {
        if ((tcp - spot).head<2>().norm() < p.hung_clear) return false;
      }
      spots.push_back(spoke_spots[static_cast<size_t>(take_nearest_spoke(spoke_spots, c, taken))]);
    }
    for (size_t i = 0; i < placed.size(); ++i) {
      const Vec3 c = placed[i].position;
      const Vec3 u(std::cos(placed[i].yaw), std::sin(placed[i].yaw), 0);  // towards the handle
      const Vec3 tcp = c - rim_mid * u;
      if (Vec3(tcp.x(), tcp.y(), 0).norm() > p.reach) return false;
      if ((tcp - trunk).head<2>().norm() < p.tree_clear) return false;
      if ((tcp - robot_F).head<2>().norm() > (trunk - robot_F).head<2>().norm() + p.beyond_tree) return false;
      const Vec3 finger = c - p.finger_out * u;
      for (size_t j = 0; j < placed.size(); ++j) {
        if (j != i && (Vec3(finger - placed[j].position).head<2>().norm() < p.finger_clear)) return false;
      }
      if (segment_distance(trunk, tcp - p.hand_half * u, tcp + p.hand_half * u) < p.trunk_clear) return false;
    }
    return true;
  }

  // spoke k's frame in the world
  Pose spoke_pose(const sim::World& w, sim::BodyId tree, int k) const {
    return w.body_pose(tree) * spoke_frame(k);
  }

  // The mug's pose at spoke k, `along` from the trunk: the point `slide_at` of the handle's hole on
  // the spoke's axis, the mug's x axis (its handle) across the spoke (along -y of the spoke's frame),
  // tilted about the spoke as it hangs at rest (its centre of mass under the spoke resting in the
  // hole's corner between the top arm and the bar), so that it drops a few mm onto the spoke at the
  // release and does not swing
  Pose hung_pose(const sim::World& w, sim::BodyId tree, int k, double along) const {
    const PlaceCupsParams& p = params_;
    const double hole_top = p.height - p.handle_bar;
    // the rod in the hole's middle radially, `hang_gap` over its middle; at rest, about in its corner
    const Vec3 slide_at(p.radius + p.hole_w / 2, 0, hole_top - p.hole_h / 2 + p.hang_gap);
    const Vec3 corner(p.radius + p.hole_w - 1.2 * p.spoke_r, 0, hole_top - 1.2 * p.spoke_r);
    const Vec3 d = mug_com_ - corner;
    const double tilt = -kPi / 2 - std::atan2(d.z(), d.x());  // turns d straight down
    // the side of the spoke the mug hangs on: the hand (on the mug's far side from the handle, tilted
    // towards the spoke) pointing away from the robot's base, not back at it
    const Pose X_WS = spoke_pose(w, tree, k);
    const Vec3 out = X_WS * Vec3(p.hang_at, 0, 0) - w.robot_config().X_WB.translation();
    const double side = X_WS.linear().col(1).dot(out) > 0 ? -1.0 : 1.0;  // mug x along -side * y_S
    const Pose X_SM = sim::yaw_pose(Vec3(along, 0, 0), -side * kPi / 2) *
                      sim::make_pose(Vec3::Zero(), sim::Quat(Eigen::AngleAxisd(-tilt, Vec3::UnitY()))) *
                      sim::make_pose(-slide_at);
    return Pose(X_WS * X_SM);
  }

  // The TCP at the grasp of `mug` (for spoke k), `dz` over it: on the rim opposite the handle, in the
  // middle of the wall, pointing down, the fingers closing along the mug's x axis. Of the two ways the
  // hand may face (a half turn apart), the one that turns the wrist least over the grasp and the
  // hanging together
  Pose grasp_pose(const sim::World& w, sim::BodyId mug, sim::BodyId tree, int k, double dz) const {
    const PlaceCupsParams& p = params_;
    const Pose X_WM = w.body_pose(mug);
    const double yaw = yaw_of(X_WM);
    const Vec3 u(std::cos(yaw), std::sin(yaw), 0);
    const double rim_mid = p.radius - p.wall / 2;
    const Vec3 at = X_WM.translation() - rim_mid * u + Vec3(0, 0, p.height - p.grasp_below + dz);
    // tcp_down(a) closes the fingers along angle a + pi/2; along u: a = yaw - pi/2 (or + pi/2)
    const double turn = sim::wrap_pi(yaw_of(hung_pose(w, tree, k, p.hang_at)) - yaw);
    double best = 0, best_cost = 1e9;
    for (const double a : {sim::wrap_pi(yaw - kPi / 2), sim::wrap_pi(yaw + kPi / 2)}) {
      const double cost = std::max(std::abs(a), std::abs(sim::wrap_pi(a + turn)));
      if (cost < best_cost) best_cost = cost, best = a;
    }
    return sim::make_pose(at, sim::Quat(tcp_down(best)));
  }

  // the spoke whose success volume mug i's top arm overlaps, or -1
  int spoke_of(const sim::World& w, const PlaceCupsScene& s, int i) const {
    const PlaceCupsParams& p = params_;
    const sim::PartId part = w.body_part(s.mugs[static_cast<size_t>(i)]);
    const sim::ShapeInstance& arm = w.part(part).shapes[static_cast<size_t>(top_arm_index())];
    const auto [lo, hi] = sim::shape_bounds(arm);
    const Pose X_WA = w.part_pose(part) * sim::make_pose((lo + hi) / 2);
    const double x0 = p.trunk_r, x1 = p.spoke_len;
    const double z0 = -p.spoke_r, z1 = p.spoke_r + p.volume_over;
    const Vec3 half((x1 - x0) / 2, p.spoke_r + p.volume_side, (z1 - z0) / 2);
    for (int k = 0; k < 3; ++k) {
      const Pose X_WV = spoke_pose(w, s.tree, k) * sim::make_pose(Vec3((x0 + x1) / 2, 0, (z0 + z1) / 2));
      if (boxes_overlap(X_WV, half, X_WA, (hi - lo) / 2)) return k;
    }
    return -1;
  }

  // is the mug's lowest point (of its shapes' bounds) `table_clear` over the table (the tree's foot)?
  bool clear_of_table(const sim::World& w, sim::BodyId tree, sim::BodyId mug) const {
    return lowest_point(w, w.body_part(mug)) > w.body_pose(tree).translation().z() + params_.table_clear;
  }

  PlaceCupsParams params_;
  Vec3 mug_com_ = centre_of_mass(mug_spec(0));  // the mug's, in its frame
};

}  // namespace

std::unique_ptr<Task> make_place_cups() {
  return std::make_unique<PlaceCups>();
}

}  // namespace tudp::tasks
