#include "sim/robot_model.h"

#include <gtest/gtest.h>

#include <fstream>

#include "sim/error.h"
#include "tests/sim/test_assets.h"

namespace tudp::sim {
namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "tudp_robot_model_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

const char* kTwoLinks = R"(<?xml version="1.0"?>
<robot name="two">
  <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="b">GEOMETRY</link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>LIMIT</joint>
</robot>)";

std::string two_links(const std::string& geometry, const std::string& limit) {
  std::string s = kTwoLinks;
  s.replace(s.find("GEOMETRY"), 8, geometry);
  s.replace(s.find("LIMIT"), 5, limit);
  return s;
}

TEST(RobotModelTest, ParsesThePanda) {
  const RobotModel m = RobotModel::from_urdf_file(testing::panda_urdf());
  EXPECT_EQ(m.name(), "panda");
  EXPECT_EQ(m.links().size(), 13U);
  EXPECT_EQ(m.joints().size(), 12U);
  const Joint& j4 = m.joint(m.find_joint("panda_joint4"));
  EXPECT_DOUBLE_EQ(j4.limits.lower, -3.0718);
  EXPECT_DOUBLE_EQ(j4.limits.upper, -0.0698);
  EXPECT_DOUBLE_EQ(j4.limits.effort, 87);
  const Joint& f2 = m.joint(m.find_joint("panda_finger_joint2"));
  ASSERT_TRUE(f2.mimic.has_value());
  EXPECT_EQ(f2.mimic->joint, m.find_joint("panda_finger_joint1"));
  EXPECT_NEAR(m.link(m.find_link("panda_link2")).inertial.mass, 2.542, 1e-12);
  EXPECT_FALSE(m.link(m.find_link("panda_hand")).collision.empty());
}

TEST(RobotModelTest, MissingFileNamesIt) {
  const std::string msg = message_of([] { RobotModel::from_urdf_file("/nonexistent/robot.urdf"); });
  EXPECT_NE(msg.find("/nonexistent/robot.urdf"), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
}

TEST(RobotModelTest, MalformedXmlNamesFileAndProblem) {
  const auto path = write_temp("broken.urdf", "<robot name='x'><link name='a'></robot>");
  const std::string msg = message_of([&] { RobotModel::from_urdf_file(path); });
  EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed"), std::string::npos) << msg;
}

TEST(RobotModelTest, JointWithoutLimitsIsRefused) {
  const auto path = write_temp("nolimit.urdf", two_links("", ""));
  const std::string msg = message_of([&] { RobotModel::from_urdf_file(path); });
  EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("limit"), std::string::npos) << msg;
}

TEST(RobotModelTest, ZeroVelocityLimitIsRefused) {
  const auto path =
      write_temp("zerovel.urdf", two_links("", R"(<limit lower="-1" upper="1" velocity="0" effort="5"/>)"));
  const std::string msg = message_of([&] { RobotModel::from_urdf_file(path); });
  EXPECT_NE(msg.find("joint 'j'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("velocity"), std::string::npos) << msg;
}

TEST(RobotModelTest, UnknownMeshPathNamesTheMesh) {
  const auto path =
      write_temp("nomesh.urdf",
                 two_links(R"(<visual><geometry><mesh filename="meshes/missing.obj"/></geometry></visual>)",
                           R"(<limit lower="-1" upper="1" velocity="1" effort="5"/>)"));
  const std::string msg = message_of([&] { RobotModel::from_urdf_file(path); });
  EXPECT_NE(msg.find("missing.obj"), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
  EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
}

TEST(RobotModelTest, UnknownLinkNameIsAnInputError) {
  const RobotModel m = RobotModel::from_urdf_file(testing::panda_urdf());
  const std::string msg = message_of([&] { m.find_link("panda_link99"); });
  EXPECT_NE(msg.find("panda_link99"), std::string::npos) << msg;
}

}  // namespace
}  // namespace tudp::sim
