// tudp-bench: parses the command line and dispatches to a subcommand; nothing else lives here.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "sim/error.h"
#include "tools/commands.h"

namespace {

// libgomp (torch's thread pool in Debian's libtorch) reads OMP_WAIT_POLICY once, when it loads, before
// main. Its default spins waiting threads; on this 2-core VM the spinning went pathological: DDPM
// training steps grew from 80 ms to 2-3 s (88 % of the time in libgomp's spin loop, perf), and
// PASSIVE brought them back to 80 ms. So unless the user chose a policy, the binary re-executes
// itself once with OMP_WAIT_POLICY=PASSIVE.
void ensure_passive_omp_wait(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr) return;
  setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
  execv("/proc/self/exe", argv);  // on failure, carry on as we are
}

}  // namespace

int main(int argc, char** argv) {
  ensure_passive_omp_wait(argv);
  CLI::App app{"tudp-bench: a benchmark harness for diffusion policies in robotic manipulation"};
  app.require_subcommand(1);
  app.failure_message(CLI::FailureMessage::help);
  tudp::tools::Action action;
  tudp::tools::add_info_command(app, action);
  tudp::tools::add_bench_command(app, action);
  tudp::tools::add_run_command(app, action);
  tudp::tools::add_demos_command(app, action);
  tudp::tools::add_train_command(app, action);
  tudp::tools::add_eval_command(app, action);
  tudp::tools::add_probe_command(app, action);
  tudp::tools::add_render_command(app, action);
  tudp::tools::add_report_command(app, action);
  tudp::tools::add_video_command(app, action);
  tudp::tools::add_export_command(app, action);
  tudp::tools::add_field_command(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;  // usage error
  }
  // what it was doing, for the message of anything that escapes
  std::string doing = "tudp-bench";
  for (const CLI::App* sub : app.get_subcommands()) doing += " " + sub->get_name();
  try {
    return action ? action() : 2;
  } catch (const tudp::InputError& e) {
    std::fprintf(stderr, "%s: error: %s\n", doing.c_str(), e.what());
    return 1;
  } catch (const std::exception& e) {
    // a library or system failure (a filesystem error, torch, out of memory): named, never a crash
    std::fprintf(stderr, "%s: error: %s\n", doing.c_str(), e.what());
    return 1;
  }
}
