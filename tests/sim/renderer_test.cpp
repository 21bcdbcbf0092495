#include "sim/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "sim/error.h"
#include "sim/world.h"
#include "tests/sim/test_assets.h"

namespace tudp::sim {
namespace {

std::shared_ptr<const RobotModel> panda() {
  static const auto model =
      std::make_shared<const RobotModel>(RobotModel::from_urdf_file(testing::panda_urdf()));
  return model;
}

// The robot at its ready pose, the table, and three static bodies of known pose.
struct Scene {
  TableConfig table;
  std::unique_ptr<World> world;
  BodyId box, sphere, cylinder;
  Vec3 box_half{0.05, 0.04, 0.03};
  Pose X_WBox;
  Vec3 sphere_centre;
  double sphere_r = 0.04;
  Pose X_WCyl;
  double cyl_r = 0.03, cyl_len = 0.10;

  Scene() {
    world = std::make_unique<World>(PhysicsConfig{}, table, panda());
    X_WBox = yaw_pose(Vec3(0.32, 0.12, table.top_z + box_half.z()), 0.4);
    box = add(ShapeInstance{Box{box_half}, Pose::Identity(), Rgba{0.8F, 0.1F, 0.1F, 1}}, X_WBox, "box");
    sphere_centre = Vec3(0.45, -0.12, table.top_z + sphere_r);
    sphere = add(ShapeInstance{Sphere{sphere_r}, Pose::Identity(), Rgba{0.1F, 0.2F, 0.9F, 1}},
                 make_pose(sphere_centre), "sphere");
    X_WCyl = make_pose(Vec3(0.24, -0.02, table.top_z + cyl_len / 2));
    cylinder = add(ShapeInstance{Cylinder{cyl_r, cyl_len}, Pose::Identity(), Rgba{0.1F, 0.7F, 0.2F, 1}},
                   X_WCyl, "cylinder");
  }
  BodyId add(const ShapeInstance& s, const Pose& X_W, const std::string& name) {
    BodySpec b;
    b.name = name;
    b.shapes.push_back(s);
    b.X_W = X_W;
    return world->add_body(b);
  }
  std::int32_t id(BodyId b) const { return world->part(world->body_part(b)).id.value; }
  std::int32_t part_id(const std::string& name) const {
    return world->part(*world->find_part(name)).id.value;
  }
};

// signed distances to the true surfaces, in the world frame
double box_distance(const Pose& X_WB, const Vec3& half, const Vec3& p_W) {
  const Vec3 q = (X_WB.inverse() * p_W).cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}
double cylinder_distance(const Pose& X_WC, double r, double len, const Vec3& p_W) {
  const Vec3 p = X_WC.inverse() * p_W;
  const Eigen::Vector2d d(std::hypot(p.x(), p.y()) - r, std::abs(p.z()) - len / 2);
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

Vec3 point(const CameraFrame& f, size_t i) {
  return Vec3(f.points_W[3 * i], f.points_W[3 * i + 1], f.points_W[3 * i + 2]);
}

const std::vector<std::string> kFixedCameras = {"front", "left_shoulder", "right_shoulder", "overhead"};

class RendererSizeTest : public ::testing::TestWithParam<int> {};

TEST(RendererTest, NeedsNoDisplay) {
  const char* display = std::getenv("DISPLAY");
  ASSERT_TRUE(display == nullptr || *display == '\0') << "the tests run with DISPLAY unset";
  Renderer renderer;
  const std::string platform = renderer.egl_info().platform;
  EXPECT_TRUE(platform == "device" || platform == "surfaceless") << platform;
}

// every pixel whose centre ray meets the box's top face (1 mm inside its edges) shows the box, with
// the depth of that intersection and a point on the face's plane
TEST_P(RendererSizeTest, BoxTopFaceDepthAndPointsAreExact) {
  const int size = GetParam();
  Scene s;
  Renderer renderer;
  renderer.load(*s.world);
  const CameraRig rig = make_camera_rig(kFixedCameras, size);
  std::vector<CameraFrame> frames;
  renderer.render(*s.world, rig, frames);
  const double top_z = s.X_WBox.translation().z() + s.box_half.z();
  for (const CameraFrame& f : frames) {
    int checked = 0;
    for (int v = 0; v < size; ++v) {
      for (int u = 0; u < size; ++u) {
        // the ray through the pixel centre, cut with the plane z = top_z
        const Vec3 o = f.X_WC.translation();
        const Vec3 d = unproject(f.K, f.X_WC, u, v, 1.0) - o;  // a ray of depth 1 m
        const double t = (top_z - o.z()) / d.z();
        const Vec3 hit = o + t * d;
        const Vec3 local = s.X_WBox.inverse() * hit;
        if (t <= 0 || std::abs(local.x()) > s.box_half.x() - 1e-3 ||
            std::abs(local.y()) > s.box_half.y() - 1e-3)
          continue;
        const size_t i = f.index(u, v);
        ASSERT_EQ(f.mask[i], s.id(s.box)) << f.camera << " pixel " << u << "," << v;
        EXPECT_NEAR(f.depth[i], t, 2e-3) << f.camera << " pixel " << u << "," << v;
        EXPECT_NEAR(point(f, i).z(), top_z, 2e-3) << f.camera;
        EXPECT_LT((point(f, i) - hit).norm(), 2e-3) << f.camera;
        ++checked;
      }
    }
    // the face covers tens of pixels at 128 px in every view
    EXPECT_GT(checked, size / 4) << f.camera;
  }
}

// the overhead camera looks straight down: the depth of the whole top face is its height below it
TEST_P(RendererSizeTest, DepthThroughTheTopFaceCentreFromAbove) {
  const int size = GetParam();
  Scene s;
  Renderer renderer;
  renderer.load(*s.world);
  std::vector<CameraFrame> frames;
  renderer.render(*s.world, make_camera_rig({"overhead", "front"}, size), frames);
  const Vec3 top_centre = s.X_WBox * Vec3(0, 0, s.box_half.z());
  for (const CameraFrame& f : frames) {
    const auto uv = project(f.K, f.X_WC, top_centre);
    ASSERT_TRUE(uv.has_value() && uv->x() >= 0 && uv->y() >= 0 && uv->x() < size && uv->y() < size)
        << f.camera;
    const int u = static_cast<int>(std::floor(uv->x())), v = static_cast<int>(std::floor(uv->y()));
    const size_t i = f.index(u, v);
    // the pixel's own ray meets the top plane within half a pixel of the known point
    const Vec3 p = point(f, i);
    EXPECT_NEAR(p.z(), top_centre.z(), 2e-3) << f.camera;
    EXPECT_LT((p - top_centre).head<2>().norm(), 0.02) << f.camera;
    if (f.camera == "overhead") {
      EXPECT_NEAR(f.depth[i], f.X_WC.translation().z() - top_centre.z(), 2e-3);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, RendererSizeTest, ::testing::Values(128, 256));

// known points project onto pixels of their body's id; nothing-hit pixels are 0 at the far plane
TEST(RendererTest, MaskLabelsProjectedKnownPoints) {
  Scene s;
  Renderer renderer;
  renderer.load(*s.world);
  std::vector<CameraFrame> frames;
  renderer.render(*s.world, make_camera_rig({"front", "overhead", "left_shoulder"}, 128), frames);
  const Pose X_WH = s.world->robot_link_pose(s.world->robot_model().find_link("panda_hand"));
  for (const CameraFrame& f : frames) {
    const Vec3 eye = f.X_WC.translation();
    const std::vector<std::pair<Vec3, std::int32_t>> known = {
        {s.X_WBox * Vec3(0.01, -0.01, s.box_half.z()), s.id(s.box)},
        {s.sphere_centre + s.sphere_r * 0.9 * (eye - s.sphere_centre).normalized(), s.id(s.sphere)},
        {s.X_WCyl * Vec3(0, 0, s.cyl_len / 2), s.id(s.cylinder)},
        {Vec3(0.45, 0.25, s.table.top_z), s.part_id("table")},
    };
    for (const auto& [p, id] : known) {
      const auto uv = project(f.K, f.X_WC, p);
      ASSERT_TRUE(uv.has_value() && uv->x() >= 0 && uv->y() >= 0 && uv->x() < f.size && uv->y() < f.size)
          << f.camera << " does not see " << p.transpose();
      const size_t i = f.index(static_cast<int>(uv->x()), static_cast<int>(uv->y()));
      EXPECT_EQ(f.mask[i], id) << f.camera << " at " << p.transpose();
    }
    if (f.camera == "front") {
      // the hand's face towards the front camera, and the sky above the floor's far edge
      const auto uv = project(f.K, f.X_WC, X_WH * Vec3(0.03, 0.05, 0.0292));
      ASSERT_TRUE(uv.has_value() && uv->x() >= 0 && uv->y() >= 0 && uv->x() < f.size && uv->y() < f.size);
      EXPECT_EQ(f.mask[f.index(static_cast<int>(uv->x()), static_cast<int>(uv->y()))],
                s.part_id("panda_hand"));
      EXPECT_EQ(f.mask[f.index(0, 0)], 0);
      EXPECT_NEAR(f.depth[f.index(0, 0)], f.far_m, 1e-3);
      // top row first: the table is at the bottom of the image, the sky at the top
      EXPECT_EQ(f.mask[f.index(64, 127)], s.part_id("table"));
    }
  }
}

// every point unprojected from one body's mask lies on that body's surface
TEST(RendererTest, PointsOfABodysMaskLieOnTheBody) {
  Scene s;
  Renderer renderer;
  renderer.load(*s.world);
  std::vector<CameraFrame> frames;
  renderer.render(*s.world, make_camera_rig(kFixedCameras, 128), frames);
  for (const CameraFrame& f : frames) {
    int counts[3] = {0, 0, 0};
    for (size_t i = 0; i < f.mask.size(); ++i) {
      const Vec3 p = point(f, i);
      if (f.mask[i] == s.id(s.box)) {
        EXPECT_LT(std::abs(box_distance(s.X_WBox, s.box_half, p)), 3e-3) << f.camera;
        ++counts[0];
      } else if (f.mask[i] == s.id(s.sphere)) {
        EXPECT_LT(std::abs((p - s.sphere_centre).norm() - s.sphere_r), 3e-3) << f.camera;
        ++counts[1];
      } else if (f.mask[i] == s.id(s.cylinder)) {
        EXPECT_LT(std::abs(cylinder_distance(s.X_WCyl, s.cyl_r, s.cyl_len, p)), 3e-3) << f.camera;
        ++counts[2];
      }
    }
    for (int c : counts) EXPECT_GT(c, 10) << f.camera;
  }
}

// after a joint move the wrist camera's extrinsics are the hand's pose times the mount, and its
// image is drawn from there: table pixels unproject onto the table top
TEST(RendererTest, WristCameraMovesWithTheHand) {
  Scene s;
  Renderer renderer;
  renderer.load(*s.world);
  const CameraRig rig = make_camera_rig({"wrist"}, 128);
  const LinkIndex hand = s.world->robot_model().find_link("panda_hand");
  VecX q = panda_ready_pose();
  std::vector<CameraFrame> frames;
  Pose previous = Pose::Identity();
  for (int move = 0; move < 3; ++move) {
    if (move > 0) {
      q[0] += 0.25;
      q[1] += 0.15;
      q[3] += 0.2;
      q[5] -= 0.15;
      q[6] += 0.3;
      s.world->set_robot_configuration(q, 0.04);
    }
    renderer.render(*s.world, rig, frames);
    const CameraFrame& f = frames[0];
    const Pose expected = s.world->robot_link_pose(hand) * wrist_camera_mount();
    EXPECT_LT((f.X_WC.matrix() - expected.matrix()).norm(), 1e-9);
    if (move > 0) {
      EXPECT_GT((f.X_WC.translation() - previous.translation()).norm(), 0.05);
    }
    previous = f.X_WC;
    int table_pixels = 0;
    for (size_t i = 0; i < f.mask.size(); ++i) {
      if (f.mask[i] != s.part_id("table")) continue;
      EXPECT_NEAR(point(f, i).z(), s.table.top_z, 2e-3) << "move " << move;
      ++table_pixels;
    }
    EXPECT_GT(table_pixels, 1000) << "move " << move;
    // the fingers move with the camera and stay in view: their pixels lie on their boxes
    for (const char* name : {"panda_leftfinger", "panda_rightfinger"}) {
      const LinkIndex link = s.world->robot_model().find_link(name);
      const Pose X_WL = s.world->robot_link_pose(link);
      int finger_pixels = 0;
      for (size_t i = 0; i < f.mask.size(); ++i) {
        if (f.mask[i] != s.part_id(name)) continue;
        double nearest = 1e9;
        for (const ShapeInstance& shape : s.world->robot_model().link(link).visual) {
          nearest =
              std::min(nearest, std::abs(box_distance(X_WL * shape.X_PS,
                                                      std::get<Box>(shape.shape).half_extents, point(f, i))));
        }
        EXPECT_LT(nearest, 3e-3) << name << ", move " << move;
        ++finger_pixels;
      }
      EXPECT_GT(finger_pixels, 20) << name << ", move " << move;
    }
  }
}

TEST(RendererTest, SameStateTwiceGivesIdenticalBytes) {
  Scene s;
  std::vector<CameraFrame> a, b, c;
  const CameraRig rig = make_camera_rig(default_camera_names(), 128);
  {
    Renderer renderer;
    renderer.load(*s.world);
    renderer.render(*s.world, rig, a);
    renderer.render(*s.world, rig, b);
  }
  Renderer fresh;
  fresh.load(*s.world);
  fresh.render(*s.world, rig, c);
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].rgb, b[k].rgb) << a[k].camera;
    EXPECT_EQ(a[k].depth, b[k].depth) << a[k].camera;
    EXPECT_EQ(a[k].mask, b[k].mask) << a[k].camera;
    EXPECT_EQ(a[k].points_W, b[k].points_W) << a[k].camera;
    EXPECT_EQ(a[k].rgb, c[k].rgb) << a[k].camera;
    EXPECT_EQ(a[k].depth, c[k].depth) << a[k].camera;
    EXPECT_EQ(a[k].mask, c[k].mask) << a[k].camera;
  }
  // and the images are not blank: the box's colour shows in the front view
  int reddish = 0;
  for (size_t i = 0; i < a[0].mask.size(); ++i) {
    if (a[0].mask[i] == s.id(s.box) && a[0].rgb[3 * i] > 2 * a[0].rgb[3 * i + 2]) ++reddish;
  }
  EXPECT_GT(reddish, 20);
}

// a recoloured part shows its new colour at the next render, without a reload
TEST(RendererTest, RecolouredPartShowsItsNewColour) {
  Scene s;
  Renderer renderer;
  renderer.load(*s.world);
  const CameraRig rig = make_camera_rig({"overhead"}, 128);
  std::vector<CameraFrame> frames;
  auto box_channels = [&] {
    renderer.render(*s.world, rig, frames);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (size_t i = 0; i < frames[0].mask.size(); ++i) {
      if (frames[0].mask[i] != s.id(s.box)) continue;
      sum += Eigen::Vector3d(frames[0].rgb[3 * i], frames[0].rgb[3 * i + 1], frames[0].rgb[3 * i + 2]);
      ++n;
    }
    EXPECT_GT(n, 20);
    return Eigen::Vector3d(sum / std::max(n, 1));
  };
  const Eigen::Vector3d red = box_channels();
  EXPECT_GT(red.x(), 3 * red.y());
  s.world->set_part_color(s.world->body_part(s.box), Rgba{0.1F, 0.8F, 0.1F, 1});
  const Eigen::Vector3d green = box_channels();
  EXPECT_GT(green.y(), 3 * green.x());
  // the masks and the other parts are untouched
  EXPECT_EQ(frames[0].mask[frames[0].index(0, 0)], s.part_id("table"));
}

TEST(RendererTest, NoEglDisplaySaysWhatWasTriedAndHowToFixIt) {
  RenderOptions o;
  o.egl.platforms = {};
  try {
    Renderer renderer(o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("Tried"), std::string::npos) << msg;
    EXPECT_NE(msg.find("libegl-mesa0"), std::string::npos) << msg;
  }
  o = RenderOptions{};
  o.egl.library = "libEGL_not_here.so.1";
  try {
    Renderer renderer(o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("libEGL_not_here.so.1"), std::string::npos) << msg;
    EXPECT_NE(msg.find("libgl1-mesa-dri"), std::string::npos) << msg;
  }
}

TEST(RendererDeathTest, RenderingAWorldThatChangedWithoutLoadAborts) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  Scene s;
  Renderer renderer;
  renderer.load(*s.world);
  s.add(ShapeInstance{Box{}, Pose::Identity(), Rgba{}}, make_pose(Vec3(0.3, 0.3, 0.9)), "late");
  std::vector<CameraFrame> frames;
  EXPECT_DEATH(renderer.render(*s.world, make_camera_rig({"front"}, 64), frames), "call load");
}

}  // namespace
}  // namespace tudp::sim
