#include "policy/train.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "policy/data.h"
#include "policy/torch_runtime.h"
#include "policy/trainer.h"
#include "sim/error.h"

namespace tudp::policy {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

nn::Batch whole_dataset(const std::vector<Sample>& samples, const Vocabulary& v, const ModelConfig& c) {
  std::vector<const Observation*> obs;
  std::vector<const sim::Action*> targets;
  for (const Sample& s : samples) {
    check_observation(s.observation, c.cameras, c.image_size);
    obs.push_back(&s.observation);
    targets.push_back(&s.target);
  }
  return make_batch(obs, targets, v, c);
}

// the rows of step k: drawn uniformly from one generator per step, so any step can be reproduced
torch::Tensor batch_rows(int64_t n, int batch, std::uint64_t seed, int step) {
  Rng rng(seed_hash(Seed{seed}, "batch", {static_cast<std::uint64_t>(step)}));
  std::vector<int64_t> rows(static_cast<size_t>(batch));
  for (auto& r : rows) r = static_cast<int64_t>(rng.below(static_cast<std::uint64_t>(n)));
  return torch::tensor(rows, torch::kLong);
}

void draw(int step, int steps, const StepLosses& l, double samples_per_s, double eta_s) {
  const int width = 24, filled = width * step / std::max(1, steps);
  std::fprintf(stderr,
               "\rtrain [%s%s] %d/%d loss %.4f (phase %d: score %.4f noise %.4f gripper %.4f) %.0f samples/s "
               "ETA %.0fs  ",
               std::string(static_cast<size_t>(filled), '#').c_str(),
               std::string(static_cast<size_t>(width - filled), '.').c_str(), step, steps, l.total, l.phase,
               l.score, l.noise, l.gripper, samples_per_s, eta_s);
  std::fflush(stderr);
}

}  // namespace

TrainReport train_policy(const std::vector<Sample>& samples, const Vocabulary& vocabulary,
                         const PolicyConfig& config, const TrainOptions& options) {
  validate(config, "the training config");
  if (samples.empty()) throw InputError("no training samples (is the dataset empty?)");
  prepare_cpu_runtime(config.train.threads);
  const torch::Device device = choose_device(config.train.device);
  fs::create_directories(options.out);
  const nn::Batch data = whole_dataset(samples, vocabulary, config.model);

  Trainer trainer(config, vocabulary.size(), device);
  int start = 0;
  struct Logged {
    int phase;
    double loss, ms;
  };
  std::vector<Logged> logged;
  const fs::path last = options.out / "last.ckpt";
  const fs::path curve_path = options.out / "curve.csv";
  if (options.resume && fs::exists(last)) {
    start = trainer.load(last).value("step", 0);
    // the curve keeps what the checkpoint has seen; steps logged after it will be logged again
    std::ifstream in(curve_path);
    std::string line, kept;
    for (bool header = true; std::getline(in, line); header = false) {
      if (header) {
        kept += line + "\n";
        continue;
      }
      // step,phase,loss,score,noise,gripper,ms
      std::vector<double> v;
      std::stringstream fields(line);
      try {
        for (std::string f; std::getline(fields, f, ',');) v.push_back(std::stod(f));
      } catch (const std::exception&) {
        v.clear();
      }
      if (v.size() != 7) {
        throw InputError("'" + curve_path.string() + "' has a line that is not step,phase,loss,score,noise," +
                         "gripper,ms: '" + line + "'");
      }
      if (v[0] > start) continue;
      kept += line + "\n";
      logged.push_back({static_cast<int>(v[1]), v[2], v[6]});
    }
    std::ofstream(curve_path) << kept;
  } else {
    std::ofstream(curve_path) << "step,phase,loss,score,noise,gripper,ms\n";
  }
  {
    std::ofstream cfg(options.out / "config.json");
    cfg << to_json(config).dump(2) << "\n";
  }
  std::ofstream curve(curve_path, std::ios::app);

  TrainReport report;
  report.device = device.str();
  const auto t0 = Clock::now();
  for (int step = start; step < config.train.steps; ++step) {
    const auto s0 = Clock::now();
    const torch::Tensor rows = batch_rows(data.image.size(0), config.train.batch, config.train.seed, step);
    const StepLosses l = trainer.step(data, rows, step);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - s0).count();
    const int done = step + 1;
    if (done % config.train.log_every == 0 || done == config.train.steps) {
      curve << done << "," << l.phase << "," << l.total << "," << l.score << "," << l.noise << ","
            << l.gripper << "," << ms << "\n";
      curve.flush();
      logged.push_back({l.phase, l.total, ms});
    }
    if (done % config.train.checkpoint_every == 0 || done == config.train.steps) {
      trainer.save(options.out / ("step_" + std::to_string(done) + ".ckpt"), done, vocabulary);
      trainer.save(last, done, vocabulary);
    }
    if (options.progress) {
      const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      const double rate = (done - start) / std::max(elapsed, 1e-9);
      draw(done, config.train.steps, l, rate * config.train.batch,
           (config.train.steps - done) / std::max(rate, 1e-9));
    }
    ++report.steps;
    if (options.stop_after >= 0 && report.steps >= options.stop_after) break;
  }
  if (options.progress) std::fprintf(stderr, "\n");
  report.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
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
  report.checkpoint = last;
  return report;
}

}  // namespace tudp::policy
