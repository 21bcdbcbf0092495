// `tudp-bench probe`: a checkpoint's keyframe errors on a dataset split, per task, with no simulator.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/observations.h"
#include "policy/methods.h"
#include "policy/probe.h"
#include "policy/train.h"
#include "sim/angles.h"
#include "sim/error.h"
#include "tasks/registry.h"
#include "tools/commands.h"

namespace tudp::tools {
namespace {

struct ProbeArgs {
  std::string checkpoint, data, tasks, method, by = "task";
  int iterations = 0, episodes = -1, batch = 32;
  std::uint64_t seed = 0;
  bool no_early = false, as_json = false, per_sample = false;
};

int run_probe(const ProbeArgs& a) {
  eval::SampleOptions so = checkpoint_samples(a.checkpoint, a.tasks);
  so.max_episodes = a.episodes;
  int episodes = 0;
  const auto samples = eval::load_training_samples(a.data, so, &episodes);
  policy::ProbeOptions o;
  o.load.iterations = a.iterations;
  if (!a.method.empty()) o.load.method = policy::parse_method(a.method);
  o.load.early_termination = !a.no_early;
  o.seed = a.seed;
  o.batch = a.batch;
  const auto predicted = policy::predict_samples(a.checkpoint, samples, o);
  const policy::ProbeGroup group = policy::parse_probe_group(a.by);
  const auto errors = policy::keyframe_errors(samples, predicted, group);
  if (a.per_sample && !a.as_json) {
    std::printf("%-24s %7s %9s %5s %22s %22s %8s %8s %5s\n", "task", "episode", "variation", "open",
                "target (m)", "predicted (m)", "err cm", "rot deg", "iters");
    for (size_t i = 0; i < samples.size(); ++i) {
      const auto& t = samples[i].target;
      const auto& p = predicted[i].action;
      const sim::Mat3 R = p.pose().linear().transpose() * t.pose().linear();
      const double rot = sim::rad_to_deg(std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)));
      std::printf("%-24s %7d %9d %2d/%-2d (%6.3f %6.3f %6.3f) (%6.3f %6.3f %6.3f) %8.2f %8.1f %5d\n",
                  samples[i].observation.task.c_str(), samples[i].episode, samples[i].observation.variation,
                  t.open() ? 1 : 0, p.open() ? 1 : 0, t.position.x(), t.position.y(), t.position.z(),
                  p.position.x(), p.position.y(), p.position.z(), 100.0 * (p.position - t.position).norm(),
                  rot, predicted[i].iterations);
    }
  }
  if (a.as_json) {
    nlohmann::json j = {{"checkpoint", a.checkpoint},
                        {"data", a.data},
                        {"episodes", episodes},
                        {"by", a.by},
                        {"tasks", nlohmann::json::array()}};
    for (const auto& e : errors) {
      nlohmann::json t = policy::to_json(e);
      t["task"] = e.task;
      if (e.keyframe >= 0) t["keyframe"] = e.keyframe;
      if (e.variation >= 0) t["variation"] = e.variation;
      j["tasks"].push_back(std::move(t));
    }
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << samples.size() << " samples from " << episodes << " episodes of " << a.data << "\n";
  // the default table as it always was; grouped, a column for the keyframe or variation after the task
  const bool grouped = group != policy::ProbeGroup::kTask;
  char head[16] = "";
  if (grouped) std::snprintf(head, sizeof head, " %9s", a.by.c_str());
  std::printf("%-30s%s %7s %10s %10s %9s %7s %8s %6s\n", "task", head, "samples", "pos med cm", "pos p90 cm",
              "rot deg", "open", "collide", "iters");
  for (const auto& e : errors) {
    const int index = std::max(e.keyframe, e.variation);
    char which[16] = "";
    if (grouped) std::snprintf(which, sizeof which, " %9s", index >= 0 ? std::to_string(index).c_str() : "");
    std::printf("%-30s%s %7d %10.2f %10.2f %9.1f %7.2f %8.2f %6.1f\n", e.task.c_str(), which, e.samples,
                e.position_median_cm, e.position_p90_cm, e.rotation_median_deg, e.open_accuracy,
                e.collide_accuracy, e.iterations_mean);
  }
  return 0;
}

}  // namespace

void add_probe_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "probe", "a checkpoint's keyframe errors on a dataset split (position, rotation, gripper, iterations)");
  auto a = std::make_shared<ProbeArgs>();
  cmd->add_option("--checkpoint", a->checkpoint, "a checkpoint of tudp-bench train")->required();
  cmd->add_option("--data", a->data, "a dataset (tudp-bench demos --out), e.g. of the val split")->required();
  cmd->add_option("--tasks", a->tasks, "a,b or all (default: every task in the dataset)");
  cmd->add_option("--method", a->method, "refuse a checkpoint of another method")
      ->check(CLI::IsMember(name_list(policy::kMethodNames)));
  cmd->add_option("--iterations", a->iterations, "denoising iterations (default: the checkpoint's)")
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("--no-early-termination", a->no_early, "TUDP: always run N iterations");
  cmd->add_option("--episodes", a->episodes, "at most this many episodes per task")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--seed", a->seed, "draws the denoising noise");
  cmd->add_option("--batch", a->batch, "observations predicted at once")->check(CLI::Range(1, 4096));
  cmd->add_option("--by", a->by,
                  "a row per task (default), per task and keyframe (1 = the episode's first action), or per "
                  "task and variation")
      ->check(CLI::IsMember(name_list(policy::kProbeGroupNames)));
  cmd->add_flag("--json", a->as_json, "print one JSON object");
  cmd->add_flag("--samples", a->per_sample, "also print every sample: target, prediction, errors");
  cmd->callback([&action, a] { action = [a] { return run_probe(*a); }; });
}

}  // namespace tudp::tools
