// `tudp-bench demos`: scripted demonstrations into a dataset; `tudp-bench tasks`: the registry;
// `tudp-bench bench demos`: scripted success, keyframes and demos per minute.
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "eval/machine.h"
#include "sim/error.h"
#include "sim/names.h"
#include "tasks/demo.h"
#include "tasks/generate.h"
#include "tasks/registry.h"
#include "tools/commands.h"

namespace tudp::tools {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

// where `bench demos` leaves its measured keyframe means, for `tasks --json`
fs::path keyframes_file() {
  return fs::path("results") / "bench" / "demos.json";
}

struct DemosArgs {
  std::string tasks = "all";
  std::string split = "train";
  int episodes = 10;
  int workers = 1;
  std::string out;
  std::uint64_t seed = 0;
  int size = 128;
  std::string cameras = "front,left_shoulder,right_shoulder,wrist";
  int every_nth = 0;
  double perturb = 0.0;
  std::string perturb_label = "executed";
  int approaches = 1;
  bool quiet = false;
};

tasks::GenerateOptions options_from(const DemosArgs& a) {
  tasks::GenerateOptions o;
  for (const tasks::Task* t : tasks::select_tasks(a.tasks)) o.tasks.push_back(t->name());
  o.split = tasks::parse_split(a.split);
  o.episodes = a.episodes;
  o.workers = a.workers;
  o.out = a.out;
  o.base_seed = Seed{a.seed};
  o.write.image_size = a.size;
  o.write.cameras = split_list(a.cameras);
  o.write.every_nth = a.every_nth;
  o.demo.perturb_m = a.perturb;
  o.demo.perturb_label = parse_name(tasks::kPerturbLabelNames, a.perturb_label, "--perturb-label");
  o.approaches = a.approaches;
  o.urdf = panda_urdf();
  o.progress = !a.quiet;
  return o;
}

json report_json(const tasks::GenerateReport& r, int episodes) {
  json tasks = json::object();
  for (const auto& [name, t] : r.tasks) {
    // scripted success: the share of episodes whose first scripted demo succeeded (RLBench discards
    // and retries the others; we want to need few retries)
    const int episodes_seen = t.complete + t.failed;
    tasks[name] = {
        {"written", t.written},
        {"skipped", t.skipped},
        {"failed", t.failed},
        {"retries", t.demos_tried - t.complete},
        {"scripted_success", episodes_seen > 0 ? static_cast<double>(t.first_try) / episodes_seen : 0.0},
        {"keyframes_mean", t.keyframes_mean},
        {"failures", t.failures}};
  }
  return {{"tasks", tasks},
          {"episodes_per_task", episodes},
          {"wall_s", r.wall_s},
          {"demos_per_min", r.demos_per_min}};
}

int run_demos(const DemosArgs& a) {
  if (a.out.empty()) throw InputError("--out DIR is required");
  const tasks::GenerateOptions o = options_from(a);
  const tasks::GenerateReport r = tasks::generate_demos(o);
  for (const auto& [name, t] : r.tasks) {
    std::cout << name << ": " << t.written << " written, " << t.skipped << " already there, " << t.failed
              << " failed; keyframes per demo " << t.keyframes_mean << "\n";
    for (const auto& f : t.failures) std::cout << "  " << f << "\n";
  }
  std::cout << r.written << " demos in " << r.wall_s << " s (" << r.demos_per_min << " per minute) into "
            << a.out << "\n";
  return 0;
}

int run_tasks(bool as_json) {
  json measured = json::object();
  if (std::ifstream f(keyframes_file()); f) {
    try {
      measured = json::parse(f).value("tasks", json::object());
    } catch (const json::exception&) {
      measured = json::object();
    }
  }
  json out = json::array();
  int variations = 0;
  for (const tasks::Task* t : tasks::all_tasks()) {
    json e = {{"name", t->name()},
              {"variations", t->variations()},
              {"instructions", t->templates()},
              {"single_view", t->single_view()},
              {"reference_keyframes", t->reference_keyframes()},
              {"keyframes_mean", nullptr}};
    if (measured.contains(t->name())) e["keyframes_mean"] = measured[t->name()].value("keyframes_mean", 0.0);
    variations += t->variations();
    out.push_back(e);
  }
  if (as_json) {
    std::cout << out.dump(2) << "\n";
  } else {
    for (const auto& e : out) {
      std::cout << e["name"].get<std::string>() << "  " << e["variations"] << " variations"
                << (e["single_view"].get<bool>() ? ", single-view" : "") << "\n";
    }
    std::cout << out.size() << " tasks, " << variations << " variations\n";
  }
  return 0;
}

int run_bench_demos(DemosArgs a, bool as_json) {
  // a fresh dataset in a scratch folder: every demo is generated and timed
  const fs::path scratch = fs::temp_directory_path() / ("tudp_bench_demos_" + std::to_string(::getpid()));
  fs::remove_all(scratch);
  a.out = scratch.string();
  tasks::GenerateOptions o = options_from(a);
  o.progress = !as_json;
  const tasks::GenerateReport r = tasks::generate_demos(o);
  fs::remove_all(scratch);
  json j = report_json(r, a.episodes);
  j["benchmark"] = "demos";
  j["workers"] = a.workers;
  j["image_size"] = a.size;
  j["cameras"] = split_list(a.cameras);
  const eval::Machine m = eval::describe_machine();
  j["machine"] = {{"cpu", m.cpu}, {"cores", m.cores}, {"memory_gib", m.memory_gib}, {"os", m.os}};
  if (as_json) {
    std::cout << j.dump(2) << "\n";
  } else {
    for (const auto& [name, t] : j["tasks"].items()) {
      std::cout << name << ": scripted success " << t["scripted_success"] << ", keyframes "
                << t["keyframes_mean"] << "\n";
    }
    std::cout << "demos per minute: " << j["demos_per_min"] << "\n";
  }
  return 0;
}

void add_demo_options(CLI::App* cmd, DemosArgs& a) {
  cmd->add_option("--tasks", a.tasks, "a,b,c or all");
  cmd->add_option("--split", a.split, "train, val or test")->check(CLI::IsMember({"train", "val", "test"}));
  cmd->add_option("--workers", a.workers, "worker processes")->check(CLI::Range(1, 256));
  cmd->add_option("--seed", a.seed, "base seed of the dataset");
  cmd->add_option("--size", a.size, "image size (px)")->check(CLI::Range(16, 2048));
  cmd->add_option("--cameras", a.cameras, "cameras, comma-separated");
  cmd->add_option("--every-nth", a.every_nth, "also store every n-th frame between keyframes (0 = off)")
      ->check(CLI::Range(0, 1000));
  cmd->add_option("--perturb", a.perturb,
                  "move each approach (the waypoint before a grasp or release) by up to this many m per axis")
      ->check(CLI::Range(0.0, 0.1));
  cmd->add_option(
         "--perturb-label", a.perturb_label,
         "with --perturb: a perturbed approach's keyframe is labelled with the pose the robot went to "
         "(executed) or the script's own approach (intended)")
      ->check(CLI::IsMember(name_list(tasks::kPerturbLabelNames)));
  cmd->add_option("--approaches", a.approaches,
                  "with --perturb: episodes per scene, each with its own perturbed approaches "
                  "(episode k shows scene k / N)")
      ->check(CLI::Range(1, 100));
}

}  // namespace

void add_demos_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("demos",
                                 "scripted demonstrations into a dataset (resumable, any number of workers)");
  auto a = std::make_shared<DemosArgs>();
  add_demo_options(cmd, *a);
  cmd->add_option("--episodes", a->episodes, "episodes per task")->check(CLI::Range(1, 100000));
  cmd->add_option("--out", a->out, "dataset folder")->required();
  cmd->add_flag("--quiet", a->quiet, "no progress on stderr");
  cmd->callback([&action, a] { action = [a] { return run_demos(*a); }; });

  auto* list =
      app.add_subcommand("tasks", "the registered tasks, their variations and instruction templates");
  auto as_json = std::make_shared<bool>(false);
  list->add_flag("--json", *as_json, "one JSON array");
  list->callback([&action, as_json] { action = [as_json] { return run_tasks(*as_json); }; });
}

void add_bench_demos(CLI::App* bench, Action& action) {
  auto* cmd = bench->add_subcommand("demos", "scripted success, keyframes and demos per minute (4 cameras)");
  auto a = std::make_shared<DemosArgs>();
  a->episodes = 100;
  a->workers = 2;
  add_demo_options(cmd, *a);
  cmd->add_option("--episodes", a->episodes, "episodes (seeds) per task")->check(CLI::Range(1, 100000));
  auto as_json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *as_json, "print one JSON object");
  cmd->callback([&action, a, as_json] { action = [a, as_json] { return run_bench_demos(*a, *as_json); }; });
}

}  // namespace tudp::tools
