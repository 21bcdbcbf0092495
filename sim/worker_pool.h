// Worker processes for a list of jobs: the one way `demos` and `eval` run in parallel. Processes, not
// threads: Bullet, EGL and torch each keep per-process state, and a physics fault or a crash in one
// job must cost that job, never the batch.
#pragma once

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
  // job i's in-progress marker: written (with the worker's pid) before the job runs, removed after
  std::function<std::filesystem::path(size_t)> marker;
  // in a worker process: runs job i, which writes its own result; an exception ends the worker
  // (its message printed), and the jobs it had not reached go to the next round
  std::function<void(size_t)> run;
  // of the given jobs, those with no result on disk yet (read once per round)
  std::function<std::vector<size_t>(const std::vector<size_t>&)> unfinished;
  // records job i as failed: its worker died while running it
  std::function<void(size_t)> crashed;
  // called about every 0.2 s while workers run (a progress update); may be empty
  std::function<void()> poll;
};

// Runs jobs 0 .. count-1 (indices into the caller's list) in rounds of worker processes, job k of a
// round going to worker k mod workers. After a round, a job whose marker is still there is the one its
// worker died on: `crashed` records it and it is not run again; the other unfinished jobs make the
// next round. Markers left by a killed earlier run are removed first (those jobs just run).
// Throws InputError when a round finishes nothing (every worker failed before its first job).
void run_jobs(const WorkerPool& pool, size_t count);

}  // namespace tudp
