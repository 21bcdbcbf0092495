// `tudp-bench bench <layer> [--json]`: each layer's benchmark, printed as one JSON object or a table.
#include <iostream>
#include <nlohmann/json.hpp>

#include "eval/machine.h"
#include "sim/bench_motion.h"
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

int run_bench_motion(const sim::MotionBenchOptions& options, bool json) {
  const sim::MotionBenchResult r = sim::bench_motion(options);
  nlohmann::json j = {
      {"benchmark", "motion"},
      {"targets", r.targets},
      {"reach_success", r.reach_success},
      {"ms_per_action", r.ms_per_action},
      {"p90_ms_per_action", r.p90_ms_per_action},
      {"plan_ms_per_action", r.plan_ms_per_action},
      {"ik_ms_per_action", r.ik_ms_per_action},
      {"straight_fraction", r.straight_fraction},
      {"sim_s_per_action", r.sim_s_per_action},
      {"failures", r.failures},
      {"machine", machine_json()},
  };
  if (json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "motion: " << r.targets << " random reachable targets from the ready pose\n"
              << "  reached " << 100 * r.reach_success << " % within 5 mm and 3 deg\n"
              << "  " << r.ms_per_action << " ms per action (median; p90 " << r.p90_ms_per_action
              << "), planning " << r.plan_ms_per_action << " ms, IK " << r.ik_ms_per_action << " ms\n";
    for (const auto& f : r.failures) std::cout << "  " << f << "\n";
  }
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, Action& action) {
  auto* bench = app.add_subcommand("bench", "performance of one layer (prints real figures)");
  bench->require_subcommand(1);
  add_bench_render(bench, action);
  add_bench_demos(bench, action);
  add_bench_policy(bench, action);
  add_bench_eval(bench, action);
  auto* physics = bench->add_subcommand(
      "physics", "steps per second of the Panda with free boxes, harness vs raw Bullet");
  auto opts = std::make_shared<sim::PhysicsBenchOptions>();
  auto json = std::make_shared<bool>(false);
  physics->add_flag("--json", *json, "print one JSON object");
  physics->add_option("--boxes", opts->boxes, "free boxes on the table")->check(CLI::Range(0, 200));
  physics->add_option("--steps", opts->steps, "timed steps per run")->check(CLI::Range(100, 10000000));
  physics->add_option("--repeats", opts->repeats, "timed runs (the best is reported)")
      ->check(CLI::Range(1, 100));
  physics->callback([&action, opts, json] {
    action = [opts, json] {
      opts->urdf = panda_urdf();
      return run_bench_physics(*opts, *json);
    };
  });

  auto* motion =
      bench->add_subcommand("motion", "IK + planning + execution of seeded random reachable targets");
  auto mopts = std::make_shared<sim::MotionBenchOptions>();
  auto mjson = std::make_shared<bool>(false);
  motion->add_flag("--json", *mjson, "print one JSON object");
  motion->add_option("--targets", mopts->targets, "number of targets")->check(CLI::Range(1, 100000));
  motion->callback([&action, mopts, mjson] {
    action = [mopts, mjson] {
      mopts->urdf = panda_urdf();
      return run_bench_motion(*mopts, *mjson);
    };
  });
}

}  // namespace tudp::tools
