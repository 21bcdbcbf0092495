// put_groceries_in_cupboard
//
// Description: nine grocery items standing on the table (a crackers box, a chocolate and a
// strawberry jello box, a soup can, a tuna can, a spam tin, a coffee can, a mustard bottle and a sugar
// box: boxes and cylinders of plausible sizes, each with a grasp point near its top) and a cupboard
// raised on four legs above the table (a shell open at the front: back, sides, roof and its bottom
// shelf, which holds the success volume). The robot grasps the named item from above at its grasp
// point (the fingers across its thin side; a can from any side), lifts it straight up to the height
// of the shelf, carries it in front of the cupboard (turned so that the fingers close across the
// cupboard's width and the item's long side points into it), slides it in straight and lets go 1.5 cm
// over the shelf.
//
// Randomizations: the task frame F (the centre of the items' spawn box is 13 cm behind it, on the
// table) at a uniform position with x in [0.14, 0.22] and y in [-0.10, 0.10], yaw uniform in [-1, 1];
// the layout frame L at F's origin, its yaw the bearing of F from the robot's base plus 0.3 of F's
// yaw off that bearing (so the cupboard's opening faces the arm within +-0.3 rad); the cupboard's
// frame C (the middle of its front edge, on the table, its opening towards -x_C) at (0.10, 0) of L,
// square with it. Per episode, all nine items are re-sampled by rejection sampling in the box
// x in [-0.28, 0.02], y in [-0.27, 0.27] of L (footprint discs, centres at least 0.1 m apart, yaw
// uniform in [-pi, pi]), the whole draw repeated if an item finds no room, if the named item is near
// the workspace's edge or the robot's base, or if the open hand over it would touch a neighbour.
// Variation v picks the item: 0 crackers, 1 chocolate jello, 2 strawberry jello, 3 soup, 4 tuna,
// 5 spam, 6 coffee, 7 mustard, 8 sugar.
//
// Success: the item overlaps the success volume over the cupboard's bottom shelf (the inside shrunk
// by 5 mm a side, from 1 mm to 6 cm over the shelf) ("{item} in the cupboard"), and nothing is
// attached to the gripper ("nothing grasped").
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "sim/collision.h"
#include "sim/error.h"
#include "tasks/scene_util.h"
#include "tasks/spawn.h"

namespace tudp::tasks {
namespace {

// one grocery item: a box (long x, thin y, tall z) or an upright cylinder, its frame at the centre of
// its main body; an optional cap (a small cylinder on top: the mustard's nozzle)
struct Grocery {
  const char* name;
  bool can;  // a cylinder of `radius` (else a box of half sizes long/2, thin/2)
  double long_, thin, radius;
  double height;  // of the main body
  double cap_radius, cap_height;
  double mass;
  double grasp_depth;     // the TCP this far under the body's top at the grasp
  sim::Rgba color, band;  // the body, and a label band around its middle
};

struct PutGroceriesInCupboardParams {
  // the items, in RLBench's order: the real (YCB) objects scaled to about 0.8 (RLBench's are small
  // too), so that nine fit in front of the cupboard 0.1 m apart; the thin sides and the cans' diameters
  // stay well under the Panda's 8 cm opening. The pads span +-9 mm around the TCP: 2 cm under the top
  // grips the upper part of each body; the taller ones are held 3-4.5 cm under the top, to keep the
  // wrist low in the cupboard (under its roof). The hand's palm is 4.5 cm over the TCP: the mustard's
  // nozzle (1.8 cm) stays under it
  // clang-format off
  std::vector<Grocery> items = {
      {"crackers", false, 0.13, 0.05, 0, 0.16, 0, 0, 0.20, 0.045, {0.85F, 0.12F, 0.10F, 1}, {0.95F, 0.80F, 0.15F, 1}},
      {"chocolate jello", false, 0.075, 0.032, 0, 0.085, 0, 0, 0.12, 0.02, {0.40F, 0.22F, 0.12F, 1}, {0.90F, 0.85F, 0.75F, 1}},
      {"strawberry jello", false, 0.075, 0.028, 0, 0.065, 0, 0, 0.10, 0.02, {0.90F, 0.25F, 0.40F, 1}, {0.95F, 0.90F, 0.90F, 1}},
      {"soup", true, 0, 0, 0.030, 0.085, 0, 0, 0.25, 0.03, {0.80F, 0.10F, 0.10F, 1}, {0.92F, 0.92F, 0.90F, 1}},
      {"tuna", true, 0, 0, 0.033, 0.032, 0, 0, 0.14, 0.014, {0.70F, 0.72F, 0.75F, 1}, {0.20F, 0.35F, 0.75F, 1}},
      {"spam", false, 0.085, 0.045, 0, 0.07, 0, 0, 0.25, 0.02, {0.15F, 0.25F, 0.60F, 1}, {0.95F, 0.80F, 0.15F, 1}},
      {"coffee", true, 0, 0, 0.034, 0.115, 0, 0, 0.25, 0.035, {0.10F, 0.12F, 0.35F, 1}, {0.75F, 0.65F, 0.40F, 1}},
      {"mustard", false, 0.075, 0.045, 0, 0.13, 0.010, 0.018, 0.18, 0.02, {0.95F, 0.80F, 0.05F, 1}, {0.85F, 0.15F, 0.10F, 1}},
      {"sugar", false, 0.075, 0.035, 0, 0.14, 0, 0, 0.20, 0.035, {0.95F, 0.95F, 0.92F, 1}, {0.20F, 0.40F, 0.80F, 1}},
  };
  // clang-format on
  double item_friction = 1.0;
  double band_height = 0.3;    // the label band: this fraction of the body's height
  double band_proud = 0.0008;  // proud of the body's faces
  // the cupboard, in C (x into it, y across, z up from the table): its inside, wall thickness, legs.
  // As RLBench's, it is raised on a stand at the back: the front camera sees the items on the table
  // under it (its line of sight over an item 0.2 m in front of the cupboard passes under the shelf).
  // The shelf height and the depth are what the Panda reaches with the hand pointing down (about
  // 0.7 m from its base at z 1.2). Its inside is tall: the hand holds an item by the top and the
  // wrist (link 6, up to 0.27 m over the TCP) comes in under the roof with it
  double depth = 0.18, width = 0.40, inside_height = 0.56, wall = 0.012;
  double shelf_z = 0.25;  // the bottom shelf's top over the table (m)
  double leg_half = 0.012;
  sim::Rgba cupboard_color{0.86F, 0.84F, 0.78F, 1.0F};
  sim::Rgba shelf_color{0.70F, 0.62F, 0.50F, 1.0F};
  sim::Rgba leg_color{0.45F, 0.33F, 0.22F, 1.0F};
  Vec3 cupboard_offset = Vec3(0.10, 0.0, 0.0);  // C in F
  // spawning the items: a box in F (centre, half sizes) in front of the cupboard (its far edge 8 cm
  // in front of the legs: the open hand over an item clears them)
  Vec3 item_box_centre = Vec3(-0.13, 0.0, 0.0);
  double box_half_x = 0.15, box_half_y = 0.27;
  double min_distance = 0.1;
  double yaw_lo = -kPi, yaw_hi = kPi;
  int sample_failures = 100;
  int layout_tries = 200;
  // the named item must lie this far inside the planner's workspace (the spawn box grown by
  // `workspace_margin`: items nudged in the grasp stay inside it) and this far from the robot's base
  // axis (closer, the arm folds onto itself); else the whole layout is drawn again
  double workspace_margin = 0.2, target_margin = 0.06, min_base_distance = 0.30;
  // the success volume over the shelf: `volume_inset` in from the walls and the front, from
  // `volume_lo` to `volume_hi` over the shelf
  double volume_inset = 0.005, volume_lo = 0.001, volume_hi = 0.06;
  // waypoints (m)
  double approach = 0.06;  // the TCP over the grasp before it
  // and at least this far over the top of any other item within `neighbour_radius` (m) of the TCP
  // (the open fingers and the palm clear it)
  double approach_clear = 0.02, neighbour_radius = 0.16;
  // the open hand's footprint around the TCP (m): the fingers' (half along the closing direction,
  // half across it) and the palm's, whose underside is `palm_over_tcp` over the TCP
  double fingers_half_along = 0.055, fingers_half_across = 0.012;
  double palm_half_along = 0.105, palm_half_across = 0.035, palm_over_tcp = 0.045;
  // a layout is drawn again unless the open hand over the named item clears its neighbours by this
  double min_hand_clearance = 0.005;
  double shelf_clear = 0.03;  // the held item's bottom over the shelf while it is carried to the front
  double drop_gap = 0.015;    // the held item's bottom over the shelf at the release
  double place_x = 0.085;     // the item's centre this far into the cupboard at the release
  double pre_place = 0.05;    // the item's front this far in front of the cupboard before the slide
  double min_lift = 0.08;     // the TCP at least this far over the grasp after the lift
  Vec3 robot_base = Vec3(-0.30, 0.0, 0.0);  // in the world: the grasp yaw's and the layout's reference
  double layout_turn = 0.3;  // the layout's yaw off the bearing from the base: this fraction of F's
  SpawnSpec spawn{0.14, 0.22, -0.10, 0.10, -1.0, 1.0};
};

struct PutGroceriesInCupboardScene : TaskScene {
  sim::BodyId cupboard;
  std::vector<sim::BodyId> items;
};

// the radius of an item's footprint disc
double footprint(const Grocery& g) {
  return g.can ? g.radius : std::hypot(g.long_ / 2, g.thin / 2);
}

// the half extent of an item along its x (the long side, into the cupboard)
double half_long(const Grocery& g) {
  return g.can ? g.radius : g.long_ / 2;
}

sim::BodySpec item_spec(const PutGroceriesInCupboardParams& p, const Grocery& g, int i) {
  sim::BodySpec b;
  b.name = std::string("grocery_") + g.name;
  for (char& c : b.name)
    if (c == ' ') c = '_';
  const double bh = g.height * p.band_height / 2, pr = p.band_proud;
  if (g.can) {
    b.shapes.push_back(cylinder(g.radius, g.height, Pose::Identity(), g.color));
    b.shapes.push_back(cylinder(g.radius + pr, 2 * bh, Pose::Identity(), g.band));
  } else {
    b.shapes.push_back(box(Vec3(g.long_ / 2, g.thin / 2, g.height / 2), Vec3::Zero(), g.color));
    b.shapes.push_back(box(Vec3(g.long_ / 2 + pr, g.thin / 2 + pr, bh), Vec3::Zero(), g.band));
  }
  if (g.cap_height > 0) {
    b.shapes.push_back(cylinder(g.cap_radius, g.cap_height,
                                sim::make_pose(Vec3(0, 0, (g.height + g.cap_height) / 2)), g.band));
  }
  b.mass_kg = g.mass;
  b.friction = p.item_friction;
  b.graspable = true;
  b.X_W =
      sim::make_pose(Vec3(0.15 * i - 0.6, 0.5, 0.2));  // parked under the table until an episode places it
  return b;
}

// the cupboard: four legs, the bottom shelf, back, sides and roof, open at the front (-x_C)
sim::BodySpec cupboard_spec(const PutGroceriesInCupboardParams& p) {
  sim::BodySpec b;
  b.name = "cupboard";
  const double d = p.depth, w = p.width, t = p.wall, z0 = p.shelf_z, h = p.inside_height;
  const sim::Rgba c = p.cupboard_color;
  b.shapes = {
      box(Vec3(d / 2, w / 2, t / 2), Vec3(d / 2, 0, z0 - t / 2), p.shelf_color),            // bottom shelf
      box(Vec3(d / 2, w / 2, t / 2), Vec3(d / 2, 0, z0 + h + t / 2), c),                    // roof
      box(Vec3(t / 2, w / 2, h / 2), Vec3(d + t / 2, 0, z0 + h / 2), c),                    // back
      box(Vec3(d / 2, t / 2, (h + 2 * t) / 2), Vec3(d / 2, w / 2 + t / 2, z0 + h / 2), c),  // sides
      box(Vec3(d / 2, t / 2, (h + 2 * t) / 2), Vec3(d / 2, -w / 2 - t / 2, z0 + h / 2), c),
  };
  const double lh = (z0 - t) / 2, l = p.leg_half;
  for (double x : {l, d - l}) {
    for (double y : {w / 2 - l, -w / 2 + l})
      b.shapes.push_back(box(Vec3(l, l, lh), Vec3(x, y, lh), p.leg_color));
  }
  b.mass_kg = 0.0;  // static
  b.friction = 0.8;
  b.X_W = sim::make_pose(Vec3(0, 0, -1.0));  // out of the way until an episode places it
  return b;
}

// how far (m) the open hand over item v (the fingers, and the palm where a neighbour's top is over
// it: each a rectangle in the hand's footprint, the hand at `yaw`) stays from the footprint discs of
// the other items (centres `c`, on the table); negative where they overlap
double hand_clearance(const PutGroceriesInCupboardParams& p, size_t v, const std::vector<Vec3>& c,
                      double yaw) {
  const Grocery& g = p.items[v];
  const double palm = g.height - g.grasp_depth + p.palm_over_tcp;  // the palm's underside over the table
  const Vec3 along(-std::sin(yaw), std::cos(yaw), 0), across(std::cos(yaw), std::sin(yaw), 0);
  double score = 1.0;
  for (size_t j = 0; j < c.size(); ++j) {
    if (j == v) continue;
    const Vec3 d = c[j] - c[v];
    const double a = std::abs(d.dot(along)), b = std::abs(d.dot(across)), r = footprint(p.items[j]);
    auto clearance = [a, b, r](double half_along, double half_across) {
      return std::hypot(std::max(a - half_along, 0.0), std::max(b - half_across, 0.0)) - r;
    };
    score = std::min(score, clearance(p.fingers_half_along, p.fingers_half_across));
    if (p.items[j].height + p.items[j].cap_height > palm) {
      score = std::min(score, clearance(p.palm_half_along, p.palm_half_across));
    }
  }
  return score;
}

class PutGroceriesInCupboard : public Task {
 public:
  std::string name() const override { return "put_groceries_in_cupboard"; }
  int variations() const override { return static_cast<int>(params_.items.size()); }
  std::vector<std::string> templates() const override {
    return {"put the {} in the cupboard", "pick up the {} and place it in the cupboard",
            "move the {} to the bottom shelf", "put away the {} in the cupboard"};
  }
  std::vector<std::string> instructions(int v) const override {
    return fill_all(templates(), params_.items[static_cast<size_t>(v)].name);
  }
  bool single_view() const override { return false; }
  double reference_keyframes() const override { return 5.0; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    const PutGroceriesInCupboardParams& p = params_;
    for (const Grocery& g : p.items) {
      TUDP_DEMAND((g.can ? 2 * g.radius : g.thin) < 0.075,
                  std::string("put_groceries_in_cupboard: the ") + g.name + " is too wide for the gripper");
    }
    auto s = std::make_unique<PutGroceriesInCupboardScene>();
    s->cupboard = world.add_body(cupboard_spec(p));
    for (size_t i = 0; i < p.items.size(); ++i) {
      s->items.push_back(world.add_body(item_spec(p, p.items[i], static_cast<int>(i))));
    }
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int variation, const Pose& X_WF,
                    Rng& rng) const override {
    const PutGroceriesInCupboardParams& p = params_;
    auto& s = static_cast<PutGroceriesInCupboardScene&>(scene);
    // the layout frame L: at F, turned from the bearing of F from the robot's base by only
    // `layout_turn` of F's yaw off that bearing (the cupboard's opening faces the base within
    // +-0.3 rad: turned further away, the wrist (links 5 and 6) hits its side on the slide in)
    const double bearing =
        std::atan2(X_WF.translation().y() - p.robot_base.y(), X_WF.translation().x() - p.robot_base.x());
    const double yaw_F = yaw_of(X_WF);
    const Pose X_WL =
        sim::yaw_pose(X_WF.translation(), bearing + p.layout_turn * std::remainder(yaw_F - bearing, 2 * kPi));
    world.set_body_pose(s.cupboard, X_WL * sim::make_pose(p.cupboard_offset));
    const size_t target = static_cast<size_t>(variation);
    // the named item where the arm grasps it well: inside the workspace, away from the base
    auto reachable = [&p, &X_WL](const Vec3& c_F) {
      const Vec3 c = X_WL * c_F;
      const SpawnSpec& a = p.spawn;
      const double m = p.workspace_margin - p.target_margin;
      return c.x() >= a.x_lo - m && c.x() <= a.x_hi + m && c.y() >= a.y_lo - m && c.y() <= a.y_hi + m &&
             (c - p.robot_base).head<2>().norm() >= p.min_base_distance;
    };
    std::vector<Placement> placed;
    for (int attempt = 0; attempt < p.layout_tries && placed.size() < p.items.size(); ++attempt) {
      BoundarySampler box(p.box_half_x, p.box_half_y, p.min_distance);
      placed.clear();
      for (const Grocery& g : p.items) {
        const auto got = box.sample(rng, footprint(g), p.yaw_lo, p.yaw_hi, p.sample_failures);
        if (!got) break;
        placed.push_back(*got);
      }
      if (placed.size() != p.items.size()) continue;
      // the open hand over the named item must clear its neighbours (crowded, the palm or the
      // fingers knock them over onto it): a box at its own yaw, a can at its best yaw
      std::vector<Vec3> c;
      for (const Placement& q : placed) c.push_back(Vec3(q.position.x(), q.position.y(), 0));
      const Vec3 c_W = X_WL * (p.item_box_centre + c[target]);
      const double bearing_L =
          std::atan2(c_W.y() - p.robot_base.y(), c_W.x() - p.robot_base.x()) - yaw_of(X_WL);
      const double clear = p.items[target].can ? best_can_yaw(c, target, bearing_L).second
                                               : hand_clearance(p, target, c, placed[target].yaw);
      if (!reachable(p.item_box_centre + placed[target].position) || clear < p.min_hand_clearance) {
        placed.clear();
      }
    }
    TUDP_DEMAND(placed.size() == p.items.size(), "put_groceries_in_cupboard: no room for the items");
    for (size_t i = 0; i < placed.size(); ++i) {
      const Vec3 c = p.item_box_centre + placed[i].position + Vec3(0, 0, p.items[i].height / 2 + 1e-4);
      world.set_body_pose(s.items[i], X_WL * sim::yaw_pose(c, placed[i].yaw));
    }
  }

  std::vector<Waypoint> waypoints(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const PutGroceriesInCupboardScene&>(scene);
    const PutGroceriesInCupboardParams& p = params_;
    const int v = s.variation;
    const Grocery& g = p.items[static_cast<size_t>(v)];
    const sim::BodyId item = s.items[static_cast<size_t>(v)], cupboard = s.cupboard;
    const double grip = g.height / 2 - g.grasp_depth;  // the TCP over the item's frame at the grasp
    // The hand's yaws at the grasp and at the release. At the release the hand has C's yaw: the
    // fingers close across the cupboard and the wrist (link 6, 8.8 cm beside the hand) is on the
    // hand's -x side, towards the opening (the other way round it hits the back wall). At the grasp
    // the fingers close across the item's thin side (a can: as at the release), of the two ways
    // (mod pi) the one nearest the bearing of the item from the robot's base (the hand turned
    // further, joint 7 runs into its limits)
    // A can is round: its grasp yaw is chosen once, in the settled scene, as the one that keeps the
    // open fingers and the palm clearest of the items around it
    const double can_yaw = g.can ? can_grasp_yaw(world, s) : 0.0;
    auto yaws = [this, item, cupboard, g, can_yaw](const sim::World& w) {
      const Vec3 p_I = w.body_pose(item).translation() - params_.robot_base;
      const double bearing = std::atan2(p_I.y(), p_I.x());
      const double place = yaw_of(w.body_pose(cupboard));
      const double ref = g.can ? can_yaw : yaw_of(w.body_pose(item));
      return std::pair<double, double>(bearing + sim::wrap_half_turn(ref - bearing), place);
    };
    // the TCP `dz` over the grasp point of the item where it is now
    auto over_item = [item, grip, yaws](double dz) {
      return [item, grip, yaws, dz](const sim::World& w) {
        return sim::make_pose(w.body_pose(item).translation() + Vec3(0, 0, grip + dz),
                              sim::Quat(tcp_down(yaws(w).first)));
      };
    };
    // the approach: `approach` over the grasp, and clear of the tops of the items around it
    auto above_item = [this, items = s.items, v, over_item](const sim::World& w) {
      return clear_of_neighbours(w, items, v, over_item(params_.approach)(w));
    };
    // the held item straight up until its bottom is `shelf_clear` over the shelf, the TCP at least
    // `min_lift` higher than at the grasp, the hand as it is. Not held (the placement check at
    // reset): the item at its nominal place in the hand
    auto lift = [this, item, cupboard, grip, g, yaws](const sim::World& w) {
      const PutGroceriesInCupboardParams& q = params_;
      const bool held = w.is_attached(w.body_part(item));
      const Vec3 c = w.body_pose(item).translation();
      const Vec3 off = held ? Vec3(w.tcp_pose().translation() - c) : Vec3(0, 0, grip);
      const double yaw = held ? yaw_of(w.tcp_pose()) : yaws(w).first;
      const double shelf = w.body_pose(cupboard).translation().z() + q.shelf_z;
      const double z = std::max(c.z() + off.z() + q.min_lift, shelf + q.shelf_clear + g.height / 2 + off.z());
      return sim::make_pose(Vec3(c.x() + off.x(), c.y() + off.y(), z), sim::Quat(tcp_down(yaw)));
    };
    // the TCP that brings the held item level, its centre `x` along x_C from the cupboard's front and
    // its bottom `dz` over the shelf, the hand at its release yaw. Not held (the placement check at
    // reset): the item at its nominal place in the hand
    auto at_cupboard = [this, item, cupboard, grip, g, yaws](double x, double dz) {
      return [this, item, cupboard, grip, g, yaws, x, dz](const sim::World& w) {
        const PutGroceriesInCupboardParams& q = params_;
        const Pose X_WC = w.body_pose(cupboard);
        const Vec3 c = X_WC * Vec3(x, 0, q.shelf_z + dz + g.height / 2);
        if (!w.is_attached(w.body_part(item))) {
          return sim::make_pose(c + Vec3(0, 0, grip), sim::Quat(tcp_down(yaws(w).second)));
        }
        const Pose X_WT = w.tcp_pose();
        const Pose X_WI = w.body_pose(item);
        const double hand = yaw_of(X_WT);
        const Pose X_WId = sim::yaw_pose(c, yaw_of(X_WI) + (yaws(w).second - hand));
        return X_WId * X_WI.inverse() * X_WT;
      };
    };
    const double pre_x = -p.pre_place - half_long(g);
    return {
        {std::string("above the ") + g.name, Pose::Identity(), true, false, false, above_item},
        {std::string("grasp the ") + g.name, Pose::Identity(), false, true, true, over_item(0.0)},
        {std::string("lift the ") + g.name, Pose::Identity(), false, true, true, lift},
        {"in front of the cupboard", Pose::Identity(), false, false, false,
         at_cupboard(pre_x, p.shelf_clear)},
        {std::string("slide the ") + g.name + " onto the shelf and release", Pose::Identity(), true, true,
         true, at_cupboard(p.place_x, p.drop_gap)},
    };
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const PutGroceriesInCupboardScene&>(scene);
    const PutGroceriesInCupboardParams& p = params_;
    const double i = p.volume_inset;
    const Vec3 half(p.depth / 2 - i, p.width / 2 - i, (p.volume_hi - p.volume_lo) / 2);
    const Vec3 centre(p.depth / 2, 0, p.shelf_z + (p.volume_lo + p.volume_hi) / 2);
    const Pose X_WV = world.body_pose(s.cupboard) * sim::make_pose(centre);
    const sim::BodyId item = s.items[static_cast<size_t>(s.variation)];
    const bool in = sim::part_overlaps_box(world, world.body_part(item), X_WV, half);
    const bool free = world.attachments().empty();
    return {in && free,
            {{std::string(p.items[static_cast<size_t>(s.variation)].name) + " in the cupboard", in},
             {"nothing grasped", free}}};
  }

 private:
  // X raised to `approach_clear` over the tops of the items (but v) within `neighbour_radius` of it
  template <typename Items>
  Pose clear_of_neighbours(const sim::World& w, const Items& items, int v, Pose X) const {
    const PutGroceriesInCupboardParams& q = params_;
    for (size_t j = 0; j < items.size(); ++j) {
      if (static_cast<int>(j) == v) continue;
      const Vec3 c = w.body_pose(items[j]).translation();
      if ((c - X.translation()).head<2>().norm() > q.neighbour_radius) continue;
      const double top = c.z() + q.items[j].height / 2 + q.items[j].cap_height;
      X.translation().z() = std::max(X.translation().z(), top + q.approach_clear);
    }
    return X;
  }

  // the grasp yaw of the named can (in (-pi/2, pi/2] about the bearing from the robot's base) that
  // keeps the open fingers and, under taller neighbours, the palm (each a rectangle in the hand's
  // footprint) furthest from the neighbours' footprint discs; ties go to the bearing
  double can_grasp_yaw(const sim::World& w, const PutGroceriesInCupboardScene& s) const {
    const PutGroceriesInCupboardParams& p = params_;
    const size_t v = static_cast<size_t>(s.variation);
    std::vector<Vec3> c;
    for (sim::BodyId b : s.items)
      c.push_back(Vec3(w.body_pose(b).translation().x(), w.body_pose(b).translation().y(), 0));
    const double bearing = std::atan2(c[v].y() - p.robot_base.y(), c[v].x() - p.robot_base.x());
    return best_can_yaw(c, v, bearing).first;
  }

  // the can's grasp yaw of `can_yaw_steps` around the bearing that keeps the hand clearest, and that
  // clearance; ties go to the bearing
  std::pair<double, double> best_can_yaw(const std::vector<Vec3>& c, size_t v, double bearing) const {
    double best = bearing, best_score = -1e9;
    for (int k = -5; k <= 6; ++k) {
      const double yaw = bearing + k * kPi / 12;
      const double score = hand_clearance(params_, v, c, yaw) - 1e-3 * std::abs(k);
      if (score > best_score) {
        best_score = score;
        best = yaw;
      }
    }
    return {best, best_score};
  }

  PutGroceriesInCupboardParams params_;
};

}  // namespace

std::unique_ptr<Task> make_put_groceries_in_cupboard() {
  return std::make_unique<PutGroceriesInCupboard>();
}

}  // namespace tudp::tasks
