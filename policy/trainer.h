// Internal to policy/ (torch): one training step of either method, shared by train_policy and the
// benchmark, and the checkpoint format.
//
// A checkpoint is one LibTorch archive holding "model" (the parameters), "optimizer" (AdamW's state),
// with train.ema "average" (the parameters' moving average), and "meta" (JSON: format tag, method,
// step, the resolved config, the vocabulary, cameras and image size).
#pragma once

#include <torch/torch.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "policy/config.h"
#include "policy/nn.h"
#include "policy/vocabulary.h"

namespace tudp::policy {

inline constexpr const char* kCheckpointFormat = "tudp-bench checkpoint 1";

torch::Device choose_device(const std::string& setting);

struct StepLosses {
  double total = 0, score = 0, noise = 0, gripper = 0;
  int phase = 2;  // TUDP: 1 discrimination, 2 unified diffusion; the baseline: 0
};

class Trainer {
 public:
  Trainer(const PolicyConfig& config, int vocabulary_size, torch::Device device);
  // one optimiser step on the rows `rows` of `data` (CPU); `step` seeds the noise and sets the lr
  StepLosses step(const nn::Batch& data, const torch::Tensor& rows, int step);
  int phase1_steps() const { return phase1_; }
  // the learning rate of step `step` (TrainConfig's schedule)
  double lr_at(int step) const;

  // "model" holds the training weights and, with train.ema, "average" their average (p0, p1, ... in
  // the order of the network's parameters), which inference and probes use
  void save(const std::filesystem::path& path, int step, const Vocabulary& vocabulary) const;
  // restores the training state (the network's weights, their average and the optimizer); returns
  // the meta JSON (throws InputError naming the file)
  nlohmann::json load(const std::filesystem::path& path);
  // load, then the weights inference uses in the network: their average with train.ema
  nlohmann::json load_for_inference(const std::filesystem::path& path);
  // With train.ema, exchanges the network's weights with their average in place (a second call
  // undoes it); without it, nothing
  void swap_average();

  nn::TudpNet tudp_net{nullptr};
  nn::DdpmNet ddpm_net{nullptr};
  torch::Tensor table;  // the baseline's cumulative alphas [T, 9]

 private:
  PolicyConfig c_;
  torch::Device device_;
  std::unique_ptr<torch::optim::AdamW> opt_;
  int phase1_ = 0;
  // AdamW's state by parameter index (a checkpoint's same bytes for the same run); load also reads
  // the layout of checkpoints written before, LibTorch's Optimizer::save
  void save_optimizer(torch::serialize::OutputArchive& out) const;
  void load_optimizer(torch::serialize::InputArchive& in);
  // each method's loss of a step (filling `out`'s parts)
  torch::Tensor tudp_loss(const nn::Batch& b, int step, at::Generator& gen, StepLosses& out);
  torch::Tensor ddpm_loss(const nn::Batch& b, at::Generator& gen, StepLosses& out);
  // the anchor supervision's term (model.anchor_loss), undefined when off
  torch::Tensor anchor_term(const torch::Tensor& logits, const nn::Encoded& e, const nn::Batch& b) const;
  std::vector<torch::Tensor> params_;   // the network's
  std::vector<torch::Tensor> average_;  // their moving average (train.ema), else empty
};

// The averaged weights in the trainer's network for this object's lifetime (train.ema)
class AveragedWeights {
 public:
  explicit AveragedWeights(Trainer& t) : t_(t) { t_.swap_average(); }
  ~AveragedWeights() { t_.swap_average(); }
  AveragedWeights(const AveragedWeights&) = delete;
  AveragedWeights& operator=(const AveragedWeights&) = delete;

 private:
  Trainer& t_;
};

// Reads a checkpoint's meta without building the model; InputError naming the file when it is
// missing, truncated or foreign.
nlohmann::json read_checkpoint_meta(const std::filesystem::path& path);
// The meta record's text as JSON: an object of kCheckpointFormat with a method and a config object;
// InputError naming `source` otherwise (read_checkpoint_meta's check, apart from the archive)
nlohmann::json parse_checkpoint_meta(const std::string& text, const std::string& source);
// The resolved config a checkpoint's meta records, with what checkpoints written before a setting
// existed were trained with: tudp.field_output "direct", model.position_readout "absolute",
// model.equivariant false, ddpm.prediction "epsilon", model.rotary_wavelengths [2, 200],
// model.anchor_stride 8, model.geometry "xyz", model.history_anchors true, model.anchor_features false.
nlohmann::json checkpoint_config(const nlohmann::json& meta);
// InputError "checkpoint '<path>' is of method 'x', expected 'y'" unless the meta's method is `expected`
void check_checkpoint_method(const nlohmann::json& meta, Method expected, const std::filesystem::path& path);

// The training augmentation of TrainConfig (shift_m, yaw_deg) applied in place to a batch: per row
// one random turn about the vertical axis through the robot's base and one shift in x and y, applied
// to the points of the images, the past poses and the target; before it, the objects alone on the
// rows at an episode's start (object_yaw_deg, object_shift_m: about their centroid, the target and
// focus with them; InputError when the batch has no object masks); and proprioception noise.
void augment_batch(nn::Batch& b, const PolicyConfig& c, at::Generator& gen);

}  // namespace tudp::policy
