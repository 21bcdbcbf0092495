#include <gtest/gtest.h>

#include <cstring>
#include <numbers>

#include "sim/bench_motion.h"
#include "sim/collision.h"
#include "sim/error.h"
#include "sim/executor.h"
#include "sim/planner.h"
#include "sim/recording.h"
#include "sim/trajectory.h"
#include "tests/sim/test_assets.h"

namespace tudp::sim {
namespace {

constexpr double kPi = std::numbers::pi;
const Mat3 kDown = Vec3(1, -1, -1).asDiagonal();  // tool z pointing down

std::shared_ptr<const RobotModel> panda() {
  static const auto model =
      std::make_shared<const RobotModel>(RobotModel::from_urdf_file(testing::panda_urdf()));
  return model;
}

std::unique_ptr<World> make_world() {
  return std::make_unique<World>(PhysicsConfig{}, TableConfig{}, panda());
}

BodySpec block(const std::string& name, const Vec3& p, const Vec3& half, double mass, bool graspable) {
  BodySpec b;
  b.name = name;
  b.shapes.push_back(ShapeInstance{Box{half}, Pose::Identity(), Rgba{0.9F, 0.2F, 0.2F, 1}});
  b.mass_kg = mass;
  b.X_W = make_pose(p);
  b.graspable = graspable;
  return b;
}

Action move_to(const Vec3& p, bool open, bool ignore = false, const Mat3& R = kDown) {
  return Action::from_pose(make_pose(p, Quat(R)), open, ignore);
}

// puts the arm with its TCP at p pointing down (teleported)
void place_arm(World& world, const Vec3& p) {
  IkOptions o;
  o.rest = panda_ready_pose();
  const IkResult r =
      solve_ik(world.tcp_chain(), world.robot_config().X_WB.inverse() * make_pose(p, Quat(kDown)),
               panda_ready_pose(), o);
  ASSERT_TRUE(r.success);
  world.set_robot_configuration(r.q, 0.08);
}

TEST(TrajectoryTest, RespectsVelocityAndAccelerationLimitsAndEndsAtWaypoints) {
  const VecX v = VecX::Constant(7, 2.0), a = VecX::Constant(7, 8.0);
  const VecX q0 = panda_ready_pose();
  const VecX q1 = q0 + 1.5 * VecX::Unit(7, 0);
  const VecX q2 = q1 + 0.7 * VecX::Unit(7, 3);
  const JointTrajectory t({q0, q1, q2}, v, a, 0.8);
  VecX q, qd, qd_prev = VecX::Zero(7);
  double peak_v = 0, peak_a = 0;
  const double h = 1e-4;
  for (double s = 0; s <= t.duration(); s += h) {
    t.sample(s, &q, &qd);
    peak_v = std::max(peak_v, qd.cwiseAbs().maxCoeff());
    peak_a = std::max(peak_a, ((qd - qd_prev) / h).cwiseAbs().maxCoeff());
    qd_prev = qd;
  }
  EXPECT_LE(peak_v, 0.8 * 2.0 + 1e-9);
  EXPECT_GT(peak_v, 0.8 * 2.0 * 0.99) << "the long segment cruises at the limit";
  EXPECT_LE(peak_a, 8.0 * 1.01);
  t.sample(t.times()[1], &q, &qd);
  EXPECT_LT((q - q1).norm(), 1e-9);
  EXPECT_LT(qd.norm(), 1e-9);
  t.sample(t.duration() + 1, &q, &qd);
  EXPECT_EQ(q, q2);
  // the arm is slow (every joint under 0.1 rad/s) only within ~13 ms of each stop
  double slow = 0;
  for (double s = 0; s <= t.duration(); s += h) {
    t.sample(s, &q, &qd);
    if (qd.cwiseAbs().maxCoeff() <= 0.1) slow += h;
  }
  EXPECT_LT(slow, 4 * 0.0126);
}

TEST(TrajectoryTest, ContinuousProfileDoesNotStopAtWaypoints) {
  const VecX v = VecX::Constant(7, 2.0), a = VecX::Constant(7, 8.0);
  std::vector<VecX> path;
  for (int i = 0; i <= 10; ++i) path.push_back(panda_ready_pose() + 0.05 * i * VecX::Ones(7));
  const JointTrajectory t = JointTrajectory::continuous(path, v, a, 0.5);
  VecX q, qd;
  t.sample(t.duration() / 2, &q, &qd);
  EXPECT_NEAR(qd.cwiseAbs().maxCoeff(), 0.5 * 2.0, 1e-9) << "mid-path it cruises";
  t.sample(t.duration(), &q, &qd);
  EXPECT_EQ(q, path.back());
}

TEST(CollisionTest, ReadyPoseIsFreeAndTheTableIsNot) {
  auto world = make_world();
  const CollisionChecker checker(*world, {});
  EXPECT_FALSE(checker.in_collision(panda_ready_pose(), 0.08))
      << checker.first_collision(panda_ready_pose(), 0.08).value_or("");
  // the hand pushed 5 cm into the table top
  IkOptions o;
  o.rest = panda_ready_pose();
  const IkResult r = solve_ik(
      world->tcp_chain(), world->robot_config().X_WB.inverse() * make_pose(Vec3(0.3, 0, 0.70), Quat(kDown)),
      panda_ready_pose(), o);
  ASSERT_TRUE(r.success);
  const auto hit = checker.first_collision(r.q, 0.08);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NE(hit->find("table"), std::string::npos) << *hit;
}

TEST(ActionTest, ValidationNamesTheProblem) {
  const Workspace w;
  EXPECT_FALSE(validate_action(move_to(Vec3(0.3, 0, 1.0), true), w).has_value());
  Action nan = move_to(Vec3(0.3, 0, 1.0), true);
  nan.position.y() = std::nan("");
  EXPECT_NE(validate_action(nan, w).value_or("").find("y is not finite"), std::string::npos);
  Action q = move_to(Vec3(0.3, 0, 1.0), true);
  q.quat_xyzw = {0, 0, 0, 2};
  EXPECT_NE(validate_action(q, w).value_or("").find("norm 2"), std::string::npos);
  EXPECT_NE(validate_action(move_to(Vec3(0.3, 0, 2.5), true), w)
                .value_or("")
                .find("above the workspace's z bound 1.6"),
            std::string::npos);
  // the array form is xyzw
  const auto arr = move_to(Vec3(0.1, 0.2, 0.9), false, true).to_array();
  EXPECT_DOUBLE_EQ(arr[7], 0.0);
  EXPECT_DOUBLE_EQ(arr[8], 1.0);
  EXPECT_NEAR(std::abs(arr[3]), 1.0, 1e-12) << "diag(1,-1,-1) is a half turn about x: qx = +-1";
}

// 100 seeded random reachable, collision-free targets in the workspace, each from the ready pose
TEST(MotionTest, ReachesRandomTargetsWithin5mmAnd3Degrees) {
  auto world = make_world();
  const std::vector<Pose> targets = random_reachable_targets(*world, 100, Seed{404});
  int reached = 0;
  for (size_t i = 0; i < targets.size(); ++i) {
    world->reset();
    const ActionResult r = execute_action(*world, Action::from_pose(targets[i], true, false));
    if (r.ok() && r.reached) {
      ++reached;
    } else {
      ADD_FAILURE() << "target " << i << ": " << to_string(r.failure) << " " << r.detail << ", error "
                    << r.position_error_m * 1000 << " mm " << r.rotation_error_rad * 180 / kPi << " deg";
    }
  }
  EXPECT_EQ(reached, 100);
}

class ObstacleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    world_ = make_world();
    // a wall 30 cm tall between the start and the target
    wall_ =
        world_->add_body(block("wall", Vec3(0.35, 0.0, 0.752 + 0.15), Vec3(0.08, 0.02, 0.15), 0.0, false));
    world_->reset();
    place_arm(*world_, Vec3(0.35, -0.25, 0.85));
    world_->step(24);
  }
  std::unique_ptr<World> world_;
  BodyId wall_;
};

TEST_F(ObstacleTest, CollisionAwarePathGoesAround) {
  const PartId wall = world_->body_part(wall_);
  bool touched = false;
  ExecutionHooks hooks;
  hooks.on_control_step = [&](const World& w) {
    for (PartId p : w.parts_touching_robot(0.0)) touched |= p == wall;
  };
  const ActionResult r =
      execute_action(*world_, move_to(Vec3(0.35, 0.25, 0.85), true), MotionConfig{}, hooks);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_TRUE(r.reached);
  EXPECT_TRUE(r.collision_checked);
  EXPECT_FALSE(r.straight) << "the straight segment goes through the wall";
  EXPECT_FALSE(touched) << "the executed path touched the wall";
}

TEST_F(ObstacleTest, IgnoringCollisionsTakesTheStraightPath) {
  const ActionResult r = execute_action(*world_, move_to(Vec3(0.35, 0.25, 0.85), true, true));
  EXPECT_TRUE(r.straight);
  EXPECT_EQ(r.path_waypoints, 2);
  EXPECT_FALSE(r.collision_checked);
}

TEST_F(ObstacleTest, PlanningIsDeterministic) {
  const CollisionChecker checker(*world_, {});
  IkOptions o;
  o.rest = panda_ready_pose();
  const IkResult goal =
      solve_ik(world_->tcp_chain(),
               world_->robot_config().X_WB.inverse() * make_pose(Vec3(0.35, 0.25, 0.85), Quat(kDown)),
               world_->robot_state().q, o);
  ASSERT_TRUE(goal.success);
  const PlanResult a = plan_path(&checker, world_->tcp_chain(), world_->robot_state().q, goal.q, 0.08);
  const PlanResult b = plan_path(&checker, world_->tcp_chain(), world_->robot_state().q, goal.q, 0.08);
  ASSERT_TRUE(a.ok) << a.detail;
  EXPECT_FALSE(a.straight);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]);
  for (size_t i = 1; i < a.path.size(); ++i)
    EXPECT_TRUE(checker.segment_free(a.path[i - 1], a.path[i], 0.08, 0.01));
}

// pick a 5 cm block, lift it, carry it 0.2 m, put it down and let go
TEST(MotionTest, PickAndPlaceLandsWithin1cm) {
  auto world = make_world();
  const Vec3 p(0.30, -0.10, 0.752 + 0.025);
  const BodyId b = world->add_body(block("block", p, Vec3::Constant(0.025), 0.1, true));
  world->reset();
  world->step(48);
  const Vec3 target = p + Vec3(0, 0.2, 0);
  const std::vector<Action> plan = {
      move_to(p + Vec3(0, 0, 0.10), true),
      move_to(p, false, true),  // descend around the block, then close
      move_to(p + Vec3(0, 0, 0.20), false),
      move_to(target + Vec3(0, 0, 0.20), false),
      move_to(target + Vec3(0, 0, 0.005), false, true),
      move_to(target + Vec3(0, 0, 0.005), true, true),  // let go
  };
  for (size_t i = 0; i < plan.size(); ++i) {
    const ActionResult r = execute_action(*world, plan[i]);
    ASSERT_TRUE(r.ok()) << "action " << i << ": " << to_string(r.failure) << " " << r.detail;
    if (i == 1) {
      ASSERT_EQ(r.grasped.size(), 1U) << "the block is grasped";
    }
    if (i == 2) {
      EXPECT_GT(world->body_pose(b).translation().z(), p.z() + 0.19) << "lifted with the hand";
    }
  }
  world->step(120);
  const Vec3 landed = world->body_pose(b).translation();
  EXPECT_LT((landed.head<2>() - target.head<2>()).norm(), 0.01) << landed.transpose();
  EXPECT_NEAR(landed.z(), p.z(), 3e-3);
  EXPECT_TRUE(world->attachments().empty());
}

// a bar along x on a rail along x (a drawer's handle): the closing fingers, across it, cannot move it
ArticulationSpec handle_on_a_rail(const Vec3& p) {
  ArticulationSpec a;
  a.name = "rail";
  a.X_W = make_pose(Vec3(p.x(), p.y(), 0.752));
  a.base_shapes = {{Box{Vec3(0.01, 0.01, 0.01)}, make_pose(Vec3(0.15, 0, 0.01)), Rgba{0.5F, 0.5F, 0.5F, 1}}};
  ArticulationLinkSpec bar;
  bar.name = "handle";
  bar.joint = JointType::kPrismatic;
  bar.X_PJ = make_pose(Vec3(0, 0, p.z() - 0.752));
  bar.axis = Vec3::UnitX();
  bar.lower = 0.0;
  bar.upper = 0.15;
  bar.damping = 2.0;
  bar.friction = 0.5;
  bar.mass_kg = 0.3;
  bar.graspable = true;
  bar.shapes = {{Cylinder{0.006, 0.10},
                 make_pose(Vec3::Zero(), Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()))),
                 Rgba{0.7F, 0.7F, 0.7F, 1}}};
  a.links.push_back(bar);
  return a;
}

struct HandleGrasp {
  std::vector<std::string> held;  // after the close
  double pulled_m = 0;            // the rail's travel after pulling the hand 8 cm along it
};

// the hand comes down over the bar with its TCP `offset` from the bar's axis, closes, and pulls
HandleGrasp grasp_the_handle(const Vec3& offset, GraspRule rule) {
  auto world = make_world();
  const Vec3 p(0.40, 0.0, 0.90);
  const ArticulationId rail = world->add_articulation(handle_on_a_rail(p));
  world->reset();
  world->step(24);
  MotionConfig c;
  c.grasp = rule;
  const Vec3 at = p + offset;
  HandleGrasp out;
  for (const Action& a : {move_to(at + Vec3(0, 0, 0.08), true), move_to(at, false, true),
                          move_to(at + Vec3(0.08, 0, 0), false, true)}) {
    const ActionResult r = execute_action(*world, a, c);
    EXPECT_TRUE(r.ok()) << to_string(r.failure) << " " << r.detail;
    if (out.held.empty())
      for (PartId g : r.grasped) out.held.push_back(world->part(g).name);
    if (a.open()) {
      EXPECT_TRUE(r.grasped.empty());
    }
  }
  out.pulled_m = world->joint_position(rail, 0);
  return out;
}

// The fingers are coupled and the arm is stiff: a fixed bar 4 mm off the middle of the gap stops one
// finger and leaves the other 8 mm short. Both-fingers holds it only centred; one-pad holds it there
// too, as RLBench's fingers (closing one by one) would; neither holds what the fingers close on air
TEST(MotionTest, AClosingGripperHoldsAFixedHandleOffTheMiddleOfTheGapByOnePad) {
  const std::vector<std::string> handle = {"rail/handle"};
  for (GraspRule rule : {GraspRule::kBothFingers, GraspRule::kOnePad}) {
    SCOPED_TRACE(to_string(rule));
    const HandleGrasp centred = grasp_the_handle(Vec3::Zero(), rule);
    EXPECT_EQ(centred.held, handle);
    EXPECT_GT(centred.pulled_m, 0.06);
    EXPECT_TRUE(grasp_the_handle(Vec3(0, 0, 0.03), rule).held.empty()) << "closed 3 cm above the bar";
  }
  // (the one finger pressed on it may still drag it by friction: not a hold)
  EXPECT_TRUE(grasp_the_handle(Vec3(0, 0.004, 0), GraspRule::kBothFingers).held.empty());
  const HandleGrasp held = grasp_the_handle(Vec3(0, 0.004, 0), GraspRule::kOnePad);
  EXPECT_EQ(held.held, handle);
  EXPECT_GT(held.pulled_m, 0.06);
  EXPECT_EQ(parse_grasp_rule("one_pad"), GraspRule::kOnePad);
  EXPECT_THROW(parse_grasp_rule("magnet"), InputError);
}

// IK that stops short of its own tolerances still reaches a target when its best configuration is
// within the reach tolerances (MotionConfig::accept_within_reach); with the option off it is
// unreachable. An IK allowed one iteration from the arm's pose stops mm short of a target 3 cm away.
TEST(MotionTest, AcceptsAnIkSolutionWithinTheReachTolerances) {
  auto world = make_world();
  world->reset();
  const Vec3 p = world->tcp_pose().translation() + Vec3(0.03, 0, 0);
  const Mat3 R = world->tcp_pose().rotation();
  MotionConfig c;
  c.ik.max_iterations = 1;
  c.ik.restarts = 0;
  c.reach_position_m = 0.05;
  c.reach_rotation_rad = 0.2;
  const ActionResult near = execute_action(*world, move_to(p, true, false, R), c);
  EXPECT_TRUE(near.ok()) << to_string(near.failure) << " " << near.detail;
  EXPECT_LT(near.position_error_m, 0.05);
  world->reset();
  c.accept_within_reach = false;
  const ActionResult strict = execute_action(*world, move_to(p, true, false, R), c);
  EXPECT_EQ(strict.failure, MotionFailure::kUnreachable) << strict.detail;
}

TEST(MotionTest, BadActionsFailWithTheRightReasonAndLeaveTheWorldUsable) {
  auto world = make_world();
  const WorldState s0 = world->save_state();
  Action nan = move_to(Vec3(0.3, 0, 1.0), true);
  nan.quat_xyzw[2] = std::nan("");
  EXPECT_EQ(execute_action(*world, nan).failure, MotionFailure::kInvalidAction);
  EXPECT_EQ(execute_action(*world, move_to(Vec3(0.3, 0, 2.2), true)).failure, MotionFailure::kInvalidAction);
  // in the workspace but 1.12 m from the base: beyond the arm's reach
  const ActionResult far = execute_action(*world, move_to(Vec3(0.7, 0.5, 0.8), true));
  EXPECT_EQ(far.failure, MotionFailure::kUnreachable) << far.detail;
  EXPECT_EQ(world->save_state(), s0) << "failed actions did not move anything";
  const ActionResult ok = execute_action(*world, move_to(Vec3(0.3, 0.1, 1.0), true));
  EXPECT_TRUE(ok.ok() && ok.reached) << ok.detail;
}

TEST(MotionTest, SameActionsGiveBitIdenticalStates) {
  auto run = [] {
    auto world = make_world();
    world->add_body(block("block", Vec3(0.3, 0.0, 0.777), Vec3::Constant(0.025), 0.1, true));
    world->reset();
    for (const Action& a : {move_to(Vec3(0.3, 0, 0.9), true), move_to(Vec3(0.3, 0, 0.777), false, true),
                            move_to(Vec3(0.2, 0.2, 1.0), false)}) {
      execute_action(*world, a);
    }
    return world->save_state();
  };
  const WorldState a = run(), b = run();
  ASSERT_EQ(a.values.size(), b.values.size());
  EXPECT_EQ(0, std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)));
  EXPECT_EQ(a.attachments, b.attachments);
  EXPECT_EQ(a.attachments.size(), 1U);
}

// a linear move follows the straight Cartesian line (drawer pulls, pushes)
TEST(MotionTest, LinearMoveStaysOnTheLine) {
  auto world = make_world();
  const Vec3 a(0.25, -0.2, 0.95), b(0.45, 0.15, 0.90);
  place_arm(*world, a);
  world->step(24);
  double worst = 0;
  ExecutionHooks hooks;
  hooks.on_control_step = [&](const World& w) {
    const Vec3 p = w.tcp_pose().translation();
    const Vec3 d = (b - a).normalized();
    worst = std::max(worst, ((p - a) - d * (p - a).dot(d)).norm());
  };
  MoveOptions linear;
  linear.linear = true;
  const ActionResult r = execute_action(*world, move_to(b, true), MotionConfig{}, hooks, linear);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_TRUE(r.linear);
  EXPECT_TRUE(r.reached);
  EXPECT_LT(worst, 3e-3) << "largest distance from the line";
}

// frames are recorded at the control rate (20 Hz at 240 Hz physics), with the gripper state
TEST(MotionTest, RecordsFramesAtTheControlRate) {
  auto world = make_world();
  FrameRecorder rec;
  const ActionResult r =
      execute_action(*world, move_to(Vec3(0.3, 0.1, 1.0), false), MotionConfig{}, rec.hooks());
  ASSERT_TRUE(r.ok()) << r.detail;
  const auto& f = rec.frames();
  // one frame per 12 physics steps along the path, plus the final one after the gripper closed
  EXPECT_GT(r.physics_steps, r.path_steps) << "settling and the gripper took steps of their own";
  EXPECT_EQ(static_cast<long>(f.size()), r.path_steps / 12 + 1);
  for (size_t i = 1; i + 1 < f.size(); ++i) EXPECT_NEAR(f[i].time_s - f[i - 1].time_s, 12.0 / 240.0, 1e-9);
  EXPECT_TRUE(f.front().gripper_open);
  EXPECT_FALSE(f.back().gripper_open) << "the gripper closed at the end";
  EXPECT_LT((f.back().X_WT.translation() - Vec3(0.3, 0.1, 1.0)).norm(), 5e-3);
}

}  // namespace
}  // namespace tudp::sim
