#include "sim/camera.h"

#include <cmath>
#include <numbers>

#include "sim/error.h"
#include "sim/world.h"

namespace tudp::sim {

Pose wrist_camera_mount() {
  const double tilt = 20.0 * std::numbers::pi / 180.0;
  Mat3 R_HC;
  // columns: the camera's x (image right), y (image down) and z (optical axis) in the hand frame
  R_HC.col(0) = -Vec3::UnitY();
  R_HC.col(1) = Vec3(std::cos(tilt), 0.0, -std::sin(tilt));
  R_HC.col(2) = Vec3(std::sin(tilt), 0.0, std::cos(tilt));
  Pose X_HC = Pose::Identity();
  X_HC.linear() = R_HC;
  X_HC.translation() = Vec3(-0.05, 0.0, 0.04);
  return X_HC;
}

Pose look_along(const Vec3& position, const Vec3& axis, const Vec3& down_W) {
  const Vec3 z = axis.normalized();
  // the image's down direction: down_W with its component along the axis removed
  const Vec3 y_raw = down_W - down_W.dot(z) * z;
  TUDP_DEMAND(y_raw.norm() > 1e-6, "look_along: the optical axis is parallel to the down direction");
  const Vec3 y = y_raw.normalized();
  Pose X_WC = Pose::Identity();
  X_WC.linear().col(0) = y.cross(z);
  X_WC.linear().col(1) = y;
  X_WC.linear().col(2) = z;
  X_WC.translation() = position;
  return X_WC;
}

const std::vector<std::string>& rig_camera_names() {
  static const std::vector<std::string> names = {"front", "left_shoulder", "right_shoulder",
                                                 "wrist", "overhead",      "side"};
  return names;
}

std::string rig_camera_list() {
  std::string known;
  for (const auto& n : rig_camera_names()) {
    if (!known.empty()) known += ", ";
    known += n;
  }
  return known;
}

const std::vector<std::string>& default_camera_names() {
  static const std::vector<std::string> names = {"front", "left_shoulder", "right_shoulder", "wrist"};
  return names;
}

CameraSpec rig_camera(const std::string& name) {
  CameraSpec c;
  c.name = name;
  // PROTOCOL.md's table: RLBench's default placements
  if (name == "front") {
    c.X_PC = look_along(Vec3(1.350, 0.0, 1.580), Vec3(-0.906, 0.0, -0.423));
    c.far_m = 4.5;
  } else if (name == "left_shoulder") {
    c.X_PC = look_along(Vec3(-0.175, 0.200, 1.980), Vec3(0.416, -0.073, -0.906));
    c.far_m = 3.2;
  } else if (name == "right_shoulder") {
    c.X_PC = look_along(Vec3(-0.175, -0.200, 1.980), Vec3(0.416, 0.073, -0.906));
    c.far_m = 3.2;
  } else if (name == "wrist") {
    c.fov_y_deg = 60.0;
    c.far_m = 3.5;
    c.link = kWristCameraLink;
    c.X_PC = wrist_camera_mount();
  } else if (name == "side") {
    // for videos, not observations (our choice): from the robot's right and behind its shoulder,
    // above the table, so that fronts turned to the robot (drawers, the safe, the cupboard) show
    c.X_PC = look_along(Vec3(-0.60, -1.45, 1.85), Vec3(0.80, 1.45, -0.85));
    c.far_m = 4.5;
  } else if (name == "overhead") {
    // straight down over the table's centre, image up = world +x (away from the robot)
    c.X_PC = look_along(Vec3(0.20, 0.0, 2.10), -Vec3::UnitZ(), -Vec3::UnitX());
    c.far_m = 3.5;
  } else {
    throw InputError("unknown camera '" + name + "' (expected one of " + rig_camera_list() + ")");
  }
  return c;
}

CameraRig make_camera_rig(const std::vector<std::string>& names, int size) {
  if (size < kMinImageSize || size > kMaxImageSize) {
    throw InputError("image size " + std::to_string(size) + " px is outside [" +
                     std::to_string(kMinImageSize) + ", " + std::to_string(kMaxImageSize) + "]");
  }
  if (names.empty()) throw InputError("a camera rig needs at least one camera");
  CameraRig rig;
  rig.size = size;
  for (const auto& n : names) {
    for (const auto& c : rig.cameras) {
      if (c.name == n) throw InputError("camera '" + n + "' is listed twice");
    }
    rig.cameras.push_back(rig_camera(n));
  }
  return rig;
}

CameraIntrinsics camera_intrinsics(const CameraSpec& camera, int size) {
  CameraIntrinsics K;
  const double half_fov = camera.fov_y_deg * std::numbers::pi / 360.0;
  K.fy = 0.5 * size / std::tan(half_fov);
  K.fx = K.fy;
  K.cx = 0.5 * size;
  K.cy = 0.5 * size;
  K.width = size;
  K.height = size;
  return K;
}

Pose camera_pose(const World& world, const CameraSpec& camera) {
  if (camera.link.empty()) return camera.X_PC;
  if (!world.has_robot()) {
    throw InputError("camera '" + camera.name + "' is attached to link '" + camera.link +
                     "' but the world has no robot");
  }
  return world.robot_link_pose(world.robot_model().find_link(camera.link)) * camera.X_PC;
}

std::optional<Eigen::Vector2d> project(const CameraIntrinsics& K, const Pose& X_WC, const Vec3& p_W) {
  const Vec3 p_C = X_WC.inverse() * p_W;
  if (p_C.z() <= 0) return std::nullopt;
  return Eigen::Vector2d(K.fx * p_C.x() / p_C.z() + K.cx, K.fy * p_C.y() / p_C.z() + K.cy);
}

Vec3 unproject(const CameraIntrinsics& K, const Pose& X_WC, int u, int v, double z) {
  const Vec3 p_C((u + 0.5 - K.cx) / K.fx * z, (v + 0.5 - K.cy) / K.fy * z, z);
  return X_WC * p_C;
}

void depth_to_points(const CameraIntrinsics& K, const Pose& X_WC, const std::vector<float>& depth,
                     std::vector<float>& points_W) {
  const int w = K.width, h = K.height;
  TUDP_DEMAND(depth.size() == static_cast<size_t>(w) * static_cast<size_t>(h),
              "depth image of the wrong size");
  points_W.resize(depth.size() * 3);
  // p_W = t + z (rx(u) R.col(0) + ry(v) R.col(1) + R.col(2)): the ray splits into a row and a column part
  const Eigen::Matrix3f R = X_WC.linear().cast<float>();
  const Eigen::Vector3f t = X_WC.translation().cast<float>();
  std::vector<float> rx(static_cast<size_t>(w));
  for (int u = 0; u < w; ++u) rx[static_cast<size_t>(u)] = static_cast<float>((u + 0.5 - K.cx) / K.fx);
  const Eigen::Vector3f ex = R.col(0);
  for (int v = 0; v < h; ++v) {
    const Eigen::Vector3f row = R.col(2) + static_cast<float>((v + 0.5 - K.cy) / K.fy) * R.col(1);
    const float* d = depth.data() + static_cast<size_t>(v) * static_cast<size_t>(w);
    float* p = points_W.data() + static_cast<size_t>(v) * static_cast<size_t>(w) * 3;
    for (int u = 0; u < w; ++u) {
      const float z = d[u];
      const float r = rx[static_cast<size_t>(u)];
      p[3 * u + 0] = t.x() + z * (row.x() + r * ex.x());
      p[3 * u + 1] = t.y() + z * (row.y() + r * ex.y());
      p[3 * u + 2] = t.z() + z * (row.z() + r * ex.z());
    }
  }
}

}  // namespace tudp::sim
