// The worker pool (sim/worker_pool.h): jobs across processes, a crash costs its job alone.
#include "sim/worker_pool.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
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

}  // namespace
}  // namespace tudp
