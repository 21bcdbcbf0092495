#include "tasks/generate.h"

#include <chrono>
#include <cstdio>
#include <fstream>

#include "sim/error.h"
#include "sim/files.h"
#include "sim/progress.h"
#include "sim/renderer.h"
#include "sim/worker_pool.h"
#include "tasks/registry.h"

namespace tudp::tasks {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Job {
  std::string task;
  int k = 0;
};

// what a worker process keeps between its jobs: the robot, a renderer, a world per task
struct WorkerState {
  explicit WorkerState(const GenerateOptions& o)
      : robot(std::make_shared<const sim::RobotModel>(sim::RobotModel::from_urdf_file(o.urdf))),
        config(generation_config(o)) {}
  std::shared_ptr<const sim::RobotModel> robot;
  sim::Renderer renderer;
  std::map<std::string, std::unique_ptr<TaskEnv>> envs;
  json config;
};

fs::path marker_path(const fs::path& out, const Job& j) {
  return out / j.task / (".episode" + std::to_string(j.k) + ".working");
}

// one demo: its episode written, or its failure when every try of the scripted demo failed
void run_job(const GenerateOptions& o, const Job& job, WorkerState& w) {
  const Task& task = find_task(job.task);
  auto& env = w.envs[job.task];
  if (!env) env = std::make_unique<TaskEnv>(task, w.robot, o.env);
  const Seed seed = episode_seed(o.base_seed, job.task, o.split, job.k / o.approaches);
  const int variation = episode_variation(seed, task.variations());
  DemoOptions demo_options = o.demo;
  demo_options.perturb_draw = job.k % o.approaches;
  std::vector<std::string> failures;
  const auto demo = record_demo(*env, variation, seed, demo_options, &failures);
  if (!demo) {
    write_failure(o.out, job.task, job.k,
                  {{"task", job.task},
                   {"episode", job.k},
                   {"variation", variation},
                   {"seed", seed.value},
                   {"reason", "every try of the scripted demo failed"},
                   {"tries", failures}});
    return;
  }
  EpisodeMeta meta;
  meta.task = job.task;
  meta.split = o.split;
  meta.index = job.k;
  meta.variation = variation;
  meta.seed = seed;
  meta.demo_seed = demo->episode.seed;
  meta.tries = demo->tries;
  meta.instructions = demo->episode.instructions;
  meta.config = w.config;
  write_episode(o.out, meta, *demo, env->world(), w.renderer, o.write);
}

int count_done(const GenerateOptions& o) {
  int n = 0;
  for (const auto& t : o.tasks) {
    for (int k = 0; k < o.episodes; ++k) n += episode_done(o.out, t, k) ? 1 : 0;
  }
  return n;
}

}  // namespace

json generation_config(const GenerateOptions& o) {
  json j = {{"split", to_string(o.split)},
            {"base_seed", o.base_seed.value},
            {"image_size", o.write.image_size},
            {"cameras", o.write.cameras},
            {"every_nth", o.write.every_nth},
            {"demo_max_tries", o.demo.max_tries},
            {"physics_dt_s", o.env.physics.time_step_s},
            {"control_period_steps", o.env.motion.control_period_steps},
            {"generator", kGeneratorVersion}};
  // only when set, so that the datasets written before the option keep their bytes
  if (o.demo.perturb_m > 0) j["demo_perturb_m"] = o.demo.perturb_m;
  if (o.approaches > 1) j["demo_perturb_approaches"] = o.approaches;
  if (o.demo.perturb_label != PerturbLabel::kExecuted)
    j["demo_perturb_label"] = to_string(o.demo.perturb_label);
  return j;
}

namespace {

// bad options fail before any work
void check_options(const GenerateOptions& o) {
  if (o.episodes < 1) throw InputError("--episodes must be at least 1");
  if (o.workers < 1) throw InputError("--workers must be at least 1");
  if (!(o.demo.perturb_m >= 0 && o.demo.perturb_m <= 0.1))
    throw InputError("--perturb must be in [0, 0.1] m, got " + std::to_string(o.demo.perturb_m));
  if (o.approaches < 1 || o.approaches > 100)
    throw InputError("--approaches must be in [1, 100], got " + std::to_string(o.approaches));
  if (o.approaches > 1 && !(o.demo.perturb_m > 0))
    throw InputError("--approaches " + std::to_string(o.approaches) +
                     " shows each scene with several perturbed approaches: it needs --perturb M > 0");
  if (o.demo.perturb_label != PerturbLabel::kExecuted && !(o.demo.perturb_m > 0))
    throw InputError(std::string("--perturb-label ") + to_string(o.demo.perturb_label) +
                     " labels perturbed approaches: it needs --perturb M > 0");
  for (const auto& t : o.tasks) find_task(t);                 // unknown names
  sim::make_camera_rig(o.write.cameras, o.write.image_size);  // bad cameras or size
}

// the report of the pending jobs and of every episode on disk
void fill_report(const GenerateOptions& o, const std::vector<Job>& pending, GenerateReport& report) {
  for (const Job& j : pending) {
    TaskReport& r = report.tasks[j.task];
    if (fs::exists(failure_path(o.out, j.task, j.k))) {
      ++r.failed;
      std::ifstream f(failure_path(o.out, j.task, j.k));
      r.failures.push_back("episode " + std::to_string(j.k) + ": " + json::parse(f).value("reason", "?"));
    } else {
      ++r.written;
      ++report.written;
    }
  }
  for (const auto& t : o.tasks) {
    TaskReport& r = report.tasks[t];
    double kf = 0;
    int n = 0;
    for (const fs::path& dir : list_episodes(o.out, t)) {
      std::ifstream low(dir / "low_dim.json"), meta(dir / "meta.json");
      kf += static_cast<double>(json::parse(low).at("keyframes").size());
      const int tries = json::parse(meta).value("tries", 1);
      r.demos_tried += tries;
      r.first_try += tries == 1 ? 1 : 0;
      ++n;
    }
    r.keyframes_mean = n > 0 ? kf / n : 0.0;
    r.complete = n;
  }
}

}  // namespace

GenerateReport generate_demos(const GenerateOptions& o) {
  check_options(o);
  const auto t0 = std::chrono::steady_clock::now();
  GenerateReport report;
  std::vector<Job> pending;
  for (const auto& t : o.tasks) {
    create_output_directory(o.out / t, "dataset directory (--out)");
    // leftovers of a killed run: half-written episodes and work markers
    for (const auto& entry : fs::directory_iterator(o.out / t)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind(".episode", 0) == 0) fs::remove_all(entry.path());
    }
    for (int k = 0; k < o.episodes; ++k) {
      if (episode_done(o.out, t, k)) {
        ++report.tasks[t].skipped;
      } else {
        pending.push_back({t, k});
      }
    }
  }
  const int total = static_cast<int>(o.tasks.size()) * o.episodes;
  const int start_done = total - static_cast<int>(pending.size());
  Progress progress("demos", "episodes", total, start_done, progress_options(o.progress));

  // the worker processes; each makes its state on its first job
  std::unique_ptr<WorkerState> state;
  WorkerPool pool;
  pool.workers = o.workers;
  pool.name = "demos";
  pool.marker = [&](size_t i) { return marker_path(o.out, pending[i]); };
  pool.run = [&](size_t i) {
    if (!state) state = std::make_unique<WorkerState>(o);
    run_job(o, pending[i], *state);
  };
  pool.unfinished = [&](const std::vector<size_t>& round) {
    std::vector<size_t> left;
    for (size_t i : round)
      if (!episode_done(o.out, pending[i].task, pending[i].k)) left.push_back(i);
    return left;
  };
  pool.crashed = [&](size_t i) {
    write_failure(
        o.out, pending[i].task, pending[i].k,
        {{"task", pending[i].task}, {"episode", pending[i].k}, {"reason", "the worker process crashed"}});
  };
  pool.poll = [&] {
    if (progress.due()) progress.update(count_done(o));
  };
  run_jobs(pool, pending.size());
  progress.update(count_done(o));
  progress.finish();

  fill_report(o, pending, report);
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report.demos_per_min = report.wall_s > 0 ? 60.0 * report.written / report.wall_s : 0.0;
  return report;
}

}  // namespace tudp::tasks
