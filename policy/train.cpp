#include "policy/train.h"

#if defined(__GLIBC__)
#include <malloc.h>  // malloc_trim
#endif

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>

#include "policy/data.h"
#include "policy/predict.h"
#include "policy/torch_runtime.h"
#include "policy/trainer.h"
#include "sim/error.h"
#include "sim/files.h"
#include "sim/progress.h"

namespace tudp::policy {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// `release`, when given, is `samples`: each sample's pixels are freed once its row is written, so
// that the images are held once, not twice, while the tensors fill
nn::Batch whole_dataset(const std::vector<Sample>& samples, const Vocabulary& v, const ModelConfig& c,
                        std::vector<Sample>* release = nullptr) {
  std::vector<const Observation*> obs;
  std::vector<const sim::Action*> targets;
  size_t paraphrases = 0;
  for (const Sample& s : samples) {
    check_observation(s.observation, c.cameras, c.image_size);
    obs.push_back(&s.observation);
    targets.push_back(&s.target);
    paraphrases = std::max(paraphrases, s.paraphrases.size());
  }
  std::function<void(size_t)> written;
  if (release) {
    written = [release](size_t i) {
      release_images((*release)[i].observation);
#if defined(__GLIBC__)
      // glibc keeps freed pixels (each under its growing mmap threshold) in its heap; give them back
      if (i % 256 == 255) malloc_trim(0);
#endif
    };
  }
  nn::Batch b = make_batch(obs, targets, v, c, written);
  for (size_t i = 0; i < samples.size(); ++i) {
    if (!samples[i].focus) continue;
    const auto y = normalize_position(*samples[i].focus, c);
    for (int d = 0; d < 3; ++d) b.focus[static_cast<int64_t>(i)][d] = y[static_cast<size_t>(d)];
    b.has_focus[static_cast<int64_t>(i)] = 1.0F;
  }
  if (paraphrases > 0) {
    // every paraphrase's words; a sample without any keeps its own instruction
    const int64_t B = b.words.size(0), P = static_cast<int64_t>(paraphrases);
    b.paraphrase_words = torch::zeros({B, P, c.max_words}, torch::kLong);
    b.paraphrase_count = torch::ones({B}, torch::kLong);
    for (int64_t i = 0; i < B; ++i) {
      const auto& list = samples[static_cast<size_t>(i)].paraphrases;
      if (list.empty()) {
        b.paraphrase_words[i][0].copy_(b.words[i]);
        continue;
      }
      b.paraphrase_count[i] = static_cast<int64_t>(list.size());
      for (size_t k = 0; k < list.size(); ++k) {
        const auto ids = v.encode(list[k], c.max_words);
        b.paraphrase_words[i][static_cast<int64_t>(k)].copy_(torch::tensor(ids, torch::kLong));
      }
    }
  }
  return b;
}

// the rows of the training samples that a probe predicts: every k-th, at most `n`
std::vector<size_t> probe_rows(size_t total, int n) {
  std::vector<size_t> rows;
  const size_t stride = std::max<size_t>(1, (total + static_cast<size_t>(n) - 1) / static_cast<size_t>(n));
  for (size_t i = 0; i < total; i += stride) rows.push_back(i);
  return rows;
}

// keeps the lines of a CSV whose first field is at most `step` (and the header)
void truncate_csv(const fs::path& path, int step) {
  std::ifstream in(path);
  if (!in) return;
  std::string line, kept;
  for (bool header = true; std::getline(in, line); header = false) {
    if (!header) {
      try {
        if (std::stoi(line.substr(0, line.find(','))) > step) continue;
      } catch (const std::exception&) {
        throw InputError("'" + path.string() + "' has a line that does not start with a step: '" + line +
                         "'");
      }
    }
    kept += line + "\n";
  }
  in.close();
  write_file_atomic(path, kept);
}

// the losses of a step, for the progress line
std::string losses_text(const StepLosses& l, double samples_per_s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "loss %.4f (phase %d: score %.4f noise %.4f gripper %.4f)  %.0f samples/s",
                l.total, l.phase, l.score, l.noise, l.gripper, samples_per_s);
  return buf;
}

// probe.csv's lines of one probe: a line per task of the split
void append_probe_rows(std::ostream& csv, int step, const std::string& split,
                       const std::vector<KeyframeErrors>& errors) {
  for (const KeyframeErrors& e : errors) {
    csv << step << "," << split << "," << e.task << "," << e.samples << "," << e.position_median_cm << ","
        << e.position_p90_cm << "," << e.rotation_median_deg << "," << e.open_accuracy << ","
        << e.collide_accuracy << "," << e.iterations_mean << "\n";
  }
  csv.flush();
}

// curve.csv's columns: a probed step's median position errors (cm) over the probed training and
// validation samples, then over their episode starts alone (the first keyframe's); empty on other
// steps. Curves written before the last two were added have 9 columns, before the probe 7
constexpr const char* kCurveHeader =
    "step,phase,loss,score,noise,gripper,ms,train_pos_cm,val_pos_cm,train_first_pos_cm,val_first_pos_cm";

// a logged step of the curve: its phase, loss and time
struct Logged {
  int phase;
  double loss, ms;
};

// keeps the lines of curve.csv a checkpoint of step `start` has seen (steps logged after it will be
// logged again) and returns them
std::vector<Logged> keep_curve_until(const fs::path& curve_path, int start) {
  std::vector<Logged> logged;
  std::ifstream in(curve_path);
  std::string line, kept;
  for (bool header = true; std::getline(in, line); header = false) {
    if (header) {  // today's, whatever the rows before the resume hold (the readers take either)
      kept += std::string(kCurveHeader) + "\n";
      continue;
    }
    // kCurveHeader's 11 fields, or the first 9 or 7; the probe's may be empty
    std::vector<double> v;
    std::stringstream fields(line);
    try {
      int k = 0;
      for (std::string f; std::getline(fields, f, ','); ++k)
        v.push_back(k >= 7 && f.empty() ? -1 : std::stod(f));
      if (!line.empty() && line.back() == ',') v.push_back(-1);
    } catch (const std::exception&) {
      v.clear();
    }
    if (v.size() != 7 && v.size() != 9 && v.size() != 11) {
      throw InputError("'" + curve_path.string() + "' has a line that is not " + kCurveHeader +
                       " (or its first 9 or 7 fields): '" + line + "'");
    }
    if (v[0] > start) continue;
    kept += line + "\n";
    logged.push_back({static_cast<int>(v[1]), v[2], v[6]});
  }
  write_file_atomic(curve_path, kept);
  return logged;
}

// The report's time per step (of the steps run, else of the logged ones: a finished run resumed), and
// its first and last loss: the means over the first and the last tenth of the logged steps of the
// last phase
void summarise(const std::vector<Logged>& logged, double wall_s, TrainReport& report) {
  report.wall_s = wall_s;
  if (report.steps > 0) {
    report.ms_per_step = 1000.0 * report.wall_s / report.steps;
  } else if (!logged.empty()) {
    for (const Logged& l : logged) report.ms_per_step += l.ms / static_cast<double>(logged.size());
  }
  std::vector<double> last_phase;
  for (const Logged& l : logged) {
    if (l.phase == logged.back().phase) last_phase.push_back(l.loss);
  }
  if (!last_phase.empty()) {
    const size_t k = std::max<size_t>(1, last_phase.size() / 10);
    for (size_t i = 0; i < k; ++i) {
      report.first_loss += last_phase[i] / static_cast<double>(k);
      report.last_loss += last_phase[last_phase.size() - 1 - i] / static_cast<double>(k);
    }
  }
}

// Where a run starts: from its last checkpoint when resumed (the curve kept up to it, the probes
// before it), else from step 0 with the curve's and probes' headers written. A finished run resumed
// probes its last step again, so that its report carries the figures (`finished`).
struct RunStart {
  int start = 0;
  bool finished = false;
  std::vector<Logged> logged;
};
RunStart begin_run(Trainer& trainer, const PolicyConfig& config, const TrainOptions& options) {
  const fs::path last = options.out / "last.ckpt", curve_path = options.out / "curve.csv",
                 probe_path = options.out / "probe.csv";
  RunStart r;
  if (options.resume && fs::exists(last)) {
    r.start = trainer.load(last).value("step", 0);
    r.finished = r.start >= config.train.steps && config.train.probe_every > 0;
    r.logged = keep_curve_until(curve_path, r.start);
    truncate_csv(probe_path, r.finished ? r.start - 1 : r.start);
  } else {
    write_file_atomic(curve_path, std::string(kCurveHeader) + "\n");
    write_file_atomic(probe_path,
                      "step,split,task,samples,position_median_cm,position_p90_cm,rotation_median_deg,"
                      "open_accuracy,collide_accuracy,iterations_mean\n");
  }
  return r;
}

// one row of curve.csv: the step's losses and time, and the probe's median position errors when the
// step was probed (`probed`)
void append_curve_row(std::ofstream& curve, int done, const StepLosses& l, double ms,
                      const TrainReport* probed) {
  curve << done << "," << l.phase << "," << l.total << "," << l.score << "," << l.noise << "," << l.gripper
        << "," << ms;
  // the "all" row's median of each probe's list (empty where the probe had none), or four empties
  if (probed) {
    const std::vector<KeyframeErrors>* lists[] = {&probed->train_errors, &probed->validation_errors,
                                                  &probed->train_first_errors,
                                                  &probed->validation_first_errors};
    for (const auto* errors : lists) {
      curve << ",";
      if (!errors->empty()) curve << errors->back().position_median_cm;
    }
  } else {
    curve << ",,,,";
  }
  curve << "\n";
  curve.flush();
}

}  // namespace

BatchDraw::BatchDraw(const std::vector<Sample>& samples, double start_weight) : size_(samples.size()) {
  if (start_weight == 1.0) return;  // uniform: the draw of every run before the setting
  cumulative_.reserve(samples.size());
  double sum = 0;
  for (const Sample& s : samples) {
    sum += at_episode_start(s.observation) ? start_weight : 1.0;
    cumulative_.push_back(sum);
  }
}

// drawn from one generator per step, so that any step can be reproduced (a resumed run's too)
std::vector<std::int64_t> BatchDraw::rows(int batch, std::uint64_t seed, int step) const {
  TUDP_DEMAND(size_ > 0 && batch > 0, "a batch is drawn from no samples");
  Rng rng(seed_hash(Seed{seed}, "batch", {static_cast<std::uint64_t>(step)}));
  std::vector<std::int64_t> rows(static_cast<size_t>(batch));
  for (auto& r : rows) {
    if (cumulative_.empty()) {
      r = static_cast<std::int64_t>(rng.below(static_cast<std::uint64_t>(size_)));
    } else {
      const double u = rng.uniform() * cumulative_.back();
      const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), u);
      r = std::min<std::int64_t>(it - cumulative_.begin(), static_cast<std::int64_t>(size_) - 1);
    }
  }
  return rows;
}

namespace {
// train_policy's body; `release`, when given, is `samples`, emptied once they are one batch
TrainReport train_samples(const std::vector<Sample>& samples, std::vector<Sample>* release,
                          const Vocabulary& vocabulary, const PolicyConfig& given,
                          const TrainOptions& options) {
  validate(given, "the training config");
  if (samples.empty()) throw InputError("no training samples (is the dataset empty?)");
  // the training keyframes' box goes into config.json and every checkpoint (model.clamp_position)
  PolicyConfig config = given;
  config.model = with_position_bounds(given.model, samples);
  prepare_cpu_runtime(config.train.threads);
  const torch::Device device = choose_device(config.train.device);
  create_output_directory(options.out, "training directory (--out)");
  const nn::Batch data = whole_dataset(samples, vocabulary, config.model, release);
  const BatchDraw draw(samples, config.train.start_weight);
  if (config.train.turns_objects() && !data.object.defined()) {
    throw InputError(
        "train.object_yaw_deg and object_shift_m need every training sample's object masks "
        "(eval::training_sample_options loads them)");
  }

  Trainer trainer(config, vocabulary.size(), device);
  const fs::path last = options.out / "last.ckpt";
  RunStart begun = begin_run(trainer, config, options);
  const int start = begun.start;
  std::vector<Logged>& logged = begun.logged;
  write_file_atomic(options.out / "config.json", to_json(config).dump(2) + "\n");
  std::ofstream curve(options.out / "curve.csv", std::ios::app);
  std::ofstream probe_csv(options.out / "probe.csv", std::ios::app);

  // the probes: a fixed subset of the training samples and every validation sample
  const std::vector<size_t> train_rows = probe_rows(samples.size(), config.train.probe_samples);
  std::vector<Sample> train_probe;
  for (size_t i : train_rows) train_probe.push_back(samples[i]);
  if (release) {
    std::vector<Sample>().swap(*release);
#if defined(__GLIBC__)
    malloc_trim(0);
#endif
  }
  nn::Batch val_data;
  if (!options.validation.empty() && config.train.probe_every > 0) {
    val_data = whole_dataset(options.validation, vocabulary, config.model);
  }
  TrainReport report;
  auto run_probe = [&](int done) {
    const LoadOptions load;
    const AveragedWeights averaged(trainer);  // what a checkpoint of this step would predict
    // every sample's errors as `split`, the episode starts' alone as `split`_first
    auto one = [&](const std::vector<Sample>& set, const nn::Batch& batch, const std::string& split,
                   std::vector<KeyframeErrors>& errors, std::vector<KeyframeErrors>& first) {
      const auto predicted = predict_rows(trainer, config, batch, load, config.train.seed, 64);
      errors = keyframe_errors(set, predicted);
      first = start_keyframe_errors(set, predicted);
      append_probe_rows(probe_csv, done, split, errors);
      append_probe_rows(probe_csv, done, split + "_first", first);
    };
    one(train_probe,
        data.index(torch::tensor(std::vector<int64_t>(train_rows.begin(), train_rows.end()), torch::kLong)),
        "train", report.train_errors, report.train_first_errors);
    if (val_data.image.defined()) {
      one(options.validation, val_data, "val", report.validation_errors, report.validation_first_errors);
    }
  };

  report.device = device.str();
  if (begun.finished) run_probe(start);  // the same figures as the first time: the same weights and samples
  const auto t0 = Clock::now();
  ProgressOptions shown = progress_options(options.progress);
  if (options.progress_lines && shown.mode != ProgressMode::kQuiet) shown.mode = ProgressMode::kLines;
  Progress progress(options.progress_label, "steps", config.train.steps, start, shown);
  for (int step = start; step < config.train.steps; ++step) {
    const auto s0 = Clock::now();
    const torch::Tensor rows =
        torch::tensor(draw.rows(config.train.batch, config.train.seed, step), torch::kLong);
    const StepLosses l = trainer.step(data, rows, step);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - s0).count();
    const int done = step + 1;
    const bool probe_now =
        config.train.probe_every > 0 && (done % config.train.probe_every == 0 || done == config.train.steps);
    if (probe_now) run_probe(done);
    if (done % config.train.log_every == 0 || done == config.train.steps || probe_now) {
      append_curve_row(curve, done, l, ms, probe_now ? &report : nullptr);
      logged.push_back({l.phase, l.total, ms});
    }
    if (done % config.train.checkpoint_every == 0 || done == config.train.steps) {
      trainer.save(options.out / ("step_" + std::to_string(done) + ".ckpt"), done, vocabulary);
      trainer.save(last, done, vocabulary);
    }
    if (progress.mode() != ProgressMode::kQuiet) {
      const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      progress.update(done, losses_text(l, (done - start) * config.train.batch / std::max(elapsed, 1e-9)));
    }
    ++report.steps;
    if (options.stop_after >= 0 && report.steps >= options.stop_after) break;
  }
  progress.finish();
  summarise(logged, std::chrono::duration<double>(Clock::now() - t0).count(), report);
  report.checkpoint = last;
  return report;
}
}  // namespace

TrainReport train_policy(const std::vector<Sample>& samples, const Vocabulary& vocabulary,
                         const PolicyConfig& config, const TrainOptions& options) {
  return train_samples(samples, nullptr, vocabulary, config, options);
}

TrainReport train_policy(std::vector<Sample>&& samples, const Vocabulary& vocabulary,
                         const PolicyConfig& config, const TrainOptions& options) {
  return train_samples(samples, &samples, vocabulary, config, options);
}

}  // namespace tudp::policy
