// A task in a world: the per-worker state that runs episodes. It builds the world (robot, table, the
// task's scene) once and resets it per episode; an episode is a pure function of (task, variation,
// seed): the same triple gives the same scene, bit for bit.
//
// reset(): world.reset(), then up to `placement_tries` times: a task frame drawn uniformly in the
// task's spawn box with a yaw from its base-yaw range, init_episode, physics settling, and a check
// that the arm is clear of the scene and every scripted waypoint has an IK solution (TASKS.md).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sim/executor.h"
#include "tasks/task.h"

namespace tudp::tasks {

struct EnvConfig {
  sim::PhysicsConfig physics;
  sim::TableConfig table;
  sim::RobotConfig robot;
  sim::MotionConfig motion;
  // the episode's start: the TCP high above the workspace, pointing down. RLBench's (0.28, 0, 1.47)
  // is at the edge of our arm's reach (elbow straight); this keeps the elbow bent (q4 = -1.68)
  Vec3 start_tcp_W = Vec3(0.20, 0.0, 1.30);
  double settle_s = 0.3;
  int placement_tries = 5;

  // the control rate (Hz): one control step per motion.control_period_steps physics steps (20 Hz)
  double control_rate_hz() const { return 1.0 / (physics.time_step_s * motion.control_period_steps); }
};

struct EpisodeInfo {
  int variation = 0;
  Seed seed;
  std::vector<std::string> instructions;  // [0] is the evaluation instruction
  int placement_tries = 0;                // tries used
  bool placed = false;                    // a valid placement was found
  std::string placement_problem;          // why the last try was rejected, when !placed
};

class TaskEnv {
 public:
  TaskEnv(const Task& task, std::shared_ptr<const sim::RobotModel> robot, const EnvConfig& config = {});

  EpisodeInfo reset(int variation, Seed seed);
  // one keyframe action; the task's update runs every control step and the action stops early once
  // the task is solved (`stop_on_success`)
  sim::ActionResult step(const sim::Action& action, const sim::ExecutionHooks& hooks = {},
                         const sim::MoveOptions& move = {}, bool stop_on_success = true);
  Success evaluate() const;

  const Task& task() const { return task_; }
  sim::World& world() { return *world_; }
  const sim::World& world() const { return *world_; }
  TaskScene& scene() { return *scene_; }
  const TaskScene& scene() const { return *scene_; }
  const EnvConfig& config() const { return config_; }
  // the arm configuration every episode starts from
  const sim::VecX& start_q() const { return config_.robot.start_q; }

 private:
  std::string check_placement(const std::vector<Waypoint>& waypoints) const;
  const Task& task_;
  EnvConfig config_;
  sim::Workspace placement_region_;  // where the scripted waypoints must lie (check_placement)
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<TaskScene> scene_;
};

// The first ObjectId that a task's own parts carry in segmentation masks: sim::World numbers the
// robot's links first, then the table and the floor, then what Task::build adds. A dataset's masks
// hold these ids (tasks/dataset.h), so ids from this one on are the task's objects
std::int32_t first_object_id(std::shared_ptr<const sim::RobotModel> robot, const EnvConfig& config = {});

// the start configuration: IK of a TCP at `p` pointing down, from the ready pose
sim::VecX start_configuration(const sim::RobotModel& model, const sim::RobotConfig& robot, const Vec3& p);

}  // namespace tudp::tasks
