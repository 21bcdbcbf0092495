// `tudp-bench render --out DIR [--size N] [--cameras a,b,...] [--task NAME --variation V --seed S]`:
// the robot at its start pose over the table with a few coloured objects (or, with --task, that
// task's first observation), rendered by each camera of the rig; see tools/render_files.h
// for the files. Everything is rendered and written into a temporary folder inside DIR first and
// moved into place only when all files exist, so a failure leaves nothing half-written.
#include <unistd.h>

#include <iostream>
#include <sstream>

#include "sim/camera.h"
#include "sim/demo_scene.h"
#include "sim/error.h"
#include "sim/renderer.h"
#include "sim/world.h"
#include "tasks/env.h"
#include "tasks/registry.h"
#include "tools/commands.h"
#include "tools/egl_env.h"
#include "tools/render_files.h"

namespace tudp::tools {
namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  std::string out;
  int size = 128;
  std::string cameras;  // comma-separated; empty = the four of the multi-view setting
  std::string task;     // empty: the demo scene
  int variation = 0;
  std::uint64_t seed = 0;
};

std::vector<std::string> split_names(const std::string& list) {
  std::vector<std::string> names;
  std::istringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    if (name.empty()) throw InputError("an empty camera name");
    names.push_back(name);
  }
  return names;
}

// creates `dir` (and parents) and a fresh temporary folder inside it
fs::path make_staging_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError("--out '" + dir.string() + "': cannot create the output directory" +
                     (ec ? " (" + ec.message() + ")" : std::string(" (a file is in the way)")));
  }
  const fs::path staging = dir / (".render-tmp-" + std::to_string(::getpid()));
  fs::remove_all(staging, ec);
  if (!fs::create_directory(staging, ec) || ec) {
    throw InputError("--out '" + dir.string() + "': the directory is not writable" +
                     (ec ? " (" + ec.message() + ")" : ""));
  }
  return staging;
}

int run_render(const RenderArgs& args) {
  // check every input before touching the disk or the GPU
  if (args.size < sim::kMinImageSize || args.size > sim::kMaxImageSize) {
    throw InputError("--size " + std::to_string(args.size) + ": expected an image size from " +
                     std::to_string(sim::kMinImageSize) + " to " + std::to_string(sim::kMaxImageSize) +
                     " px");
  }
  sim::CameraRig rig;
  try {
    rig = sim::make_camera_rig(args.cameras.empty() ? sim::default_camera_names() : split_names(args.cameras),
                               args.size);
  } catch (const InputError& e) {
    throw InputError("--cameras '" + args.cameras + "': " + e.what());
  }
  const sim::EglOptions egl = egl_options_from_env();

  // the scene: a task's first observation, or the robot at its start pose, the table, five objects
  const auto robot = std::make_shared<const sim::RobotModel>(sim::RobotModel::from_urdf_file(panda_urdf()));
  const sim::TableConfig table;
  std::unique_ptr<tasks::TaskEnv> env;
  std::unique_ptr<sim::World> demo;
  std::string instruction;
  if (!args.task.empty()) {
    env = std::make_unique<tasks::TaskEnv>(tasks::find_task(args.task), robot);
    const tasks::EpisodeInfo info = env->reset(args.variation, Seed{args.seed});
    if (!info.placed)
      throw InputError("--task " + args.task + ": no valid placement: " + info.placement_problem);
    instruction = info.instructions.front();
  } else {
    demo = std::make_unique<sim::World>(sim::PhysicsConfig{}, table, robot);
    sim::add_demo_objects(*demo, table, 5);
  }
  sim::World& world = env ? env->world() : *demo;

  sim::RenderOptions options;
  options.egl = egl;
  std::unique_ptr<sim::Renderer> made;
  try {
    made = std::make_unique<sim::Renderer>(options);
  } catch (const InputError& e) {
    const std::string note = egl_env_note();
    throw InputError(std::string(e.what()) +
                     (note.empty() ? "" : "\n(set in the environment: " + note + ")"));
  }
  sim::Renderer& renderer = *made;
  renderer.load(world);
  std::vector<sim::CameraFrame> frames;
  renderer.render(world, rig, frames);

  // write into the staging folder, then move every file into place
  const fs::path dir(args.out);
  const fs::path staging = make_staging_dir(dir);
  try {
    for (size_t i = 0; i < frames.size(); ++i) write_camera_files(staging, rig.cameras[i], frames[i], world);
    for (const auto& entry : fs::directory_iterator(staging))
      fs::rename(entry.path(), dir / entry.path().filename());
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove_all(staging, ec);
    throw InputError("--out '" + dir.string() + "': " + e.what());
  }
  fs::remove(staging);
  std::cout << "rendered " << frames.size() << " camera(s) at " << rig.size << "x" << rig.size << " with "
            << renderer.egl_info().gl_renderer << " (EGL " << renderer.egl_info().platform << ") into "
            << dir.string() << "\n";
  if (!instruction.empty()) std::cout << "instruction: " << instruction << "\n";
  return 0;
}

}  // namespace

void add_render_command(CLI::App& app, Action& action) {
  auto* cmd =
      app.add_subcommand("render", "render the robot, table and objects from each camera to PNG + JSON");
  auto args = std::make_shared<RenderArgs>();
  cmd->add_option("--out", args->out, "output directory")->required();
  cmd->add_option("--size", args->size, "image width = height in pixels (128; 256 is the paper's)");
  cmd->add_option("--cameras", args->cameras,
                  "comma-separated cameras: " + sim::rig_camera_list() + " (default: the first four)");
  cmd->add_option("--task", args->task, "render this task's first observation (see `tudp-bench tasks`)");
  cmd->add_option("--variation", args->variation, "the task's variation")->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", args->seed, "the episode seed");
  cmd->callback([&action, args] { action = [args] { return run_render(*args); }; });
}

}  // namespace tudp::tools
