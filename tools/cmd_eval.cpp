// `tudp-bench eval`: rollouts of a checkpoint, the scripted expert or random poses on the test split,
// one record per episode in RUN/episodes.jsonl (resumable).
#include <unistd.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "eval/machine.h"
#include "eval/policies.h"
#include "eval/rollout.h"
#include "policy/ensemble.h"
#include "policy/methods.h"
#include "sim/camera.h"
#include "sim/error.h"
#include "tasks/registry.h"
#include "tools/commands.h"

namespace tudp::tools {
namespace {

struct EvalArgs {
  std::string checkpoint, policy, method, tasks = "all", setting = "multi", out, label, group, split = "test",
                                          tudp_step, ensemble_choice = "medoid", grasp = "one_pad",
                                          path = "line_first", clamp_position;
  int episodes = 25, repeats = 1, iterations = 0, workers = 1, max_steps = 25, candidates = 1;
  double anchor_window = -1;
  eval::VideoOptions video;
  std::uint64_t seed = 0;
  bool no_early_termination = false, quiet = false, follow_expert = false;
};

int run_eval(const EvalArgs& a) {
  if (a.checkpoint.empty() == a.policy.empty())
    throw InputError("give exactly one of --checkpoint F and --policy NAME");
  eval::EvalOptions o;
  o.policy = a.checkpoint.empty() ? a.policy : a.checkpoint;
  if (!a.method.empty() && a.checkpoint.empty()) throw InputError("--method goes with --checkpoint");
  if (!a.method.empty()) o.method = policy::parse_method(a.method);
  o.setting = eval::parse_setting(a.setting);
  for (const tasks::Task* t : tasks::select_tasks(a.tasks)) {
    if (o.setting == eval::Setting::kSingle && !t->single_view()) {
      if (a.tasks == "all") continue;  // the single-view setting has its 10 tasks
      throw InputError("task '" + t->name() + "' is not in the single-view setting");
    }
    o.tasks.push_back(t->name());
  }
  o.episodes = a.episodes;
  o.repeats = a.repeats;
  o.iterations = a.iterations;
  o.early_termination = !a.no_early_termination;
  if (!a.tudp_step.empty()) o.tudp_step = parse_name(policy::kTudpStepNames, a.tudp_step, "--tudp-step");
  if (a.anchor_window >= 0) o.anchor_window = a.anchor_window;
  if (!a.clamp_position.empty()) o.clamp_position = a.clamp_position == "on";
  o.candidates = a.candidates;
  o.ensemble_choice = parse_name(policy::kEnsembleChoiceNames, a.ensemble_choice, "--ensemble-choice");
  o.follow_expert = a.follow_expert;
  o.grasp = parse_name(sim::kGraspRuleNames, a.grasp, "--grasp");
  o.path = parse_name(eval::kPathRuleNames, a.path, "--path");
  o.workers = a.workers;
  o.max_steps = a.max_steps;
  o.base_seed = Seed{a.seed};
  o.split = tasks::parse_split(a.split);
  o.out = a.out;
  o.urdf = panda_urdf();
  o.label = a.label;
  if (!a.group.empty()) o.group = eval::parse_group(a.group);
  if (a.iterations > 0) o.params["iterations"] = a.iterations;
  o.progress = !a.quiet;
  o.video = a.video;
  const eval::EvalSummary s = eval::run_evaluation(o);
  std::cout << s.episodes << " episodes recorded (" << s.recorded_before << " were already), success "
            << (s.episodes > 0 ? 100.0 * s.successes / s.episodes : 0.0) << " %, " << s.episodes_per_min
            << " episodes/min (" << s.steps_per_min << " actions/min), in " << a.out << "/episodes.jsonl\n";
  if (a.video.episodes > 0)
    std::cout << "videos in " << (std::filesystem::path(a.out) / "videos").string() << "\n";
  return 0;
}

struct BenchEvalArgs {
  std::string checkpoint, tasks = "all", grasp = "one_pad", path = "line_first";
  int episodes = 2, workers = 2;
  bool json = false;
};

// `bench eval`: episodes and keyframe actions per minute of the oracle and of a checkpoint (TUDP by
// default: the quick run's), in a scratch folder removed afterwards. Episodes per minute depend on
// how long the policy's episodes are (a failing one runs to the step limit); actions per minute
// are the rate of inference and execution alone.
int bench_eval(const BenchEvalArgs& a) {
  namespace fs = std::filesystem;
  std::string checkpoint = a.checkpoint;
  if (checkpoint.empty()) {  // the quick preset's TUDP, when there is one
    const fs::path train = fs::path("runs") / "quick" / "train";
    if (fs::exists(train))
      for (const auto& d : fs::directory_iterator(train))
        if (d.path().filename().string().rfind("tudp_multi_", 0) == 0 && fs::exists(d.path() / "done.json"))
          checkpoint = (d.path() / "last.ckpt").string();
  }
  const fs::path scratch = fs::temp_directory_path() / ("tudp-bench-eval-" + std::to_string(getpid()));
  nlohmann::json out = {{"machine", eval::machine_summary(eval::describe_machine())},
                        {"workers", a.workers},
                        {"episodes_per_task", a.episodes}};
  std::vector<std::string> names;
  for (const tasks::Task* t : tasks::select_tasks(a.tasks)) names.push_back(t->name());
  out["tasks"] = names;
  auto measure = [&](const std::string& key, const std::string& policy) {
    eval::EvalOptions o;
    o.policy = policy;
    o.tasks = names;
    o.episodes = a.episodes;
    o.workers = a.workers;
    o.out = scratch / key;
    o.urdf = panda_urdf();
    o.progress = !a.json;
    o.grasp = parse_name(sim::kGraspRuleNames, a.grasp, "--grasp");
    o.path = parse_name(eval::kPathRuleNames, a.path, "--path");
    if (!a.json) std::cout << "bench eval: " << key << " (" << policy << ")\n";
    const eval::EvalSummary s = eval::run_evaluation(o);
    out["episodes_per_min_" + key] = s.episodes_per_min;
    out["steps_per_min_" + key] = s.steps_per_min;
    out["steps_per_episode_" + key] = s.episodes > 0 ? static_cast<double>(s.steps) / s.episodes : 0.0;
    out["success_" + key] = s.episodes > 0 ? static_cast<double>(s.successes) / s.episodes : 0.0;
  };
  out["grasp"] = a.grasp;
  out["path"] = a.path;
  try {
    measure("oracle", "oracle");
    if (!checkpoint.empty()) {
      measure("tudp", checkpoint);
      out["checkpoint"] = checkpoint;
    } else {
      out["episodes_per_min_tudp"] = nullptr;
      out["note"] = "no checkpoint: pass --checkpoint F (or run the quick preset first)";
    }
  } catch (...) {
    fs::remove_all(scratch);
    throw;
  }
  fs::remove_all(scratch);
  if (a.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << "oracle: " << out["episodes_per_min_oracle"] << " episodes/min ("
              << out["steps_per_min_oracle"] << " actions/min)";
    if (!out["episodes_per_min_tudp"].is_null())
      std::cout << ", TUDP: " << out["episodes_per_min_tudp"] << " episodes/min ("
                << out["steps_per_min_tudp"] << " actions/min)";
    std::cout << " (" << a.workers << " workers)\n";
  }
  return 0;
}

}  // namespace

void add_bench_eval(CLI::App* bench, Action& action) {
  auto* cmd =
      bench->add_subcommand("eval", "episodes per minute of the oracle and of a trained TUDP checkpoint");
  auto a = std::make_shared<BenchEvalArgs>();
  cmd->add_option("--checkpoint", a->checkpoint, "a TUDP checkpoint (default: the quick run's, runs/quick)");
  cmd->add_option("--tasks", a->tasks, "a,b or all");
  cmd->add_option("--episodes", a->episodes, "test episodes per task")->check(CLI::Range(1, 10000));
  cmd->add_option("--workers", a->workers, "worker processes")->check(CLI::Range(1, 256));
  cmd->add_option("--grasp", a->grasp, "the grasp rule, as eval's --grasp")
      ->check(CLI::IsMember(name_list(sim::kGraspRuleNames)));
  cmd->add_option("--path", a->path, "the path rule, as eval's --path")
      ->check(CLI::IsMember(name_list(eval::kPathRuleNames)));
  cmd->add_flag("--json", a->json, "print one JSON object");
  cmd->callback([&action, a] { action = [a] { return bench_eval(*a); }; });
}

void add_eval_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "eval", "evaluate a checkpoint, the scripted expert or random poses on the test split");
  auto a = std::make_shared<EvalArgs>();
  cmd->add_option("--checkpoint", a->checkpoint,
                  "a checkpoint written by train, or three or more separated by commas: an ensemble of them "
                  "(each step the member action whose position is the members' medoid)");
  std::string named;
  for (const eval::PolicyInfo& p : eval::registered_policies()) {
    if (!p.checkpoint) named += (named.empty() ? "" : "; ") + p.name + ": " + p.description;
  }
  cmd->add_option("--policy", a->policy, "a named policy (" + named + ")")
      ->check(CLI::IsMember(eval::named_policies()));
  cmd->add_option("--method", a->method, "tudp or ddpm: refuse a checkpoint of another method")
      ->check(CLI::IsMember(name_list(policy::kMethodNames)));
  cmd->add_option("--tasks", a->tasks, "a,b or all");
  cmd->add_option("--setting", a->setting, "multi (4 cameras) or single (front)")
      ->check(CLI::IsMember({"multi", "single"}));
  cmd->add_option("--episodes", a->episodes, "test episodes per task")->check(CLI::Range(1, 100000));
  cmd->add_option("--repeats", a->repeats, "repeats with other policy-noise seeds")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--iterations", a->iterations, "denoising iterations (N or K; 0 = the checkpoint's)")
      ->check(CLI::Range(0, 100000));
  cmd->add_flag("--no-early-termination", a->no_early_termination, "TUDP: always run N iterations");
  cmd->add_option(
         "--tudp-step", a->tudp_step,
         "TUDP: field (the paper's step, at most the velocity limit) or target (to the field's point "
         "D(y) at once); default: the checkpoint's tudp.step")
      ->check(CLI::IsMember({"field", "target"}));
  cmd->add_option("--anchor-window", a->anchor_window,
                  "the anchored readout averages the anchors within this distance (normalised units, 0.1 = "
                  "5 cm; 0 = every anchor) of the most attended one; default: the checkpoint's "
                  "model.anchor_window")
      ->check(CLI::Range(0.0, 4.0));
  cmd->add_option("--clamp-position", a->clamp_position,
                  "on: each predicted position is clamped into the box of the training keyframes (grown by "
                  "model.clamp_margin_m), as 3D Diffuser Actor clamps; off: as predicted; default: the "
                  "checkpoint's model.clamp_position")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--candidates", a->candidates,
                  "TUDP: start each action from K draws and keep the end point the score branch rates "
                  "highest (1 = one draw, the paper's)")
      ->check(CLI::Range(1, policy::kMaxCandidates));
  cmd->add_option("--ensemble-choice", a->ensemble_choice,
                  "an ensemble's action each step: medoid (of the members' positions; default) or score (the "
                  "member action the members' TUDP score branches rate highest together)")
      ->check(CLI::IsMember(name_list(policy::kEnsembleChoiceNames)));
  cmd->add_flag("--quiet", a->quiet, "no progress on stderr");
  cmd->add_flag("--follow-expert", a->follow_expert,
                "the scripted expert acts while the policy predicts; records hold the predictions (read them "
                "with versus-expert)");
  cmd->add_option("--grasp", a->grasp,
                  "which parts a closing gripper holds: one_pad (default: those touching both fingers or "
                  "either pad's inner face, as RLBench's fingers close one by one) or both_fingers (only "
                  "those touching both, the rule of runs before it)")
      ->check(CLI::IsMember(name_list(sim::kGraspRuleNames)));
  cmd->add_option("--path", a->path,
                  "how a policy's actions are moved to: line_first (default: the straight Cartesian line "
                  "when IK follows it and it is free, else as joint; RLBench's planner) or joint (the "
                  "straight joint-space segment when free, else RRT-Connect; the rule of runs before it)")
      ->check(CLI::IsMember(name_list(eval::kPathRuleNames)));
  cmd->add_option("--max-steps", a->max_steps, "keyframe steps per episode")->check(CLI::Range(1, 1000));
  cmd->add_option("--workers", a->workers, "worker processes")->check(CLI::Range(1, 256));
  cmd->add_option("--seed", a->seed, "the dataset's base seed (test episodes are its test split)");
  cmd->add_option("--split", a->split, "test (default; every table) or val (to choose settings on)")
      ->check(CLI::IsMember({"test", "val"}));
  cmd->add_option("--label", a->label, "the row's name in reports");
  cmd->add_option("--group", a->group,
                  "ablation family in reports (main, components, radius, variance, iterations)");
  cmd->add_option("--video", a->video.episodes,
                  "film the first K episodes of each task into RUN/videos/<task>/episode<k>.mp4 (episodes "
                  "recorded before are filmed again)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--video-camera", a->video.camera,
                  "the videos' camera (" + sim::rig_camera_list() + "; default side)");
  cmd->add_option("--video-size", a->video.size, "the videos' image size in px (even)");
  cmd->add_option("--out", a->out, "run folder")->required();
  cmd->callback([&action, a] { action = [a] { return run_eval(*a); }; });
}

}  // namespace tudp::tools
