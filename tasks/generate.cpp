#include "tasks/generate.h"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <thread>

#include "sim/error.h"
#include "sim/files.h"
#include "sim/progress.h"
#include "sim/renderer.h"
#include "tasks/registry.h"

namespace tudp::tasks {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Job {
  std::string task;
  int k = 0;
};

// one worker process: its share of the jobs, one world per task and one renderer
int run_worker(const GenerateOptions& o, const std::vector<Job>& jobs, int worker, int workers) {
  const auto robot = std::make_shared<const sim::RobotModel>(sim::RobotModel::from_urdf_file(o.urdf));
  sim::Renderer renderer;
  std::map<std::string, std::unique_ptr<TaskEnv>> envs;
  const json config = generation_config(o);
  for (size_t j = static_cast<size_t>(worker); j < jobs.size(); j += static_cast<size_t>(workers)) {
    const Job& job = jobs[j];
    const Task& task = find_task(job.task);
    auto& env = envs[job.task];
    if (!env) env = std::make_unique<TaskEnv>(task, robot, o.env);
    // a marker names the episode this worker is on, so a crash can be pinned on it
    const fs::path marker = o.out / job.task / (".episode" + std::to_string(job.k) + ".working");
    std::ofstream(marker) << getpid() << "\n";
    const Seed seed = episode_seed(o.base_seed, job.task, o.split, job.k);
    const int variation = episode_variation(seed, task.variations());
    std::vector<std::string> failures;
    const auto demo = record_demo(*env, variation, seed, o.demo, &failures);
    if (!demo) {
      write_failure(o.out, job.task, job.k,
                    {{"task", job.task},
                     {"episode", job.k},
                     {"variation", variation},
                     {"seed", seed.value},
                     {"reason", "every try of the scripted demo failed"},
                     {"tries", failures}});
    } else {
      EpisodeMeta meta;
      meta.task = job.task;
      meta.split = o.split;
      meta.index = job.k;
      meta.variation = variation;
      meta.seed = seed;
      meta.demo_seed = demo->episode.seed;
      meta.tries = demo->tries;
      meta.instructions = demo->episode.instructions;
      meta.config = config;
      write_episode(o.out, meta, *demo, env->world(), renderer, o.write);
    }
    fs::remove(marker);
  }
  return 0;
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
  return {{"split", to_string(o.split)},
          {"base_seed", o.base_seed.value},
          {"image_size", o.write.image_size},
          {"cameras", o.write.cameras},
          {"every_nth", o.write.every_nth},
          {"demo_max_tries", o.demo.max_tries},
          {"physics_dt_s", o.env.physics.time_step_s},
          {"control_period_steps", o.env.motion.control_period_steps},
          {"generator", kGeneratorVersion}};
}

GenerateReport generate_demos(const GenerateOptions& o) {
  if (o.episodes < 1) throw InputError("--episodes must be at least 1");
  if (o.workers < 1) throw InputError("--workers must be at least 1");
  for (const auto& t : o.tasks) find_task(t);                 // unknown names fail before any work
  sim::make_camera_rig(o.write.cameras, o.write.image_size);  // bad cameras or size too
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

  // rounds of workers: a crashed worker's unfinished jobs go to the next round
  std::vector<Job> round = pending;
  while (!round.empty()) {
    const int workers = std::min<int>(o.workers, static_cast<int>(round.size()));
    std::fflush(nullptr);
    std::vector<pid_t> pids;
    for (int w = 0; w < workers; ++w) {
      const pid_t pid = fork();
      if (pid < 0) throw InputError("cannot start a worker process (fork failed)");
      if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed generator takes its workers with it
        int rc = 1;
        try {
          rc = run_worker(o, round, w, workers);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "\ndemos worker %d: %s\n", w, e.what());
        }
        std::fflush(nullptr);
        _exit(rc);
      }
      pids.push_back(pid);
    }
    size_t running = pids.size();
    while (running > 0) {
      int status = 0;
      const pid_t done = waitpid(-1, &status, WNOHANG);
      if (done > 0) {
        --running;
        continue;
      }
      progress.update(count_done(o));
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    // what did not finish: the episode a crashed worker was on is failed, the rest run again
    std::vector<Job> next;
    for (const Job& j : round) {
      if (episode_done(o.out, j.task, j.k)) continue;
      const fs::path marker = o.out / j.task / (".episode" + std::to_string(j.k) + ".working");
      if (fs::exists(marker)) {
        write_failure(o.out, j.task, j.k,
                      {{"task", j.task}, {"episode", j.k}, {"reason", "the worker process crashed"}});
        fs::remove(marker);
      } else {
        next.push_back(j);
      }
    }
    if (next.size() == round.size())
      throw InputError("demo workers exited without progress (see the messages above)");
    round = next;
  }
  progress.update(count_done(o));
  progress.finish();

  // the report, from what is on disk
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
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report.demos_per_min = report.wall_s > 0 ? 60.0 * report.written / report.wall_s : 0.0;
  return report;
}

}  // namespace tudp::tasks
