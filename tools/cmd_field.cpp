// `tudp-bench field`: the velocity field a checkpoint denoises along, over a plane through one
// dataset sample's label action (the paper's velocity-field figure), as SVG, PNG and JSON.
#include <iostream>
#include <memory>

#include "eval/field_plot.h"
#include "eval/observations.h"
#include "policy/field.h"
#include "policy/probe.h"
#include "sim/error.h"
#include "sim/files.h"
#include "tools/commands.h"

namespace tudp::tools {
namespace {

struct FieldArgs {
  std::string checkpoint, data, tasks, out = "field";
  int sample = 0, resolution = 33;
  double half_width = 0;
  std::uint64_t seed = 0;
};

int run_field(const FieldArgs& a) {
  const eval::SampleOptions so = checkpoint_samples(a.checkpoint, a.tasks);
  const auto samples = eval::load_training_samples(a.data, so);
  if (a.sample < 0 || static_cast<std::size_t>(a.sample) >= samples.size()) {
    throw InputError("--sample " + std::to_string(a.sample) + ": " + a.data + " holds " +
                     std::to_string(samples.size()) + " samples" + (a.tasks.empty() ? "" : " of " + a.tasks) +
                     ", expected 0 to " + std::to_string(static_cast<long>(samples.size()) - 1));
  }
  policy::FieldOptions o;
  o.resolution = a.resolution;
  o.half_width = a.half_width;
  o.seed = a.seed;
  const policy::VelocityField f =
      policy::velocity_field(a.checkpoint, samples[static_cast<std::size_t>(a.sample)], a.sample, o);
  const std::filesystem::path stem(a.out);
  if (stem.has_parent_path()) create_output_directory(stem.parent_path(), "output directory (--out)");
  eval::write_field_files(f, stem);
  std::cout << policy::to_string(f.method) << " field of " << f.task << " sample " << a.sample << " (episode "
            << f.episode << "): " << stem.string() << ".svg, .png and .json\n";
  return 0;
}

}  // namespace

void add_field_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "field",
      "the velocity field of a checkpoint over a plane through a sample's label action (SVG, PNG, JSON)");
  auto a = std::make_shared<FieldArgs>();
  cmd->add_option("--checkpoint", a->checkpoint, "a checkpoint of tudp-bench train (TUDP or the baseline)")
      ->required();
  cmd->add_option("--data", a->data, "a dataset (tudp-bench demos --out)")->required();
  cmd->add_option("--sample", a->sample, "the sample's index, as tudp-bench probe --samples lists them");
  cmd->add_option("--tasks", a->tasks, "a,b or all: count samples of these tasks only (default: every task)");
  cmd->add_option("--resolution", a->resolution, "grid points per axis")->check(CLI::Range(3, 401));
  cmd->add_option("--half-width", a->half_width,
                  "m either side of the label (default 0: the whole workspace)")
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--seed", a->seed, "draws the noise of the checkpoint's own action, marked on the figure");
  cmd->add_option("--out", a->out, "writes OUT.svg, OUT.png and OUT.json (default: ./field)");
  cmd->callback([&action, a] { action = [a] { return run_field(*a); }; });
}

}  // namespace tudp::tools
