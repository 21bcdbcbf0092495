// meat_off_grill
//
// Description: a barbecue grill on four legs (an open firebox with a grate of round bars, its lid
// standing open behind the grate, a side shelf with a rimmed tray on its +y side) with a chicken leg
// and a steak on the grate. The robot grasps the meat the variation names from above (the fingers
// closing across it), lifts it, carries it over the tray beside the grill, lowers it and releases it.
//
// Randomizations: the task frame F (the grill's footprint centre, on the table; the grate spans
// x_F in [-0.10, 0.10], y_F in [-0.13, 0.13], the lid hinges on its -x_F edge, the tray lies on the
// +y_F side) at a uniform position with x in [0.14, 0.26] and y in [-0.08, 0.08], yaw uniform in
// [-pi, pi]. Variation v: 0 chicken, 1 steak. The meats lie at fixed places on the grate (the chicken
// at (-0.02, -0.06), the steak at (0, 0.06) in F), as in RLBench, where only the base pose varies.
//
// Success: the chosen meat overlaps the success volume over the tray (its inner area, from 2 mm to
// 4 cm above its floor) ("<meat> beside the grill"), and nothing is attached to the gripper
// ("nothing grasped").
#include <cmath>
#include <numbers>

#include "sim/collision.h"
#include "tasks/scene_util.h"

namespace tudp::tasks {
namespace {

struct MeatOffGrillParams {
  // the grill in F (m): legs, the firebox (a bottom and four walls) and the grate on its rim
  double half_x = 0.10, half_y = 0.13;  // the firebox's inner half sizes (the grate)
  double wall = 0.01;
  double leg_h = 0.16, leg_half = 0.012;
  double grate_h = 0.28;  // the bars' tops over the table
  double bar_r = 0.004, bar_pitch = 0.02;
  // the lid: a shallow box as long as the grate, open about its hinge on the -x_F rim
  double lid_depth = 0.2, lid_rim = 0.025, lid_thickness = 0.006;
  double lid_open = 2.0;  // rad from closed (pi/2: upright)
  // the side shelf on +y_F and the tray on it (inner area, floor, rim)
  double shelf_y0 = 0.14, shelf_y1 = 0.29, shelf_half_x = 0.10;
  double shelf_top = 0.265, shelf_thickness = 0.012;
  double tray_half_x = 0.085, tray_y0 = 0.15, tray_y1 = 0.28;
  double tray_floor = 0.004, tray_rim_h = 0.012, tray_rim_w = 0.005;
  sim::Rgba body_color{0.12F, 0.12F, 0.13F, 1.0F};
  sim::Rgba grate_color{0.45F, 0.45F, 0.47F, 1.0F};
  sim::Rgba tray_color{0.85F, 0.85F, 0.82F, 1.0F};
  // the chicken leg (its frame at the centre of its body's box): a body, a hump, a bone, a knob
  Vec3 chicken_half = Vec3(0.0425, 0.025, 0.017);
  double chicken_hump_r = 0.026, chicken_hump_dz = 0.012;
  double bone_r = 0.007, bone_len = 0.045, knob_r = 0.011;
  Vec3 chicken_at = Vec3(-0.02, -0.06, 0.0);  // on the grate, in F
  double chicken_mass = 0.12;
  sim::Rgba chicken_color{0.80F, 0.52F, 0.22F, 1.0F};
  sim::Rgba bone_color{0.93F, 0.90F, 0.82F, 1.0F};
  // the steak: a slab (its frame at its centre)
  Vec3 steak_half = Vec3(0.055, 0.0325, 0.015);
  Vec3 steak_at = Vec3(0.0, 0.06, 0.0);
  double steak_mass = 0.15;
  sim::Rgba steak_color{0.55F, 0.18F, 0.14F, 1.0F};
  double meat_friction = 0.8;
  // the success volume over the tray: from `volume_lo` to `volume_hi` above its floor
  double volume_lo = 0.002, volume_hi = 0.04;
  // waypoints (m): the TCP over the meat's centre at the grasp (the pads span +-9 mm, the finger
  // tips reach 1 cm below the TCP: 5 mm over the bars), above it before, the lift, and the held
  // meat's bottom over the tray's floor before and at the release
  double grasp_dz = 0.004, approach = 0.10, lift = 0.15;
  double above_tray = 0.07, drop_gap = 0.01;
  SpawnSpec spawn{0.14, 0.26, -0.08, 0.08, -kPi, kPi};
};

const char* kMeats[] = {"chicken", "steak"};

struct MeatOffGrillScene : TaskScene {
  sim::BodyId grill;
  sim::BodyId meats[2];  // chicken, steak
};

// an angle wrapped into (-pi/2, pi/2]: the hand looks the same after a half turn
double wrap_half_turn(double a) {
  while (a <= -kPi / 2) a += kPi;
  while (a > kPi / 2) a -= kPi;
  return a;
}

// the grill as one static body in F: legs, firebox, grate bars, the open lid, the shelf and its tray
sim::BodySpec grill_spec(const MeatOffGrillParams& p) {
  sim::BodySpec b;
  b.name = "grill";
  const double hx = p.half_x, hy = p.half_y, w = p.wall;
  const double top = p.grate_h;  // the firebox's rim is level with the bars' tops
  const double bottom = p.leg_h;
  auto add = [&](const Vec3& half, const Vec3& c, const sim::Rgba& col) {
    b.shapes.push_back(box(half, c, col));
  };
  // legs
  for (int i = 0; i < 4; ++i) {
    const double x = (i % 2 ? 1 : -1) * (hx + w - p.leg_half), y = (i / 2 ? 1 : -1) * (hy + w - p.leg_half);
    add(Vec3(p.leg_half, p.leg_half, bottom / 2), Vec3(x, y, bottom / 2), p.body_color);
  }
  // the firebox: a bottom and four walls
  add(Vec3(hx + w, hy + w, w / 2), Vec3(0, 0, bottom + w / 2), p.body_color);
  const double wall_h = top - bottom - w;
  const double wz = bottom + w + wall_h / 2;
  add(Vec3(w / 2, hy + w, wall_h / 2), Vec3(hx + w / 2, 0, wz), p.body_color);
  add(Vec3(w / 2, hy + w, wall_h / 2), Vec3(-hx - w / 2, 0, wz), p.body_color);
  add(Vec3(hx, w / 2, wall_h / 2), Vec3(0, hy + w / 2, wz), p.body_color);
  add(Vec3(hx, w / 2, wall_h / 2), Vec3(0, -hy - w / 2, wz), p.body_color);
  // the grate: bars along y_F, their tops at the rim
  const int bars = static_cast<int>(std::floor(2 * hx / p.bar_pitch));
  const Pose along_y = sim::make_pose(Vec3::Zero(), sim::Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitX())));
  for (int i = 0; i < bars; ++i) {
    const double x = -hx + p.bar_pitch * (i + 0.5) + (2 * hx - bars * p.bar_pitch) / 2;
    Pose X = along_y;
    X.translation() = Vec3(x, 0, top - p.bar_r);
    b.shapes.push_back(cylinder(p.bar_r, 2 * hy, X, p.grate_color));
  }
  // the lid, turned open about its hinge on the -x rim: a plate and its rim, in the lid's closed
  // frame (the hinge at the origin, the plate reaching towards +x)
  const Pose X_FH =
      sim::make_pose(Vec3(-hx - w, 0, top), sim::Quat(Eigen::AngleAxisd(-p.lid_open, Vec3::UnitY())));
  auto lid_part = [&](const Vec3& half, const Vec3& c) {
    b.shapes.push_back(sim::ShapeInstance{sim::Box{half}, X_FH * sim::make_pose(c), p.body_color});
  };
  const double d = p.lid_depth, t = p.lid_thickness, r = p.lid_rim;
  lid_part(Vec3(d / 2, hy + w, t / 2), Vec3(d / 2, 0, p.lid_rim - t / 2));
  lid_part(Vec3(t / 2, hy + w, r / 2), Vec3(d - t / 2, 0, r / 2));  // the front rim
  lid_part(Vec3(d / 2, t / 2, r / 2), Vec3(d / 2, hy + w - t / 2, r / 2));
  lid_part(Vec3(d / 2, t / 2, r / 2), Vec3(d / 2, -hy - w + t / 2, r / 2));
  b.shapes.push_back(sim::ShapeInstance{sim::Box{Vec3(0.012, 0.05, 0.006)},
                                        X_FH * sim::make_pose(Vec3(d + 0.012, 0, r / 2)), p.grate_color});
  // the side shelf against the +y wall, and the tray on it
  const double sy = (p.shelf_y0 + p.shelf_y1) / 2, shy = (p.shelf_y1 - p.shelf_y0) / 2;
  add(Vec3(p.shelf_half_x, shy, p.shelf_thickness / 2), Vec3(0, sy, p.shelf_top - p.shelf_thickness / 2),
      p.body_color);
  // two legs under the shelf's outer edge
  const double shelf_leg_h = p.shelf_top - p.shelf_thickness;
  for (int i = 0; i < 2; ++i) {
    add(Vec3(p.leg_half, p.leg_half, shelf_leg_h / 2),
        Vec3((i ? 1 : -1) * (p.shelf_half_x - p.leg_half), p.shelf_y1 - p.leg_half, shelf_leg_h / 2),
        p.body_color);
  }
  const double ty = (p.tray_y0 + p.tray_y1) / 2, thy = (p.tray_y1 - p.tray_y0) / 2;
  const double floor = p.shelf_top + p.tray_floor, rw = p.tray_rim_w, rh = p.tray_rim_h;
  add(Vec3(p.tray_half_x + rw, thy + rw, p.tray_floor / 2), Vec3(0, ty, p.shelf_top + p.tray_floor / 2),
      p.tray_color);
  add(Vec3(rw / 2, thy + rw, rh / 2), Vec3(p.tray_half_x + rw / 2, ty, floor + rh / 2), p.tray_color);
  add(Vec3(rw / 2, thy + rw, rh / 2), Vec3(-p.tray_half_x - rw / 2, ty, floor + rh / 2), p.tray_color);
  add(Vec3(p.tray_half_x, rw / 2, rh / 2), Vec3(0, p.tray_y1 + rw / 2, floor + rh / 2), p.tray_color);
  add(Vec3(p.tray_half_x, rw / 2, rh / 2), Vec3(0, p.tray_y0 - rw / 2, floor + rh / 2), p.tray_color);
  b.friction = p.meat_friction;
  b.X_W = sim::make_pose(Vec3(0, 0, -1.0));  // out of the way until an episode places it
  return b;
}

sim::BodySpec chicken_spec(const MeatOffGrillParams& p) {
  sim::BodySpec b;
  b.name = "chicken";
  const Vec3& h = p.chicken_half;
  const Pose along_x = sim::make_pose(Vec3::Zero(), sim::Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY())));
  Pose bone = along_x;
  bone.translation() = Vec3(h.x() + p.bone_len / 2, 0, 0);
  b.shapes = {box(h, Vec3::Zero(), p.chicken_color),
              sim::ShapeInstance{sim::Sphere{p.chicken_hump_r}, sim::make_pose(Vec3(0, 0, p.chicken_hump_dz)),
                                 p.chicken_color},
              cylinder(p.bone_r, p.bone_len, bone, p.bone_color),
              sim::ShapeInstance{sim::Sphere{p.knob_r}, sim::make_pose(Vec3(h.x() + p.bone_len, 0, 0)),
                                 p.bone_color}};
  b.mass_kg = p.chicken_mass;
  b.friction = p.meat_friction;
  b.graspable = true;
  b.X_W = sim::make_pose(Vec3(0.5, 0.6, 0.2));
  return b;
}

sim::BodySpec steak_spec(const MeatOffGrillParams& p) {
  sim::BodySpec b;
  b.name = "steak";
  b.shapes = {box(p.steak_half, Vec3::Zero(), p.steak_color)};
  b.mass_kg = p.steak_mass;
  b.friction = p.meat_friction;
  b.graspable = true;
  b.X_W = sim::make_pose(Vec3(0.7, 0.6, 0.2));
  return b;
}

class MeatOffGrill : public Task {
 public:
  std::string name() const override { return "meat_off_grill"; }
  int variations() const override { return 2; }
  std::vector<std::string> templates() const override {
    return {"take the {} off the grill", "pick up the {} and place it next to the grill",
            "remove the {} from the grill and set it down to the side"};
  }
  std::vector<std::string> instructions(int v) const override { return fill_all(templates(), kMeats[v]); }
  bool single_view() const override { return true; }
  double reference_keyframes() const override { return 5.0; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    auto s = std::make_unique<MeatOffGrillScene>();
    s->grill = world.add_body(grill_spec(params_));
    s->meats[0] = world.add_body(chicken_spec(params_));
    s->meats[1] = world.add_body(steak_spec(params_));
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int /*variation*/, const Pose& X_WF,
                    Rng& /*rng*/) const override {
    const MeatOffGrillParams& p = params_;
    auto& s = static_cast<MeatOffGrillScene&>(scene);
    world.set_body_pose(s.grill, X_WF);
    const double lift = 1e-4;  // clear of the bars, to settle onto them
    world.set_body_pose(
        s.meats[0], X_WF * sim::make_pose(p.chicken_at + Vec3(0, 0, p.grate_h + p.chicken_half.z() + lift)));
    world.set_body_pose(s.meats[1],
                        X_WF * sim::make_pose(p.steak_at + Vec3(0, 0, p.grate_h + p.steak_half.z() + lift)));
  }

  std::vector<Waypoint> waypoints(const sim::World& /*world*/, const TaskScene& scene) const override {
    const auto& s = static_cast<const MeatOffGrillScene&>(scene);
    const MeatOffGrillParams& p = params_;
    const int v = s.variation;
    const sim::BodyId meat = s.meats[v];
    const double half_z = v == 0 ? p.chicken_half.z() : p.steak_half.z();
    // the TCP `dz` over the meat where it is now, the fingers closing across it (along its y)
    auto over_meat = [meat](double dz) {
      return [meat, dz](const sim::World& w) {
        const Pose X_WM = w.body_pose(meat);
        return sim::make_pose(X_WM.translation() + Vec3(0, 0, dz),
                              sim::Quat(tcp_down(wrap_half_turn(yaw_of(X_WM)))));
      };
    };
    // the TCP that brings the held meat's frame over its place on the tray (its place on the grate
    // moved onto the tray), its bottom `gap` above the tray's floor, the hand as it is. Not held (the
    // placement check at reset): the meat at its nominal place in the hand.
    const Vec3 at = v == 0 ? p.chicken_at : p.steak_at;
    const Vec3 on_tray(at.x(), (p.tray_y0 + p.tray_y1) / 2, p.shelf_top + p.tray_floor + half_z);
    auto over_tray = [this, meat, grill = s.grill, on_tray](double gap) {
      return [this, meat, grill, on_tray, gap](const sim::World& w) {
        const Vec3 target = w.body_pose(grill) * (on_tray + Vec3(0, 0, gap));
        const Pose X_WT = w.tcp_pose();
        if (!w.is_attached(w.body_part(meat))) {
          const double yaw = wrap_half_turn(yaw_of(w.body_pose(meat)));
          return sim::make_pose(target + Vec3(0, 0, params_.grasp_dz), sim::Quat(tcp_down(yaw)));
        }
        const Vec3 offset = X_WT.translation() - w.body_pose(meat).translation();
        return sim::make_pose(target + offset, sim::Quat(tcp_down(yaw_of(X_WT))));
      };
    };
    return {
        {"above the " + std::string(kMeats[v]), Pose::Identity(), true, false, false,
         over_meat(p.grasp_dz + p.approach)},
        {"grasp the " + std::string(kMeats[v]), Pose::Identity(), false, true, true, over_meat(p.grasp_dz)},
        // straight up from the grasp, the hand as it is (not held: over the meat, the check at reset)
        {"lift the " + std::string(kMeats[v]), Pose::Identity(), false, true, true,
         [meat, over_meat, dz = p.lift, grasp = p.grasp_dz](const sim::World& w) {
           if (!w.is_attached(w.body_part(meat))) return over_meat(grasp + dz)(w);
           Pose X = w.tcp_pose();
           X.linear() = tcp_down(yaw_of(X));
           X.translation().z() += dz;
           return X;
         }},
        {"above the tray", Pose::Identity(), false, false, false, over_tray(p.above_tray)},
        {"lower and release onto the tray", Pose::Identity(), true, true, true, over_tray(p.drop_gap)},
    };
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const MeatOffGrillScene&>(scene);
    const MeatOffGrillParams& p = params_;
    const double floor = p.shelf_top + p.tray_floor;
    const Vec3 centre(0, (p.tray_y0 + p.tray_y1) / 2, floor + (p.volume_lo + p.volume_hi) / 2);
    const Vec3 half(p.tray_half_x, (p.tray_y1 - p.tray_y0) / 2, (p.volume_hi - p.volume_lo) / 2);
    const Pose X_WV = world.body_pose(s.grill) * sim::make_pose(centre);
    const bool beside = sim::part_overlaps_box(world, world.body_part(s.meats[s.variation]), X_WV, half);
    const bool free = world.attachments().empty();
    return {beside && free,
            {{std::string(kMeats[s.variation]) + " beside the grill", beside}, {"nothing grasped", free}}};
  }

 private:
  MeatOffGrillParams params_;
};

}  // namespace

std::unique_ptr<Task> make_meat_off_grill() {
  return std::make_unique<MeatOffGrill>();
}

}  // namespace tudp::tasks
