// The worker pool (sim/worker_pool.h): jobs across processes, a crash costs its job alone.
#include "sim/worker_pool.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "sim/error.h"

namespace fs = std::filesystem;

namespace tudp {
namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tudp_pool_test_" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// a pool whose job i writes DIR/i.done, except the jobs `fail` does something else to
struct Fixture {
  explicit Fixture(fs::path d) : dir(std::move(d)) {}
  fs::path dir;
  std::vector<size_t> crashed;
  std::function<void(size_t)> fail = [](size_t) {};
  WorkerPool pool(int workers) {
    WorkerPool p;
    p.workers = workers;
    p.name = "test";
    p.marker = [this](size_t i) { return dir / (".working." + std::to_string(i)); };
    p.run = [this](size_t i) {
      fail(i);
      std::ofstream(dir / (std::to_string(i) + ".done")) << getpid();
    };
    p.unfinished = [this](const std::vector<size_t>& round) {
      std::vector<size_t> u;
      for (size_t i : round)
        if (!fs::exists(dir / (std::to_string(i) + ".done"))) u.push_back(i);
      return u;
    };
    p.crashed = [this](size_t i) { crashed.push_back(i); };
    return p;
  }
  bool done(size_t i) const { return fs::exists(dir / (std::to_string(i) + ".done")); }
};

TEST(WorkerPoolTest, EveryJobRunsInAWorkerProcess) {
  Fixture f{scratch("all")};
  run_jobs(f.pool(3), 10);
  for (size_t i = 0; i < 10; ++i) {
    ASSERT_TRUE(f.done(i)) << i;
    std::ifstream in(f.dir / (std::to_string(i) + ".done"));
    pid_t pid = 0;
    in >> pid;
    EXPECT_NE(pid, getpid()) << "job " << i << " ran in the parent";
  }
  EXPECT_TRUE(f.crashed.empty());
}

TEST(WorkerPoolTest, ACrashCostsItsJobAloneAndTheRestRunInTheNextRound) {
  Fixture f{scratch("crash")};
  f.fail = [](size_t i) {
    if (i == 3) std::raise(SIGKILL);                             // a segfault, an abort: the process dies
    if (i == 6) throw std::runtime_error("bad state in job 6");  // an escaping exception ends the worker
  };
  run_jobs(f.pool(2), 10);
  EXPECT_EQ(f.crashed, (std::vector<size_t>{3, 6}));
  for (size_t i = 0; i < 10; ++i) EXPECT_EQ(f.done(i), i != 3 && i != 6) << i;
  for (size_t i = 0; i < 10; ++i) EXPECT_FALSE(fs::exists(f.dir / (".working." + std::to_string(i)))) << i;
}

TEST(WorkerPoolTest, AMarkerLeftByAKilledRunIsNoCrash) {
  Fixture f{scratch("leftover")};
  std::ofstream(f.dir / ".working.1") << 12345;
  run_jobs(f.pool(2), 3);
  EXPECT_TRUE(f.crashed.empty());
  for (size_t i = 0; i < 3; ++i) EXPECT_TRUE(f.done(i)) << i;
}

TEST(WorkerPoolTest, WorkersThatFinishNothingAreAnError) {
  Fixture f{scratch("none")};
  WorkerPool p = f.pool(2);
  p.marker = [](size_t) { return fs::path("/nonexistent/dir/marker"); };  // no marker can be written
  p.run = [](size_t) { throw std::runtime_error("cannot start"); };
  try {
    run_jobs(p, 4);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test workers exited without progress"), std::string::npos)
        << e.what();
  }
}

// one process per job (the sweep's way): each job in a fresh process, its exit status reported
TEST(WorkerPoolTest, OneProcessPerJobReportsEachJobsExitStatus) {
  const fs::path dir = scratch("per_job");
  WorkerPool p;
  p.workers = 2;
  p.name = "test";
  p.process_per_job = true;
  p.run = [&](size_t i) {
    std::ofstream(dir / (std::to_string(i) + ".pid")) << getpid();
    if (i == 1) _exit(3);                               // a job that fails
    if (i == 2) std::raise(SIGKILL);                    // a job that crashes
    if (i == 3) throw std::runtime_error("bad job 3");  // an escaping exception: exit 1
  };
  std::vector<size_t> started;
  std::map<size_t, int> status;
  p.started = [&](size_t i) { started.push_back(i); };
  p.finished = [&](size_t i, int rc, double seconds) {
    EXPECT_GE(seconds, 0.0);
    status[i] = rc;
  };
  run_jobs(p, 5);
  EXPECT_EQ(started, (std::vector<size_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(status, (std::map<size_t, int>{{0, 0}, {1, 3}, {2, 128 + SIGKILL}, {3, 1}, {4, 0}}));
  std::set<pid_t> pids;
  for (size_t i = 0; i < 5; ++i) {
    std::ifstream in(dir / (std::to_string(i) + ".pid"));
    pid_t pid = 0;
    in >> pid;
    EXPECT_NE(pid, getpid()) << "job " << i << " ran in the parent";
    pids.insert(pid);
  }
  EXPECT_EQ(pids.size(), 5u) << "two jobs shared a process";
}

TEST(WorkerPoolTest, OneProcessPerJobRunsAtMostWorkersAtOnce) {
  const fs::path dir = scratch("per_job_limit");
  WorkerPool p;
  p.workers = 2;
  p.process_per_job = true;
  // each job holds a file while it runs; a third at once would see two others
  p.run = [&](size_t i) {
    const fs::path mine = dir / ("running." + std::to_string(i));
    std::ofstream(mine) << 1;
    int others = 0;
    for (int k = 0; k < 30; ++k) {
      others = 0;
      for (const auto& e : fs::directory_iterator(dir)) others += e.path() != mine ? 1 : 0;
      if (others > 1) _exit(9);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    fs::remove(mine);
  };
  std::vector<int> status;
  p.finished = [&](size_t, int rc, double) { status.push_back(rc); };
  run_jobs(p, 6);
  EXPECT_EQ(status, std::vector<int>(6, 0));
}

TEST(WorkerPoolTest, StartProcessAndWaitGiveTheChildsExitStatus) {
  EXPECT_EQ(wait_process(start_process("test", [] { return 7; })), 7);
  EXPECT_EQ(wait_process(start_process("test", []() -> int { throw std::runtime_error("no"); })), 1);
}

}  // namespace
}  // namespace tudp
