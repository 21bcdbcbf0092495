#include "sim/camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/error.h"

namespace tudp::sim {
namespace {

TEST(CameraTest, IntrinsicsOfTheFortyDegreeCamera) {
  const CameraSpec front = rig_camera("front");
  const CameraIntrinsics k128 = camera_intrinsics(front, 128);
  EXPECT_NEAR(k128.fx, 175.84, 0.01);
  EXPECT_NEAR(k128.fy, 175.84, 0.01);
  EXPECT_EQ(k128.cx, 64.0);
  EXPECT_EQ(k128.cy, 64.0);
  const CameraIntrinsics k256 = camera_intrinsics(front, 256);
  EXPECT_NEAR(k256.fx, 351.68, 0.01);
  EXPECT_EQ(k256.cx, 128.0);
  // the wrist camera's 60 degrees: fy = 64 / tan(30 deg)
  EXPECT_NEAR(camera_intrinsics(rig_camera("wrist"), 128).fy, 64 / std::tan(M_PI / 6), 1e-9);
}

TEST(CameraTest, LookAlongIsARightHandedOpenCvFrame) {
  const Vec3 axis(-0.906, 0.0, -0.423);
  const Pose X = look_along(Vec3(1.35, 0, 1.58), axis);
  const Mat3 R = X.linear();
  EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_LT((R.col(2) - axis.normalized()).norm(), 1e-12);
  // image down points down in the world, image right is level (no roll)
  EXPECT_LT(R.col(1).z(), -0.9);
  EXPECT_NEAR(R.col(0).z(), 0.0, 1e-12);
  // looking back at the robot along -x, image right is world +y
  EXPECT_NEAR(R.col(0).y(), 1.0, 1e-12);
}

TEST(CameraTest, RigMatchesProtocolTable) {
  const CameraSpec left = rig_camera("left_shoulder");
  EXPECT_LT((left.X_PC.translation() - Vec3(-0.175, 0.200, 1.980)).norm(), 1e-12);
  EXPECT_LT((left.X_PC.linear().col(2) - Vec3(0.416, -0.073, -0.906).normalized()).norm(), 1e-12);
  EXPECT_EQ(left.far_m, 3.2);
  EXPECT_EQ(rig_camera("front").far_m, 4.5);
  EXPECT_EQ(rig_camera("wrist").fov_y_deg, 60.0);
  EXPECT_EQ(rig_camera("wrist").link, "panda_hand");
  EXPECT_EQ(default_camera_names().size(), 4U);
}

TEST(CameraTest, UnknownCameraAndBadSizesNameTheInput) {
  try {
    rig_camera("fisheye");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'fisheye'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("left_shoulder"), std::string::npos) << msg;
  }
  EXPECT_THROW(make_camera_rig({"front"}, 8), InputError);
  EXPECT_THROW(make_camera_rig({"front"}, 4096), InputError);
  EXPECT_THROW(make_camera_rig({"front", "front"}, 128), InputError);
  EXPECT_THROW(make_camera_rig({}, 128), InputError);
  EXPECT_EQ(make_camera_rig({"wrist", "front"}, 64).cameras[1].name, "front");
}

TEST(CameraTest, ProjectInvertsUnprojectAtPixelCentres) {
  const CameraSpec cam = rig_camera("right_shoulder");
  const CameraIntrinsics K = camera_intrinsics(cam, 128);
  for (int u : {0, 17, 64, 127}) {
    for (int v : {0, 40, 127}) {
      const Vec3 p = unproject(K, cam.X_PC, u, v, 1.3);
      EXPECT_NEAR((cam.X_PC.inverse() * p).z(), 1.3, 1e-12);
      const auto uv = project(K, cam.X_PC, p);
      ASSERT_TRUE(uv.has_value());
      EXPECT_NEAR(uv->x(), u + 0.5, 1e-9);
      EXPECT_NEAR(uv->y(), v + 0.5, 1e-9);
    }
  }
  // a point behind the camera does not project
  EXPECT_FALSE(project(K, cam.X_PC, cam.X_PC * Vec3(0, 0, -1)).has_value());
}

TEST(CameraTest, DepthToPointsAgreesWithUnproject) {
  const CameraSpec cam = rig_camera("front");
  const CameraIntrinsics K = camera_intrinsics(cam, 32);
  std::vector<float> depth(32 * 32);
  for (size_t i = 0; i < depth.size(); ++i) depth[i] = 0.5F + 0.001F * static_cast<float>(i);
  std::vector<float> points;
  depth_to_points(K, cam.X_PC, depth, points);
  ASSERT_EQ(points.size(), depth.size() * 3);
  for (int v = 0; v < 32; v += 5) {
    for (int u = 0; u < 32; u += 3) {
      const size_t i = static_cast<size_t>(v * 32 + u);
      const Vec3 expected = unproject(K, cam.X_PC, u, v, depth[i]);
      const Vec3 got(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
      EXPECT_LT((got - expected).norm(), 1e-5) << u << "," << v;
    }
  }
}

TEST(CameraTest, WristMountLooksAheadAcrossTheApproachAxis) {
  const Pose X_HC = wrist_camera_mount();
  const Mat3 R = X_HC.linear();
  EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  // outside the hand's body (|x| <= 0.03), looking within 20 degrees of the approach axis +z
  EXPECT_GT(std::abs(X_HC.translation().x()), 0.03);
  EXPECT_NEAR(R.col(2).dot(Vec3::UnitZ()), std::cos(20.0 * M_PI / 180.0), 1e-12);
  // the optical axis crosses the approach axis (x = 0) beyond the TCP (z = 0.1034)
  const double t = -X_HC.translation().x() / R.col(2).x();
  const Vec3 crossing = X_HC.translation() + t * R.col(2);
  EXPECT_NEAR(crossing.x(), 0.0, 1e-12);
  EXPECT_NEAR(crossing.y(), 0.0, 1e-12);
  EXPECT_GT(crossing.z(), 0.1034);
  EXPECT_LT(crossing.z(), 0.2);
}

}  // namespace
}  // namespace tudp::sim
