// `tudp-bench run`: the main job. It runs every stage of the pipeline that exists so far and says
// plainly which stages do not exist yet; it never pretends to have run them.
#include <chrono>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "eval/machine.h"
#include "sim/bench_physics.h"
#include "sim/egl_context.h"
#include "sim/error.h"
#include "tools/commands.h"

namespace tudp::tools {
namespace {

int run_main(const std::filesystem::path& out) {
  const auto t0 = std::chrono::steady_clock::now();
  std::filesystem::create_directories(out);
  nlohmann::json summary;
  summary["machine"] = eval::machine_summary(eval::describe_machine());

  std::cout << "[1/2] headless renderer\n";
  try {
    const auto ctx = sim::EglContext::create();
    summary["renderer"] = ctx->info().gl_renderer + " via EGL " + ctx->info().platform;
    std::cout << "      " << summary["renderer"].get<std::string>() << "\n";
  } catch (const InputError& e) {
    summary["renderer"] = std::string("unavailable: ") + e.what();
    std::cout << "      unavailable: " << e.what() << "\n";
  }

  std::cout << "[2/2] physics: the Panda and 20 boxes on the table\n";
  sim::PhysicsBenchOptions options;
  options.urdf = assets_dir() / "panda" / "panda.urdf";
  const sim::PhysicsBenchResult r = sim::bench_physics(options);
  summary["physics"] = {{"steps_per_s", r.steps_per_s},
                        {"raw_steps_per_s", r.raw_steps_per_s},
                        {"real_time_factor", r.real_time_factor}};
  std::cout << "      " << static_cast<long>(r.steps_per_s) << " steps/s (" << static_cast<long>(r.real_time_factor)
            << "x real time), raw Bullet " << static_cast<long>(r.raw_steps_per_s) << " steps/s\n";

  const std::vector<std::string> missing = {"demos", "train", "eval", "report"};
  summary["stages_not_yet_implemented"] = missing;
  std::cout << "not yet implemented (no results written for them): demos, train, eval, report\n";

  summary["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto path = out / "summary.json";
  const auto tmp = out / "summary.json.tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw InputError("cannot write '" + tmp.string() + "'");
    f << summary.dump(2) << "\n";
  }
  std::filesystem::rename(tmp, path);
  std::cout << "wrote " << path.string() << "\n";
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("run", "the main job: every pipeline stage that exists, end to end");
  auto out = std::make_shared<std::string>("runs/latest");
  cmd->add_option("--out", *out, "run directory");
  cmd->callback([&action, out] { action = [out] { return run_main(*out); }; });
}

}  // namespace tudp::tools
