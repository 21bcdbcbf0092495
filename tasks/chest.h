// The chest of three drawers that open_drawer and put_item_in_drawer share: the carcass as the fixed
// base, each drawer a prismatic link opening along -x whose frame is the centre of its front face,
// with a tray behind the face and a bar handle on two posts in front of it.
#pragma once

#include <numbers>
#include <string>

#include "tasks/scene_util.h"

namespace tudp::tasks {

// the drawers, bottom to top (variation v of both tasks names drawer v)
inline constexpr const char* kDrawerNames[3] = {"bottom", "middle", "top"};

struct ChestParams {
  double depth = 0.26, width = 0.34;  // carcass (x along the chest frame's +x, y)
  double plinth = 0.10, drawer_h = 0.11, gap = 0.005, wall = 0.012;
  double drawer_travel = 0.22;  // joint limit (m)
  double drawer_mass = 0.5, drawer_damping = 2.0, drawer_friction = 0.5;
  double handle_len = 0.10, handle_r = 0.01, handle_offset = 0.035;  // bar in front of the face
  double tray_floor = 0.004;                                         // half thickness of the floor
};

// the chest's articulation, its base frame at the carcass's front bottom centre; links
// "<bottom|middle|top>_drawer"
inline sim::ArticulationSpec chest_of_drawers(const ChestParams& p, const std::string& name) {
  sim::ArticulationSpec a;
  a.name = name;
  const double h = p.plinth + 3 * p.drawer_h + p.wall;
  const double d = p.depth, w = p.width, t = p.wall;
  a.base_shapes = {
      box(Vec3(d / 2, w / 2, p.plinth / 2), Vec3(d / 2, 0, p.plinth / 2), kWood),  // plinth
      box(Vec3(d / 2, t / 2, h / 2), Vec3(d / 2, (w - t) / 2, h / 2), kWood),      // sides
      box(Vec3(d / 2, t / 2, h / 2), Vec3(d / 2, -(w - t) / 2, h / 2), kWood),
      box(Vec3(d / 2, w / 2, t / 2), Vec3(d / 2, 0, h - t / 2), kWood),  // top
      box(Vec3(t / 2, w / 2, h / 2), Vec3(d - t / 2, 0, h / 2), kWood),  // back
  };
  for (int i = 1; i < 3; ++i) {  // dividers
    a.base_shapes.push_back(
        box(Vec3(d / 2, w / 2 - t, 0.003), Vec3(d / 2, 0, p.plinth + i * p.drawer_h), kWood));
  }
  for (int i = 0; i < 3; ++i) {
    sim::ArticulationLinkSpec l;
    l.name = std::string(kDrawerNames[i]) + "_drawer";
    l.joint = sim::JointType::kPrismatic;
    // the link frame: the centre of the drawer's front face
    l.X_PJ = sim::make_pose(Vec3(0, 0, p.plinth + (i + 0.5) * p.drawer_h));
    l.axis = -Vec3::UnitX();
    l.lower = 0.0;
    l.upper = p.drawer_travel;
    l.damping = p.drawer_damping;
    l.friction = p.drawer_friction;
    l.mass_kg = p.drawer_mass;
    l.graspable = true;
    const double fh = p.drawer_h - 2 * p.gap, iw = w - 2 * t - 2 * p.gap, id = d - 2 * t;
    const double f = p.tray_floor;
    l.shapes = {
        box(Vec3(t / 2, iw / 2, fh / 2), Vec3(t / 2, 0, 0), kLightWood),             // front panel
        box(Vec3(id / 2, iw / 2, f), Vec3(id / 2 + t, 0, -fh / 2 + f), kLightWood),  // tray floor
        box(Vec3(id / 2, 0.005, fh * 0.3), Vec3(id / 2 + t, iw / 2 - 0.005, -fh * 0.2), kLightWood),
        box(Vec3(id / 2, 0.005, fh * 0.3), Vec3(id / 2 + t, -iw / 2 + 0.005, -fh * 0.2), kLightWood),
        box(Vec3(0.005, iw / 2, fh * 0.3), Vec3(id + t - 0.005, 0, -fh * 0.2), kLightWood),
        // the handle: a bar on two posts
        cylinder(p.handle_r, p.handle_len,
                 sim::make_pose(Vec3(-p.handle_offset, 0, 0),
                                sim::Quat(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitX()))),
                 kMetal),
        box(Vec3(p.handle_offset / 2, 0.006, 0.006), Vec3(-p.handle_offset / 2, 0.04, 0), kMetal),
        box(Vec3(p.handle_offset / 2, 0.006, 0.006), Vec3(-p.handle_offset / 2, -0.04, 0), kMetal),
    };
    a.links.push_back(l);
  }
  return a;
}

}  // namespace tudp::tasks
