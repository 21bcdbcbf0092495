// put_money_in_safe
//
// Description: a safe (a steel box open at the front, its door swung open against the wall beside
// it) with three shelves: its floor (bottom), and two plates above (middle, top), each with a success
// volume; and a stack of bank notes (graspable, a banded block of paper) on the table beside it. The
// robot grasps the stack from above by its rear end (the fingers across it), lifts it, turns and
// carries it level in front of the chosen shelf, slides it in straight and lets go, so that it drops
// the last 8 mm onto the shelf with most of its length (its centre of mass too) over the shelf.
//
// Randomizations: the task frame F (the centre of the notes' spawn box, on the table) at a uniform
// position with x in [0.08, 0.15] and y in [-0.05, 0.20], yaw uniform in [0, pi/2]; the safe's frame
// S (the centre of its front face, on the table, the opening towards -x_S) at (0.14, -0.19) of F,
// square with it. Per episode, the notes are re-sampled by rejection sampling in the box |x| <= 0.135,
// |y| <= 0.125 of F (a footprint disc of radius 0.105 m: centres within |x| <= 0.03, |y| <= 0.02), yaw
// uniform in [0, pi/2] (so that the stack never swings towards the safe). Variation v picks the
// shelf: 0 bottom, 1 middle, 2 top.
//
// Keyposes: x up to about 0.35 m against PerAct's 0.25 and z down to 0.763 against 0.79: the safe
// stands farther from the robot than in PerAct's data, and it is low (its bottom shelf 2 cm over the
// table) so that the wrist passes over its roof.
//
// Success: the notes overlap the chosen shelf's success volume (a box over the shelf inside the
// safe, from 1 mm to 4 cm above it, 5 mm in from the walls) ("money on the {bottom|middle|top}
// shelf"), and nothing is attached to the gripper ("nothing grasped").
#include <cmath>
#include <numbers>
#include <string>

#include "sim/collision.h"
#include "sim/error.h"
#include "tasks/scene_util.h"
#include "tasks/spawn.h"

namespace tudp::tasks {
namespace {

struct PutMoneyInSafeParams {
  // the safe, in S (x into the safe, y across, z up from the table)
  // Low and with close shelves: the wrist (link 6, 0.16-0.26 m over the TCP, reaching 0.14 m along
  // its joint axis) must pass over the roof while the hand is at the bottom shelf
  double depth = 0.20, width = 0.26, height = 0.185, wall = 0.015;
  double shelf_top[3] = {0.02, 0.07, 0.12};  // bottom (the floor's top), middle, top (m over the table)
  double shelf_thickness = 0.01;
  double door_thickness = 0.02, door_open = 165.0 * kPi / 180.0;  // hinged at the -y front edge
  double dial_radius = 0.03, dial_length = 0.012;
  sim::Rgba safe_color{0.30F, 0.32F, 0.34F, 1.0F};
  sim::Rgba shelf_color{0.55F, 0.57F, 0.60F, 1.0F};
  // S in F. Far enough from the notes that the hand over a stack turned across (its fingers, 0.2 m
  // wide, towards the safe) clears the safe's front: nearer, the arm ran into it on the way there
  Vec3 safe_offset = Vec3(0.14, -0.19, 0.0);
  // the stack of bank notes (its frame at its centre): length (x), width (y, across the fingers),
  // thickness, and a paper band around its middle, proud on the top and sides only (the bottom stays
  // one flat face)
  double notes_length = 0.20, notes_width = 0.065, notes_thickness = 0.02;
  double band_width = 0.03, band_proud = 0.001;
  double notes_mass = 0.1, notes_friction = 0.8;
  sim::Rgba notes_color{0.45F, 0.66F, 0.47F, 1.0F};
  sim::Rgba band_color{0.93F, 0.91F, 0.84F, 1.0F};
  // spawning the notes: a box in F (half sizes), a footprint disc, a yaw range
  double box_half_x = 0.135, box_half_y = 0.125;
  double footprint = 0.105;  // the stack's half diagonal (0.1052 m), rounded
  double min_distance = 0.01;
  double yaw_lo = 0.0, yaw_hi = kPi / 2;
  int sample_failures = 100;
  // the success volume over each shelf: from `volume_lo` to `volume_hi` above it, `volume_inset` in
  // from the walls and the front
  double volume_lo = 0.001, volume_hi = 0.04, volume_inset = 0.005;
  // waypoints (m). The pads span +-9 mm around the TCP (and 8.75 mm along the stack)
  double grasp_in = 0.015;     // the TCP this far in from the stack's rear end
  double grasp_dz = 0.001;     // the TCP over the stack's centre plane (fingertips 1.5 mm over the table)
  double approach = 0.10;      // the TCP over the grasp before it
  double lift = 0.12;          // the TCP over the grasp after it
  double front_clear = 0.048;  // the TCP in front of the safe's face at the release (the hand and
                               // the wrist, 4 cm about the tool axis, stay out of the safe)
  double pre_insert = 0.03;    // the stack's front end in front of the safe's face before the slide
  double drop_gap = 0.008;     // the stack's bottom over the shelf while it slides in
  // x from 0.08: nearer the robot, a grasp at the stack's rear end turned towards the base (0.27 m
  // in front of it) folds the elbow to its limit, the straight descent to it has no IK, and the
  // planned fallback sweeps the hand through the stack and knocks it onto its edge (the fingers
  // close on nothing)
  SpawnSpec spawn{0.08, 0.15, -0.05, 0.20, 0.0, kPi / 2};
};

const char* kShelves[] = {"bottom", "middle", "top"};

struct PutMoneyInSafeScene : TaskScene {
  sim::BodyId safe;
  sim::BodyId notes;
};

// the safe: walls, roof, floor (the bottom shelf), two shelf plates, the door swung open to the -y side
sim::BodySpec safe_spec(const PutMoneyInSafeParams& p) {
  sim::BodySpec b;
  b.name = "safe";
  const double d = p.depth, w = p.width, h = p.height, t = p.wall;
  const sim::Rgba c = p.safe_color;
  b.shapes = {
      box(Vec3(d / 2, t / 2, h / 2), Vec3(d / 2, (w - t) / 2, h / 2), c),  // sides
      box(Vec3(d / 2, t / 2, h / 2), Vec3(d / 2, -(w - t) / 2, h / 2), c),
      box(Vec3(t / 2, w / 2 - t, h / 2), Vec3(d - t / 2, 0, h / 2), c),  // back
      box(Vec3(d / 2, w / 2 - t, t / 2), Vec3(d / 2, 0, h - t / 2), c),  // roof
      box(Vec3(d / 2 - t / 2, w / 2 - t, p.shelf_top[0] / 2),            // floor: the bottom shelf
          Vec3((d - t) / 2, 0, p.shelf_top[0] / 2), p.shelf_color),
  };
  for (int k = 1; k < 3; ++k) {
    b.shapes.push_back(box(Vec3(d / 2 - t / 2, w / 2 - t, p.shelf_thickness / 2),
                           Vec3((d - t) / 2, 0, p.shelf_top[k] - p.shelf_thickness / 2), p.shelf_color));
  }
  // the door: closed it would span the front (x in [-door_thickness, 0]); it turns about the hinge
  // at the -y front edge by door_open, its free end forwards and out to -y
  const Pose X_SH = sim::yaw_pose(Vec3(-p.door_thickness / 2, -w / 2, 0), p.door_open);
  b.shapes.push_back(sim::ShapeInstance{sim::Box{Vec3(p.door_thickness / 2, w / 2, h / 2)},
                                        X_SH * sim::make_pose(Vec3(0, w / 2, h / 2)), c});
  // a combination dial on the door's outer face
  b.shapes.push_back(
      cylinder(p.dial_radius, p.dial_length,
               X_SH * sim::make_pose(Vec3(-p.door_thickness / 2 - p.dial_length / 2, w * 0.6, h * 0.55),
                                     sim::Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()))),
               p.shelf_color));
  b.mass_kg = 0.0;  // static
  b.friction = 0.8;
  b.X_W = sim::make_pose(Vec3(0, 0, -1.0));  // out of the way until an episode places it
  return b;
}

class PutMoneyInSafe : public Task {
 public:
  std::string name() const override { return "put_money_in_safe"; }
  int variations() const override { return 3; }
  std::vector<std::string> templates() const override {
    return {"put the money away in the safe on the {} shelf", "leave the money on the {} shelf on the safe",
            "place the stack of bank notes on the {} shelf of the safe"};
  }
  std::vector<std::string> instructions(int v) const override { return fill_all(templates(), kShelves[v]); }
  bool single_view() const override { return false; }
  double reference_keyframes() const override { return 5.0; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    const PutMoneyInSafeParams& p = params_;
    TUDP_DEMAND(2 * p.footprint >= std::hypot(p.notes_length, p.notes_width) - 1e-3,
                "put_money_in_safe: the notes' footprint disc is smaller than the stack");
    auto s = std::make_unique<PutMoneyInSafeScene>();
    s->safe = world.add_body(safe_spec(p));
    sim::BodySpec n;
    n.name = "bank_notes";
    const double bw = p.band_width / 2, pr = p.band_proud;
    n.shapes = {
        box(Vec3(p.notes_length / 2, p.notes_width / 2, p.notes_thickness / 2), Vec3::Zero(), p.notes_color),
        box(Vec3(bw, p.notes_width / 2 + pr, p.notes_thickness / 2 + pr / 2), Vec3(0, 0, pr / 2),
            p.band_color),
    };
    n.mass_kg = p.notes_mass;
    n.friction = p.notes_friction;
    n.graspable = true;
    n.X_W = sim::make_pose(Vec3(0.5, 0.5, 0.2));  // parked under the table until an episode places it
    s->notes = world.add_body(n);
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int /*variation*/, const Pose& X_WF,
                    Rng& rng) const override {
    const PutMoneyInSafeParams& p = params_;
    auto& s = static_cast<PutMoneyInSafeScene&>(scene);
    world.set_body_pose(s.safe, X_WF * sim::make_pose(p.safe_offset));
    BoundarySampler box(p.box_half_x, p.box_half_y, p.min_distance);
    const auto got = box.sample(rng, p.footprint, p.yaw_lo, p.yaw_hi, p.sample_failures);
    TUDP_DEMAND(got.has_value(), "put_money_in_safe: no room for the notes in their spawn box");
    world.set_body_pose(
        s.notes, X_WF * sim::yaw_pose(got->position + Vec3(0, 0, p.notes_thickness / 2 + 1e-4), got->yaw));
  }

  std::vector<Waypoint> waypoints(const sim::World& /*world*/, const TaskScene& scene) const override {
    const auto& s = static_cast<const PutMoneyInSafeScene&>(scene);
    const PutMoneyInSafeParams& p = params_;
    const sim::BodyId notes = s.notes, safe = s.safe;
    const int v = s.variation;
    const double back = p.notes_length / 2 - p.grasp_in;  // the grasp behind the stack's centre
    // the TCP `dz` over the grasp point of the stack where it is now (its -x end), the fingers across it
    auto over_notes = [notes, back](double dz) {
      return [notes, back, dz](const sim::World& w) {
        const Pose X_WN = w.body_pose(notes);
        const Vec3 g = X_WN * Vec3(-back, 0, 0);
        return sim::make_pose(g + Vec3(0, 0, dz), sim::Quat(tcp_down(yaw_of(X_WN))));
      };
    };
    // the TCP that brings the held stack level in front of or into the shelf, pointing into the safe
    // (its x along x_S), its bottom `drop_gap` over the shelf, its centre `x` along x_S from the face
    // (the squeeze tilts the stack a little in the hand: the hand goes where that puts it level).
    // Not held (the placement check at reset): the stack at its nominal place in the hand.
    auto at_shelf = [this, notes, safe, v, back](double x) {
      return [this, notes, safe, v, back, x](const sim::World& w) {
        const PutMoneyInSafeParams& q = params_;
        const Pose X_WS = w.body_pose(safe);
        const Vec3 c = X_WS * Vec3(x, 0, q.shelf_top[v] + q.drop_gap + q.notes_thickness / 2);
        const Pose X_WNd = sim::yaw_pose(c, yaw_of(X_WS));
        if (!w.is_attached(w.body_part(notes))) {
          return X_WNd * sim::make_pose(Vec3(-back, 0, q.grasp_dz), sim::Quat(tcp_down(0.0)));
        }
        const Pose X_WN = w.body_pose(notes);
        return X_WNd * X_WN.inverse() * w.tcp_pose();
      };
    };
    const double release_x = -p.front_clear + back;  // the stack's centre at the release
    const double pre_x = -p.pre_insert - p.notes_length / 2;
    return {
        {"above the money", Pose::Identity(), true, false, false, over_notes(p.grasp_dz + p.approach)},
        {"grasp the money", Pose::Identity(), false, true, true, over_notes(p.grasp_dz)},
        {"lift the money", Pose::Identity(), false, true, true, over_notes(p.grasp_dz + p.lift)},
        {std::string("in front of the ") + kShelves[v] + " shelf", Pose::Identity(), false, false, false,
         at_shelf(pre_x)},
        {std::string("slide the money onto the ") + kShelves[v] + " shelf and release", Pose::Identity(),
         true, true, true, at_shelf(release_x)},
    };
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const PutMoneyInSafeScene&>(scene);
    const PutMoneyInSafeParams& p = params_;
    const double d = p.depth, t = p.wall, i = p.volume_inset;
    const Vec3 half((d - t - 2 * i) / 2, p.width / 2 - t - i, (p.volume_hi - p.volume_lo) / 2);
    const Vec3 centre(i + half.x(), 0, p.shelf_top[s.variation] + (p.volume_lo + p.volume_hi) / 2);
    const Pose X_WV = world.body_pose(s.safe) * sim::make_pose(centre);
    const bool on = sim::part_overlaps_box(world, world.body_part(s.notes), X_WV, half);
    const bool free = world.attachments().empty();
    return {
        on && free,
        {{std::string("money on the ") + kShelves[s.variation] + " shelf", on}, {"nothing grasped", free}}};
  }

 private:
  PutMoneyInSafeParams params_;
};

}  // namespace

std::unique_ptr<Task> make_put_money_in_safe() {
  return std::make_unique<PutMoneyInSafe>();
}

}  // namespace tudp::tasks
