#include "policy/probe.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <utility>

#include "policy/data.h"
#include "policy/predict.h"
#include "policy/torch_runtime.h"
#include "policy/trainer.h"
#include "sim/angles.h"
#include "sim/error.h"
#include "sim/quantile.h"

namespace tudp::policy {

using sim::quantile;

std::vector<PolicyOutput> predict_rows(Trainer& trainer, const PolicyConfig& c, const nn::Batch& data,
                                       const LoadOptions& load, std::uint64_t seed, int batch) {
  torch::NoGradGuard no_grad;
  const torch::Device device = choose_device(c.train.device);
  const bool tudp = c.train.method == Method::kTudp;
  const int iterations =
      load.iterations > 0 ? load.iterations : (tudp ? c.tudp.iterations : c.ddpm.inference_steps);
  const bool early = load.early_termination && c.tudp.early_termination;
  const double delta = load.delta >= 0 ? load.delta : c.tudp.delta;
  if (tudp) {
    trainer.tudp_net->eval();
  } else {
    trainer.ddpm_net->eval();
  }
  const int64_t n = data.image.size(0);
  std::vector<PolicyOutput> out;
  out.reserve(static_cast<size_t>(n));
  for (int64_t first = 0, chunk = 0; first < n; first += batch, ++chunk) {
    const auto t0 = std::chrono::steady_clock::now();
    const int64_t count = std::min<int64_t>(batch, n - first);
    const nn::Batch b = data.index(torch::arange(first, first + count, torch::kLong)).to(device);
    at::Generator gen = at::detail::createCPUGenerator(
        seed_hash(Seed{seed}, "probe", {static_cast<std::uint64_t>(chunk)}).value);
    Predicted p;
    if (tudp) {
      p = predict_tudp(trainer.tudp_net, c.tudp, trainer.tudp_net->encoder(b), iterations, early, delta, gen,
                       device, load.candidates);
    } else {
      p = predict_ddpm(trainer.ddpm_net, c.ddpm, trainer.table, trainer.ddpm_net->encoder(b), iterations, gen,
                       device);
    }
    const torch::Tensor y = p.y.cpu().contiguous(), g = p.grip.cpu().contiguous(), it = p.iterations.cpu();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    for (int64_t i = 0; i < count; ++i) {
      PolicyOutput o;
      o.action = to_action(y[i].data_ptr<float>(), g[i][0].item<float>(), g[i][1].item<float>(), c.model);
      o.iterations = static_cast<int>(it[i].item<int64_t>());
      o.inference_ms = ms / static_cast<double>(count);
      out.push_back(std::move(o));
    }
  }
  return out;
}

nlohmann::json read_checkpoint_config(const std::filesystem::path& checkpoint) {
  return to_json(config_from_json(checkpoint_config(read_checkpoint_meta(checkpoint)),
                                  "checkpoint '" + checkpoint.string() + "'"));
}

std::vector<PolicyOutput> predict_samples(const std::filesystem::path& checkpoint,
                                          const std::vector<Sample>& samples, const ProbeOptions& o) {
  const nlohmann::json meta = read_checkpoint_meta(checkpoint);
  if (o.load.method) check_checkpoint_method(meta, *o.load.method, checkpoint);
  const PolicyConfig c =
      config_from_json(checkpoint_config(meta), "checkpoint '" + checkpoint.string() + "'");
  const Vocabulary vocabulary = Vocabulary::from_words(meta.at("vocabulary").get<std::vector<std::string>>());
  prepare_cpu_runtime(c.train.threads);
  Trainer trainer(c, vocabulary.size(), choose_device(c.train.device));
  trainer.load_for_inference(checkpoint);
  std::vector<const Observation*> obs;
  for (const Sample& s : samples) {
    check_observation(s.observation, c.model.cameras, c.model.image_size);
    obs.push_back(&s.observation);
  }
  if (obs.empty()) return {};
  return predict_rows(trainer, c, make_batch(obs, {}, vocabulary, c.model), o.load, o.seed,
                      std::max(1, o.batch));
}

namespace {

// keyframe_errors over the samples `keep` accepts (their places among their episodes' kept samples),
// without copying them; `caller` names the function in the error for unequal lengths
std::vector<KeyframeErrors> errors_of_kept(const std::vector<Sample>& samples,
                                           const std::vector<PolicyOutput>& predicted, ProbeGroup group,
                                           const std::function<bool(const Sample&)>& keep,
                                           const char* caller) {
  if (samples.size() != predicted.size()) {
    throw InputError(std::string(caller) + ": " + std::to_string(predicted.size()) + " predictions for " +
                     std::to_string(samples.size()) + " samples");
  }
  struct Acc {
    std::vector<double> pos, rot;
    int open = 0, collide = 0, n = 0;
    double iterations = 0;
  };
  // (task, keyframe or variation; -1 when grouped by task alone)
  std::map<std::pair<std::string, int>, Acc> by_task;
  std::map<std::pair<std::string, int>, int> seen;  // samples so far of each (task, episode)
  Acc all;
  for (size_t i = 0; i < samples.size(); ++i) {
    if (!keep(samples[i])) continue;
    const std::string& task = samples[i].observation.task;
    const int place = ++seen[{task, samples[i].episode}];
    const int index = group == ProbeGroup::kKeyframe    ? place
                      : group == ProbeGroup::kVariation ? samples[i].observation.variation
                                                        : -1;
    const sim::Action& a = predicted[i].action;
    const sim::Action& t = samples[i].target;
    const double pos = 100.0 * (a.position - t.position).norm();
    const sim::Mat3 R = a.pose().linear().transpose() * t.pose().linear();
    const double rot = sim::rad_to_deg(std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)));
    for (Acc* acc : {&by_task[{task, index}], &all}) {
      acc->pos.push_back(pos);
      acc->rot.push_back(rot);
      acc->open += a.open() == t.open() ? 1 : 0;
      acc->collide += a.ignores_collisions() == t.ignores_collisions() ? 1 : 0;
      acc->iterations += predicted[i].iterations;
      ++acc->n;
    }
  }
  auto row = [](const std::string& task, const Acc& a) {
    KeyframeErrors e;
    e.task = task;
    e.samples = a.n;
    if (a.n == 0) return e;
    e.position_median_cm = quantile(a.pos, 0.5);
    e.position_p90_cm = quantile(a.pos, 0.9);
    e.rotation_median_deg = quantile(a.rot, 0.5);
    e.open_accuracy = static_cast<double>(a.open) / a.n;
    e.collide_accuracy = static_cast<double>(a.collide) / a.n;
    e.iterations_mean = a.iterations / a.n;
    return e;
  };
  std::vector<KeyframeErrors> out;
  for (const auto& [key, acc] : by_task) {
    KeyframeErrors e = row(key.first, acc);
    (group == ProbeGroup::kKeyframe ? e.keyframe : e.variation) = key.second;  // -1 by task
    out.push_back(std::move(e));
  }
  out.push_back(row("all", all));
  return out;
}

}  // namespace

std::vector<KeyframeErrors> keyframe_errors(const std::vector<Sample>& samples,
                                            const std::vector<PolicyOutput>& predicted, ProbeGroup group) {
  return errors_of_kept(
      samples, predicted, group, [](const Sample&) { return true; }, "keyframe_errors");
}

nlohmann::json to_json(const KeyframeErrors& e) {
  return {{"samples", e.samples},
          {"position_median_cm", e.position_median_cm},
          {"position_p90_cm", e.position_p90_cm},
          {"rotation_median_deg", e.rotation_median_deg},
          {"open_accuracy", e.open_accuracy},
          {"collide_accuracy", e.collide_accuracy},
          {"iterations_mean", e.iterations_mean}};
}

KeyframeErrors keyframe_errors_from_json(const std::string& task, const nlohmann::json& j) {
  KeyframeErrors e;
  e.task = task;
  e.samples = j.value("samples", 0);
  e.position_median_cm = j.value("position_median_cm", 0.0);
  e.position_p90_cm = j.value("position_p90_cm", 0.0);
  e.rotation_median_deg = j.value("rotation_median_deg", 0.0);
  e.open_accuracy = j.value("open_accuracy", 0.0);
  e.collide_accuracy = j.value("collide_accuracy", 0.0);
  e.iterations_mean = j.value("iterations_mean", 0.0);
  return e;
}

std::vector<KeyframeErrors> start_keyframe_errors(const std::vector<Sample>& samples,
                                                  const std::vector<PolicyOutput>& predicted) {
  std::vector<KeyframeErrors> rows = errors_of_kept(
      samples, predicted, ProbeGroup::kTask, [](const Sample& s) { return at_episode_start(s.observation); },
      "start_keyframe_errors");
  if (rows.back().samples == 0) return {};  // only "all", over none
  return rows;
}

}  // namespace tudp::policy
