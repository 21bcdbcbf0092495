// The task interface (STYLE.md, practice 1; ManiSkill's hooks). A Task is const and shared: it
// describes a task's scene, variations, instructions, scripted waypoints and success. What changes
// per world and episode lives in a TaskScene the task builds once per world and fills per episode.
//
// Call order (TaskEnv drives it): build(world) once; then per episode: world.reset(), the framework
// picks the task frame X_WF (a random position in spawn() and a yaw in the base-yaw range), then
// init_episode(world, scene, variation, X_WF, rng) places and colours everything; physics settles;
// waypoints(world, scene) gives the scripted demo; update(world, scene) runs every control step
// (latched and ordered conditions); evaluate(world, scene) says whether the task is solved.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/pose.h"
#include "sim/rng.h"
#include "sim/world.h"

namespace tudp::tasks {

using sim::Pose;
using sim::Vec3;

// One scripted keypose: the TCP target, the gripper state once there, and the planning flag.
// `refine`, when set, recomputes the target from the live world just before the arm moves
// (RLBench's waypoint hooks: onto the handle of the chosen drawer, above the block where it is now).
struct Waypoint {
  std::string name;
  Pose X_WT = Pose::Identity();
  bool gripper_open = true;
  bool ignore_collisions = false;
  bool linear = false;  // follow the straight Cartesian line (a pull, a push)
  std::function<Pose(const sim::World&)> refine;
};

// A named sub-condition of success ("lid on the target jar", "nothing grasped").
struct Condition {
  std::string name;
  bool met = false;
};

struct Success {
  bool success = false;
  std::vector<Condition> conditions;
};

// where the task frame may go: a box on the table and a yaw range (rad)
struct SpawnSpec {
  double x_lo = 0.0, x_hi = 0.5;
  double y_lo = -0.4, y_hi = 0.4;
  double yaw_lo = 0.0, yaw_hi = 0.0;
};

// Per-world task state: the handles build() returned and the episode's choices. Tasks derive from it.
struct TaskScene {
  virtual ~TaskScene() = default;
  int variation = 0;
  Pose X_WF = Pose::Identity();  // the task frame of this episode
};

class Task {
 public:
  virtual ~Task() = default;

  virtual std::string name() const = 0;
  virtual int variations() const = 0;
  // the instruction templates; {} marks where the variation's word goes. [0] is used at evaluation.
  virtual std::vector<std::string> templates() const = 0;
  // the templates variation v's instructions fill: templates() unless a task words some variations
  // otherwise (place_cups: RLBench has another list for one cup), as many in any case
  virtual std::vector<std::string> variation_templates(int /*variation*/) const { return templates(); }
  // every instruction of a variation, filled in, in template order
  virtual std::vector<std::string> instructions(int variation) const = 0;
  // part of the 10-task single-view setting
  virtual bool single_view() const = 0;
  // keyframes per demo in PerAct's data (TASKS.md), for the keyframe check
  virtual double reference_keyframes() const = 0;
  // why this task's success rates cannot be compared with published RLBench figures ("" when they can);
  // every report table marks such a task with the reason
  virtual std::string not_comparable() const { return {}; }
  virtual SpawnSpec spawn() const = 0;

  virtual std::unique_ptr<TaskScene> build(sim::World& world) const = 0;
  virtual void init_episode(sim::World& world, TaskScene& scene, int variation, const Pose& X_WF,
                            Rng& rng) const = 0;
  virtual std::vector<Waypoint> waypoints(const sim::World& world, const TaskScene& scene) const = 0;
  // runs every control step: latched and ordered conditions, state shown by colour (a pressed button)
  virtual void update(sim::World& /*world*/, TaskScene& /*scene*/) const {}
  virtual Success evaluate(const sim::World& world, const TaskScene& scene) const = 0;
};

// fills "{}" in a template with `word`
std::string fill(const std::string& templ, const std::string& word);
// every template filled with `word`, in order (what most tasks' instructions(v) are)
std::vector<std::string> fill_all(const std::vector<std::string>& templates, const std::string& word);

}  // namespace tudp::tasks
