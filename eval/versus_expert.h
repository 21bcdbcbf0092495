// `tudp-bench versus-expert RUN --expert EXPERT_RUN`: where a policy's rollouts leave the scripted
// expert's path. A probe (policy/probe.h) predicts each demo keyframe from the demo's own past poses;
// a rollout's later actions start from the policy's earlier ones, so its errors can only be read off
// the rollouts. Both runs must hold the same episodes (same split and base seed: each episode's
// `seed` is checked); the expert run is `tudp-bench eval --policy oracle` on them.
//
// Step k of a policy's episode is compared with step k of the expert's (the expert's k-th waypoint:
// for most tasks approach, grasp, lift or pull, ...); a policy that takes a detour is compared step
// by step all the same, so the later steps of a failed episode say less than its first ones. Per
// task, step and outcome (succeeded or failed): the episodes, the median and p90 position error (cm),
// the signed median error per world axis (cm; + = the policy's action lies further along the axis),
// the median rotation error (degrees) and how often the gripper command agrees.
#pragma once

#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tudp::eval {

struct StepErrors {
  std::string task;
  int step = 0;          // 0-based
  bool success = false;  // the policy's episode's outcome
  int episodes = 0;
  double position_median_cm = 0, position_p90_cm = 0;
  std::array<double, 3> signed_median_cm{};  // x, y, z
  double rotation_median_deg = 0;
  double gripper_agreement = 0;  // fraction of episodes whose open command equals the expert's
};

struct VersusExpert {
  std::filesystem::path run, expert;
  int matched = 0;                    // episodes present in both with the same seed
  std::vector<std::string> warnings;  // unmatched episodes, seed mismatches, corrupt lines
  std::vector<StepErrors> rows;       // by task, step, then failed before succeeded
};

// Throws InputError naming the run when it cannot be read, and when no episode of RUN is in EXPERT.
VersusExpert versus_expert(const std::filesystem::path& run, const std::filesystem::path& expert,
                           int max_steps = 3);
std::string versus_expert_text(const VersusExpert& v);
nlohmann::json versus_expert_json(const VersusExpert& v);

}  // namespace tudp::eval
