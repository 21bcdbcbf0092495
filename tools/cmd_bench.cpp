// `tudp-bench bench <layer> [--json]`: each layer's benchmark, printed as one JSON object or a table.
#include <iostream>
#include <nlohmann/json.hpp>

#include "eval/machine.h"
#include "sim/bench_physics.h"
#include "tools/commands.h"

namespace tudp::tools {
namespace {

nlohmann::json machine_json() {
  const eval::Machine m = eval::describe_machine();
  return {{"cpu", m.cpu}, {"cores", m.cores}, {"memory_gib", m.memory_gib}, {"os", m.os}};
}

int run_bench_physics(const sim::PhysicsBenchOptions& options, bool json) {
  const sim::PhysicsBenchResult r = sim::bench_physics(options);
  nlohmann::json j = {
      {"benchmark", "physics"},
      {"steps_per_s", r.steps_per_s},
      {"raw_steps_per_s", r.raw_steps_per_s},
      {"real_time_factor", r.real_time_factor},
      {"harness_overhead", r.raw_steps_per_s > 0 ? 1.0 - r.steps_per_s / r.raw_steps_per_s : 0.0},
      {"time_step_s", r.time_step_s},
      {"free_boxes", r.bodies},
      {"steps_timed", r.steps},
      {"same_state_as_raw", r.deterministic},
      {"machine", machine_json()},
  };
  if (json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "physics: Panda + " << r.bodies << " boxes at " << 1.0 / r.time_step_s << " Hz, one thread\n"
              << "  harness " << r.steps_per_s << " steps/s (" << r.real_time_factor << "x real time)\n"
              << "  raw     " << r.raw_steps_per_s << " steps/s\n"
              << "  overhead " << 100.0 * j["harness_overhead"].get<double>() << " %\n";
  }
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, Action& action) {
  auto* bench = app.add_subcommand("bench", "performance of one layer (prints real figures)");
  bench->require_subcommand(1);
  auto* physics = bench->add_subcommand("physics", "steps per second of the Panda with free boxes, harness vs raw Bullet");
  auto opts = std::make_shared<sim::PhysicsBenchOptions>();
  auto json = std::make_shared<bool>(false);
  physics->add_flag("--json", *json, "print one JSON object");
  physics->add_option("--boxes", opts->boxes, "free boxes on the table")->check(CLI::Range(0, 200));
  physics->add_option("--steps", opts->steps, "timed steps per run")->check(CLI::Range(100, 10000000));
  physics->add_option("--repeats", opts->repeats, "timed runs (the best is reported)")->check(CLI::Range(1, 100));
  physics->callback([&action, opts, json] {
    action = [opts, json] {
      opts->urdf = assets_dir() / "panda" / "panda.urdf";
      return run_bench_physics(*opts, *json);
    };
  });
}

}  // namespace tudp::tools
