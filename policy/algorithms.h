// Internal to policy/ (torch): the mathematics of TUDP (TUDP.md) and of the DDPM/DDIM baseline,
// over tensors whose last dimension is the action, independent of any network (the toy problem of
// the tests uses them with small MLPs).
#pragma once

#include <torch/torch.h>

#include <functional>

#include "policy/config.h"

namespace tudp::policy::alg {

// ---- TUDP ----
// noisy training actions around y_hat [.., D] (M per row, [.., M, D]): y = y_hat + s n with s = sigma,
// or, for a near_fraction of them (the first ones of each row), s = l sqrt(2 / D): about l sqrt(2) away
// in any dimension D
torch::Tensor noisy_actions(const torch::Tensor& y_hat, int m, const TudpConfig& c, at::Generator& gen);
// phase 2's training actions for the labels y_hat [B, D] (M per row, [B, M, D]), in this order along
// each row: a field_near_fraction near the label and the rest at sigma (noisy_actions), of which the
// last field_other_fraction lie near another row's label (a random pairing of the rows, at the near
// scale; a row may draw its own) and, last of all, a start_fraction drawn from the inference start
// distribution (N(0, I), or uniform in [-1, 1] without init_normal), independent of any label
torch::Tensor field_actions(const torch::Tensor& y_hat, int m, const TudpConfig& c, at::Generator& gen);
// the conditional field: v (y - y_hat) / max(v, ||y - y_hat||), or y - y_hat without the limit
torch::Tensor conditional_field(const torch::Tensor& y, const torch::Tensor& y_hat, const TudpConfig& c);
// eps_theta from the unified branch's output `out` at y (both [.., D]), per c.field_output: "direct"
// returns out; "target" reads out as the point D the field leads to: the limited field
// v (y - D) / max(v, ||y - D||), or y - D without the velocity limit (so D = y_hat gives exactly
// conditional_field(y, y_hat))
torch::Tensor field_from_output(const torch::Tensor& y, const torch::Tensor& out, const TudpConfig& c);
// the discrimination label exp(m relu(||y - y_hat|| - l)), over the last dimension
torch::Tensor score_label(const torch::Tensor& y, const torch::Tensor& y_hat, const TudpConfig& c);
// lambda = 1 - s sgn(||y_hat - y|| - l)
torch::Tensor action_weight(const torch::Tensor& s, const torch::Tensor& y, const torch::Tensor& y_hat,
                            const TudpConfig& c);

// the per-sample score loss of logits against soft labels (L1 on the sigmoid, or BCE, per the config)
torch::Tensor score_loss(const torch::Tensor& logits, const torch::Tensor& label, const TudpConfig& c);
// d [..., D] with its position's dimensions (the first three, or all of a lower-dimensional toy action)
// times w
torch::Tensor position_weighted(const torch::Tensor& d, double w);
// the per-sample noise loss ||W (pred - target)|| (the norm, squared, or L1, per the config) over the last
// dimension, W weighting the position's dimensions by tudp.position_weight
torch::Tensor noise_loss(const torch::Tensor& pred, const torch::Tensor& target, const TudpConfig& c);

struct Denoised {
  torch::Tensor y;
  int iterations = 0;
};
// y_{t+1} = y_t - field(y_t), at most `n` times; with early termination it stops once every sample's
// step is shorter than delta. `field` maps [.., D] to [.., D].
Denoised tudp_denoise(const std::function<torch::Tensor(const torch::Tensor&)>& field, torch::Tensor y0,
                      int n, double delta, bool early);

// ---- DDPM / DDIM ----
// cumulative alphas per timestep and action dimension [T, D]: the first `position_dims` dimensions on
// the scaled-linear schedule, the rest on the squared-cosine schedule (3D Diffuser Actor's choice)
torch::Tensor alpha_bar_table(int timesteps, int dims, int position_dims);
// x_t = sqrt(abar_t) x0 + sqrt(1 - abar_t) noise; t is an int64 tensor of x0's leading shape
torch::Tensor q_sample(const torch::Tensor& x0, const torch::Tensor& t, const torch::Tensor& noise,
                       const torch::Tensor& table);
// K denoising steps from x_T: K = T runs ancestral DDPM (noise drawn from `gen`), K < T runs DDIM
// (eta = 0) on evenly spaced timesteps. `eps(x, t)` predicts the noise; x0 is clipped to [-1, 1].
torch::Tensor diffusion_sample(const std::function<torch::Tensor(const torch::Tensor&, int64_t)>& eps,
                               torch::Tensor x, int steps, const torch::Tensor& table, at::Generator& gen);

}  // namespace tudp::policy::alg
