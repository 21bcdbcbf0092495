// Small helpers the task files share: shapes, colours, and TCP orientations.
#pragma once

#include "sim/shape.h"
#include "sim/world.h"
#include "tasks/task.h"

namespace tudp::tasks {

inline sim::ShapeInstance box(const Vec3& half, const Vec3& centre, const sim::Rgba& color) {
  return sim::ShapeInstance{sim::Box{half}, sim::make_pose(centre), color};
}
inline sim::ShapeInstance cylinder(double radius, double length, const Pose& X_PS, const sim::Rgba& color) {
  return sim::ShapeInstance{sim::Cylinder{radius, length}, X_PS, color};
}

// the TCP pointing straight down (tool z = -z_W) with the fingers closing along the world direction
// of angle `yaw` about z (yaw 0: fingers along y_W, as in PANDA.md's ready pose)
inline sim::Mat3 tcp_down(double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(M_PI, Vec3::UnitX())).toRotationMatrix();
}

// the TCP pointing horizontally along `approach` (unit, horizontal), fingers closing vertically
inline sim::Mat3 tcp_horizontal(const Vec3& approach) {
  const Vec3 z = approach.normalized();
  const Vec3 y = -Vec3::UnitZ();
  sim::Mat3 R;
  R.col(0) = y.cross(z);
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

inline constexpr sim::Rgba kWood{0.55F, 0.38F, 0.22F, 1.0F};
inline constexpr sim::Rgba kLightWood{0.78F, 0.62F, 0.42F, 1.0F};
inline constexpr sim::Rgba kMetal{0.25F, 0.25F, 0.28F, 1.0F};

}  // namespace tudp::tasks
