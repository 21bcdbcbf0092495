#include "tasks/env.h"

#include <cmath>

#include "sim/collision.h"
#include "sim/error.h"
#include "sim/ik.h"

namespace tudp::tasks {

sim::VecX start_configuration(const sim::RobotModel& model, const sim::RobotConfig& robot, const Vec3& p) {
  const sim::Chain chain(model, model.find_link(robot.tcp_link));
  sim::IkOptions o;
  o.rest = sim::panda_ready_pose();
  const Pose X_WT = sim::make_pose(p, sim::Quat(sim::Mat3(Vec3(1, -1, -1).asDiagonal())));
  const sim::IkResult r = sim::solve_ik(chain, robot.X_WB.inverse() * X_WT, sim::panda_ready_pose(), o);
  if (!r.success) {
    throw InputError("the start TCP position (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
                     ", " + std::to_string(p.z()) + ") is out of the arm's reach");
  }
  return r.q;
}

std::int32_t first_object_id(std::shared_ptr<const sim::RobotModel> robot, const EnvConfig& config) {
  const sim::World world(config.physics, config.table, std::move(robot), config.robot);
  return world.num_parts() + 1;
}

TaskEnv::TaskEnv(const Task& task, std::shared_ptr<const sim::RobotModel> robot, const EnvConfig& config)
    : task_(task), config_(config) {
  if (config_.robot.start_q.size() == 0) {
    config_.robot.start_q = start_configuration(*robot, config_.robot, config_.start_tcp_W);
  }
  // actions are checked against PerAct's one scene bound; the task's scripted waypoints must lie in its
  // own region (its spawn area grown by 0.2 m), which keeps the placements the tasks were made with
  config_.motion.workspace = sim::Workspace::scene_bounds(config_.table.top_z);
  const SpawnSpec spawn = task.spawn();
  placement_region_ =
      sim::Workspace::around_spawn_area(spawn.x_lo, spawn.x_hi, spawn.y_lo, spawn.y_hi, config_.table.top_z);
  world_ = std::make_unique<sim::World>(config_.physics, config_.table, std::move(robot), config_.robot);
  scene_ = task.build(*world_);
  TUDP_DEMAND(scene_ != nullptr, "Task::build returned no scene");
}

std::string TaskEnv::check_placement(const std::vector<Waypoint>& waypoints) const {
  const sim::CollisionChecker checker(*world_, {});
  if (auto hit = checker.first_collision(start_q(), world_->gripper_opening()))
    return "the arm collides: " + *hit;
  const Pose X_WB = config_.robot.X_WB;
  sim::IkOptions ik = config_.motion.ik;
  ik.rest = start_q();
  for (const Waypoint& w : waypoints) {
    const Pose X = w.refine ? w.refine(*world_) : w.X_WT;
    if (!placement_region_.contains(X.translation()) || !config_.motion.workspace.contains(X.translation()))
      return "waypoint '" + w.name + "' is outside the task's region or the workspace";
    if (!sim::solve_ik(world_->tcp_chain(), X_WB.inverse() * X, start_q(), ik).success) {
      return "waypoint '" + w.name + "' is unreachable";
    }
  }
  return {};
}

EpisodeInfo TaskEnv::reset(int variation, Seed seed) {
  if (variation < 0 || variation >= task_.variations()) {
    throw InputError("task '" + task_.name() + "' has variations 0.." +
                     std::to_string(task_.variations() - 1) + ", not " + std::to_string(variation));
  }
  EpisodeInfo info;
  info.variation = variation;
  info.seed = seed;
  info.instructions = task_.instructions(variation);
  Rng rng(seed);
  const SpawnSpec spawn = task_.spawn();
  const int settle_steps = static_cast<int>(std::ceil(config_.settle_s / config_.physics.time_step_s));
  for (int attempt = 1; attempt <= config_.placement_tries; ++attempt) {
    world_->reset();
    const Vec3 p(rng.uniform(spawn.x_lo, spawn.x_hi), rng.uniform(spawn.y_lo, spawn.y_hi),
                 config_.table.top_z);
    const Pose X_WF = sim::yaw_pose(p, rng.uniform(spawn.yaw_lo, spawn.yaw_hi));
    scene_->variation = variation;
    scene_->X_WF = X_WF;
    task_.init_episode(*world_, *scene_, variation, X_WF, rng);
    const sim::StepResult settled = world_->step(settle_steps);
    info.placement_tries = attempt;
    info.placement_problem = settled.ok ? check_placement(task_.waypoints(*world_, *scene_)) : settled.fault;
    if (info.placement_problem.empty()) {
      info.placed = true;
      break;
    }
  }
  return info;
}

sim::ActionResult TaskEnv::step(const sim::Action& action, const sim::ExecutionHooks& hooks,
                                const sim::MoveOptions& move, bool stop_on_success) {
  sim::ExecutionHooks h = hooks;
  h.stop = [this, stop_on_success, outer = hooks.stop](const sim::World& w) {
    task_.update(*world_, *scene_);
    if (outer && outer(w)) return true;
    return stop_on_success && task_.evaluate(w, *scene_).success;
  };
  return sim::execute_action(*world_, action, config_.motion, h, move);
}

Success TaskEnv::evaluate() const {
  return task_.evaluate(*world_, *scene_);
}

}  // namespace tudp::tasks
