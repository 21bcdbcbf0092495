// The subcommands of tudp-bench. Each add_* registers its options on `app` and, when chosen, sets
// `action` to the function main runs after parsing. Actions return the process exit code.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>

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

}  // namespace tudp::tools
