#include "sim/executor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "sim/angles.h"
#include "sim/trajectory.h"

namespace tudp::sim {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// steps physics, runs the hooks each control period, and remembers a fault or a stop request
class Stepper {
 public:
  Stepper(World& world, const MotionConfig& config, const ExecutionHooks& hooks, ActionResult& result)
      : world_(world), config_(config), hooks_(hooks), result_(result) {}

  // false when the action must end here (a fault or a stop request); `on_path` steps are recorded
  bool step(bool on_path = false) {
    const StepResult s = world_.step();
    ++result_.physics_steps;
    if (on_path) ++result_.path_steps;
    if (!s.ok) {
      fault_ = s.fault;
      return false;
    }
    if (result_.physics_steps % config_.control_period_steps == 0) {
      if (on_path && hooks_.on_control_step) hooks_.on_control_step(world_);
      if (hooks_.stop && hooks_.stop(world_)) {
        result_.stopped_early = true;
        return false;
      }
    }
    return true;
  }
  const std::string& fault() const { return fault_; }

 private:
  World& world_;
  const MotionConfig& config_;
  const ExecutionHooks& hooks_;
  ActionResult& result_;
  std::string fault_;
};

void measure_error(const World& world, const Pose& X_WT, const MotionConfig& config, ActionResult& r) {
  const Pose X = world.tcp_pose();
  r.position_error_m = (X.translation() - X_WT.translation()).norm();
  r.rotation_error_rad = rotation_angle(X.linear(), X_WT.linear());
  r.reached =
      r.position_error_m <= config.reach_position_m && r.rotation_error_rad <= config.reach_rotation_rad;
}

// IK along the straight line from the TCP's pose at q0 to X_WT, each point seeded by the last; empty
// when a point has no solution near its predecessor
std::vector<VecX> cartesian_line(const Chain& chain, const Pose& X_WB, const VecX& q0, const Pose& X_WT,
                                 const MoveOptions& move, const IkOptions& base) {
  const Pose X_B0 = forward_kinematics(chain, q0);
  const Pose X_B1 = X_WB.inverse() * X_WT;
  const double dist = (X_B1.translation() - X_B0.translation()).norm();
  const double angle = rotation_angle(X_B0.linear(), X_B1.linear());
  const int n = std::max(
      1, static_cast<int>(std::ceil(std::max(dist / move.linear_step_m, angle / move.linear_step_rad))));
  const Quat r0(X_B0.linear()), r1(X_B1.linear());
  IkOptions ik = base;
  ik.restarts = 0;
  ik.pick_nearest = false;
  std::vector<VecX> path = {q0};
  for (int k = 1; k <= n; ++k) {
    const double u = static_cast<double>(k) / n;
    const Pose X =
        make_pose(X_B0.translation() + u * (X_B1.translation() - X_B0.translation()), r0.slerp(u, r1));
    ik.rest = path.back();
    const IkResult r = solve_ik(chain, X, path.back(), ik);
    if (!r.success || (r.q - path.back()).cwiseAbs().maxCoeff() > 0.25) return {};
    path.push_back(r.q);
  }
  return path;
}

// What execute_action's stages share: the world, the target and where the arm starts.
struct Motion {
  World& world;
  const Action& action;
  const MotionConfig& config;
  const MoveOptions& move;
  const Chain& chain;
  Pose X_WB, X_WT;
  VecX q0;
  double opening = 0;
};

// Stage 1, inverse kinematics: every solution found, the nearest to the arm first. A best attempt
// within the reach tolerances counts when config.accept_within_reach; nothing when the target has no
// solution (r says why).
std::optional<IkResult> solve_target(const Motion& m, IkOptions& ik, ActionResult& r) {
  const auto t0 = Clock::now();
  ik = m.config.ik;
  ik.pick_nearest = true;
  if (ik.rest.size() != m.chain.dof()) {
    const VecX& start = m.world.robot_config().start_q;
    ik.rest = start.size() == m.chain.dof() ? start : panda_ready_pose();
  }
  IkResult solution = solve_ik(m.chain, m.X_WB.inverse() * m.X_WT, m.q0, ik);
  r.ik_ms = ms_since(t0);
  if (!solution.success && m.config.accept_within_reach && solution.q.size() == m.chain.dof() &&
      solution.position_error <= m.config.reach_position_m &&
      solution.rotation_error <= m.config.reach_rotation_rad) {
    solution.success = true;
    solution.solutions = {solution.q};
  }
  if (!solution.success) {
    r.failure = MotionFailure::kUnreachable;
    r.detail = "no IK solution (best: " + std::to_string(solution.position_error * 1000) + " mm, " +
               std::to_string(rad_to_deg(solution.rotation_error)) + " deg off)";
    return std::nullopt;
  }
  return solution;
}

// Stage 2, planning: the straight Cartesian line when asked for, else a collision-free path to the
// first IK solution out of collision (the touched and held parts left out of the scene), else, as
// PerAct retries, a path without collision checks. Nothing when no path is allowed (r says why);
// `goal` is the configuration the path ends at.
std::optional<PlanResult> plan_motion(const Motion& m, const IkResult& solution, const IkOptions& ik,
                                      VecX& goal, ActionResult& r) {
  const auto t0 = Clock::now();
  std::optional<CollisionChecker> checker;
  if (!m.action.ignores_collisions()) {
    checker.emplace(m.world, m.world.parts_touching_robot(m.config.touch_tolerance_m), m.config.collision);
  }
  PlanResult plan;
  goal = solution.solutions.front();
  if (m.move.linear) {
    std::vector<VecX> line = cartesian_line(m.chain, m.X_WB, m.q0, m.X_WT, m.move, ik);
    bool free = !line.empty();
    for (size_t i = 1; free && checker && i < line.size(); ++i) {
      free = checker->segment_free(line[i - 1], line[i], m.opening, m.config.planner.resolution_rad);
    }
    if (free) {
      plan.ok = true;
      plan.path = std::move(line);
      goal = plan.path.back();
      r.linear = true;
      r.collision_checked = checker.has_value();
    }
  }
  if (!plan.ok && checker) {
    bool free_goal = false;
    for (const VecX& s : solution.solutions) {
      if (!checker->in_collision(s, m.opening)) {
        goal = s;
        free_goal = true;
        break;
      }
    }
    if (free_goal) {
      plan = plan_path(&*checker, m.chain, m.q0, goal, m.opening, m.config.planner);
    } else {
      plan.detail =
          "every IK solution is in collision: " + checker->first_collision(goal, m.opening).value_or("?");
    }
    r.collision_checked = plan.ok;
  }
  if (!plan.ok) {
    if (checker && !m.config.retry_without_collisions) {
      r.failure = MotionFailure::kNoPath;
      r.detail = plan.detail;
      r.plan_ms = ms_since(t0);
      return std::nullopt;
    }
    r.fell_back = checker.has_value();
    goal = solution.solutions.front();
    plan = plan_path(nullptr, m.chain, m.q0, goal, m.opening, m.config.planner);
  }
  r.plan_ms = ms_since(t0);
  r.straight = plan.straight && !r.linear;
  r.path_waypoints = static_cast<int>(plan.path.size());
  return plan;
}

// Stage 3, tracking: the timed path, then the goal held until the arm settles. False when the
// stepper stopped (a fault or a stop request); `settled` says whether the arm came to rest in time.
bool track_path(const Motion& m, const PlanResult& plan, bool linear, const VecX& goal, Stepper& stepper,
                bool& settled) {
  const VecX accel = VecX::Constant(m.chain.dof(), m.config.acceleration_limit);
  const JointTrajectory trajectory =
      (linear || plan.dense)
          ? JointTrajectory::continuous(plan.path, m.chain.velocity_limits(), accel, m.config.velocity_scale)
          : JointTrajectory(plan.path, m.chain.velocity_limits(), accel, m.config.velocity_scale);
  const double dt = m.world.physics_config().time_step_s;
  const int n = static_cast<int>(std::ceil(trajectory.duration() / dt));
  VecX q, qd;
  for (int k = 1; k <= n; ++k) {
    trajectory.sample(k * dt, &q, &qd);
    m.world.command_arm(q, qd);
    if (!stepper.step(true)) return false;
  }
  m.world.command_arm(goal);
  settled = false;
  const int settle_steps = static_cast<int>(std::ceil(m.config.settle_timeout_s / dt));
  for (int k = 0; k < settle_steps && !settled; ++k) {
    const RobotState s = m.world.robot_state();
    settled = (s.q - goal).cwiseAbs().maxCoeff() <= m.config.settle_tolerance_rad &&
              s.qd.cwiseAbs().maxCoeff() <= m.config.settle_speed;
    if (!settled && !stepper.step()) return false;
  }
  return true;
}

// Stage 4, the gripper when its state changes: closing until the fingers stop, then RLBench's grasp
// (graspable parts touching both fingers are fixed to the hand); opening releases what is held and
// waits for the fingers to open. False when the stepper stopped.
bool actuate_gripper(const Motion& m, Stepper& stepper) {
  World& world = m.world;
  const double dt = world.physics_config().time_step_s;
  const bool was_open = world.commanded_opening() > 0.04;
  const int gripper_steps = static_cast<int>(std::ceil(m.config.gripper_timeout_s / dt));
  if (was_open && !m.action.open()) {
    world.command_gripper(0.0);
    int still = 0;
    for (int k = 0; k < gripper_steps && still < 6; ++k) {
      if (!stepper.step()) return false;
      const RobotState s = world.robot_state();
      still = (std::abs(s.finger_qd[0]) < 1e-3 && std::abs(s.finger_qd[1]) < 1e-3) ? still + 1 : 0;
    }
    const auto left = world.parts_touching_finger(0, m.config.touch_tolerance_m);
    const auto right = world.parts_touching_finger(1, m.config.touch_tolerance_m);
    for (PartId p : left) {
      if (world.part(p).graspable && std::find(right.begin(), right.end(), p) != right.end())
        world.attach_to_hand(p);
    }
    if (m.config.grasp == GraspRule::kOnePad) {
      for (PartId p : world.parts_on_finger_pads(m.config.touch_tolerance_m))
        if (world.part(p).graspable) world.attach_to_hand(p);
    }
  } else if (!was_open && m.action.open()) {
    world.detach_all();
    world.command_gripper(0.08);
    for (int k = 0; k < gripper_steps && world.gripper_opening() < 0.079; ++k) {
      if (!stepper.step()) return false;
    }
    const int release_steps = static_cast<int>(std::ceil(m.config.release_time_s / dt));
    for (int k = 0; k < release_steps; ++k) {
      if (!stepper.step()) return false;
    }
  }
  return true;
}

}  // namespace

const char* to_string(MotionFailure f) {
  switch (f) {
    case MotionFailure::kNone:
      return "none";
    case MotionFailure::kInvalidAction:
      return "invalid_action";
    case MotionFailure::kUnreachable:
      return "unreachable";
    case MotionFailure::kNoPath:
      return "no_path";
    case MotionFailure::kTimeout:
      return "timeout";
    case MotionFailure::kPhysicsFault:
      return "physics_fault";
  }
  return "unknown";
}

ActionResult execute_action(World& world, const Action& action, const MotionConfig& config,
                            const ExecutionHooks& hooks, const MoveOptions& move) {
  ActionResult r;
  if (auto why = validate_action(action, config.workspace)) {
    r.failure = MotionFailure::kInvalidAction;
    r.detail = *why;
    return r;
  }
  const WorldState before = world.save_state();
  const Motion m{world,
                 action,
                 config,
                 move,
                 world.tcp_chain(),
                 world.robot_config().X_WB,
                 action.pose(),
                 world.robot_state().q,
                 world.gripper_opening()};
  IkOptions ik;
  const std::optional<IkResult> solution = solve_target(m, ik, r);
  if (!solution) return r;
  VecX goal;
  const std::optional<PlanResult> plan = plan_motion(m, *solution, ik, goal, r);
  if (!plan) return r;

  const auto t0 = Clock::now();
  Stepper stepper(world, config, hooks, r);
  auto end = [&](MotionFailure f, const std::string& detail) {
    if (f == MotionFailure::kPhysicsFault) world.restore_state(before);
    r.failure = f;
    r.detail = detail;
    measure_error(world, m.X_WT, config, r);
    r.grasped.clear();
    for (const Attachment& a : world.attachments()) r.grasped.push_back(a.part);
    if (hooks.on_control_step) hooks.on_control_step(world);
    r.execute_ms = ms_since(t0);
    return r;
  };
  auto interrupted = [&]() {
    return stepper.fault().empty() ? end(MotionFailure::kNone, "")
                                   : end(MotionFailure::kPhysicsFault, stepper.fault());
  };
  bool settled = false;
  if (!track_path(m, *plan, r.linear, goal, stepper, settled)) return interrupted();
  if (!actuate_gripper(m, stepper)) return interrupted();
  measure_error(world, m.X_WT, config, r);
  if (!settled && !r.reached) {
    return end(MotionFailure::kTimeout, "the arm did not settle at the target within " +
                                            std::to_string(config.settle_timeout_s) + " s");
  }
  return end(MotionFailure::kNone, "");
}

}  // namespace tudp::sim
