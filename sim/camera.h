// Cameras: the pinhole model, the rig of PROTOCOL.md, and the maths between pixels and the world.
// This header is plain data and free functions (no GL): the renderer, tasks and policies share it.
//
// Camera frame C (OpenCV's convention): x to the right of the image, y down the image, z forward
// along the optical axis; right-handed; metres. X_WC is the camera-to-world extrinsic transform:
// p_W = X_WC * p_C.
//
// Images are square, `size` x `size` pixels, stored row-major with the top row first. Pixel (u, v)
// is column u, row v and covers [u, u + 1) x [v, v + 1) of the image plane; its centre is at
// (u + 0.5, v + 0.5). A point p_C projects to (fx x / z + cx, fy y / z + cy), so with
// (cx, cy) = (size / 2, size / 2) the principal point is the centre of the image. At 128 px a 40 degree
// camera has fx = fy = 64 / tan(20 deg) = 175.84 px.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sim/pose.h"

namespace tudp::sim {

class World;

struct CameraIntrinsics {
  double fx = 0, fy = 0;  // focal lengths (px)
  double cx = 0, cy = 0;  // principal point (px, continuous image coordinates)
  int width = 0, height = 0;
};

// One camera: either fixed in the world (`link` empty, X_PC = X_WC) or attached to a robot link
// (`link` names it, X_PC = X_LC, the camera in that link's URDF frame), so it moves with the link.
struct CameraSpec {
  std::string name;
  double fov_y_deg = 40.0;  // vertical field of view (square images: horizontal is the same)
  double near_m = 0.01;     // clip planes along the optical axis (m)
  double far_m = 4.5;
  std::string link;
  Pose X_PC = Pose::Identity();
};

// A set of cameras rendered together at one square size.
struct CameraRig {
  int size = 128;  // px; 128 is PerAct's setting, 256 the paper's
  std::vector<CameraSpec> cameras;
};

// The smallest and largest image sizes the renderer accepts (px).
inline constexpr int kMinImageSize = 16;
inline constexpr int kMaxImageSize = 2048;

// The wrist camera's mounting X_HC on the hand (link "panda_hand": +z is the gripper's approach
// axis, the fingers open along +-y, the hand's body spans x in [-0.03, 0.03] m and z in [0, 0.058] m).
// The camera sits 5 cm out along the hand's -x and 4 cm along +z, just clear of the body, and looks
// along the approach direction tilted 20 degrees in towards the approach axis, which its optical axis
// crosses 0.177 m from the hand's base (7 cm beyond the TCP). At the ready pose the hand's -x points
// back at the robot's base, so the camera looks down and ahead over the table. Image right is the
// hand's -y (the fingers open horizontally in the image); image down points towards the approach
// axis, so the fingertips show in the lower part of the image and the object between them near the
// centre.
// (Looking exactly parallel to the approach axis, the hand's body would hide the fingertips.)
Pose wrist_camera_mount();
inline constexpr const char* kWristCameraLink = "panda_hand";

// PROTOCOL.md's cameras by name: front, left_shoulder, right_shoulder, wrist, overhead; and side, for
// videos (not an observation camera of any setting).
// Throws InputError naming the camera and listing the known names for any other name.
CameraSpec rig_camera(const std::string& name);
// the names rig_camera knows, the four of the multi-view setting first.
const std::vector<std::string>& rig_camera_names();
// the same as one line for messages and help texts: "front, left_shoulder, ..."
std::string rig_camera_list();
// the multi-view setting's four cameras (front, left_shoulder, right_shoulder, wrist).
const std::vector<std::string>& default_camera_names();
// a rig of the named cameras at `size`; throws InputError for an unknown name or a size outside
// [kMinImageSize, kMaxImageSize].
CameraRig make_camera_rig(const std::vector<std::string>& names, int size = 128);

// A camera at `position` (W) whose optical axis is `axis` (W, any length) and whose image "down"
// is as close to `down_W` as the axis allows (default: world -z, so the horizon is level).
// TUDP_DEMANDs an axis not parallel to `down_W`.
Pose look_along(const Vec3& position, const Vec3& axis, const Vec3& down_W = -Vec3::UnitZ());

// the pinhole intrinsics of `camera` at `size` x `size` pixels.
CameraIntrinsics camera_intrinsics(const CameraSpec& camera, int size);
// X_WC of `camera` in the world's current state. Throws InputError when the camera is attached to a
// link and the world has no robot or the robot has no such link.
Pose camera_pose(const World& world, const CameraSpec& camera);

// The continuous image coordinates (u, v) of p_W, or nothing when the point is behind the camera.
std::optional<Eigen::Vector2d> project(const CameraIntrinsics& K, const Pose& X_WC, const Vec3& p_W);
// The world point at depth z (m, along the optical axis) through the centre of pixel (u, v).
Vec3 unproject(const CameraIntrinsics& K, const Pose& X_WC, int u, int v, double z);

// The point cloud of a depth image: points_W (size*size*3 floats, row-major, top row first, xyz in
// W) from depth (size*size metres along the optical axis). Resizes `points_W` as needed.
void depth_to_points(const CameraIntrinsics& K, const Pose& X_WC, const std::vector<float>& depth,
                     std::vector<float>& points_W);

}  // namespace tudp::sim
