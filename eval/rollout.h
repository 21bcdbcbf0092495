// Evaluation rollouts (PROTOCOL.md, "Evaluation protocol"): per task the test-split episodes, at
// most `max_steps` keyframe steps each, success if the task's condition holds after any step (the
// episode ends there). Policies come from the registry (eval/policies.h): a checkpoint, the scripted
// expert on the test seeds ("oracle"), random workspace poses ("random") or one registered. Observations
// are rendered only for a policy that names cameras.
//
// One record per episode is appended to RUN/episodes.jsonl as the episode ends; a rerun skips what is
// recorded. With `video`, the first episodes of each task are also filmed. Workers are processes; a
// record's content (all but its timings) does not depend on their number. An episode whose worker
// crashes is recorded as a physics fault, never the batch.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eval/records.h"
#include "eval/video.h"
#include "policy/ensemble.h"
#include "policy/methods.h"
#include "sim/executor.h"
#include "sim/rng.h"
#include "tasks/dataset.h"

namespace tudp::eval {

// How a policy's action is moved to (the scripted expert's own moves are left as its script says).
//  kJoint: PROTOCOL.md's, the straight joint-space segment when it is free, else RRT-Connect.
//  kLineFirst (default): RLBench's (PyRep's Arm.get_path, which EndEffectorPoseViaPlanning calls):
//    the straight Cartesian line when IK follows it in 1 cm steps and it is free of collisions (or
//    the action ignores them), else as kJoint (sim::MoveOptions::linear)
enum class PathRule { kJoint, kLineFirst };
inline constexpr NameTable<PathRule, 2> kPathRuleNames = {
    {{PathRule::kJoint, "joint"}, {PathRule::kLineFirst, "line_first"}}};
inline const char* to_string(PathRule p) {
  return name_in(kPathRuleNames, p);
}

struct EvalOptions {
  std::string policy;  // a checkpoint file or a registered name ("oracle", "random", ...)
  std::vector<std::string> tasks;
  Setting setting = Setting::kMulti;  // multi: 4 cameras; single: the front camera
  int episodes = 25;                  // test episodes per task
  int repeats = 1;                    // with different policy-noise seeds
  int max_steps = 25;
  int iterations = 0;                    // > 0 overrides the checkpoint's N or K
  std::optional<policy::Method> method;  // a checkpoint of another method is refused (none = any)
  bool early_termination = true;
  std::optional<policy::TudpStep>
      tudp_step;                        // TUDP only: policy::LoadOptions::tudp_step (none = the checkpoint's)
  std::optional<double> anchor_window;  // policy::LoadOptions::anchor_window (none = the checkpoint's)
  std::optional<bool> clamp_position;   // policy::LoadOptions::clamp_position (none = the checkpoint's)
  int candidates = 1;                   // policy::LoadOptions::candidates
  // how an ensemble of checkpoints picks among its members' actions (policy/ensemble.h)
  policy::EnsembleChoice ensemble_choice = policy::EnsembleChoice::kMedoid;
  // the scripted expert acts while the policy predicts; records hold the predictions (teacher
  // forcing, eval/policies.h's following_the_expert), their success the expert's
  bool follow_expert = false;
  // which parts a closing gripper holds (sim/executor.h); recorded in config.json, where a run
  // written before the key held them by both fingers
  sim::GraspRule grasp = sim::GraspRule::kOnePad;
  // how a policy's actions are moved to; recorded in config.json, where a run written before the key
  // moved them in joint space
  PathRule path = PathRule::kLineFirst;
  int workers = 1;
  Seed base_seed{0};  // the dataset's base seed: test episodes are its test split
  // the split the episodes are drawn from: test for every table; val to choose settings on episodes
  // no table reports (train would replay demos' scenes)
  tasks::Split split = tasks::Split::kTest;
  std::filesystem::path out;
  std::filesystem::path urdf;
  std::string label;           // the row's name in reports (default: from the policy)
  Group group = Group::kMain;  // ablation family
  nlohmann::json params = nlohmann::json::object();
  bool progress = true;
  // videos of the first video.episodes episodes per task (repeat 0) into RUN/videos (eval/video.h),
  // and of a task's first success and first failure when those are not among them; recorded episodes
  // are filmed again (their records kept). Not part of config.json: filming changes no record
  VideoOptions video;
};

struct EvalSummary {
  int episodes = 0, recorded_before = 0, successes = 0;
  // keyframe actions this call rolled out (not those of episodes recorded before; a copy rolls out
  // none): a rate per action compares execution costs where the episodes differ in length
  long steps = 0;
  double wall_s = 0, episodes_per_min = 0, steps_per_min = 0;
};

EvalSummary run_evaluation(const EvalOptions& options);

// The evaluation `options` asks for, from the finished run `from` of the same episodes (the same
// policy, setting, split, seed and step limit; that its iterations and early termination give the
// same actions is the caller's to know): its records of options' tasks, episodes and repeats,
// relabelled with options' run, label, group and params, in their order and otherwise to the byte,
// and config.json as run_evaluation writes it. Their inference and wall times stay those measured in
// `from`. Nothing is written and nullopt returned when `from` lacks one of those episodes; InputError
// when it is another evaluation or options' run directory already holds records.
std::optional<EvalSummary> copy_evaluation(const EvalOptions& options, const std::filesystem::path& from);

// the cameras of a setting: multi, the four of PROTOCOL.md; single, the front camera
std::vector<std::string> setting_cameras(Setting setting);

}  // namespace tudp::eval
