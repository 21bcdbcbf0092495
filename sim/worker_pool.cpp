#include "sim/worker_pool.h"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <fstream>
#include <numeric>
#include <system_error>
#include <thread>

#include "sim/error.h"

namespace fs = std::filesystem;

namespace tudp {
namespace {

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

}  // namespace

void run_jobs(const WorkerPool& pool, size_t count) {
  std::vector<size_t> round(count);
  std::iota(round.begin(), round.end(), size_t{0});
  for (size_t job : round) {
    std::error_code ec;
    fs::remove(pool.marker(job), ec);
  }
  while (!round.empty()) {
    const int workers = std::min<int>(pool.workers, static_cast<int>(round.size()));
    std::fflush(nullptr);  // nothing buffered is written twice by the children
    for (int w = 0; w < workers; ++w) {
      const pid_t pid = fork();
      if (pid < 0) throw InputError("cannot start a " + pool.name + " worker process (fork failed)");
      if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed parent takes its workers with it
        int rc = 1;
        try {
          rc = work(pool, round, w, workers);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "\n%s worker %d: %s\n", pool.name.c_str(), w, e.what());
        }
        std::fflush(nullptr);
        _exit(rc);
      }
    }
    for (int running = workers; running > 0;) {
      int status = 0;
      if (waitpid(-1, &status, WNOHANG) > 0) {
        --running;
        continue;
      }
      if (pool.poll) pool.poll();
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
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

}  // namespace tudp
