// `tudp-bench train`: TUDP or the baseline on a dataset of demos; `tudp-bench bench policy`: training
// step and inference times.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "eval/curves.h"
#include "eval/machine.h"
#include "eval/observations.h"
#include "policy/config.h"
#include "policy/methods.h"
#include "policy/train.h"
#include "sim/error.h"
#include "tasks/registry.h"
#include "tools/commands.h"

namespace tudp::tools {
namespace {
namespace fs = std::filesystem;

struct TrainArgs {
  std::string data, val, out, method = "tudp", config, tasks;
  int steps = 0, probe_every = -1;
  bool resume = false, quiet = false;
};

std::vector<std::string> names(const std::string& list) {
  std::vector<std::string> out;
  if (list.empty()) return out;
  for (const tasks::Task* t : tasks::select_tasks(list)) out.push_back(t->name());
  return out;
}

int run_train(const TrainArgs& a) {
  policy::PolicyConfig c = a.config.empty() ? policy::PolicyConfig{} : policy::load_config_file(a.config);
  c.train.method = policy::parse_method(a.method);
  if (a.steps > 0) c.train.steps = a.steps;
  if (a.probe_every >= 0) c.train.probe_every = a.probe_every;
  policy::validate(c, "the training config");
  const eval::SampleOptions so = eval::training_sample_options(c, names(a.tasks), panda_urdf());
  int episodes = 0;
  auto samples = eval::load_training_samples(a.data, so, &episodes);
  std::cout << "training " << policy::to_string(c.train.method) << " on " << samples.size()
            << " samples from " << episodes << " episodes of " << a.data << "\n";
  policy::TrainOptions o;
  o.out = a.out;
  o.resume = a.resume;
  o.progress = !a.quiet;
  if (!a.val.empty()) {
    o.validation = eval::load_training_samples(a.val, so, &episodes);
    std::cout << "validating on " << o.validation.size() << " samples from " << episodes << " episodes of "
              << a.val << (c.train.probe_every > 0 ? "" : " (train.probe_every is 0: never)") << "\n";
  }
  // the samples go, once they are the training's tensors
  const policy::TrainReport r = policy::train_policy(std::move(samples), eval::task_vocabulary(), c, o);
  std::cout << r.steps << " steps in " << r.wall_s << " s (" << r.ms_per_step << " ms/step on " << r.device
            << "); loss " << r.first_loss << " -> " << r.last_loss << "; checkpoint " << r.checkpoint.string()
            << "\n";
  eval::write_training_plots(a.out);
  if (!r.train_errors.empty()) {
    std::cout << "median keyframe error: train " << r.train_errors.back().position_median_cm << " cm";
    if (!r.validation_errors.empty())
      std::cout << ", val " << r.validation_errors.back().position_median_cm << " cm";
    std::cout << " (" << (fs::path(a.out) / "probe.csv").string() << ")\n";
  }
  if (!r.train_first_errors.empty()) {
    std::cout << "median first keyframe error (episode starts): train "
              << r.train_first_errors.back().position_median_cm << " cm";
    if (!r.validation_first_errors.empty())
      std::cout << ", val " << r.validation_first_errors.back().position_median_cm << " cm";
    std::cout << "\n";
  }
  return 0;
}

int run_bench_policy(bool as_json, const std::string& config, bool profile) {
  policy::PolicyConfig c = config.empty() ? policy::PolicyConfig{} : policy::load_config_file(config);
  const std::vector<int> ns = {1, 2, 5, 10, 25, 100};
  nlohmann::json j = {{"benchmark", "policy"},
                      {"batch", c.train.batch},
                      {"cameras", c.model.cameras.size()},
                      {"image_size", c.model.image_size},
                      {"encoder_size", c.model.encoder_size},
                      {"width", c.model.width},
                      {"config", config.empty() ? nlohmann::json("defaults") : nlohmann::json(config)},
                      {"model", policy::to_json(c)["model"]}};
  for (const policy::Method m : {policy::Method::kTudp, policy::Method::kDdpm}) {
    c.train.method = m;
    const std::string method = policy::to_string(m);
    const policy::PolicyTimings t = policy::time_policy(c, ns, 5, profile);
    j["train_step_ms_" + method] = t.train_step_ms;
    if (t.objects_untimed) j["objects_untimed"] = true;
    for (const auto& [n, ms] : t.infer_ms) j["infer_ms_" + method + "_" + std::to_string(n)] = ms;
    if (profile) {
      nlohmann::json ops = nlohmann::json::array();
      for (const policy::OpTime& o : t.profile)
        ops.push_back({{"op", o.name}, {"ms_per_step", o.ms_per_step}, {"calls_per_step", o.calls_per_step}});
      j["profile_" + method] = {{"profiled_step_ms", t.profiled_step_ms}, {"ops", ops}};
    }
  }
  const eval::Machine m = eval::describe_machine();
  j["machine"] = {{"cpu", m.cpu}, {"cores", m.cores}, {"memory_gib", m.memory_gib}, {"os", m.os}};
  if (as_json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "train step (batch " << c.train.batch << "): tudp " << j["train_step_ms_tudp"]
              << " ms, ddpm " << j["train_step_ms_ddpm"] << " ms";
    if (j.contains("objects_untimed"))
      std::cout << " (without the config's turn of the task's objects: synthetic observations have no object "
                   "masks)";
    std::cout << "\n";
    for (int n : ns) {
      std::cout << "  N = " << n << ": tudp " << j["infer_ms_tudp_" + std::to_string(n)] << " ms, ddpm "
                << j["infer_ms_ddpm_" + std::to_string(n)] << " ms\n";
    }
    for (const char* method : {"tudp", "ddpm"}) {
      if (!j.contains(std::string("profile_") + method)) continue;
      const nlohmann::json& p = j[std::string("profile_") + method];
      const double total = p["profiled_step_ms"].get<double>();
      std::cout << method << " training step profiled: " << total
                << " ms (the profiler's cost per call included); self time by operation:\n";
      const size_t shown = std::min<size_t>(15, p["ops"].size());
      for (size_t i = 0; i < shown; ++i) {
        const nlohmann::json& o = p["ops"][i];
        const double ms = o["ms_per_step"].get<double>();
        char line[96];
        std::snprintf(line, sizeof line, "  %8.2f ms %5.1f %%  %6.0f calls  ", ms,
                      total > 0 ? 100.0 * ms / total : 0.0, o["calls_per_step"].get<double>());
        std::cout << line << o["op"].get<std::string>() << "\n";
      }
    }
  }
  return 0;
}

}  // namespace

void add_train_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("train", "train TUDP or the time-varying diffusion baseline on a dataset");
  auto a = std::make_shared<TrainArgs>();
  cmd->add_option("--data", a->data, "dataset folder (tudp-bench demos --out)")->required();
  cmd->add_option("--method", a->method, "tudp or ddpm")
      ->check(CLI::IsMember(name_list(policy::kMethodNames)));
  cmd->add_option("--config", a->config, "a YAML file over the default settings");
  cmd->add_option("--steps", a->steps, "training steps (overrides the config)")
      ->check(CLI::Range(1, 100000000));
  cmd->add_option("--tasks", a->tasks, "a,b or all (default: every task in the dataset)");
  cmd->add_option("--out", a->out, "run folder: checkpoints, curve.csv, config.json")->required();
  cmd->add_flag("--resume", a->resume, "continue from OUT/last.ckpt");
  cmd->add_flag("--quiet", a->quiet, "no progress on stderr");
  cmd->add_option("--val", a->val,
                  "a dataset of the val split whose keyframe errors are written to probe.csv");
  cmd->add_option("--probe-every", a->probe_every,
                  "probe the training and val samples every K steps (train.probe_every)")
      ->check(CLI::Range(0, 100000000));
  cmd->callback([&action, a] { action = [a] { return run_train(*a); }; });
}

void add_bench_policy(CLI::App* bench, Action& action) {
  auto* cmd = bench->add_subcommand("policy", "training step and inference times of TUDP and the baseline");
  auto as_json = std::make_shared<bool>(false);
  auto config = std::make_shared<std::string>();
  auto profile = std::make_shared<bool>(false);
  cmd->add_flag("--json", *as_json, "print one JSON object");
  cmd->add_flag("--profile", *profile,
                "also each operation's self time in a training step (LibTorch's profiler), largest first");
  cmd->add_option("--config", *config,
                  "a YAML file over the default settings (model sizes and readout, batch, M)");
  cmd->callback([&action, as_json, config, profile] {
    action = [as_json, config, profile] { return run_bench_policy(*as_json, *config, *profile); };
  });
}

}  // namespace tudp::tools
