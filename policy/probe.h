// How close a policy's actions come to the demonstrated keyframes, without a simulator: batched
// predictions of a checkpoint on dataset samples, and per task the keyframe position error (median,
// p90), the rotation error, the gripper-state accuracy and the iterations used. `tudp-bench probe`
// prints them; training writes them for its validation and training samples into curve.csv.
// Torch-free interface.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "policy/policy.h"
#include "policy/sample.h"
#include "sim/names.h"

namespace tudp::policy {

struct ProbeOptions {
  LoadOptions load;        // iterations, early termination, delta
  std::uint64_t seed = 0;  // draws the denoising noise: the same seed gives the same predictions
  int batch = 32;          // observations predicted at once
};

// The resolved config a checkpoint was trained with (its cameras, image size, ...), as JSON; throws
// InputError naming the file when it is missing, truncated or foreign.
nlohmann::json read_checkpoint_config(const std::filesystem::path& checkpoint);

// One prediction per sample, in order (inference_ms is the batch's time shared among its samples).
std::vector<PolicyOutput> predict_samples(const std::filesystem::path& checkpoint,
                                          const std::vector<Sample>& samples, const ProbeOptions& options);

// What keyframe_errors gives a row for: each task, or each task's keyframes by their place in the
// episode (1 = the first action, from the episode's start, where the instruction alone says what to
// do), or each task's variations
enum class ProbeGroup { kTask, kKeyframe, kVariation };
inline constexpr NameTable<ProbeGroup, 3> kProbeGroupNames = {{{ProbeGroup::kTask, "task"},
                                                               {ProbeGroup::kKeyframe, "keyframe"},
                                                               {ProbeGroup::kVariation, "variation"}}};
inline const char* to_string(ProbeGroup g) {
  return name_in(kProbeGroupNames, g);
}
// InputError "probe group 'x': expected one of task, keyframe, variation"
inline ProbeGroup parse_probe_group(const std::string& name) {
  return parse_name(kProbeGroupNames, name, "probe group");
}

struct KeyframeErrors {
  std::string task;  // "all" for every sample together
  // the row's keyframe (1-based place in its episode) or variation under ProbeGroup kKeyframe or
  // kVariation; -1 on a task's row and on "all"
  int keyframe = -1, variation = -1;
  int samples = 0;
  double position_median_cm = 0, position_p90_cm = 0;
  double rotation_median_deg = 0;
  double open_accuracy = 0;     // the gripper state predicted as demonstrated
  double collide_accuracy = 0;  // the collision flag predicted as demonstrated
  double iterations_mean = 0;
};

// One task's figures as JSON, the task's name left out: what done.json and `probe --json` hold.
nlohmann::json to_json(const KeyframeErrors& e);
// The figures to_json wrote, named `task` (a missing field reads as 0).
KeyframeErrors keyframe_errors_from_json(const std::string& task, const nlohmann::json& j);

// Per task (sorted by name; under kKeyframe or kVariation per task and keyframe or variation, in
// order) and then "all"; `predicted` is parallel to `samples`. A sample's keyframe is its place among
// its episode's samples (task and episode), in the order given, as the datasets list them.
std::vector<KeyframeErrors> keyframe_errors(const std::vector<Sample>& samples,
                                            const std::vector<PolicyOutput>& predicted,
                                            ProbeGroup group = ProbeGroup::kTask);

// The same per task and "all" over the samples at an episode's start alone (the arm at its start
// pose: the first keyframe's, where the policy finds the named object from the scene and the
// instruction alone, every later one starting next to it). Empty when none of `samples` is one
std::vector<KeyframeErrors> start_keyframe_errors(const std::vector<Sample>& samples,
                                                  const std::vector<PolicyOutput>& predicted);

}  // namespace tudp::policy
