// Scripted demonstrations: the task's waypoints executed through the motion layer, the robot
// recorded at the control rate (with the world state of every frame, so that observations can be
// rendered afterwards at the frames that turn out to be keyframes), keyframes found by PerAct's rule
// and checked against the waypoint boundaries.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sim/names.h"
#include "tasks/env.h"
#include "tasks/keyframes.h"

namespace tudp::tasks {

// What a perturbed approach's keyframe is labelled with: the pose the robot went to (executed, what
// every dataset before the option holds) or the script's own approach (intended: DART's label, the
// supervisor's action at the state, while the frames still show the perturbed execution)
enum class PerturbLabel { kExecuted, kIntended };
inline constexpr NameTable<PerturbLabel, 2> kPerturbLabelNames = {
    {{PerturbLabel::kExecuted, "executed"}, {PerturbLabel::kIntended, "intended"}}};
inline const char* to_string(PerturbLabel l) {
  return name_in(kPerturbLabelNames, l);
}

struct DemoOptions {
  int max_tries = 10;   // a failed demo is retried with a new sub-seed this many times in all
  double tail_s = 1.0;  // physics after the last waypoint when the task is not yet solved
  // Each pre-interaction waypoint (one that keeps the gripper as it is, followed by one that opens or
  // closes it: an approach) is moved by an offset uniform in [-perturb_m, perturb_m] on each axis,
  // drawn from the try's seed, so the next waypoint starts from a pose the script would not take and
  // the demo shows how to get from there to the grasp. Trained on such demos a policy must place its
  // grasp from what it sees rather than from its last pose, which in a rollout is its own imperfect
  // approach (DART's noise injection, Laskey et al. 2017, at keyframes; our choice). 0 = off
  double perturb_m = 0.0;
  // Which draw of the perturbation: 0 = the seed's own (what every dataset before this option holds),
  // d > 0 another draw over the same scene, so one scene can be shown with several approaches
  int perturb_draw = 0;
  // The label of a perturbed approach's keyframe (the one where its waypoint ended): with kIntended
  // the executed TCP pose less the offset that was added, so the training pair is (the state before
  // the approach, the script's approach) and only the later keyframes see the perturbed hand
  PerturbLabel perturb_label = PerturbLabel::kExecuted;
};

struct Demo {
  EpisodeInfo episode;                // the episode that succeeded (its seed is the sub-seed used)
  int tries = 0;                      // demos run, failed ones included
  std::vector<std::string> failures;  // why each failed try failed
  std::vector<sim::RobotFrame> frames;
  std::vector<sim::WorldState> states;  // the world at every frame
  std::vector<std::string> waypoint_names;
  std::vector<bool> waypoint_ignore_collisions;
  std::vector<sim::Vec3> waypoint_offsets;  // the perturbation added to each waypoint (zero when none)
  std::vector<int> boundaries;              // the frame where each waypoint ended (PerAct's end rule applied)
  std::vector<int> keyframes;               // PerAct's heuristic over the frames
  std::vector<sim::Action> keyframe_actions;  // TCP pose, gripper open, ignore-collisions at each keyframe
  Success success;
  // keyframes and boundaries agree: the same count, each keyframe within one frame of its boundary
  bool keyframes_match_boundaries() const;
};

// The sub-seed of try t of an episode (t = 0 is the episode seed itself).
Seed demo_try_seed(Seed episode_seed, int t);

// Runs the scripted demo of (variation, seed), retrying failed ones; nothing when every try failed
// (`failures` then says why each did).
std::optional<Demo> record_demo(TaskEnv& env, int variation, Seed seed, const DemoOptions& options = {},
                                std::vector<std::string>* failures = nullptr);

}  // namespace tudp::tasks
