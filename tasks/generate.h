// Generating a dataset of scripted demos with worker processes. Each (task, episode) is a job whose
// output depends only on (base seed, task, split, episode), so the dataset is the same bytes for any
// number of workers. Workers are forked processes with their own world and EGL context; a worker
// that crashes costs the episode it was writing (recorded as failed), never the batch. Episodes
// already complete are skipped, so a killed run is finished by running it again.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tasks/dataset.h"
#include "tasks/env.h"

namespace tudp::tasks {

struct GenerateOptions {
  std::filesystem::path out;
  std::filesystem::path urdf;
  std::vector<std::string> tasks;
  Split split = Split::kTrain;
  int episodes = 10;  // per task
  // Perturbed approaches per scene (needs demo.perturb_m > 0): episode k shows scene k / approaches
  // (its seed and variation those of episode k / approaches with 1) with perturbation draw
  // k % approaches, so 50 episodes at 5 are 10 scenes with 5 approaches each; 1 = a scene per episode
  int approaches = 1;
  int workers = 1;
  Seed base_seed{0};
  WriteOptions write;
  DemoOptions demo;
  EnvConfig env;
  bool progress = true;  // a progress bar on stderr
};

struct TaskReport {
  int written = 0;                    // this run
  int skipped = 0;                    // already complete
  int failed = 0;                     // every try failed, or the worker crashed
  int demos_tried = 0;                // tries summed over the complete episodes on disk
  int first_try = 0;                  // complete episodes whose first scripted demo succeeded
  int complete = 0;                   // complete episodes on disk
  double keyframes_mean = 0;          // over every complete episode on disk
  std::vector<std::string> failures;  // "episode k: why"
};

struct GenerateReport {
  std::map<std::string, TaskReport> tasks;
  double wall_s = 0;
  int written = 0;
  double demos_per_min = 0;  // episodes written per minute of wall time
};

// the resolved config written beside every episode (no worker count, no times: bytes must not vary)
nlohmann::json generation_config(const GenerateOptions& options);

GenerateReport generate_demos(const GenerateOptions& options);

}  // namespace tudp::tasks
