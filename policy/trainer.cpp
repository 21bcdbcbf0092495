#include "policy/trainer.h"

#include <cmath>
#include <fstream>

#include "policy/algorithms.h"
#include "sim/error.h"

namespace tudp::policy {
namespace fs = std::filesystem;
using nlohmann::json;

torch::Device choose_device(const std::string& setting) {
  if (setting == "cpu") return torch::kCPU;
  if (setting == "cuda") {
    if (!torch::cuda::is_available())
      throw InputError("train.device is cuda but this LibTorch sees no CUDA device");
    return torch::kCUDA;
  }
  return torch::cuda::is_available() ? torch::Device(torch::kCUDA) : torch::Device(torch::kCPU);
}

Trainer::Trainer(const PolicyConfig& config, int vocabulary_size, torch::Device device)
    : c_(config), device_(device) {
  torch::manual_seed(config.train.seed);
  std::vector<torch::Tensor> params;
  if (config.train.method == "tudp") {
    tudp_net = nn::TudpNet(config.model, vocabulary_size);
    tudp_net->to(device);
    params = tudp_net->parameters();
    phase1_ = config.tudp.action_wise
                  ? static_cast<int>(std::lround(config.tudp.phase1_fraction * config.train.steps))
                  : 0;
  } else {
    ddpm_net = nn::DdpmNet(config.model, vocabulary_size);
    ddpm_net->to(device);
    params = ddpm_net->parameters();
    table = alg::alpha_bar_table(config.ddpm.train_timesteps, nn::kActionDim, 3).to(device);
  }
  opt_ = std::make_unique<torch::optim::AdamW>(
      params, torch::optim::AdamWOptions(config.train.lr).weight_decay(config.train.weight_decay));
}

StepLosses Trainer::step(const nn::Batch& data, const torch::Tensor& rows, int step) {
  // cosine decay of the learning rate over the run
  const double lr = c_.train.lr * 0.5 * (1.0 + std::cos(M_PI * step / std::max(1, c_.train.steps)));
  for (auto& group : opt_->param_groups()) static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
  at::Generator gen = at::detail::createCPUGenerator(
      seed_hash(Seed{c_.train.seed}, "noise", {static_cast<std::uint64_t>(step)}).value);
  const nn::Batch b = data.index(rows).to(device_);
  const torch::Tensor open = b.open.unsqueeze(1), collide = b.collide.unsqueeze(1);
  StepLosses out;
  torch::Tensor loss;
  if (tudp_net) {
    tudp_net->train();
    const TudpConfig& t = c_.tudp;
    const int M = t.noisy_per_observation;
    const bool phase1 = step < phase1_;
    out.phase = phase1 ? 1 : 2;
    nn::Encoded e;
    if (!phase1 && !t.finetune_encoder && t.action_wise) {
      torch::NoGradGuard g;
      e = tudp_net->encoder(b);
    } else {
      e = tudp_net->encoder(b);
    }
    if (phase1) {
      const torch::Tensor y = alg::noisy_actions(b.target.cpu(), M, t, gen).to(device_);
      const torch::Tensor y_hat = b.target.unsqueeze(1).expand_as(y);
      loss = alg::score_loss(tudp_net->score_logits(e, y), alg::score_label(y, y_hat, t), t).mean();
      out.score = loss.item<double>();
    } else {
      TudpConfig plain = t;  // phase 2's share of near samples
      plain.near_fraction = t.field_near_fraction;
      const torch::Tensor y = alg::noisy_actions(b.target.cpu(), M, plain, gen).to(device_);
      const torch::Tensor y_hat = b.target.unsqueeze(1).expand_as(y);
      torch::Tensor lambda = torch::ones(y.sizes().slice(0, 2), y.options());
      if (t.action_wise) {
        torch::NoGradGuard g;
        lambda = alg::action_weight(torch::sigmoid(tudp_net->score_logits(e, y)), y, y_hat, t);
      }
      const auto [raw, grip] = tudp_net->field(e, y);
      const torch::Tensor eps = alg::field_from_output(y, raw, t);
      const torch::Tensor noise =
          alg::noise_loss(eps, lambda.unsqueeze(-1) * alg::conditional_field(y, y_hat, t), t).mean();
      const torch::Tensor g =
          torch::binary_cross_entropy_with_logits(grip.select(2, 0), open.expand_as(grip.select(2, 0))) +
          torch::binary_cross_entropy_with_logits(grip.select(2, 1), collide.expand_as(grip.select(2, 1)));
      loss = noise + t.w_open * g;
      out.noise = noise.item<double>();
      out.gripper = g.item<double>();
    }
  } else {
    ddpm_net->train();
    const DdpmConfig& d = c_.ddpm;
    const int M = d.noisy_per_observation;
    const int64_t B = b.target.size(0);
    out.phase = 0;
    const nn::Encoded e = ddpm_net->encoder(b);
    const torch::Tensor ts = torch::randint(0, d.train_timesteps, {B, M}, gen, torch::kLong).to(device_);
    const torch::Tensor n = torch::randn({B, M, nn::kActionDim}, gen).to(device_);
    const torch::Tensor x0 = b.target.unsqueeze(1).expand({B, M, nn::kActionDim});
    const torch::Tensor xt = alg::q_sample(x0, ts, n, table);
    const auto [eps, grip] = ddpm_net->forward(e, xt, ts);
    const torch::Tensor pos = (eps.narrow(2, 0, 3) - n.narrow(2, 0, 3)).abs().mean();
    const torch::Tensor rot = (eps.narrow(2, 3, 6) - n.narrow(2, 3, 6)).abs().mean();
    const torch::Tensor g =
        torch::binary_cross_entropy_with_logits(grip.select(2, 0), open.expand_as(grip.select(2, 0))) +
        torch::binary_cross_entropy_with_logits(grip.select(2, 1), collide.expand_as(grip.select(2, 1)));
    const torch::Tensor noise = d.position_weight * pos + d.rotation_weight * rot;
    loss = noise + d.w_open * g;
    out.noise = noise.item<double>();
    out.gripper = g.item<double>();
  }
  // gradients are dropped, not zeroed: a frozen branch (the score branch in phase 2) must not move by
  // the optimiser's momentum or weight decay, and a resumed run must see the same as an unbroken one
  for (auto& group : opt_->param_groups()) {
    for (auto& p : group.params()) p.mutable_grad() = torch::Tensor();
  }
  loss.backward();
  opt_->step();
  out.total = loss.item<double>();
  return out;
}

void Trainer::save(const fs::path& path, int step, const Vocabulary& vocabulary) const {
  torch::serialize::OutputArchive archive, model, optim;
  if (tudp_net) {
    tudp_net->save(model);
  } else {
    ddpm_net->save(model);
  }
  opt_->save(optim);
  archive.write("model", model);
  archive.write("optimizer", optim);
  const json meta = {{"format", kCheckpointFormat},
                     {"method", c_.train.method},
                     {"step", step},
                     {"config", to_json(c_)},
                     {"vocabulary", vocabulary.words()}};
  archive.write("meta", c10::IValue(meta.dump()));
  // written beside and renamed into place: a killed run never leaves a half checkpoint
  const fs::path tmp = path.string() + ".tmp";
  archive.save_to(tmp.string());
  fs::rename(tmp, path);
}

json read_checkpoint_meta(const fs::path& path) {
  if (!fs::exists(path)) throw InputError("checkpoint '" + path.string() + "' does not exist");
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path.string());
  } catch (const c10::Error&) {
    throw InputError("checkpoint '" + path.string() + "' is truncated or not a LibTorch archive");
  }
  c10::IValue meta;
  if (!archive.try_read("meta", meta) || !meta.isString()) {
    throw InputError("'" + path.string() + "' is not a tudp-bench checkpoint (no meta record)");
  }
  json j;
  try {
    j = json::parse(meta.toStringRef());
  } catch (const json::exception&) {
    throw InputError("checkpoint '" + path.string() + "' has a corrupt meta record");
  }
  if (j.value("format", "") != kCheckpointFormat) {
    throw InputError("'" + path.string() + "' is a checkpoint of format '" + j.value("format", "?") +
                     "', expected '" + kCheckpointFormat + "'");
  }
  return j;
}

json checkpoint_config(const json& meta) {
  json c = meta.at("config");
  if (c.contains("tudp") && c["tudp"].is_object() && !c["tudp"].contains("field_output")) {
    c["tudp"]["field_output"] = "direct";
  }
  return c;
}

json Trainer::load(const fs::path& path) {
  const json meta = read_checkpoint_meta(path);
  if (meta.value("method", "") != c_.train.method) {
    throw InputError("checkpoint '" + path.string() + "' is of method '" + meta.value("method", "?") +
                     "', expected '" + c_.train.method + "'");
  }
  // the same weights read through another output layer would be another policy
  const std::string output = checkpoint_config(meta).value("/tudp/field_output"_json_pointer, "direct");
  if (c_.train.method == "tudp" && output != c_.tudp.field_output) {
    throw InputError("checkpoint '" + path.string() + "' was trained with tudp.field_output '" + output +
                     "', expected '" + c_.tudp.field_output + "'");
  }
  torch::serialize::InputArchive archive, model, optim;
  archive.load_from(path.string(), device_);
  archive.read("model", model);
  archive.read("optimizer", optim);
  try {
    if (tudp_net) {
      tudp_net->load(model);
    } else {
      ddpm_net->load(model);
    }
    opt_->load(optim);
  } catch (const c10::Error& e) {
    throw InputError("checkpoint '" + path.string() +
                     "' does not fit this model's config: " + e.what_without_backtrace());
  }
  return meta;
}

}  // namespace tudp::policy
