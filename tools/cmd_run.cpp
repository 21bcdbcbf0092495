// `tudp-bench run [--preset quick|paper|FILE] [--out DIR]`, the main job, and
// `tudp-bench sweep PLAN.yaml --out DIR`: both execute a plan (eval/sweep.h): the scripted demos,
// one training per distinct training config, the evaluations, the report. Each job runs in a process
// of its own through the worker pool (sim/worker_pool.h): this binary again, as `sweep PLAN --stage S
// --job I` (the command a Slurm array task runs too), so a crash costs one job, and this process never
// starts torch's thread pools before it forks. Every
// stage is resumable: running the same command again continues where a killed run stopped.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <utility>

#include "eval/machine.h"
#include "eval/report.h"
#include "eval/sweep.h"
#include "presets.h"
#include "sim/error.h"
#include "sim/files.h"
#include "sim/progress.h"
#include "sim/worker_pool.h"
#include "tools/commands.h"

namespace tudp::tools {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// a preset by name (the embedded copies of eval/presets/) or a plan file
eval::Plan load_named_plan(const std::string& name) {
  if (name == "quick") return eval::parse_plan(presets::kQuick, "'quick'");
  if (name == "standard") return eval::parse_plan(presets::kStandard, "'standard'");
  if (name == "paper") return eval::parse_plan(presets::kPaper, "'paper'");
  if (!fs::exists(name))
    throw InputError("preset '" + name +
                     "' is neither quick, standard, paper nor an existing YAML plan file");
  return eval::load_plan_file(name);
}

// OUT/plan.yaml holds the plan a run directory belongs to; a different plan is refused, not mixed in
fs::path claim_run_dir(const eval::Plan& plan, const fs::path& out) {
  create_output_directory(out, "run directory (--out)");
  const fs::path file = out / "plan.yaml";
  if (fs::exists(file)) {
    std::ifstream in(file);
    std::stringstream s;
    s << in.rdbuf();
    if (s.str() != plan.text)
      throw InputError("run directory '" + out.string() + "' holds another plan (" + file.string() +
                       " differs from plan " + plan.source + "); choose another --out or remove it");
    return file;
  }
  write_file_atomic(file, plan.text);
  return file;
}

std::string job_name(const eval::Jobs& jobs, eval::Stage s, int i) {
  if (s == eval::Stage::kData) return "demos";
  if (s == eval::Stage::kTrain) return jobs.train[i].id;
  return jobs.eval[i].id;
}

// The time the jobs not yet finished will take, from the mean of each stage's finished jobs (the
// trainings' divided by how many run at once): "about 12m left", or what is not known yet ("the rest
// known after the first train job"). `finished`: the jobs of `stage` finished so far
std::string eta_text(const eval::Jobs& jobs, eval::Stage stage, int finished,
                     const std::map<eval::Stage, std::pair<double, int>>& spent, int train_at_once) {
  double left = 0;
  bool any = false;
  for (eval::Stage s : {eval::Stage::kData, eval::Stage::kTrain, eval::Stage::kEval}) {
    if (s < stage) continue;
    const int remaining = jobs.count(s) - (s == stage ? finished : 0);
    if (remaining <= 0) continue;
    const auto it = spent.find(s);
    if (it == spent.end() || it->second.second == 0)
      return std::string("the rest known after the first ") + eval::stage_name(s) + " job";
    const int at_once = s == eval::Stage::kTrain ? std::max(1, std::min(train_at_once, remaining)) : 1;
    left += remaining * it->second.first / it->second.second / at_once;
    any = true;
  }
  return any ? "about " + human_duration(left) + " left" : "the last job";
}

// the report of a run directory's evaluation jobs: what a local sweep ends with and a Slurm run's last
// job (`sweep --stage report`) writes
void write_plan_report(const fs::path& out, const eval::Jobs& jobs, const fs::path& report_out) {
  const std::vector<fs::path> runs = eval::eval_runs(out, jobs);
  eval::Report report = eval::build_report(runs);
  for (const auto& w : report.warnings) std::cerr << "report: " << w << "\n";
  eval::write_report(report, report_out);
}

// What a plan's run has done so far, for its job lines and summary: jobs started, the time each stage's
// finished jobs took, which trainings failed, the jobs that failed
struct PlanRun {
  PlanRun(const eval::Plan& p, const eval::Jobs& j, fs::path file, fs::path dir, bool q)
      : plan(p),
        jobs(j),
        plan_file(std::move(file)),
        out(std::move(dir)),
        quiet(q),
        total(1 + static_cast<int>(j.train.size() + j.eval.size())),
        train_ok(j.train.size(), true) {}
  const eval::Plan& plan;
  const eval::Jobs& jobs;
  fs::path plan_file, out;
  bool quiet = false;
  Clock::time_point t0 = Clock::now();
  int step = 0, total = 0;
  std::map<eval::Stage, std::pair<double, int>> spent;  // per stage: seconds and jobs finished
  std::vector<bool> train_ok;
  json failed = json::array();
};

// Runs one stage's jobs, each in a process of its own through the worker pool: `sweep PLAN --stage S
// --job I`, the command a Slurm array task runs too, so a crash costs that job, and this process never
// starts torch's thread pools. An evaluation whose training failed is skipped. Returns each job's time.
json run_stage(PlanRun& run, eval::Stage s) {
  const eval::Jobs& jobs = run.jobs;
  json per_job = json::object();
  std::vector<int> runnable;  // the stage's jobs that can run (an evaluation needs its training)
  for (int i = 0; i < jobs.count(s); ++i) {
    if (s == eval::Stage::kEval && jobs.eval[i].train >= 0 && !run.train_ok[jobs.eval[i].train]) {
      std::cout << "[" << ++run.step << "/" << run.total << "] " << job_name(jobs, s, i)
                << ": skipped (its training job failed)\n";
      run.failed.push_back(job_name(jobs, s, i));
      continue;
    }
    runnable.push_back(i);
  }
  WorkerPool pool;
  pool.name = "plan";
  pool.process_per_job = true;
  pool.parent_death_signal = SIGTERM;  // a killed run takes its job with it
  // trainings side by side (the plan's train_workers), each with its share of the cores
  const int threads =
      s == eval::Stage::kTrain && runnable.size() > 1
          ? eval::concurrent_train_threads(run.plan, static_cast<int>(std::thread::hardware_concurrency()))
          : 0;
  if (threads > 0) pool.workers = std::min(run.plan.train_workers, static_cast<int>(runnable.size()));
  pool.run = [&](size_t k) {
    std::vector<std::string> args{"sweep",   run.plan_file.string(), "--out", run.out.string(),
                                  "--stage", eval::stage_name(s),    "--job", std::to_string(runnable[k])};
    if (threads > 0) {
      args.emplace_back("--threads");
      args.emplace_back(std::to_string(threads));
    }
    if (run.quiet) args.emplace_back("--quiet");
    exec_self(args);
  };
  std::vector<int> number(runnable.size(), 0);  // each job's place among the run's jobs, as it started
  const int skipped = static_cast<int>(jobs.count(s) - runnable.size());
  pool.started = [&](size_t k) {
    number[k] = ++run.step;
    if (!run.quiet)
      std::cout << "[" << number[k] << "/" << run.total << "] " << eval::stage_name(s) << " "
                << job_name(jobs, s, runnable[k]) << "\n"
                << std::flush;
  };
  pool.finished = [&](size_t k, int rc, double took) {
    const int i = runnable[k];
    const std::string name = job_name(jobs, s, i);
    per_job[name] = took;
    run.spent[s].first += took;
    run.spent[s].second += 1;
    if (!run.quiet) {
      std::cout << "[" << number[k] << "/" << run.total << "] " << name << ": "
                << (rc == 0 ? "done" : "failed") << " in " << human_duration(took) << "; "
                << human_duration(seconds_since(run.t0)) << " so far, "
                << eta_text(jobs, s, skipped + run.spent[s].second, run.spent, pool.workers) << "\n"
                << std::flush;
    }
    if (rc == 0) return;
    std::cerr << "job " << name << " failed (exit " << rc << ")\n";
    run.failed.push_back(name);
    if (s == eval::Stage::kTrain) run.train_ok[static_cast<size_t>(i)] = false;
  };
  run_jobs(pool, runnable.size());
  if (s == eval::Stage::kData && !run.failed.empty())
    throw InputError("the demos of " + run.out.string() +
                     " could not be completed; rerun the same command to retry");
  return per_job;
}

int execute_plan(const eval::Plan& plan, const fs::path& out, const fs::path& report_out, bool quiet) {
  const eval::Jobs jobs = eval::expand(plan);
  PlanRun run(plan, jobs, claim_run_dir(plan, out), out, quiet);
  std::cout << "plan " << plan.name << ": " << plan.tasks.size() << " tasks, 1 data job, "
            << jobs.train.size() << " training job(s), " << jobs.eval.size() << " evaluation job(s) in "
            << out.string() << "\n";
  json stages = json::object();
  for (eval::Stage s : {eval::Stage::kData, eval::Stage::kTrain, eval::Stage::kEval}) {
    const auto ts = Clock::now();
    const json per_job = run_stage(run, s);
    stages[std::string(eval::stage_name(s)) + "_s"] = seconds_since(ts);
    stages[std::string(eval::stage_name(s)) + "_jobs_s"] = per_job;
  }
  if (!quiet) std::cout << "report\n";
  write_plan_report(out, jobs, report_out);
  json training = json::object();
  for (const auto& t : jobs.train) {
    std::ifstream in(out / "train" / t.id / "done.json");
    if (in) training[t.id] = json::parse(in, nullptr, false);
  }
  const eval::Machine m = eval::describe_machine();
  const json summary = {{"plan", plan.name},
                        {"machine", eval::machine_summary(m)},
                        {"wall_s", seconds_since(run.t0)},
                        {"stages", stages},
                        {"training", training},
                        {"failed_jobs", run.failed},
                        {"run_dir", out.string()},
                        {"report", report_out.string()}};
  write_file_atomic(out / "summary.json", summary.dump(2) + "\n");
  write_file_atomic(report_out / "run.json", summary.dump(2) + "\n");
  std::cout << "done in " << summary["wall_s"].get<double>() / 60
            << " min; report: " << (report_out / "index.html").string() << "\n";
  return run.failed.empty() ? 0 : 1;
}

void print_jobs(const eval::Plan& plan, const eval::Jobs& jobs) {
  std::cout << "plan " << plan.name << " (" << plan.tasks.size() << " tasks)\n";
  std::cout << "data  0  demos: " << plan.data_episodes << " per task, " << plan.data_size << " px, "
            << plan.data_cameras.size() << " cameras\n";
  for (size_t i = 0; i < jobs.train.size(); ++i) {
    const auto& t = jobs.train[i];
    std::cout << "train " << i << "  " << t.id << ": " << t.config["train"]["steps"] << " steps on "
              << t.tasks.size() << " tasks\n";
  }
  for (size_t i = 0; i < jobs.eval.size(); ++i) {
    const auto& e = jobs.eval[i];
    std::cout << "eval  " << i << "  " << e.id << ": " << e.label << " (" << eval::to_string(e.group) << ", "
              << eval::to_string(e.setting)
              << (e.train >= 0 ? ", from " + jobs.train[e.train].id : std::string()) << ") params "
              << e.params.dump()
              << (e.copy_of >= 0 ? ": the episodes of " + jobs.eval[static_cast<size_t>(e.copy_of)].id
                                 : std::string())
              << "\n";
  }
}

struct SweepArgs {
  std::string plan, out, stage;
  int job = -1, slurm_gpus = 1, threads = 0;
  bool emit_slurm = false, list = false, quiet = false;
};

int sweep_main(const SweepArgs& a) {
  const eval::Plan plan = eval::load_plan_file(a.plan);
  const eval::Jobs jobs = eval::expand(plan);
  if (a.list) {
    print_jobs(plan, jobs);
    return 0;
  }
  if (a.out.empty()) throw InputError("sweep needs --out DIR (the run directory)");
  const fs::path out = a.out;
  if (a.stage == "report") {  // a Slurm run's last job: the report of what the jobs recorded
    write_plan_report(out, jobs, out / "report");
    std::cout << "report: " << (out / "report" / "index.html").string() << "\n";
    return 0;
  }
  if (!a.stage.empty()) {  // one job, in this process (a local child or a Slurm array task)
    if (a.job < 0) throw InputError("--stage needs --job I");
    const eval::Stage stage = eval::stage_from_name(a.stage);
    if (a.threads > 0 && stage != eval::Stage::kTrain) throw InputError("--threads is for --stage train");
    eval::run_job(plan, jobs, out, panda_urdf(), stage, a.job, !a.quiet, a.threads);
    return 0;
  }
  if (a.job >= 0) throw InputError("--job needs --stage data|train|eval");
  if (a.emit_slurm) {
    const fs::path plan_file = claim_run_dir(plan, out);
    const fs::path self = fs::read_symlink("/proc/self/exe");
    for (const auto& f : eval::write_slurm(plan, jobs, plan_file, out, self, a.slurm_gpus))
      std::cout << f.string() << "\n";
    std::cout << "submit with: bash " << (out / "slurm" / "submit.sh").string() << "\n";
    return 0;
  }
  return execute_plan(plan, out, out / "report", a.quiet);
}

}  // namespace

void add_run_command(CLI::App& app, Action& action) {
  auto* cmd =
      app.add_subcommand("run", "the main job: demos, training of TUDP and the baseline, evaluation, report");
  auto preset = std::make_shared<std::string>("quick");
  auto out = std::make_shared<std::string>();
  auto report = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  cmd->add_option("--preset", *preset,
                  "quick (30 minutes on 2 cores), standard (about 2 hours on 2 cores, resumable), paper (the "
                  "paper's protocol) or a plan file");
  cmd->add_option("--out", *out, "run directory (default runs/PRESET)");
  cmd->add_option("--report", *report,
                  "where the report goes (default results/PRESET for quick and paper, else OUT/report)");
  cmd->add_flag("--quiet", *quiet, "no per-job lines and no progress from the jobs (errors still print)");
  cmd->callback([&action, preset, out, report, quiet] {
    action = [preset, out, report, quiet] {
      const eval::Plan plan = load_named_plan(*preset);
      const bool named = *preset == "quick" || *preset == "standard" || *preset == "paper";
      const fs::path dir = out->empty() ? fs::path("runs") / plan.name : fs::path(*out);
      const fs::path rep = !report->empty() ? fs::path(*report)
                           : named          ? fs::path("results") / plan.name
                                            : dir / "report";
      return execute_plan(plan, dir, rep, *quiet);
    };
  });

  auto* sweep = app.add_subcommand(
      "sweep", "expand a plan into demo, training and evaluation jobs and run them (or emit Slurm)");
  auto a = std::make_shared<SweepArgs>();
  sweep->add_option("plan", a->plan, "the plan (YAML; eval/plans/ has the paper's)")->required();
  sweep->add_option("--out", a->out, "run directory (shared by every job)");
  sweep->add_flag("--emit-slurm", a->emit_slurm, "write OUT/slurm/*.sbatch and submit.sh instead of running");
  sweep->add_flag("--list", a->list, "print the jobs and exit");
  sweep->add_flag("--quiet", a->quiet, "no per-job lines and no progress from the jobs (errors still print)");
  sweep->add_option("--slurm-gpus", a->slurm_gpus,
                    "GPUs each training task asks Slurm for (--emit-slurm; 0 for a cluster without GPUs)");
  sweep->add_option("--stage", a->stage,
                    "run one job of this stage only (data, train, eval), or write the report (report)");
  sweep->add_option("--job", a->job, "the job's index within its stage (with --stage)")
      ->check(CLI::NonNegativeNumber);
  sweep
      ->add_option("--threads", a->threads,
                   "with --stage train: torch threads of the training (what a run of train_workers > 1 "
                   "gives each), its progress as lines that name the job")
      ->check(CLI::Range(1, 1024));
  sweep->callback([&action, a] { action = [a] { return sweep_main(*a); }; });
}

}  // namespace tudp::tools
