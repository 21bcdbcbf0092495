// A keyframe action (PROTOCOL.md, "Action"): the target TCP pose in the world frame, the gripper
// state and the ignore-collisions bit. Plain data: the policy layer builds these too.
//
// As an array: [x, y, z, qx, qy, qz, qw, gripper_open, ignore_collisions] (quaternion xyzw).
#pragma once

#include <array>
#include <optional>
#include <string>

#include "sim/pose.h"

namespace tudp::sim {

struct Action {
  Vec3 position = Vec3::Zero();                    // m, world frame, the TCP
  std::array<double, 4> quat_xyzw = {0, 0, 0, 1};  // the TCP orientation, xyzw
  double gripper_open = 1.0;                       // > 0.5 = open
  double ignore_collisions = 0.0;                  // > 0.5 = plan without collision checks

  bool open() const { return gripper_open > 0.5; }
  bool ignores_collisions() const { return ignore_collisions > 0.5; }
  // the target pose (quaternion normalised); call validate() first for untrusted input
  Pose pose() const;

  std::array<double, 9> to_array() const;
  static Action from_array(const std::array<double, 9>& a);
  static Action from_pose(const Pose& X_WT, bool gripper_open, bool ignore_collisions);
};

// The workspace check of PROTOCOL.md: one scene bound for every task, PerAct's (x -0.3..0.7,
// y -0.5..0.5, z 0.6..1.6 in RLBench's world frame, which ours copies), with z no lower than the table
// top. A bound per task (the spawn area grown by 0.2 m, used before) sat within 1-2 cm of many demos'
// keyposes and turned a learned action 1 cm off into a failure the real benchmark would not have.
struct Workspace {
  Vec3 lo = Vec3(-0.3, -0.5, 0.752);
  Vec3 hi = Vec3(0.7, 0.5, 1.6);
  bool contains(const Vec3& p) const {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
  // PerAct's scene bound with z from `table_z` up
  static Workspace scene_bounds(double table_z);
  // a task's spawn area (x0, x1, y0, y1) grown by `margin_m`, with z from `table_z` to `table_z +
  // height_m`: where the task's scripted waypoints must lie (a placement that needs one outside is
  // drawn again), not the bound actions are checked against
  static Workspace around_spawn_area(double x0, double x1, double y0, double y1, double table_z,
                                     double margin_m = 0.2, double height_m = 1.0);
};

// Why an action is invalid, or nothing when it is valid: a non-finite number, a quaternion whose norm
// is off 1 by more than `quat_tolerance`, or a position outside the workspace (the message names the
// bound and the value).
std::optional<std::string> validate_action(const Action& a, const Workspace& workspace,
                                           double quat_tolerance = 1e-2);

}  // namespace tudp::sim
