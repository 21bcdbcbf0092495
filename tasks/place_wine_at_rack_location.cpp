// place_wine_at_rack_location
//
// Description: a wooden wine rack with three slots side by side and, beside it on the right, a
// one-bottle stand holding a wine bottle lying level. Every slot (and the stand) is a pair of
// V-shaped saddles (two planks at 45 degrees) in which a bottle lies along the rack's depth, its neck
// towards the rack's back. The robot grasps the bottle from above across its body, lifts it, carries
// it above the variation's slot (pre-place), lowers it into the saddles and releases it. (RLBench's
// bottle stands on the table and is laid into the rack; here it starts lying on a stand at the height
// of the slots, so that the hand grasps it from above, as our arm reaches a bottle's side at that
// height only with its wrist at a joint limit.)
//
// Randomizations: the task frame F (on the table, the middle of the scripted keyposes) at a uniform
// position with x in [0.12, 0.30] and y in [-0.15, 0.12], yaw uniform in [-pi/4, pi/4]; the rack's
// frame R (its footprint centre, slots along x_R, its front at -x_R) at (0, 0.0575) in F, square with
// it, the stand beside the rack at y_R = -0.20. As in RLBench, only the base pose varies. Variation
// v: 0 middle slot (y_R = 0), 1 left (y_R = +0.085), 2 right (y_R = -0.085), left and right as seen
// facing the rack's front (from -x_R).
//
// Success: the bottle overlaps the chosen slot's success volume (a box of half size 5 x 0.8 x 0.8 cm
// on the slot's axis, between the saddles, where the body of a bottle resting in them lies) ("bottle
// in the <loc> slot"), and nothing is attached to the gripper ("nothing grasped").
#include <cmath>
#include <numbers>

#include "sim/collision.h"
#include "tasks/scene_util.h"

namespace tudp::tasks {
namespace {

struct PlaceWineParams {
  // the bottle (its frame at its bottom centre, the neck along +z): body, label, shoulder, neck, foil
  double body_r = 0.032, body_len = 0.22;
  double label_r = 0.0325, label_lo = 0.06, label_hi = 0.13;
  double shoulder_r = 0.022, shoulder_len = 0.025;
  double neck_r = 0.0125, neck_len = 0.06, foil_r = 0.0135, foil_len = 0.02;
  double bottle_mass = 0.3, bottle_friction = 0.8;
  // the rack's frame R (its footprint centre) in F (F is the middle of the keyposes, so that the
  // hand stays within 0.2 m of it: the workspace around the spawn area), and the stand's slot in R
  Vec3 rack_at = Vec3(0.0, 0.0575, 0.0);
  double stand_y = -0.20;
  double stand_post_half_y = 0.03;
  sim::Rgba glass{0.08F, 0.28F, 0.14F, 1.0F};
  sim::Rgba label{0.92F, 0.88F, 0.74F, 1.0F};
  sim::Rgba foil{0.45F, 0.05F, 0.08F, 1.0F};
  // the rack in R: slots along x_R at y_R = slot_y[v], their axes (a resting bottle's) `slot_h` over
  // the table; each slot has two V saddles (planks `plank_len` long, `plank_t` thick, `plank_half_x`
  // half deep) at x_R = +-saddle_x, on cross beams; side panels at y_R = +-panel_y
  double slot_y[3] = {0.0, 0.085, -0.085};
  double slot_h = 0.17;
  double saddle_x = 0.08, plank_len = 0.045, plank_t = 0.008, plank_half_x = 0.012;
  double beam_half_y = 0.13, beam_h = 0.02;
  double panel_y = 0.13, panel_half_x = 0.10, panel_t = 0.012;
  double bottom_x = -0.12;  // where a resting bottle's bottom lies along x_R (saddles at 0.04, 0.20 of it)
  // the success volume per slot (centre x in R, on the slot's axis; half sizes)
  double volume_x = 0.0;
  Vec3 volume_half = Vec3(0.05, 0.008, 0.008);
  // waypoints (m): where the fingers hold the body (from the bottle's bottom, between the saddles),
  // the TCP above the grasp before it and after the lift, and the bottle's axis over its resting
  // height above the slot and at the release
  double grasp_at = 0.12, approach = 0.08, lift = 0.08;
  double above_slot = 0.06, drop_gap = 0.004;
  SpawnSpec spawn{0.12, 0.30, -0.15, 0.12, -kPi / 4, kPi / 4};
};

const char* kLocations[] = {"middle", "left", "right"};

struct PlaceWineScene : TaskScene {
  sim::BodyId rack, stand, bottle;
};

// the V saddles' bottom line over the table, and the top of what carries them
double saddle_apex(const PlaceWineParams& p) {
  return p.slot_h - p.body_r * std::sqrt(2.0);
}
double saddle_base(const PlaceWineParams& p) {
  return saddle_apex(p) - p.plank_t * std::sqrt(0.5);
}

// the two saddles of a slot at y: per saddle, a V of two planks at 45 degrees whose faces touch a
// bottle of radius `body_r` lying with its axis `slot_h` over the table
void add_slot(const PlaceWineParams& p, double y, std::vector<sim::ShapeInstance>& shapes) {
  for (int s = -1; s <= 1; s += 2) {             // front and back saddle
    for (int side = -1; side <= 1; side += 2) {  // the V's two planks
      // the plank's length along u (rising outwards), its thickness along n (towards the axis)
      const Vec3 u(0, side * std::sqrt(0.5), std::sqrt(0.5));
      const Vec3 n(0, -side * std::sqrt(0.5), std::sqrt(0.5));
      const Vec3 c = Vec3(s * p.saddle_x, y, saddle_apex(p)) + u * (p.plank_len / 2) - n * (p.plank_t / 2);
      const Pose X = sim::make_pose(c, sim::Quat(Eigen::AngleAxisd(side * kPi / 4, Vec3::UnitX())));
      shapes.push_back(
          sim::ShapeInstance{sim::Box{Vec3(p.plank_half_x, p.plank_len / 2, p.plank_t / 2)}, X, kLightWood});
    }
  }
}

// the rack in R: side panels, two cross beams and the three slots' saddles
sim::BodySpec rack_spec(const PlaceWineParams& p) {
  sim::BodySpec b;
  b.name = "wine_rack";
  const double top = saddle_base(p);
  for (int s = -1; s <= 1; s += 2) {
    b.shapes.push_back(
        box(Vec3(p.panel_half_x, p.panel_t / 2, top / 2), Vec3(0, s * p.panel_y, top / 2), kWood));
    b.shapes.push_back(box(Vec3(p.plank_half_x, p.beam_half_y, p.beam_h / 2),
                           Vec3(s * p.saddle_x, 0, top - p.beam_h / 2), kWood));
  }
  for (double y : p.slot_y) add_slot(p, y, b.shapes);
  b.friction = p.bottle_friction;
  b.X_W = sim::make_pose(Vec3(0, 0, -1.0));  // out of the way until an episode places it
  return b;
}

// the stand in R: a slot's saddles on two posts, at y_R = stand_y
sim::BodySpec stand_spec(const PlaceWineParams& p) {
  sim::BodySpec b;
  b.name = "bottle_stand";
  const double top = saddle_base(p);
  for (int s = -1; s <= 1; s += 2) {
    b.shapes.push_back(box(Vec3(p.plank_half_x, p.stand_post_half_y, top / 2),
                           Vec3(s * p.saddle_x, p.stand_y, top / 2), kMetal));
  }
  add_slot(p, p.stand_y, b.shapes);
  b.friction = p.bottle_friction;
  b.X_W = sim::make_pose(Vec3(0, 0.5, -1.0));
  return b;
}

sim::BodySpec bottle_spec(const PlaceWineParams& p) {
  sim::BodySpec b;
  b.name = "wine_bottle";
  auto along = [](double z) { return sim::make_pose(Vec3(0, 0, z)); };
  const double shoulder = p.body_len + p.shoulder_len / 2;
  const double neck = p.body_len + p.shoulder_len + p.neck_len / 2;
  const double foil = p.body_len + p.shoulder_len + p.neck_len - p.foil_len / 2;
  b.shapes = {cylinder(p.body_r, p.body_len, along(p.body_len / 2), p.glass),
              cylinder(p.label_r, p.label_hi - p.label_lo, along((p.label_lo + p.label_hi) / 2), p.label),
              cylinder(p.shoulder_r, p.shoulder_len, along(shoulder), p.glass),
              cylinder(p.neck_r, p.neck_len, along(neck), p.glass),
              cylinder(p.foil_r, p.foil_len, along(foil), p.foil)};
  b.mass_kg = p.bottle_mass;
  b.friction = p.bottle_friction;
  b.graspable = true;
  b.X_W = sim::make_pose(Vec3(0.5, -0.6, 0.2));
  return b;
}

// a level bottle's frame in R: its bottom at (bottom_x, y, slot_h + dz), its neck along +x_R
Pose bottle_in_slot(const PlaceWineParams& p, double y, double dz) {
  return sim::make_pose(Vec3(p.bottom_x, y, p.slot_h + dz),
                        sim::Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY())));
}

class PlaceWineAtRackLocation : public Task {
 public:
  std::string name() const override { return "place_wine_at_rack_location"; }
  int variations() const override { return 3; }
  std::vector<std::string> templates() const override {
    return {"stack the wine bottle to the {} of the rack", "slide the bottle onto the {} part of the rack",
            "put the wine on the {}", "leave the wine on the {} section of the shelf",
            "grasp the bottle and put it away on the {}"};
  }
  std::vector<std::string> instructions(int v) const override { return fill_all(templates(), kLocations[v]); }
  bool single_view() const override { return false; }
  double reference_keyframes() const override { return 5.0; }
  std::string not_comparable() const override {
    return "the bottle starts lying on a stand and is grasped from above; RLBench's stands upright (a "
           "horizontal hand 0.17 m over the table needs joint 5 at its limit)";
  }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    auto s = std::make_unique<PlaceWineScene>();
    s->rack = world.add_body(rack_spec(params_));
    s->stand = world.add_body(stand_spec(params_));
    s->bottle = world.add_body(bottle_spec(params_));
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int /*variation*/, const Pose& X_WF,
                    Rng& /*rng*/) const override {
    const PlaceWineParams& p = params_;
    auto& s = static_cast<PlaceWineScene&>(scene);
    const Pose X_WR = X_WF * sim::make_pose(p.rack_at);
    world.set_body_pose(s.rack, X_WR);
    world.set_body_pose(s.stand, X_WR);
    world.set_body_pose(s.bottle, X_WR * bottle_in_slot(p, p.stand_y, 1e-4));
  }

  std::vector<Waypoint> waypoints(const sim::World& /*world*/, const TaskScene& scene) const override {
    const auto& s = static_cast<const PlaceWineScene&>(scene);
    const PlaceWineParams& p = params_;
    const sim::BodyId bottle = s.bottle, rack = s.rack;
    // the TCP `dz` over the bottle's axis at `grasp_at` from its bottom, pointing down, the fingers
    // closing across the bottle
    auto over_bottle = [bottle, at = p.grasp_at](double dz) {
      return [bottle, at, dz](const sim::World& w) {
        const Pose X_WB = w.body_pose(bottle);
        const Vec3 axis = X_WB.linear().col(2);
        return sim::make_pose(X_WB * Vec3(0, 0, at) + Vec3(0, 0, dz),
                              sim::Quat(tcp_down(sim::wrap_half_turn(std::atan2(axis.y(), axis.x())))));
      };
    };
    // the TCP that lays the held bottle level in the chosen slot, its axis `dz` over its resting
    // height: the smallest turn of the hand that brings the bottle's axis along x_R, and the bottle's
    // bottom where it belongs. Not held (the placement check at reset): the bottle at its nominal
    // place in the hand.
    const double y = p.slot_y[s.variation];
    auto in_slot = [this, bottle, rack, y](double dz) {
      return [this, bottle, rack, y, dz](const sim::World& w) {
        const PlaceWineParams& q = params_;
        const Pose X_WR = w.body_pose(rack);
        const Pose X_WS = X_WR * bottle_in_slot(q, y, dz);  // the bottle's target frame
        const Vec3 d = X_WS.linear().col(2);
        if (!w.is_attached(w.body_part(bottle))) {
          return sim::make_pose(X_WS * Vec3(0, 0, q.grasp_at),
                                sim::Quat(tcp_down(sim::wrap_half_turn(std::atan2(d.y(), d.x())))));
        }
        const Pose X_WT = w.tcp_pose();
        const Pose X_WB = w.body_pose(bottle);
        const sim::Mat3 R =
            sim::Quat::FromTwoVectors(X_WB.linear().col(2), d).toRotationMatrix() * X_WT.linear();
        const Vec3 bottom_T = X_WT.inverse() * X_WB.translation();  // the bottle's bottom in the hand
        const Vec3 bottom_rel_T = X_WT.linear() * bottom_T;         // ... from the TCP, in world axes
        const sim::Mat3 turn = R * X_WT.linear().transpose();
        return sim::make_pose(X_WS.translation() - turn * bottom_rel_T, sim::Quat(R));
      };
    };
    const std::string slot = std::string(kLocations[s.variation]) + " slot";
    return {
        {"above the bottle", Pose::Identity(), true, false, false, over_bottle(p.approach)},
        {"grasp the bottle", Pose::Identity(), false, true, true, over_bottle(0.0)},
        // straight up, the hand as it is (not held: over the bottle, the check at reset)
        {"lift the bottle", Pose::Identity(), false, true, true,
         [bottle, over_bottle, dz = p.lift](const sim::World& w) {
           if (!w.is_attached(w.body_part(bottle))) return over_bottle(dz)(w);
           Pose X = w.tcp_pose();
           X.linear() = tcp_down(yaw_of(X));
           X.translation().z() += dz;
           return X;
         }},
        {"above the " + slot, Pose::Identity(), false, false, false, in_slot(p.above_slot)},
        {"into the " + slot + " and release", Pose::Identity(), true, true, true, in_slot(p.drop_gap)},
    };
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const PlaceWineScene&>(scene);
    const PlaceWineParams& p = params_;
    const Pose X_WV =
        world.body_pose(s.rack) * sim::make_pose(Vec3(p.volume_x, p.slot_y[s.variation], p.slot_h));
    const bool in = sim::part_overlaps_box(world, world.body_part(s.bottle), X_WV, p.volume_half);
    const bool free = world.attachments().empty();
    return {
        in && free,
        {{"bottle in the " + std::string(kLocations[s.variation]) + " slot", in}, {"nothing grasped", free}}};
  }

 private:
  PlaceWineParams params_;
};

}  // namespace

std::unique_ptr<Task> make_place_wine_at_rack_location() {
  return std::make_unique<PlaceWineAtRackLocation>();
}

}  // namespace tudp::tasks
