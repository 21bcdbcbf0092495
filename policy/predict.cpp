#include "policy/predict.h"

#include "policy/algorithms.h"

namespace tudp::policy {

Predicted predict_tudp(nn::TudpNet& net, const TudpConfig& c, const nn::Encoded& e, int iterations,
                       bool early, double delta, at::Generator& gen, const torch::Device& device,
                       int candidates) {
  const bool target_step = c.step == TudpStep::kTarget;
  const int64_t B = e.scene.size(0), K = candidates;
  torch::Tensor y = c.init_normal ? torch::randn({B, K, nn::kActionDim}, gen)
                                  : torch::rand({B, K, nn::kActionDim}, gen) * 2 - 1;
  y = y.to(device);
  torch::Tensor active = torch::ones({B}, torch::TensorOptions().dtype(torch::kBool).device(device));
  torch::Tensor used = torch::zeros({B}, torch::TensorOptions().dtype(torch::kLong).device(device));
  torch::Tensor grip;
  std::vector<torch::Tensor> steps;
  for (int t = 0; t < iterations; ++t) {
    auto [out, g] = net->field(e, y);
    // target_step: the whole way to the field's point D(y) (= out) at once
    const torch::Tensor eps = target_step ? y - out : alg::field_from_output(y, out, c);
    const torch::Tensor on = active.view({B, 1, 1});
    // a stopped sample keeps its action and its gripper logits
    y = torch::where(on, c.clip_sample ? torch::clamp(y - eps, -1.0, 1.0) : y - eps, y);
    grip = grip.defined() ? torch::where(on, g, grip) : g;
    // a sample's step: its candidates' longest
    const torch::Tensor step =
        torch::where(active, std::get<0>(eps.norm(2, -1).max(1)), torch::zeros({B}, y.options()));
    steps.push_back(step);
    used = used + active.to(torch::kLong);
    if (early) {
      active = active & step.ge(delta);
      if (!active.any().item<bool>()) break;
    }
  }
  if (K > 1) {
    // the candidate the score branch rates highest, per sample
    const torch::Tensor best = net->score_logits(e, y).argmax(1);  // [B]
    const torch::Tensor rows = torch::arange(B, best.options());
    y = y.index({rows, best}).unsqueeze(1);
    grip = grip.index({rows, best}).unsqueeze(1);
  }
  return {y.squeeze(1), grip.squeeze(1), used, torch::stack(steps)};
}

Predicted predict_ddpm(nn::DdpmNet& net, const DdpmConfig& c, const torch::Tensor& table,
                       const nn::Encoded& e, int steps, at::Generator& gen, const torch::Device& device) {
  const int64_t B = e.scene.size(0);
  const torch::Tensor xT = torch::randn({B, 1, nn::kActionDim}, gen).to(device);
  const auto long_opts = torch::TensorOptions().dtype(torch::kLong).device(device);
  auto eps = [&](const torch::Tensor& x, int64_t t) {
    const torch::Tensor out = net->forward(e, x, torch::full({B, 1}, t, long_opts)).first;
    if (c.prediction != "sample") return out;
    // the noise that takes the predicted x0 to x_t
    const torch::Tensor ab = table[t];
    return (x - torch::sqrt(ab) * out) / torch::sqrt(1.0 - ab);
  };
  const int k = std::min(steps, c.train_timesteps);
  const torch::Tensor x = alg::diffusion_sample(eps, xT, k, table, gen);
  const torch::Tensor grip = net->forward(e, x, torch::zeros({B, 1}, long_opts)).second;
  return {x.squeeze(1), grip.squeeze(1), torch::full({B}, k, long_opts), torch::Tensor()};
}

}  // namespace tudp::policy
