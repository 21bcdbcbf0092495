// tudp-bench: parses the command line and dispatches to a subcommand; nothing else lives here.
#include <cstdio>

#include "sim/error.h"
#include "tools/commands.h"

int main(int argc, char** argv) {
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
  tudp::tools::add_render_command(app, action);
  tudp::tools::add_report_command(app, action);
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
  try {
    return action ? action() : 2;
  } catch (const tudp::InputError& e) {
    std::fprintf(stderr, "tudp-bench: error: %s\n", e.what());
    return 1;
  }
}
