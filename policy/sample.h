// A training sample as plain data: the observation at one keyframe (or the episode start) and the
// action of the next keyframe. eval/ builds these from the dataset; policy/ never reads files of
// other layers.
#pragma once

#include <vector>

#include "policy/policy.h"

namespace tudp::policy {

struct Sample {
  Observation observation;
  sim::Action target;  // the next keyframe's action (world frame, xyzw)
  int episode = 0;     // for reporting
  // every paraphrase of the episode's instruction (training may draw among them each step); empty:
  // the observation's instruction only
  std::vector<std::string> paraphrases;
};

}  // namespace tudp::policy
