// `tudp-bench eval`: rollouts of a checkpoint, the scripted expert or random poses on the test split,
// one record per episode in RUN/episodes.jsonl (resumable).
#include <iostream>

#include "eval/rollout.h"
#include "sim/error.h"
#include "tasks/registry.h"
#include "tools/commands.h"

namespace tudp::tools {
namespace {

struct EvalArgs {
  std::string checkpoint, policy, tasks = "all", setting = "multi", out, label, group;
  int episodes = 25, repeats = 1, iterations = 0, workers = 1, max_steps = 25;
  std::uint64_t seed = 0;
  bool no_early_termination = false;
};

int run_eval(const EvalArgs& a) {
  if (a.checkpoint.empty() == a.policy.empty())
    throw InputError("give exactly one of --checkpoint F and --policy oracle|random");
  eval::EvalOptions o;
  o.policy = a.checkpoint.empty() ? a.policy : a.checkpoint;
  for (const tasks::Task* t : tasks::select_tasks(a.tasks)) {
    if (a.setting == "single" && !t->single_view()) {
      if (a.tasks == "all") continue;  // the single-view setting has its 10 tasks
      throw InputError("task '" + t->name() + "' is not in the single-view setting");
    }
    o.tasks.push_back(t->name());
  }
  o.setting = a.setting;
  o.episodes = a.episodes;
  o.repeats = a.repeats;
  o.iterations = a.iterations;
  o.early_termination = !a.no_early_termination;
  o.workers = a.workers;
  o.max_steps = a.max_steps;
  o.base_seed = Seed{a.seed};
  o.out = a.out;
  o.urdf = assets_dir() / "panda" / "panda.urdf";
  o.label = a.label;
  o.group = a.group;
  if (a.iterations > 0) o.params["iterations"] = a.iterations;
  const eval::EvalSummary s = eval::run_evaluation(o);
  std::cout << s.episodes << " episodes recorded (" << s.recorded_before << " were already), success "
            << (s.episodes > 0 ? 100.0 * s.successes / s.episodes : 0.0) << " %, " << s.episodes_per_min
            << " episodes/min, in " << a.out << "/episodes.jsonl\n";
  return 0;
}

}  // namespace

void add_eval_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "eval", "evaluate a checkpoint, the scripted expert or random poses on the test split");
  auto a = std::make_shared<EvalArgs>();
  cmd->add_option("--checkpoint", a->checkpoint, "a checkpoint written by train");
  cmd->add_option("--policy", a->policy, "oracle or random")->check(CLI::IsMember({"oracle", "random"}));
  cmd->add_option("--tasks", a->tasks, "a,b or all");
  cmd->add_option("--setting", a->setting, "multi (4 cameras) or single (front)")
      ->check(CLI::IsMember({"multi", "single"}));
  cmd->add_option("--episodes", a->episodes, "test episodes per task")->check(CLI::Range(1, 100000));
  cmd->add_option("--repeats", a->repeats, "repeats with other policy-noise seeds")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--iterations", a->iterations, "denoising iterations (N or K; 0 = the checkpoint's)")
      ->check(CLI::Range(0, 100000));
  cmd->add_flag("--no-early-termination", a->no_early_termination, "TUDP: always run N iterations");
  cmd->add_option("--max-steps", a->max_steps, "keyframe steps per episode")->check(CLI::Range(1, 1000));
  cmd->add_option("--workers", a->workers, "worker processes")->check(CLI::Range(1, 256));
  cmd->add_option("--seed", a->seed, "the dataset's base seed (test episodes are its test split)");
  cmd->add_option("--label", a->label, "the row's name in reports");
  cmd->add_option("--group", a->group,
                  "ablation family in reports (main, components, radius, variance, iterations)");
  cmd->add_option("--out", a->out, "run folder")->required();
  cmd->callback([&action, a] { action = [a] { return run_eval(*a); }; });
}

}  // namespace tudp::tools
