// `tudp-bench export DATASET... --format robomimic --out FILE.hdf5`: demos for other tools.
#include <iostream>

#include "sim/error.h"
#include "tasks/registry.h"
#include "tasks/robomimic.h"
#include "tools/commands.h"

namespace tudp::tools {
namespace {

struct ExportArgs {
  std::vector<std::string> datasets;
  std::string format = "robomimic", out, tasks = "all";
  int compression = 4;
  bool quiet = false;
};

int run_export(const ExportArgs& a) {
  namespace fs = std::filesystem;
  if (a.format != "robomimic") throw InputError("--format '" + a.format + "': expected robomimic");
  const fs::path out(a.out);
  if (out.extension() != ".hdf5" && out.extension() != ".h5")
    throw InputError("--out '" + a.out + "': expected a file name ending in .hdf5 or .h5");
  tasks::RobomimicOptions o;
  if (a.tasks != "all")
    for (const tasks::Task* t : tasks::select_tasks(a.tasks)) o.tasks.push_back(t->name());
  o.compression = a.compression;
  o.progress = !a.quiet;
  const std::vector<fs::path> datasets(a.datasets.begin(), a.datasets.end());
  const tasks::RobomimicSummary s = tasks::export_robomimic(datasets, out, o);
  std::cout << s.demos << " demos, " << s.samples << " samples into " << out.string() << " ("
            << s.bytes / 1000000.0 << " MB); masks:";
  for (const auto& [key, n] : s.demos_per_mask) std::cout << " " << key << " " << n;
  std::cout << "\n";
  return 0;
}

}  // namespace

void add_export_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "export",
      "datasets in robomimic's HDF5 layout (data/demo_<i>/{actions, obs/...}, mask/{train, valid})");
  auto a = std::make_shared<ExportArgs>();
  cmd->add_option("datasets", a->datasets,
                  "dataset folders (DIR/<task>/episode<k>); each episode's split gives its mask")
      ->required();
  cmd->add_option("--format", a->format, "the layout (robomimic)");
  cmd->add_option("--out", a->out, "the HDF5 file (.hdf5 or .h5)")->required();
  cmd->add_option("--tasks", a->tasks, "tasks to export, a,b,c or all");
  cmd->add_option("--compression", a->compression, "gzip level of the images, 0-9 (0: uncompressed)");
  cmd->add_flag("--quiet", a->quiet, "no progress on stderr");
  cmd->callback([&action, a] { action = [a] { return run_export(*a); }; });
}

}  // namespace tudp::tools
