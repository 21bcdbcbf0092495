// Internal to policy/ (torch): from plain observations and actions to tensors and back. Positions are
// normalised to [-1, 1] by the workspace bounds; rotations are the first two columns of the rotation
// matrix (6-D), turned back by Gram-Schmidt; images are area-averaged to the encoder's size.
#pragma once

#include <torch/torch.h>

#include <array>
#include <functional>
#include <vector>

#include "policy/config.h"
#include "policy/nn.h"
#include "policy/sample.h"
#include "policy/vocabulary.h"

namespace tudp::policy {

// a world position (m) in the workspace's [-1, 1] units
std::array<float, 3> normalize_position(const sim::Vec3& p_W, const ModelConfig& c);
std::array<float, 9> normalize_pose(const sim::Pose& X_WT, const ModelConfig& c);
sim::Pose denormalize_pose(const float* y, const ModelConfig& c);
// the action from a normalised pose and the gripper logits (open, ignore collisions), its position
// clamped into the training keyframes' box when c.clamp_position
sim::Action to_action(const float* y, float open_logit, float collide_logit, const ModelConfig& c);
// c with position_lo / position_hi the bounds of the samples' target positions, where c leaves them
// empty (ModelConfig::clamp_position's box); else c as it is
ModelConfig with_position_bounds(const ModelConfig& c, const std::vector<Sample>& samples);

// [C, 6, S, S] rgb and normalised xyz of an observation's cameras, in the config's camera order
void observation_image(const Observation& o, const ModelConfig& c, float* out);

// the batch of these observations (targets too when given); `row_written(i)`, when given, once row
// i's images are in the batch (a caller may then free observation i's pixels)
nn::Batch make_batch(const std::vector<const Observation*>& obs,
                     const std::vector<const sim::Action*>& targets, const Vocabulary& vocabulary,
                     const ModelConfig& c, const std::function<void(size_t)>& row_written = {});

}  // namespace tudp::policy
