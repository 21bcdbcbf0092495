// The trained policies behind policy.h: TUDP's time-unified iterative denoising and the baseline's
// DDPM/DDIM sampling, both encoding the observation once per action.
#include <chrono>

#include "policy/algorithms.h"
#include "policy/data.h"
#include "policy/policy.h"
#include "policy/predict.h"
#include "policy/torch_runtime.h"
#include "policy/trainer.h"
#include "sim/error.h"

namespace tudp::policy {
namespace {

using Clock = std::chrono::steady_clock;

class TorchPolicy : public Policy {
 public:
  TorchPolicy(PolicyConfig config, Vocabulary vocabulary, const LoadOptions& o)
      : c_(std::move(config)), vocab_(std::move(vocabulary)), device_(choose_device(c_.train.device)) {
    early_ = o.early_termination && c_.tudp.early_termination;
    if (o.delta >= 0) c_.tudp.delta = o.delta;
    if (o.tudp_step) {  // checked as any config is (a step to D needs a point to step to)
      c_.tudp.step = *o.tudp_step;
      validate(c_, std::string("the checkpoint with --tudp-step ") + to_string(*o.tudp_step));
    }
    iterations_ = o.iterations > 0
                      ? o.iterations
                      : (c_.train.method == Method::kTudp ? c_.tudp.iterations : c_.ddpm.inference_steps);
    candidates_ = o.candidates;
  }
  std::vector<std::string> cameras() const override { return c_.model.cameras; }
  int image_size() const override { return c_.model.image_size; }

 protected:
  nn::Batch batch(const Observation& o) const {
    check_observation(o, c_.model.cameras, c_.model.image_size);
    return make_batch({&o}, {}, vocab_, c_.model).to(device_);
  }
  // the action of a batch of one
  PolicyOutput output(const Predicted& p) const {
    const torch::Tensor y = p.y.reshape({-1}).cpu().contiguous(), g = p.grip.reshape({-1}).cpu();
    PolicyOutput out;
    out.action = to_action(y.data_ptr<float>(), g[0].item<float>(), g[1].item<float>(), c_.model);
    out.iterations = static_cast<int>(p.iterations[0].item<int64_t>());
    return out;
  }
  PolicyConfig c_;
  Vocabulary vocab_;
  torch::Device device_;
  bool early_ = true;
  int iterations_ = 5;
  int candidates_ = 1;  // LoadOptions::candidates
};

class TudpPolicy : public TorchPolicy {
 public:
  TudpPolicy(PolicyConfig c, Vocabulary v, const LoadOptions& o, nn::TudpNet net)
      : TorchPolicy(std::move(c), std::move(v), o), net_(std::move(net)) {
    net_->eval();
  }
  std::string name() const override { return "tudp"; }
  PolicyOutput act(const Observation& o, Seed seed) override {
    const auto t0 = Clock::now();
    torch::NoGradGuard g;
    const nn::Encoded e = net_->encoder(batch(o));
    at::Generator gen = at::detail::createCPUGenerator(seed.value);
    const Predicted p =
        predict_tudp(net_, c_.tudp, e, iterations_, early_, c_.tudp.delta, gen, device_, candidates_);
    PolicyOutput out = output(p);
    const torch::Tensor steps = p.steps.select(1, 0).cpu();
    for (int t = 0; t < out.iterations; ++t) out.steps.push_back(steps[t].item<double>());
    out.inference_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return out;
  }
  bool rates_actions() const override { return c_.tudp.action_wise; }
  std::vector<double> rate(const Observation& o, const std::vector<sim::Action>& actions) override {
    if (!rates_actions()) return Policy::rate(o, actions);
    torch::NoGradGuard g;
    const nn::Encoded e = net_->encoder(batch(o));
    const int64_t K = static_cast<int64_t>(actions.size());
    std::vector<float> ys;
    for (const sim::Action& a : actions) {
      const std::array<float, 9> v = normalize_pose(a.pose(), c_.model);
      ys.insert(ys.end(), v.begin(), v.end());
    }
    const torch::Tensor y = torch::from_blob(ys.data(), {1, K, nn::kActionDim}).to(device_);
    const torch::Tensor s = torch::sigmoid(net_->score_logits(e, y)).reshape({-1}).to(torch::kDouble).cpu();
    return std::vector<double>(s.data_ptr<double>(), s.data_ptr<double>() + K);
  }

 private:
  nn::TudpNet net_;
};

class DdpmPolicy : public TorchPolicy {
 public:
  DdpmPolicy(PolicyConfig c, Vocabulary v, const LoadOptions& o, nn::DdpmNet net)
      : TorchPolicy(std::move(c), std::move(v), o), net_(std::move(net)) {
    net_->eval();
    table_ = alg::alpha_bar_table(c_.ddpm.train_timesteps, nn::kActionDim, 3).to(device_);
  }
  std::string name() const override { return "ddpm"; }
  PolicyOutput act(const Observation& o, Seed seed) override {
    const auto t0 = Clock::now();
    torch::NoGradGuard g;
    const nn::Encoded e = net_->encoder(batch(o));
    at::Generator gen = at::detail::createCPUGenerator(seed.value);
    PolicyOutput out = output(predict_ddpm(net_, c_.ddpm, table_, e, iterations_, gen, device_));
    out.inference_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return out;
  }

 private:
  nn::DdpmNet net_;
  torch::Tensor table_;
};

}  // namespace

std::unique_ptr<Policy> load_policy(const std::filesystem::path& checkpoint, const LoadOptions& options) {
  const nlohmann::json meta = read_checkpoint_meta(checkpoint);
  if (options.method) check_checkpoint_method(meta, *options.method, checkpoint);
  PolicyConfig config = config_from_json(checkpoint_config(meta), "checkpoint '" + checkpoint.string() + "'");
  Vocabulary vocabulary = Vocabulary::from_words(meta.at("vocabulary").get<std::vector<std::string>>());
  prepare_cpu_runtime(config.train.threads);
  // the trainer builds the same network and reads the archive into it
  if (options.anchor_window) {
    config.model.anchor_window = *options.anchor_window;
    validate(config, "the checkpoint with --anchor-window " + std::to_string(*options.anchor_window));
  }
  if (options.clamp_position) config.model.clamp_position = *options.clamp_position;
  if (config.model.clamp_position && config.model.position_lo.size() != 3)
    throw InputError("checkpoint '" + checkpoint.string() +
                     "' has no training keyframes' box (model.position_lo, written by train since "
                     "model.clamp_position): its positions cannot be clamped");
  if (options.candidates < 1 || options.candidates > kMaxCandidates)
    throw InputError("candidates " + std::to_string(options.candidates) + " for checkpoint '" +
                     checkpoint.string() + "': expected 1 to " + std::to_string(kMaxCandidates));
  if (options.candidates > 1 && (config.train.method != Method::kTudp || !config.tudp.action_wise))
    throw InputError("candidates " + std::to_string(options.candidates) + ": checkpoint '" +
                     checkpoint.string() + "' has no trained score branch to choose among them (" +
                     (config.train.method != Method::kTudp
                          ? std::string("a ") + to_string(config.train.method) + " checkpoint"
                          : std::string("TUDP trained without tudp.action_wise")) +
                     "); expected a TUDP checkpoint with the action-wise score");
  Trainer trainer(config, vocabulary.size(), choose_device(config.train.device));
  trainer.load_for_inference(checkpoint);
  if (config.train.method == Method::kTudp)
    return std::make_unique<TudpPolicy>(config, vocabulary, options, trainer.tudp_net);
  return std::make_unique<DdpmPolicy>(config, vocabulary, options, trainer.ddpm_net);
}

}  // namespace tudp::policy
