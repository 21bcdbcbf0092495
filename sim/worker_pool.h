// Worker processes for a list of jobs: the one way this program runs work in parallel or apart from
// itself (`demos`, `eval`, and the jobs of `run` and `sweep`). Processes, not threads: Bullet, EGL and
// torch each keep per-process state, and a physics fault or a crash in one job must cost that job,
// never the batch.
#pragma once

#include <sys/types.h>

#include <csignal>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace tudp {

struct WorkerPool {
  int workers = 1;
  // how messages name the pool's processes: "<name> worker 2: ...", "<name> workers exited ..."
  std::string name = "job";
  // How jobs are placed on processes:
  //  - rounds (false, the default): each worker process runs its share of a round of jobs and keeps
  //    what it built (a world, an EGL context, a model) from one job to the next. A job's in-progress
  //    marker tells which job a dead worker was on; `marker`, `unfinished` and `crashed` are needed.
  //  - one process per job (true): each job gets a fresh process, which `run` may replace by exec;
  //    the process's exit status tells how it ended (`finished`); no markers.
  bool process_per_job = false;
  // the signal a worker gets when the pool's process dies: SIGKILL, or SIGTERM for a job that cleans up
  int parent_death_signal = SIGKILL;
  // in a worker process: runs job i, which writes its own result. An exception ends the worker (its
  // message printed; exit status 1); in rounds, the jobs it had not reached go to the next round
  std::function<void(size_t)> run;
  // rounds: job i's in-progress marker, written (with the worker's pid) before the job runs, removed after
  std::function<std::filesystem::path(size_t)> marker;
  // rounds: of the given jobs, those with no result on disk yet (read once per round)
  std::function<std::vector<size_t>(const std::vector<size_t>&)> unfinished;
  // rounds: records job i as failed: its worker died while running it
  std::function<void(size_t)> crashed;
  // one process per job, in the pool's process: job i starts, and job i's process ended with `status`
  // (its exit code, 128 + the signal that killed it) after `seconds`; either may be empty
  std::function<void(size_t)> started;
  std::function<void(size_t, int status, double seconds)> finished;
  // called about every 0.2 s while workers run (a progress update); may be empty
  std::function<void()> poll;
};

// Runs jobs 0 .. count-1 (indices into the caller's list) on the pool's worker processes.
// In rounds, job k of a round goes to worker k mod workers. After a round, a job whose marker is still
// there is the one its worker died on: `crashed` records it and it is not run again; the other
// unfinished jobs make the next round. Markers left by a killed earlier run are removed first (those
// jobs just run). Throws InputError when a round finishes nothing (every worker failed before its first
// job). With one process per job, up to `workers` jobs run at once, in order; every job runs once.
void run_jobs(const WorkerPool& pool, size_t count);

// Starts a child process that runs `body` and exits with its return value (an exception: its message
// on stderr, exit 1). Buffered output is flushed first, so nothing is written twice; the child gets
// `parent_death_signal` when this process dies. Throws InputError naming `what` when fork fails.
pid_t start_process(const std::string& what, const std::function<int()>& body,
                    int parent_death_signal = SIGKILL);
// Waits for child `pid` to end: its exit code, or 128 + the signal that ended it.
int wait_process(pid_t pid);
// In a child process: replaces it by this program's running binary with `args` (argv[1..]): through the
// kernel's link to the running file, not its path, so a binary rebuilt while a run goes on still runs
// the same code in every job. Returns only on failure (exit 127 follows).
[[noreturn]] void exec_self(const std::vector<std::string>& args);

}  // namespace tudp
