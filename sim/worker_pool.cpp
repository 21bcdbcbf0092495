#include "sim/worker_pool.h"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <exception>
#include <fstream>
#include <map>
#include <numeric>
#include <system_error>
#include <thread>
#include <utility>

#include "sim/error.h"

namespace fs = std::filesystem;

namespace tudp {
namespace {

using Clock = std::chrono::steady_clock;

// the body of worker `w` of `n`: its share of the round's jobs, each behind its marker
int work(const WorkerPool& pool, const std::vector<size_t>& round, int w, int n) {
  for (size_t k = static_cast<size_t>(w); k < round.size(); k += static_cast<size_t>(n)) {
    const size_t job = round[k];
    const fs::path marker = pool.marker(job);
    std::ofstream(marker) << getpid() << "\n";
    pool.run(job);
    std::error_code ec;
    fs::remove(marker, ec);
  }
  return 0;
}

// the exit status of a waitpid status word
int exit_status(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// a child that has ended, if any (pid 0 when none has), without waiting
std::pair<pid_t, int> reap() {
  int status = 0;
  const pid_t pid = waitpid(-1, &status, WNOHANG);
  return {pid > 0 ? pid : 0, exit_status(status)};
}

void pause(const WorkerPool& pool) {
  if (pool.poll) pool.poll();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
}

void run_rounds(const WorkerPool& pool, size_t count) {
  std::vector<size_t> round(count);
  std::iota(round.begin(), round.end(), size_t{0});
  for (size_t job : round) {
    std::error_code ec;
    fs::remove(pool.marker(job), ec);
  }
  while (!round.empty()) {
    const int workers = std::min<int>(pool.workers, static_cast<int>(round.size()));
    for (int w = 0; w < workers; ++w) {
      start_process(
          pool.name + " worker", [&, w] { return work(pool, round, w, workers); }, pool.parent_death_signal);
    }
    for (int running = workers; running > 0;) {
      if (reap().first > 0) {
        --running;
        continue;
      }
      pause(pool);
    }
    // what did not finish: the job a dead worker was on failed, the rest run again
    std::vector<size_t> next;
    for (size_t job : pool.unfinished(round)) {
      const fs::path marker = pool.marker(job);
      if (fs::exists(marker)) {
        pool.crashed(job);
        std::error_code ec;
        fs::remove(marker, ec);
      } else {
        next.push_back(job);
      }
    }
    if (next.size() == round.size()) {
      throw InputError(pool.name + " workers exited without progress (see the messages above)");
    }
    round = next;
  }
}

void run_one_process_each(const WorkerPool& pool, size_t count) {
  std::map<pid_t, std::pair<size_t, Clock::time_point>> running;  // pid: its job and its start
  for (size_t next = 0; next < count || !running.empty();) {
    if (next < count && static_cast<int>(running.size()) < std::max(1, pool.workers)) {
      const size_t job = next++;
      if (pool.started) pool.started(job);
      const pid_t pid = start_process(
          pool.name + " job",
          [&, job] {
            pool.run(job);
            return 0;
          },
          pool.parent_death_signal);
      running[pid] = {job, Clock::now()};
      continue;
    }
    const auto [pid, status] = reap();
    const auto it = running.find(pid);
    if (it == running.end()) {
      pause(pool);
      continue;
    }
    const auto [job, t0] = it->second;
    running.erase(it);
    if (pool.finished) pool.finished(job, status, std::chrono::duration<double>(Clock::now() - t0).count());
  }
}

}  // namespace

pid_t start_process(const std::string& what, const std::function<int()>& body, int parent_death_signal) {
  std::fflush(nullptr);  // nothing buffered is written twice by the child
  const pid_t pid = fork();
  if (pid < 0) throw InputError("cannot start a " + what + " process (fork failed)");
  if (pid > 0) return pid;
  prctl(PR_SET_PDEATHSIG, parent_death_signal);  // a killed parent takes its children with it
  int rc = 1;
  try {
    rc = body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\n%s %d: %s\n", what.c_str(), static_cast<int>(getpid()), e.what());
  }
  std::fflush(nullptr);
  _exit(rc);
}

int wait_process(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return 128;
  }
  return exit_status(status);
}

void exec_self(const std::vector<std::string>& args) {
  std::error_code ec;
  const std::string self = fs::read_symlink("/proc/self/exe", ec).string();
  std::vector<const char*> argv{self.c_str()};
  for (const auto& a : args) argv.push_back(a.c_str());
  argv.push_back(nullptr);
  std::fflush(nullptr);
  execv("/proc/self/exe", const_cast<char* const*>(argv.data()));
  std::perror("exec tudp-bench");
  _exit(127);
}

void run_jobs(const WorkerPool& pool, size_t count) {
  if (pool.process_per_job) {
    run_one_process_each(pool, count);
  } else {
    run_rounds(pool, count);
  }
}

}  // namespace tudp
