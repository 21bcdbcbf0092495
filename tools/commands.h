// The subcommands of tudp-bench. Each add_* registers its options on `app` and, when chosen, sets
// `action` to the function main runs after parsing. Actions return the process exit code.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>

namespace tudp::eval {
struct SampleOptions;
}

namespace tudp::tools {

using Action = std::function<int()>;

void add_info_command(CLI::App& app, Action& action);
void add_bench_command(CLI::App& app, Action& action);
void add_run_command(CLI::App& app, Action& action);
void add_demos_command(CLI::App& app, Action& action);  // also `tasks`
void add_bench_demos(CLI::App* bench, Action& action);
void add_train_command(CLI::App& app, Action& action);
void add_eval_command(CLI::App& app, Action& action);
void add_probe_command(CLI::App& app, Action& action);
void add_bench_eval(CLI::App* bench, Action& action);
void add_bench_policy(CLI::App* bench, Action& action);
void add_render_command(CLI::App& app, Action& action);
void add_report_command(CLI::App& app, Action& action);  // also `compare`
void add_video_command(CLI::App& app, Action& action);
void add_field_command(CLI::App& app, Action& action);
void add_export_command(CLI::App& app, Action& action);
// `bench render`, registered under `bench` by add_bench_command
void add_bench_render(CLI::App* bench, Action& action);

// the project's assets: $TUDP_ASSETS if set; else, for an installed binary (PREFIX/bin), the assets
// installed beside it (PREFIX/share/tudp-bench/assets); else the source tree's assets/ it was built from.
std::filesystem::path assets_dir();
// the robot every command loads: assets_dir()'s panda/panda.urdf
std::filesystem::path panda_urdf();

// the samples of a dataset as `checkpoint` reads them (its cameras, image size and history), of the
// tasks of `tasks` ("a,b,c", "all" or empty: every task the dataset holds)
eval::SampleOptions checkpoint_samples(const std::string& checkpoint, const std::string& tasks);

}  // namespace tudp::tools
