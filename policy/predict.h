// Internal to policy/ (torch): batched action prediction of either method from encoded observations,
// shared by the policies' act(), `tudp-bench probe` and the validation figures written during training.
#pragma once

#include <torch/torch.h>

#include "policy/config.h"
#include "policy/nn.h"
#include "policy/policy.h"
#include "policy/trainer.h"

namespace tudp::policy {

struct Predicted {
  torch::Tensor y;           // [B, 9] normalised actions
  torch::Tensor grip;        // [B, 2] logits: open, ignore collisions
  torch::Tensor iterations;  // [B] int64, denoising iterations each sample used
  torch::Tensor steps;       // TUDP: [iterations run, B] the length of each sample's steps (0 once stopped)
};

// TUDP: y_0 ~ N(0, I) (or uniform in [-1, 1]), y_{t+1} = y_t - eps(x, y_t), at most `iterations`
// times; with `early` each sample stops at its first step shorter than `delta` (the batch runs until
// every sample has stopped). One draw of the start per sample from `gen`. With c.step "target" an
// iteration goes to the field's point, y_{t+1} = D(x, y_t), not at most v towards it.
// With `candidates` K > 1 each sample starts K times (K draws, one batch of queries: the fusion
// modules attend from each query alone), stops when all K have, and keeps the end point the score
// branch rates highest (its gripper logits with it); `iterations` and `steps` are the sample's
// longest candidate's. K = 1 draws and returns exactly what it did before K existed.
Predicted predict_tudp(nn::TudpNet& net, const TudpConfig& c, const nn::Encoded& e, int iterations,
                       bool early, double delta, at::Generator& gen, const torch::Device& device,
                       int candidates = 1);

// The baseline: K DDPM/DDIM steps from x_T ~ N(0, I) (ddpm.prediction decides how the network's
// output is read), the gripper heads at t = 0 on the result.
Predicted predict_ddpm(nn::DdpmNet& net, const DdpmConfig& c, const torch::Tensor& table,
                       const nn::Encoded& e, int steps, at::Generator& gen, const torch::Device& device);

// One prediction per row of `data` (observations only), `batch` rows at a time, with the trainer's
// networks in eval mode; the noise of each chunk is drawn from (seed, chunk). `load` gives the
// iterations, early termination, delta and (TUDP) candidates, as it does a loaded policy.
std::vector<PolicyOutput> predict_rows(Trainer& trainer, const PolicyConfig& c, const nn::Batch& data,
                                       const LoadOptions& load, std::uint64_t seed, int batch);

}  // namespace tudp::policy
