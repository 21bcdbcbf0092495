// `bench policy`: the time of a training step and of one action at each iteration count, on
// synthetic observations of the configured shapes (the speed does not depend on the pixels).
#include <torch/csrc/autograd/profiler_legacy.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>

#include "policy/data.h"
#include "policy/torch_runtime.h"
#include "policy/train.h"
#include "policy/trainer.h"

namespace tudp::policy {
namespace {

using Clock = std::chrono::steady_clock;

Observation synthetic_observation(const ModelConfig& c, Rng& rng) {
  Observation o;
  const size_t px = static_cast<size_t>(c.image_size) * static_cast<size_t>(c.image_size);
  for (const auto& name : c.cameras) {
    CameraObservation cam;
    cam.name = name;
    cam.size = c.image_size;
    cam.rgb.resize(3 * px);
    cam.depth.resize(px);
    cam.points_W.resize(3 * px);
    for (auto& v : cam.rgb) v = static_cast<std::uint8_t>(rng.below(256));
    for (size_t i = 0; i < px; ++i) {
      cam.depth[i] = static_cast<float>(rng.uniform(0.5, 2.0));
      for (int k = 0; k < 3; ++k)
        cam.points_W[3 * i + static_cast<size_t>(k)] = static_cast<float>(rng.uniform(-0.3, 1.2));
    }
    o.cameras.push_back(std::move(cam));
  }
  o.gripper_history = {sim::make_pose(sim::Vec3(0.2, 0, 1.2))};
  o.instruction = "open the top drawer";
  return o;
}

// Each operation's self time over the events of a legacy profile: a range's time less that of the
// ranges opened inside it, per thread (the backward pass of CPU tensors runs on the caller's)
std::vector<OpTime> self_times(const torch::autograd::profiler::thread_event_lists& lists, int steps,
                               double& top_level_ms) {
  namespace prof = torch::autograd::profiler;
  std::map<std::string, OpTime> by_name;
  double top_us = 0;
  for (const auto& list : lists) {
    struct Open {
      const prof::LegacyEvent* event;
      double inner_us;
    };
    std::vector<Open> open;
    for (const auto& e : list) {
      if (e.kind() == prof::EventKind::PushRange) {
        open.push_back({&e, 0.0});
      } else if (e.kind() == prof::EventKind::PopRange && !open.empty()) {
        const Open o = open.back();
        open.pop_back();
        const double us = o.event->cpuElapsedUs(e);
        OpTime& t = by_name[o.event->name()];
        t.ms_per_step += (us - o.inner_us) / 1000.0 / steps;
        t.calls_per_step += 1.0 / steps;
        if (open.empty()) {
          top_us += us;
        } else {
          open.back().inner_us += us;
        }
      }
    }
  }
  top_level_ms = top_us / 1000.0 / steps;
  std::vector<OpTime> out;
  for (auto& [name, t] : by_name) {
    t.name = name;
    out.push_back(t);
  }
  std::sort(out.begin(), out.end(), [](const OpTime& a, const OpTime& b) {
    return a.ms_per_step != b.ms_per_step ? a.ms_per_step > b.ms_per_step : a.name < b.name;
  });
  return out;
}

}  // namespace

PolicyTimings time_policy(const PolicyConfig& config, const std::vector<int>& iterations, int repeats,
                          bool profile) {
  prepare_cpu_runtime(config.train.threads);
  const torch::Device device = choose_device(config.train.device);
  const Vocabulary vocab({"open the top drawer"});
  Rng rng(Seed{config.train.seed});
  std::vector<Observation> obs;
  std::vector<sim::Action> targets;
  for (int i = 0; i < config.train.batch; ++i) {
    obs.push_back(synthetic_observation(config.model, rng));
    targets.push_back(sim::Action::from_pose(sim::make_pose(sim::Vec3(0.2, 0.1, 0.9)), true, false));
  }
  std::vector<const Observation*> op;
  std::vector<const sim::Action*> tp;
  for (int i = 0; i < config.train.batch; ++i) {
    op.push_back(&obs[static_cast<size_t>(i)]);
    tp.push_back(&targets[static_cast<size_t>(i)]);
  }
  const nn::Batch data = make_batch(op, tp, vocab, config.model);
  PolicyConfig c = config;
  c.tudp.phase1_fraction = 0.0;  // time the unified-diffusion step (phase 2: both branches run)
  // synthetic observations carry no object masks, so a config's turn of the task's objects
  // (train.object_yaw_deg, object_shift_m) is left out of the timed step (PolicyTimings::objects_untimed)
  c.train.object_yaw_deg = 0.0;
  c.train.object_shift_m = 0.0;
  Trainer trainer(c, vocab.size(), device);
  const torch::Tensor rows = torch::arange(config.train.batch, torch::kLong);
  PolicyTimings t;
  t.objects_untimed = config.train.turns_objects();
  trainer.step(data, rows, 0);  // warm up
  const auto t0 = Clock::now();
  for (int r = 0; r < repeats; ++r) trainer.step(data, rows, r + 1);
  t.train_step_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count() / repeats;
  if (profile) {
    namespace prof = torch::autograd::profiler;
    prof::enableProfilerLegacy(prof::ProfilerConfig(prof::ProfilerState::CPU, false, false));
    for (int r = 0; r < repeats; ++r) trainer.step(data, rows, repeats + r + 1);
    t.profile = self_times(prof::disableProfilerLegacy(), repeats, t.profiled_step_ms);
  }

  // inference through the real path: a checkpoint loaded by load_policy
  const std::filesystem::path ckpt =
      std::filesystem::temp_directory_path() / ("tudp_bench_policy_" + std::to_string(getpid()) + ".ckpt");
  trainer.save(ckpt, 1, vocab);
  for (int n : iterations) {
    LoadOptions lo;
    lo.iterations = n;
    lo.early_termination = false;  // exactly n iterations
    auto p = load_policy(ckpt, lo);
    p->act(obs[0], Seed{1});
    double ms = 0;
    for (int r = 0; r < repeats; ++r) ms += p->act(obs[0], Seed{static_cast<std::uint64_t>(r)}).inference_ms;
    t.infer_ms.emplace_back(n, ms / repeats);
  }
  std::filesystem::remove(ckpt);
  return t;
}

}  // namespace tudp::policy
