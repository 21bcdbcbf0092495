// A training sample as plain data: the observation at one keyframe (or the episode start) and the
// action of the next keyframe. eval/ builds these from the dataset; policy/ never reads files of
// other layers.
#pragma once

#include <optional>
#include <vector>

#include "policy/config.h"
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

// `o`'s cameras as a model of `c` reads them, in place of their images (Observation::encoded): what
// such a model computes from `o` is the same to the bit, and the full-size pixels are freed. Throws
// InputError naming what does not match when `o` is not an observation of `c`'s cameras and size.
void encode_cameras(Observation& o, const ModelConfig& c);

// Frees the pixels `o` holds, encoded or not, keeping the rest (a training's samples once they are
// its tensors: their instructions, poses and targets are what its probes report by)
void release_images(Observation& o);

}  // namespace tudp::policy
