#include "sim/action.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tudp::sim {

Pose Action::pose() const {
  return make_pose(position, quat_from_xyzw(quat_xyzw));
}

std::array<double, 9> Action::to_array() const {
  return {position.x(), position.y(), position.z(), quat_xyzw[0],     quat_xyzw[1],
          quat_xyzw[2], quat_xyzw[3], gripper_open, ignore_collisions};
}

Action Action::from_array(const std::array<double, 9>& a) {
  Action x;
  x.position = Vec3(a[0], a[1], a[2]);
  x.quat_xyzw = {a[3], a[4], a[5], a[6]};
  x.gripper_open = a[7];
  x.ignore_collisions = a[8];
  return x;
}

Action Action::from_pose(const Pose& X_WT, bool gripper_open, bool ignore_collisions) {
  Action x;
  x.position = X_WT.translation();
  x.quat_xyzw = quat_to_xyzw(Quat(X_WT.linear()));
  x.gripper_open = gripper_open ? 1.0 : 0.0;
  x.ignore_collisions = ignore_collisions ? 1.0 : 0.0;
  return x;
}

Workspace Workspace::scene_bounds(double table_z) {
  Workspace w;
  w.lo = Vec3(-0.3, -0.5, std::max(0.6, table_z));
  w.hi = Vec3(0.7, 0.5, 1.6);
  return w;
}

Workspace Workspace::around_spawn_area(double x0, double x1, double y0, double y1, double table_z,
                                       double margin_m, double height_m) {
  Workspace w;
  w.lo = Vec3(x0 - margin_m, y0 - margin_m, table_z);
  w.hi = Vec3(x1 + margin_m, y1 + margin_m, table_z + height_m);
  return w;
}

std::optional<std::string> validate_action(const Action& a, const Workspace& workspace,
                                           double quat_tolerance) {
  const auto v = a.to_array();
  static const char* kNames[] = {"x", "y", "z", "qx", "qy", "qz", "qw", "gripper_open", "ignore_collisions"};
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return std::string("action component ") + kNames[i] + " is not finite";
  }
  const double norm = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
  if (std::abs(norm - 1.0) > quat_tolerance) {
    std::ostringstream s;
    s << "action quaternion (xyzw) has norm " << norm << ", expected 1 within " << quat_tolerance;
    return s.str();
  }
  static const char* kAxes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const double p = a.position[i];
    if (p >= workspace.lo[i] && p <= workspace.hi[i]) continue;
    std::ostringstream s;
    s << "action position " << kAxes[i] << " = " << p << " m is " << (p < workspace.lo[i] ? "below" : "above")
      << " the workspace's " << kAxes[i] << " bound "
      << (p < workspace.lo[i] ? workspace.lo[i] : workspace.hi[i]) << " (workspace ["
      << workspace.lo.transpose() << "] .. [" << workspace.hi.transpose() << "])";
    return s.str();
  }
  return std::nullopt;
}

}  // namespace tudp::sim
