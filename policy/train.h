// Training TUDP or the time-varying diffusion baseline (torch-free interface). AdamW with cosine
// decay, a seeded data order and seeded noise per step (so a resumed run equals an uninterrupted one),
// a progress bar, a CSV training curve, and checkpoints every K steps and at the end.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "policy/config.h"
#include "policy/probe.h"
#include "policy/sample.h"
#include "policy/vocabulary.h"

namespace tudp::policy {

struct TrainOptions {
  std::filesystem::path out;  // checkpoints, curve.csv, config.json
  bool resume = false;        // continue from out/last.ckpt
  bool progress = true;
  // what begins each progress line ("train"; a plan's concurrent trainings add their job's name), and
  // whether those are whole lines every few seconds, never a redrawn bar, as where several trainings
  // share a terminal
  std::string progress_label = "train";
  bool progress_lines = false;
  // stop after this many steps of this invocation (a time-boxed run, resumed later); -1 = never
  int stop_after = -1;
  // samples of the validation split (demos --split val) that train.probe_every predicts; may be empty
  std::vector<Sample> validation;
};

struct TrainReport {
  int steps = 0;
  double wall_s = 0;
  // mean over this invocation's steps (one that resumed a finished run: over the curve's logged steps)
  double ms_per_step = 0;
  // the loss at the start and at the end of the last phase (TUDP: phase 2), means of the first and
  // last 10 % of its logged steps, over the whole run (a resumed one: the curve kept from before too)
  double first_loss = 0, last_loss = 0;
  std::filesystem::path checkpoint;
  std::string device;
  // the last probe's keyframe errors (empty when train.probe_every is 0), "all" last in each
  std::vector<KeyframeErrors> train_errors, validation_errors;
  // the same over the probed samples at an episode's start alone (start_keyframe_errors; empty when
  // the probe held none)
  std::vector<KeyframeErrors> train_first_errors, validation_first_errors;
};

// Which training samples each step's batch holds: uniform over the samples, or with an episode's
// start samples start_weight times as likely as any other (TrainConfig::start_weight)
class BatchDraw {
 public:
  BatchDraw(const std::vector<Sample>& samples, double start_weight);
  std::vector<std::int64_t> rows(int batch, std::uint64_t seed, int step) const;

 private:
  size_t size_;
  std::vector<double> cumulative_;  // empty: uniform
};

TrainReport train_policy(const std::vector<Sample>& samples, const Vocabulary& vocabulary,
                         const PolicyConfig& config, const TrainOptions& options);
// The same, releasing the samples once they are one batch: a training keeps its samples as tensors
// at the encoder's size (about 0.4 MB each with four cameras at 64 px) and the probe's few, so the
// observations as loaded (about 1.3 MB each at 128 px) need not stay beside them for the whole run
TrainReport train_policy(std::vector<Sample>&& samples, const Vocabulary& vocabulary,
                         const PolicyConfig& config, const TrainOptions& options);

// One operation's share of a profiled training step: its self time (the time inside it, less the
// operations it called) and its calls, per step
struct OpTime {
  std::string name;
  double ms_per_step = 0;
  double calls_per_step = 0;
};

// Timings for `bench policy` (synthetic inputs of the configured shapes): a training step (ms) of the
// method, and inference (ms, batch 1, encoder included) at each iteration count. With `profile`, the
// same steps run again under LibTorch's profiler: each operation's self time, largest first, and the
// profiled step's time (longer than train_step_ms by the profiler's cost per call, which inflates
// the many small operations)
struct PolicyTimings {
  double train_step_ms = 0;
  std::vector<std::pair<int, double>> infer_ms;  // (iterations, ms)
  double profiled_step_ms = 0;
  std::vector<OpTime> profile;
  bool objects_untimed = false;  // the config turns the task's objects, which the timed step left out
};
PolicyTimings time_policy(const PolicyConfig& config, const std::vector<int>& iterations, int repeats,
                          bool profile = false);

}  // namespace tudp::policy
