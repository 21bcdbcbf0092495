// A training sample as plain data: the observation at one keyframe (or the episode start) and the
// action of the next keyframe. eval/ builds these from the dataset; policy/ never reads files of
// other layers.
#pragma once

#include <optional>
#include <vector>

#include "policy/policy.h"

namespace tudp::policy {

struct Sample {
  Observation observation;
  sim::Action target;  // the next keyframe's action (world frame, xyzw)
  int episode = 0;     // for reporting
  // The point a free-space target prepares for (world frame): where the gripper next closes or opens,
  // when that is at a later keyframe than the target (an approach's grasp). Absent where the target
  // itself closes or opens the gripper, or no such keyframe follows. ModelConfig::anchor_target
  // "interaction" supervises the readout's attention towards it, on these samples only
  std::optional<sim::Vec3> focus;
  // every paraphrase of the episode's instruction (training may draw among them each step); empty:
  // the observation's instruction only
  std::vector<std::string> paraphrases;
};

}  // namespace tudp::policy
