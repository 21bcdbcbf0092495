// Rigid transforms. A pose X_AB is the frame B expressed in frame A (Drake's monogram notation):
// p_A = X_AB * p_B. Units are metres. Quaternions cross every boundary (files, actions, JSON) in
// xyzw order; Eigen's Quaterniond *constructor* takes (w, x, y, z), so use the helpers below.
#pragma once

#include <Eigen/Geometry>
#include <array>

namespace tudp::sim {

using Pose = Eigen::Isometry3d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

inline Pose make_pose(const Vec3& p, const Quat& q) {
  Pose X = Pose::Identity();
  X.linear() = q.normalized().toRotationMatrix();
  X.translation() = p;
  return X;
}
inline Pose make_pose(const Vec3& p) {
  return make_pose(p, Quat::Identity());
}

// URDF's rpy: extrinsic roll about x, then pitch about y, then yaw about z (R = Rz * Ry * Rx).
inline Mat3 rpy_to_matrix(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

inline Quat quat_from_xyzw(const std::array<double, 4>& xyzw) {
  return Quat(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
}
inline std::array<double, 4> quat_to_xyzw(const Quat& q) {
  return {q.x(), q.y(), q.z(), q.w()};
}

// the rotation angle between two orientations, in [0, pi].
inline double rotation_angle(const Mat3& R_a, const Mat3& R_b) {
  return Eigen::AngleAxisd(R_a.transpose() * R_b).angle();
}

// a yaw rotation about world z.
inline Pose yaw_pose(const Vec3& p, double yaw) {
  return make_pose(p, Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())));
}

}  // namespace tudp::sim
