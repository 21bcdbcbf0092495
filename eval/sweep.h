// Sweep plans (`tudp-bench sweep PLAN.yaml`, and the presets of `tudp-bench run`): a plan names the
// data, the training budget and the rows of the tables to fill (methods x settings x ablations x
// iteration counts x tasks x repeats); expand() turns it into jobs: one data job, one training job per
// distinct training config (method, cameras, resolved policy config) and one evaluation job per row
// and setting. Jobs are run one by one by run_job() in any order their stages allow (data, then
// train, then eval), locally or as a Slurm job array over a shared directory.
//
// The plan, as YAML (eval/plans/ and eval/presets/ hold examples):
//   name: quick                      # required
//   seed: 0                          # base seed of the dataset (train split) and of every training
//   workers: 2                       # worker processes of demos and evaluation
//   train_workers: 1                 # trainings run at once by sweep and run (default 1), each with
//                                    # cores / train_workers torch threads: on a CPU, where one
//                                    # training's threads leave cores idle (results/bench)
//   tasks: all                       # or a list; the single setting keeps the single-view ones
//   settings: [multi]                # default of every row (multi: 4 cameras, single: front only)
//   data: {episodes: 10, size: 128, cameras: [front, left_shoulder, right_shoulder, wrist]}
//                                    # val_episodes: N adds N demos per task of the val split, whose
//                                    # keyframe errors training writes (policy.train.probe_every);
//                                    # perturb: M, perturb_label: executed|intended and approaches: A
//                                    # are demos --perturb, --perturb-label and --approaches for the
//                                    # train split (episodes = scenes x A; val stays unperturbed)
//   policy: {...}                    # over policy/config.h's defaults, for every trained row
//   eval: {episodes: 5, repeats: 1, max_steps: 25}
//                                    # video: K films the first K episodes per task of every main row
//                                    # (eval --video; the report links them)
//   rows:
//     - label: TUDP                  # required: the row's name in the tables
//       policy: tudp                 # required: tudp, ddpm (trained here), oracle, random or one registered
//       group: iterations            # main (default), components, radius, variance, iterations
//       settings: [multi, single]    # default: the plan's
//       config: {tudp: {radius: 0.2}}  # over the plan's policy (training and inference)
//       iterations: [1, 2, 5]        # N or K at evaluation, one row each (params.iterations)
//       early_termination: false     # TUDP at evaluation (default true)
//       vary: {param: radius, key: tudp.radius, symbol: l, values: [0.4, 0.2]}  # one row per value
//       params: {...}                # recorded as they are with every episode
// Rows of the components group get params action_wise, velocity_limit and early_termination from
// their resolved config; a vary writes its value to params[param]. A row of a family is labelled with
// its value ("TUDP l=0.4", "TUDP N=5", "DDPM K=10"): the tables key their rows by label.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/records.h"
#include "tasks/demo.h"

namespace tudp::eval {

struct PlanRow {
  std::string label, policy;
  Group group = Group::kMain;
  std::vector<Setting> settings;
  nlohmann::json config = nlohmann::json::object();
  nlohmann::json params = nlohmann::json::object();
  std::vector<int> iterations;  // empty: the checkpoint's
  bool early_termination = true;
  std::string vary_param, vary_key, vary_symbol;
  std::vector<nlohmann::json> vary_values;
};

struct Plan {
  std::string name, text, source;
  std::uint64_t seed = 0;
  int workers = 2;
  int train_workers = 1;           // trainings at once (a local run), each with cores / train_workers threads
  std::vector<std::string> tasks;  // resolved against the registry
  std::vector<Setting> settings = {Setting::kMulti};
  int data_episodes = 10, data_size = 128;
  int data_val_episodes = 0;  // demos per task of the val split (training's keyframe errors), 0 = none
  double data_perturb_m = 0;  // the train split's approaches moved by up to this per axis (demos --perturb)
  tasks::PerturbLabel data_perturb_label = tasks::PerturbLabel::kExecuted;  // demos --perturb-label
  int data_approaches = 1;  // perturbed approaches per scene (demos --approaches); episodes = scenes x this
  std::vector<std::string> data_cameras;
  nlohmann::json policy = nlohmann::json::object();
  int eval_episodes = 25, eval_repeats = 1, eval_max_steps = 25;
  int eval_video = 0;  // episodes filmed per task of each main row
  std::vector<PlanRow> rows;
};

// Throws InputError naming `source` and what was expected. Tasks are checked against the registry.
Plan parse_plan(const std::string& yaml_text, const std::string& source);
Plan load_plan_file(const std::filesystem::path& file);

enum class Stage { kData, kTrain, kEval };
const char* stage_name(Stage s);
Stage stage_from_name(const std::string& name);  // data, train, eval; InputError otherwise

struct TrainJob {
  std::string id;                     // method_setting_hash: the folder under OUT/train
  Setting setting = Setting::kMulti;  // whose cameras and tasks it trains on
  std::vector<std::string> tasks;
  nlohmann::json config;  // the resolved policy config
};

struct EvalJob {
  std::string id;  // the folder under OUT/eval
  std::string label, policy;
  Group group = Group::kMain;
  Setting setting = Setting::kMulti;
  int train = -1;  // index of its training job; -1 for a named policy (oracle, random, ...)
  std::vector<std::string> tasks;
  int iterations = 0;
  bool early_termination = true;
  nlohmann::json params = nlohmann::json::object();
  // An earlier job that rolls out the same episodes (the same training, setting and tasks, the same
  // iterations once the checkpoint's default is resolved, the same early termination: the
  // components row of the full model, TUDP N = 10 or DDPM K = 100 beside the main row), or -1.
  // Once that one has finished this job's records are its records relabelled (copy_evaluation),
  // not a second rollout; a job that films (a main row of a plan with eval.video) is never a copy
  int copy_of = -1;
};

struct Jobs {
  std::vector<TrainJob> train;
  std::vector<EvalJob> eval;
  int count(Stage s) const;
};

Jobs expand(const Plan& plan);

// One job of a stage; a rerun continues a killed job (demos, training and records are all resumable).
// The data job generates OUT/data; a training job needs it, an evaluation job its training job's
// checkpoint. Throws InputError when what a job needs is missing.
// `progress`: the job's progress lines on stderr (sim/progress.h); false is --quiet.
// `train_threads` > 0: a training job runs with that many torch threads (its config's train.threads
// and its name are left as they are) and, as it shares the terminal with other trainings then, its
// progress comes as whole lines that begin with its name; 0 = its config's threads.
void run_job(const Plan& plan, const Jobs& jobs, const std::filesystem::path& out,
             const std::filesystem::path& urdf, Stage stage, int index, bool progress = true,
             int train_threads = 0);

// What the data job made of one task's demos in one split (from tasks::TaskReport)
struct DemoTally {
  std::string split, task;
  int complete = 0;                   // episodes on disk
  std::vector<std::string> failures;  // "episode k: why", every try failed or the worker crashed
};
// The data job's verdict on its demos. A failed demo costs its episode, not the run (training reads
// the complete episodes on disk; demos are deterministic, so a rerun would fail it again): one
// warning on `warnings` names every failure (a task left without val demos has no val figures).
// Throws InputError naming each task left without a complete train episode, and the failures
void check_demos(const std::vector<DemoTally>& tallies, std::ostream& warnings);

// the torch threads of each training when `plan.train_workers` run at once on `cores` cores
// (at least 1); 0 when they run one at a time (each then as its config says)
int concurrent_train_threads(const Plan& plan, int cores);

// a label as a folder name: lower case letters, digits and '_'
std::string slug(const std::string& label);

// A training job's name: "<policy>_<setting>_" and a hash of its resolved config's fields that differ
// from the defaults and of its tasks. A field at its default (one a config from before its setting
// existed lacks) changes no name, so a run directory's finished trainings stay found; nor do the other
// method's settings (a plan's policy section applies to both), which train nothing
std::string training_job_id(const std::string& policy, Setting setting, const nlohmann::json& resolved,
                            const std::vector<std::string>& tasks);

std::filesystem::path data_dir(const std::filesystem::path& out);
std::filesystem::path val_data_dir(const std::filesystem::path& out);  // the val split's demos
std::filesystem::path checkpoint_path(const std::filesystem::path& out, const TrainJob& job);
std::filesystem::path eval_dir(const std::filesystem::path& out, const EvalJob& job);

// The run folders the report reads: every evaluation job's folder that exists.
std::vector<std::filesystem::path> eval_runs(const std::filesystem::path& out, const Jobs& jobs);

// A Slurm job array per stage and a submit script that chains them (afterok), each array task running
// `binary sweep PLAN --out OUT --stage S --job $SLURM_ARRAY_TASK_ID` against the shared OUT, then one
// job for the report (`--stage report`, the same report a local sweep writes). Each training task asks
// for `gpus_per_training` GPUs (--gres=gpu:N; 0 asks for none, for a CPU cluster). Returns the files
// written (under OUT/slurm).
std::vector<std::filesystem::path> write_slurm(const Plan& plan, const Jobs& jobs,
                                               const std::filesystem::path& plan_file,
                                               const std::filesystem::path& out,
                                               const std::filesystem::path& binary,
                                               int gpus_per_training = 1);

}  // namespace tudp::eval
