#include "sim/world.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <numbers>

#include "sim/ik.h"
#include "sim/mesh_io.h"
#include "tests/sim/test_assets.h"

namespace tudp::sim {
namespace {

constexpr double kPi = std::numbers::pi;

std::shared_ptr<const RobotModel> panda() {
  static const auto model =
      std::make_shared<const RobotModel>(RobotModel::from_urdf_file(testing::panda_urdf()));
  return model;
}

std::unique_ptr<World> make_world() {
  return std::make_unique<World>(PhysicsConfig{}, TableConfig{}, panda());
}

BodySpec box_spec(const std::string& name, const Vec3& p, double half = 0.025, double mass = 0.1) {
  BodySpec b;
  b.name = name;
  b.shapes.push_back(ShapeInstance{Box{Vec3::Constant(half)}, Pose::Identity(), Rgba{0.8F, 0.1F, 0.1F, 1}});
  b.mass_kg = mass;
  b.X_W = make_pose(p);
  b.graspable = true;
  return b;
}

// The arm joints' reference along a smooth (quintic) path from a to b over T seconds.
void quintic(const VecX& a, const VecX& b, double T, double t, VecX* q, VecX* qd) {
  const double s = std::clamp(t / T, 0.0, 1.0);
  const double p = 10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5);
  const double dp = (30 * s * s - 60 * s * s * s + 30 * s * s * s * s) / T;
  *q = a + p * (b - a);
  *qd = dp * (b - a);
}

// Bullet's link transforms and the model's forward kinematics are two computations of one thing
TEST(WorldTest, BulletLinkPosesMatchForwardKinematics) {
  auto world = make_world();
  const Chain& chain = world->tcp_chain();
  const Pose X_WB = world->robot_config().X_WB;
  Rng rng(Seed{11});
  for (int trial = 0; trial < 10; ++trial) {
    VecX q(7);
    for (int i = 0; i < 7; ++i) q[i] = rng.uniform(chain.lower()[i], chain.upper()[i]);
    world->set_robot_configuration(q, 0.06);
    const Pose X_fk = X_WB * forward_kinematics(chain, q);
    const Pose X_bt = world->tcp_pose();
    EXPECT_LT((X_fk.translation() - X_bt.translation()).norm(), 1e-5);
    EXPECT_LT(rotation_angle(X_fk.linear(), X_bt.linear()), 1e-5);
    // the left finger sits at 0.03 along the hand's +y
    const Chain finger(world->robot_model(), world->robot_model().find_link("panda_leftfinger"));
    VecX qf(8);
    qf << q, 0.03;
    const Pose X_f = world->robot_link_pose(world->robot_model().find_link("panda_leftfinger"));
    EXPECT_LT(((X_WB * forward_kinematics(finger, qf)).translation() - X_f.translation()).norm(), 1e-5);
  }
}

TEST(WorldTest, HoldsReadyPoseUnderGravity) {
  auto world = make_world();
  world->step(24);  // let the servo take the load
  const Vec3 p0 = world->tcp_pose().translation();
  double worst = 0.0;
  for (int i = 0; i < 480; ++i) {
    ASSERT_TRUE(world->step().ok);
    worst = std::max(worst, (world->tcp_pose().translation() - p0).norm());
  }
  EXPECT_LT(worst, 1e-3) << "TCP drifted " << worst << " m over 2 s";
  // and the ready pose is where PANDA.md puts it (base at (-0.3, 0, 0.752))
  EXPECT_LT((p0 - Vec3(0.3069 - 0.30, 0, 0.4869 + 0.752)).norm(), 2e-3) << p0.transpose();
}

TEST(WorldTest, TracksJointTrajectory) {
  auto world = make_world();
  const VecX a = panda_ready_pose();
  VecX b = a;
  b << 0.6, -0.2, -0.4, -2.0, 0.3, 1.9, 0.2;
  const double T = 2.0;
  const double dt = world->physics_config().time_step_s;
  double worst = 0.0;
  VecX q, qd;
  for (int i = 1; i <= static_cast<int>(T / dt) + 48; ++i) {
    quintic(a, b, T, i * dt, &q, &qd);
    world->command_arm(q, qd);
    ASSERT_TRUE(world->step().ok);
    worst = std::max(worst, (world->robot_state().q - q).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 0.01) << "worst joint tracking error " << worst << " rad";
  EXPECT_LT((world->robot_state().q - b).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(WorldTest, VelocityLimitsHold) {
  auto world = make_world();
  VecX far = panda_ready_pose();
  far[0] = 2.5;  // a 2.5 rad jump in one command
  world->command_arm(far);
  double peak = 0.0;
  for (int i = 0; i < 240; ++i) {
    world->step();
    peak = std::max(peak, std::abs(world->robot_state().qd[0]));
  }
  EXPECT_LT(peak, 2.175 * 1.02);
  EXPECT_GT(peak, 2.0);  // it moved as fast as allowed
}

// a grasp by friction alone: the coupled fingers squeeze a 5 cm box, the arm lifts it 0.2 m and holds
// it 3 s; checked at four places across the workspace
class GraspTest : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(GraspTest, GraspedBoxSlipsLessThan5mm) {
  auto world = make_world();
  const Vec3 box_p(GetParam().first, GetParam().second, 0.752 + 0.025);
  const BodyId box = world->add_body(box_spec("box", box_p));
  world->reset();
  world->step(60);  // settle
  const Pose X_WB = world->robot_config().X_WB;
  const Chain& chain = world->tcp_chain();
  Pose target = make_pose(world->body_pose(box).translation(), Quat(Mat3(Vec3(1, -1, -1).asDiagonal())));
  IkOptions ik;
  ik.rest = panda_ready_pose();
  const IkResult grasp = solve_ik(chain, X_WB.inverse() * target, panda_ready_pose(), ik);
  ASSERT_TRUE(grasp.success);
  world->set_robot_configuration(grasp.q, 0.08);
  world->step(24);
  world->command_gripper(0.0);
  world->step(120);
  EXPECT_NEAR(world->gripper_opening(), 0.05, 3e-3) << "fingers should rest on the box faces";
  const RobotState s = world->robot_state();
  EXPECT_NEAR(s.finger_q[0], s.finger_q[1], 1e-3) << "fingers are coupled";
  const Vec3 offset0 = world->tcp_pose().inverse() * world->body_pose(box).translation();

  target.translation().z() += 0.2;
  const IkResult lift = solve_ik(chain, X_WB.inverse() * target, grasp.q, ik);
  ASSERT_TRUE(lift.success);
  const double dt = world->physics_config().time_step_s;
  VecX q, qd;
  for (int i = 1; i <= static_cast<int>(1.0 / dt); ++i) {
    quintic(grasp.q, lift.q, 1.0, i * dt, &q, &qd);
    world->command_arm(q, qd);
    ASSERT_TRUE(world->step().ok);
  }
  const Vec3 lifted = world->body_pose(box).translation();
  EXPECT_GT(lifted.z(), box_p.z() + 0.19) << "the box came up with the hand";
  const Vec3 offset1 = world->tcp_pose().inverse() * lifted;
  ASSERT_TRUE(world->step(static_cast<int>(3.0 / dt)).ok);
  const Vec3 offset2 = world->tcp_pose().inverse() * world->body_pose(box).translation();
  EXPECT_LT((offset2 - offset1).norm(), 5e-3) << "slip over the 3 s hold";
  EXPECT_LT((offset2 - offset0).norm(), 5e-3) << "slip since the grasp";
}

INSTANTIATE_TEST_SUITE_P(AcrossWorkspace, GraspTest,
                         ::testing::Values(std::pair{0.25, 0.05}, std::pair{0.35, -0.2}, std::pair{0.45, 0.0},
                                           std::pair{0.1, 0.3}));

ArticulationSpec drawer_spec() {
  ArticulationSpec a;
  a.name = "cabinet";
  a.fixed_base = true;
  a.X_W = make_pose(Vec3(0.3, 0.0, 0.752));
  const Rgba wood{0.5F, 0.35F, 0.2F, 1};
  // an open-fronted carcass: bottom, top, two sides, back
  a.base_shapes = {
      {Box{Vec3(0.15, 0.15, 0.01)}, make_pose(Vec3(0, 0, 0.01)), wood},
      {Box{Vec3(0.15, 0.15, 0.01)}, make_pose(Vec3(0, 0, 0.19)), wood},
      {Box{Vec3(0.15, 0.01, 0.09)}, make_pose(Vec3(0, 0.14, 0.10)), wood},
      {Box{Vec3(0.15, 0.01, 0.09)}, make_pose(Vec3(0, -0.14, 0.10)), wood},
      {Box{Vec3(0.01, 0.15, 0.09)}, make_pose(Vec3(-0.14, 0, 0.10)), wood},
  };
  ArticulationLinkSpec d;
  d.name = "drawer";
  d.joint = JointType::kPrismatic;
  d.X_PJ = make_pose(Vec3(0.0, 0.0, 0.10));
  d.axis = Vec3::UnitX();
  d.lower = 0.0;
  d.upper = 0.20;
  d.damping = 2.0;
  d.friction = 0.5;
  d.mass_kg = 0.5;
  d.shapes = {{Box{Vec3(0.125, 0.12, 0.06)}, make_pose(Vec3(0.0, 0, 0)), Rgba{0.8F, 0.7F, 0.5F, 1}}};
  a.links.push_back(d);
  return a;
}

TEST(WorldTest, DrawerOpensWhenPulledAndStopsAtLimit) {
  auto world = make_world();
  const ArticulationId cab = world->add_articulation(drawer_spec());
  world->reset();
  world->step(48);
  EXPECT_NEAR(world->joint_position(cab, 0), 0.0, 1e-3) << "closed at rest";
  const PartId drawer = world->articulation_part(cab, 0);
  double q_half = 0;
  for (int i = 0; i < 480; ++i) {
    world->apply_force(drawer, Vec3(15, 0, 0));
    ASSERT_TRUE(world->step().ok);
    if (i == 20) q_half = world->joint_position(cab, 0);
  }
  EXPECT_GT(q_half, 0.005) << "it moved when pulled";
  EXPECT_NEAR(world->joint_position(cab, 0), 0.20, 5e-3) << "it stops at its limit";
  // friction holds it once the pull stops
  const double q_end = world->joint_position(cab, 0);
  world->step(120);
  EXPECT_NEAR(world->joint_position(cab, 0), q_end, 2e-3);
}

// one scenario: boxes dropped on the table, the arm sweeping a trajectory, the gripper closing
void run_scenario(World& world, int steps) {
  const double dt = world.physics_config().time_step_s;
  VecX b = panda_ready_pose();
  b << 0.4, 0.1, -0.2, -2.2, 0.1, 2.1, 0.5;
  VecX q, qd;
  for (int i = 1; i <= steps; ++i) {
    quintic(panda_ready_pose(), b, 2.0, i * dt, &q, &qd);
    world.command_arm(q, qd);
    if (i == steps / 2) world.command_gripper(0.0);
    world.step();
  }
}

std::unique_ptr<World> scenario_world() {
  auto world = make_world();
  for (int i = 0; i < 6; ++i) {
    world->add_body(
        box_spec("box" + std::to_string(i), Vec3(0.1 + 0.07 * i, -0.2 + 0.08 * i, 0.9 + 0.05 * i), 0.02));
  }
  return world;
}

TEST(WorldTest, SameScenarioGivesBitIdenticalStates) {
  auto a = scenario_world();
  auto b = scenario_world();
  run_scenario(*a, 1000);
  run_scenario(*b, 1000);
  const WorldState sa = a->save_state(), sb = b->save_state();
  ASSERT_EQ(sa.values.size(), sb.values.size());
  EXPECT_EQ(0, std::memcmp(sa.values.data(), sb.values.data(), sa.values.size() * sizeof(double)));
  // a world reset after other work continues exactly as a fresh one
  run_scenario(*b, 300);
  b->reset();
  run_scenario(*b, 1000);
  const WorldState sc = b->save_state();
  EXPECT_EQ(0, std::memcmp(sa.values.data(), sc.values.data(), sa.values.size() * sizeof(double)));
  // and the scenario did move things (a test that cannot fail proves nothing)
  EXPECT_GT((a->robot_state().q - panda_ready_pose()).norm(), 0.5);
}

TEST(WorldTest, PhysicsFaultIsContainedAndResetRecovers) {
  auto world = make_world();
  const BodyId box = world->add_body(box_spec("box", Vec3(0.3, 0, 0.8)));
  world->set_body_pose(box, make_pose(Vec3(std::nan(""), 0, 0.8)));
  const StepResult r = world->step(5);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.fault.find("box"), std::string::npos) << r.fault;
  world->reset();
  EXPECT_TRUE(world->step(240).ok);
  EXPECT_NEAR(world->body_pose(box).translation().z(), 0.752 + 0.025, 2e-3);
}

// a mesh body: a 6 cm octahedron written as OBJ, loaded through assimp, simulated as its convex hull
TEST(WorldTest, MeshBodyRestsOnTheTableAtItsHullHeight) {
  const auto path = std::filesystem::temp_directory_path() / "tudp_world_test_octahedron.obj";
  {
    std::ofstream obj(path);
    obj << "v 0.03 0 0\nv -0.03 0 0\nv 0 0.03 0\nv 0 -0.03 0\nv 0 0 0.03\nv 0 0 -0.03\n"
        << "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";
  }
  const auto meshes = load_mesh_file(path);
  ASSERT_EQ(meshes.size(), 1U);
  EXPECT_NEAR(shape_volume(Mesh{meshes[0]}), 4.0 / 3.0 * std::pow(0.03, 3), 1e-9);
  auto world = make_world();
  BodySpec b;
  b.name = "octahedron";
  b.mass_kg = 0.05;
  b.shapes.push_back(ShapeInstance{Mesh{meshes[0], MeshCollision::kConvexHull}, Pose::Identity(), Rgba{}});
  b.X_W = make_pose(Vec3(0.3, 0.1, 0.9), Quat(Eigen::AngleAxisd(0.4, Vec3(1, 0.3, 0).normalized())));
  const BodyId id = world->add_body(b);
  ASSERT_TRUE(world->step(960).ok);
  // dropped tilted, it topples onto a face: its centre rests one inradius (0.03 / sqrt 3) above the top
  const double z = world->body_pose(id).translation().z() - 0.752;
  EXPECT_NEAR(z, 0.03 / std::sqrt(3.0), 2e-3);
  EXPECT_LT(world->body_linear_velocity(id).norm(), 1e-2);
}

// a spring-loaded button: pressed down by a force, it returns when released
TEST(WorldTest, SpringButtonReturnsWhenReleased) {
  auto world = make_world();
  ArticulationSpec a;
  a.name = "button";
  a.X_W = make_pose(Vec3(0.3, -0.2, 0.752));
  a.base_shapes = {{Box{Vec3(0.04, 0.04, 0.01)}, make_pose(Vec3(0, 0, 0.01)), Rgba{}}};
  ArticulationLinkSpec cap;
  cap.name = "cap";
  cap.X_PJ = make_pose(Vec3(0, 0, 0.03));
  cap.axis = -Vec3::UnitZ();  // q > 0 is pressed
  cap.lower = 0.0;
  cap.upper = 0.01;
  cap.mass_kg = 0.02;
  cap.spring_stiffness = 200.0;
  cap.damping = 1.0;
  cap.shapes = {{Cylinder{0.02, 0.01}, Pose::Identity(), Rgba{1, 0, 0, 1}}};
  a.links.push_back(cap);
  const ArticulationId id = world->add_articulation(a);
  const PartId part = world->articulation_part(id, 0);
  for (int i = 0; i < 120; ++i) {
    world->apply_force(part, Vec3(0, 0, -5));
    world->step();
  }
  EXPECT_NEAR(world->joint_position(id, 0), 0.01, 1e-3) << "pressed to its limit";
  world->step(240);
  EXPECT_LT(world->joint_position(id, 0), 2e-3) << "released, the spring pushes it back";
}

}  // namespace
}  // namespace tudp::sim
