// `tudp-bench bench render [--json]`: four-camera sets per second at 128 and 256 px against raw
// frames (sim/bench_render.h), with the GL renderer and the machine they ran on.
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>

#include "eval/machine.h"
#include "sim/bench_render.h"
#include "sim/error.h"
#include "tools/commands.h"
#include "tools/egl_env.h"

namespace tudp::tools {
namespace {

int run_bench_render(sim::RenderBenchOptions options, bool json) {
  options.urdf = panda_urdf();
  options.egl = egl_options_from_env();
  // the machine's load before the run: other processes share its cores
  double load[1] = {-1};
  getloadavg(load, 1);
  sim::RenderBenchResult r;
  try {
    r = sim::bench_render(options);
  } catch (const InputError& e) {
    const std::string note = egl_env_note();
    throw InputError(std::string(e.what()) +
                     (note.empty() ? "" : "\n(set in the environment: " + note + ")"));
  }
  const eval::Machine m = eval::describe_machine();
  const nlohmann::json j = {
      {"benchmark", "render"},
      {"sets_per_s_128", r.sets_per_s_128},
      {"sets_per_s_256", r.sets_per_s_256},
      {"frames_per_s_raw_128", r.frames_per_s_raw_128},
      {"frames_per_s_raw_256", r.frames_per_s_raw_256},
      {"set_vs_4_raw_128", r.set_vs_4_raw_128},
      {"set", "front, left_shoulder, right_shoulder, wrist: RGB + depth + mask + point cloud each"},
      {"raw_frame", "front camera: clear, one draw, read back RGBA and depth"},
      {"scene", {{"parts", r.parts}, {"triangles", r.triangles}, {"objects", options.objects}}},
      {"gl_renderer", r.gl_renderer},
      {"gl_version", r.gl_version},
      {"egl_platform", r.egl_platform},
      {"lp_num_threads",
       r.lp_num_threads.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.lp_num_threads)},
      {"rounds", options.rounds},
      {"seconds_per_round", options.seconds_per_round},
      {"machine", {{"cpu", m.cpu}, {"cores", m.cores}, {"memory_gib", m.memory_gib}, {"os", m.os}}},
      {"load_average_1min_before", load[0]},
  };
  if (json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << "render: Panda + table + " << options.objects << " objects (" << r.triangles << " triangles), "
            << r.gl_renderer << " via EGL " << r.egl_platform << "\n"
            << "  four-camera sets  " << r.sets_per_s_128 << "/s at 128 px, " << r.sets_per_s_256
            << "/s at 256 px\n"
            << "  raw frames        " << r.frames_per_s_raw_128 << "/s at 128 px, " << r.frames_per_s_raw_256
            << "/s at 256 px\n"
            << "  set / (raw / 4)   " << r.set_vs_4_raw_128 << " at 128 px\n"
            << "  machine           " << eval::machine_summary(m) << "\n";
  return 0;
}

}  // namespace

void add_bench_render(CLI::App* bench, Action& action) {
  auto* cmd = bench->add_subcommand(
      "render", "four-camera RGB-D sets per second at 128 and 256 px, against raw frames");
  auto opts = std::make_shared<sim::RenderBenchOptions>();
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "print one JSON object");
  cmd->add_option("--objects", opts->objects, "coloured objects on the table")->check(CLI::Range(0, 12));
  cmd->add_option("--rounds", opts->rounds, "timed rounds (the best is reported)")->check(CLI::Range(1, 100));
  cmd->add_option("--seconds", opts->seconds_per_round, "seconds per measurement per round")
      ->check(CLI::Range(0.01, 60.0));
  cmd->callback([&action, opts, json] { action = [opts, json] { return run_bench_render(*opts, *json); }; });
}

}  // namespace tudp::tools
