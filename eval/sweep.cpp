#include "eval/sweep.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "eval/curves.h"
#include "eval/field_plot.h"
#include "eval/observations.h"
#include "eval/policies.h"
#include "eval/rollout.h"
#include "policy/config.h"
#include "policy/train.h"
#include "sim/error.h"
#include "sim/files.h"
#include "sim/names.h"
#include "tasks/generate.h"
#include "tasks/registry.h"

namespace tudp::eval {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string hex64(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// A resolved config without the fields at their defaults: what names a training job. A setting added
// later, at its default, leaves every job's id (and so a run directory's finished trainings) as it was
json without_defaults(const json& resolved) {
  static const json defaults = policy::to_json(policy::PolicyConfig{});
  json out = json::object();
  for (const auto& [section, fields] : resolved.items()) {
    if (!fields.is_object() || !defaults.contains(section)) {
      out[section] = fields;
      continue;
    }
    for (const auto& [key, value] : fields.items()) {
      const json& d = defaults[section];
      if (!d.contains(key) || d[key] != value) out[section][key] = value;
    }
  }
  return out;
}

std::string value_text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

json::json_pointer pointer_of(const std::string& dotted) {
  std::string p;
  std::stringstream ss(dotted);
  for (std::string part; std::getline(ss, part, '.');) p += "/" + part;
  return json::json_pointer(p);
}

std::vector<std::string> setting_tasks(const Plan& plan, Setting setting) {
  if (setting == Setting::kMulti) return plan.tasks;
  std::vector<std::string> out;
  for (const auto& t : plan.tasks)
    if (tasks::find_task(t).single_view()) out.push_back(t);
  return out;
}

fs::path report_file(const fs::path& out, const TrainJob& job) {
  return out / "train" / job.id / "done.json";
}

}  // namespace

std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') {
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else if (!out.empty() && out.back() != '_') {
      out += '_';
    }
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out.empty() ? "row" : out;
}

namespace {
constexpr NameTable<Stage, 3> kStageNames = {
    {{Stage::kData, "data"}, {Stage::kTrain, "train"}, {Stage::kEval, "eval"}}};
}  // namespace

const char* stage_name(Stage s) {
  return name_in(kStageNames, s);
}

Stage stage_from_name(const std::string& n) {
  if (const std::optional<Stage> s = find_name(kStageNames, n)) return *s;
  throw InputError("stage '" + n + "': expected one of " + names_of(kStageNames) +
                   " (sweep --stage also takes report)");
}

int Jobs::count(Stage s) const {
  if (s == Stage::kData) return 1;
  return static_cast<int>(s == Stage::kTrain ? train.size() : eval.size());
}

namespace {

// The training job of a row's setting and value (one per distinct resolved config: rows that train the
// same policy share it), its index in `train`; returns the resolved config
policy::PolicyConfig add_training_job(const Plan& plan, const PlanRow& row, Setting setting,
                                      const std::vector<std::string>& tasks, const json& value,
                                      const std::string& where, Jobs& jobs,
                                      std::map<std::string, int>& train_index, int& train) {
  json overlay = plan.policy;
  overlay.merge_patch(row.config);
  if (!value.is_null()) overlay[pointer_of(row.vary_key)] = value;
  for (const auto& [section, v] : overlay.items()) {
    if (!v.is_object())
      throw InputError(where + ": policy section '" + section +
                       "' must be a mapping (policy/config.h), got " + v.type_name());
  }
  overlay["model"]["cameras"] = setting_cameras(setting);
  overlay["model"]["image_size"] = plan.data_size;
  overlay["train"]["method"] = row.policy;
  overlay["train"]["seed"] = plan.seed;
  const policy::PolicyConfig c = policy::config_from_json(overlay, where);
  policy::validate(c, where);
  const json resolved = policy::to_json(c);
  const std::string id = training_job_id(row.policy, setting, resolved, tasks);
  auto it = train_index.find(id);
  if (it == train_index.end()) {
    it = train_index.emplace(id, static_cast<int>(jobs.train.size())).first;
    jobs.train.push_back({id, setting, tasks, resolved});
  }
  train = it->second;
  return c;
}

// One evaluation job of a row: its label (the family's value, the iterations), params and unique id
EvalJob eval_job(const PlanRow& row, Setting setting, const std::vector<std::string>& tasks,
                 const json& value, const json& params, int train, int n, std::set<std::string>& eval_ids) {
  EvalJob e;
  // each row of a family gets its value in its label: rows are keyed by label in the tables
  e.label = row.label;
  if (!value.is_null()) e.label += " " + row.vary_symbol + "=" + value_text(value);
  const bool baseline = find_name(policy::kMethodNames, row.policy) == policy::Method::kDdpm;
  if (n > 0) e.label += std::string(baseline ? " K=" : " N=") + std::to_string(n);
  e.group = row.group;
  e.policy = row.policy;
  e.setting = setting;
  e.train = train;
  e.tasks = tasks;
  e.iterations = n;
  e.early_termination = row.early_termination;
  e.params = params;
  if (n > 0) e.params["iterations"] = n;
  // appended piece by piece: GCC 12 warns (-Wrestrict, falsely) on "_" + std::string here
  std::string id = slug(row.label);
  for (const std::string& part :
       {std::string(to_string(setting)), row.group == Group::kMain ? std::string() : to_string(row.group),
        value.is_null() ? std::string() : slug(row.vary_param + "=" + value_text(value)),
        n > 0 ? std::string(1, 'n').append(std::to_string(n)) : std::string()}) {
    if (part.empty()) continue;
    id += '_';
    id += part;
  }
  if (!row.early_termination) id += "_no_et";
  const std::string base = id;
  for (int k = 2; eval_ids.count(id); ++k) id = base + "_" + std::to_string(k);
  eval_ids.insert(id);
  e.id = id;
  return e;
}

// the iterations an evaluation job rolls out with: its own, else its checkpoint's default
int resolved_iterations(const Jobs& jobs, const EvalJob& e) {
  if (e.iterations > 0) return e.iterations;
  const json& c = jobs.train[static_cast<size_t>(e.train)].config;
  return find_name(policy::kMethodNames, e.policy) == policy::Method::kDdpm
             ? c["ddpm"]["inference_steps"].get<int>()
             : c["tudp"]["iterations"].get<int>();
}

// EvalJob::copy_of: each trained job that films nothing is a copy of the first job of the same episodes
void mark_copies(const Plan& plan, Jobs& jobs) {
  for (size_t j = 0; j < jobs.eval.size(); ++j) {
    EvalJob& e = jobs.eval[j];
    if (e.train < 0 || (e.group == Group::kMain && plan.eval_video > 0)) continue;
    for (size_t i = 0; i < j; ++i) {
      const EvalJob& o = jobs.eval[i];
      if (o.train == e.train && o.policy == e.policy && o.setting == e.setting && o.tasks == e.tasks &&
          o.early_termination == e.early_termination &&
          resolved_iterations(jobs, o) == resolved_iterations(jobs, e)) {
        e.copy_of = static_cast<int>(i);
        break;
      }
    }
  }
}

}  // namespace

Jobs expand(const Plan& plan) {
  Jobs jobs;
  std::map<std::string, int> train_index;  // id -> index
  std::set<std::string> eval_ids;
  for (size_t ri = 0; ri < plan.rows.size(); ++ri) {
    const PlanRow& row = plan.rows[ri];
    const std::string where = "plan " + plan.source + ".rows[" + std::to_string(ri) + "] (" + row.label + ")";
    const bool trained = is_checkpoint_method(row.policy);
    const std::vector<json> values = row.vary_values.empty() ? std::vector<json>{nullptr} : row.vary_values;
    const std::vector<int> iterations = row.iterations.empty() ? std::vector<int>{0} : row.iterations;
    for (const Setting setting : row.settings) {
      const std::vector<std::string> tasks = setting_tasks(plan, setting);
      if (tasks.empty())
        throw InputError(where + ": none of the plan's tasks is in the " + to_string(setting) + " setting");
      for (const json& value : values) {
        int train = -1;
        json params = row.params;
        if (!value.is_null()) params[row.vary_param] = value;
        if (trained) {
          const policy::PolicyConfig c =
              add_training_job(plan, row, setting, tasks, value, where, jobs, train_index, train);
          if (row.group == Group::kComponents && c.train.method == policy::Method::kTudp) {
            params["action_wise"] = c.tudp.action_wise;
            params["velocity_limit"] = c.tudp.velocity_limited;
            params["early_termination"] = row.early_termination;
          }
        }
        for (int n : iterations)
          jobs.eval.push_back(eval_job(row, setting, tasks, value, params, train, n, eval_ids));
      }
    }
  }
  mark_copies(plan, jobs);
  return jobs;
}

fs::path data_dir(const fs::path& out) {
  return out / "data";
}
fs::path val_data_dir(const fs::path& out) {
  return out / "data_val";
}
fs::path checkpoint_path(const fs::path& out, const TrainJob& job) {
  return out / "train" / job.id / "last.ckpt";
}
fs::path eval_dir(const fs::path& out, const EvalJob& job) {
  return out / "eval" / job.id;
}

namespace {

// the demos of the plan's tasks, and its val-split demos
void run_data_job(const Plan& plan, const fs::path& out, const fs::path& urdf, bool progress) {
  tasks::GenerateOptions g;
  g.out = data_dir(out);
  g.progress = progress;
  g.urdf = urdf;
  g.tasks = plan.tasks;
  g.episodes = plan.data_episodes;
  g.workers = plan.workers;
  g.base_seed = Seed{plan.seed};
  g.write.image_size = plan.data_size;
  g.write.cameras = plan.data_cameras;
  g.demo.perturb_m = plan.data_perturb_m;
  g.demo.perturb_label = plan.data_perturb_label;
  g.approaches = plan.data_approaches;
  std::vector<DemoTally> tallies;
  auto tally = [&](const tasks::GenerateReport& r, const char* split) {
    for (const auto& [task, tr] : r.tasks) tallies.push_back({split, task, tr.complete, tr.failures});
  };
  tally(tasks::generate_demos(g), "train");
  if (plan.data_val_episodes > 0) {
    // the validation split, for the keyframe errors training writes (never the test split)
    g.out = val_data_dir(out);
    g.split = tasks::Split::kVal;
    g.episodes = plan.data_val_episodes;
    g.demo.perturb_m = 0;  // the demos as the expert shows them
    g.demo.perturb_label = tasks::PerturbLabel::kExecuted;
    g.approaches = 1;
    tally(tasks::generate_demos(g), "val");
  }
  check_demos(tallies, std::cerr);
}

// one training, resumed from its last checkpoint; its done.json, figures and field figure
void run_train_job(const Plan& plan, const TrainJob& job, const fs::path& out, const fs::path& urdf,
                   bool progress, int threads) {
  if (fs::exists(report_file(out, job))) return;  // finished (the run directory holds one plan)
  policy::PolicyConfig c = policy::config_from_json(job.config, "training job " + job.id);
  if (threads > 0) c.train.threads = threads;
  const SampleOptions so = training_sample_options(c, job.tasks, urdf);
  if (!fs::exists(data_dir(out)))
    throw InputError("training job " + job.id + " needs the data of " + data_dir(out).string() +
                     " (stage data)");
  auto samples = load_training_samples(data_dir(out), so);
  const size_t sample_count = samples.size();
  policy::TrainOptions to;
  to.out = out / "train" / job.id;
  to.progress = progress;
  if (threads > 0) {  // beside other trainings
    to.progress_label = "train " + job.id;
    to.progress_lines = true;
  }
  to.resume = true;
  if (plan.data_val_episodes > 0) to.validation = load_training_samples(val_data_dir(out), so);
  // the field figure of the checkpoint on the first validation sample (else the first training one),
  // kept before the training releases its samples (concurrent trainings hold their tensors alone)
  std::optional<policy::Sample> shown;
  if (!to.validation.empty() || !samples.empty())
    shown = to.validation.empty() ? samples.front() : to.validation.front();
  const policy::TrainReport r = policy::train_policy(std::move(samples), task_vocabulary(), c, to);
  write_training_plots(to.out);
  if (shown) write_field_files(policy::velocity_field(r.checkpoint, *shown, 0), to.out / "field");
  json done = {{"job", job.id},
               {"setting", to_string(job.setting)},
               {"steps", c.train.steps},
               {"samples", sample_count},
               {"wall_s", r.wall_s},
               {"ms_per_step", r.ms_per_step},
               {"first_loss", r.first_loss},
               {"last_loss", r.last_loss},
               {"device", r.device}};
  // the last probe's keyframe errors per task, training and validation samples
  auto errors = [](const std::vector<policy::KeyframeErrors>& list) {
    json j = json::object();
    for (const auto& e : list) j[e.task] = policy::to_json(e);
    return j;
  };
  if (!r.train_errors.empty()) done["train_errors"] = errors(r.train_errors);
  if (!r.validation_errors.empty()) done["validation_errors"] = errors(r.validation_errors);
  // the same over the episode starts (the first keyframes) alone
  if (!r.train_first_errors.empty()) done["train_first_errors"] = errors(r.train_first_errors);
  if (!r.validation_first_errors.empty()) done["validation_first_errors"] = errors(r.validation_first_errors);
  write_file_atomic(report_file(out, job), done.dump(2) + "\n");
}

// one evaluation (resumed: recorded episodes are kept), from its training's checkpoint if it has one
void run_eval_job(const Plan& plan, const Jobs& jobs, const EvalJob& job, const fs::path& out,
                  const fs::path& urdf, bool progress) {
  EvalOptions o;
  o.policy = job.policy;
  if (job.train >= 0) {
    const TrainJob& t = jobs.train[job.train];
    if (!fs::exists(report_file(out, t)))
      throw InputError("evaluation job " + job.id + " needs the finished training job " + t.id + " (" +
                       report_file(out, t).string() + " is missing)");
    o.policy = checkpoint_path(out, t).string();
    o.method = policy::parse_method(job.policy);
  }
  o.tasks = job.tasks;
  o.setting = job.setting;
  o.episodes = plan.eval_episodes;
  o.repeats = plan.eval_repeats;
  o.max_steps = plan.eval_max_steps;
  o.iterations = job.iterations;
  o.early_termination = job.early_termination;
  o.workers = plan.workers;
  o.base_seed = Seed{plan.seed};
  o.out = eval_dir(out, job);
  o.progress = progress;
  o.urdf = urdf;
  o.label = job.label;
  o.group = job.group;
  o.params = job.params;
  if (job.group == Group::kMain) o.video.episodes = plan.eval_video;
  if (job.copy_of >= 0 && !fs::exists(o.out / "episodes.jsonl")) {
    const EvalJob& same = jobs.eval[static_cast<size_t>(job.copy_of)];
    if (const std::optional<EvalSummary> copied = copy_evaluation(o, eval_dir(out, same))) {
      if (progress)
        std::cerr << "eval " << job.id << ": the " << copied->episodes << " episodes of " << same.id
                  << " (the same checkpoint, iterations and early termination), relabelled\n";
      return;
    }
  }
  run_evaluation(o);
}

}  // namespace

void check_demos(const std::vector<DemoTally>& tallies, std::ostream& warnings) {
  std::string failures, empty;
  size_t failed = 0;
  for (const DemoTally& t : tallies) {
    failed += t.failures.size();
    for (const std::string& f : t.failures) failures += "\n  " + t.split + " " + t.task + " " + f;
    if (t.complete == 0 && t.split == "train") empty += (empty.empty() ? "" : ", ") + t.task;
  }
  if (!empty.empty())
    throw InputError("no train demo of " + empty + " succeeded: nothing to train on" + failures);
  if (failed > 0) {
    warnings << "warning: " << failed
             << " demo episode(s) failed and are left out (the others are used):" << failures << "\n";
  }
}

void run_job(const Plan& plan, const Jobs& jobs, const fs::path& out, const fs::path& urdf, Stage stage,
             int index, bool progress, int train_threads) {
  if (index < 0 || index >= jobs.count(stage))
    throw InputError(std::string("job ") + std::to_string(index) + " of stage " + stage_name(stage) +
                     " does not exist (the plan has " + std::to_string(jobs.count(stage)) + ")");
  if (stage == Stage::kData) {
    run_data_job(plan, out, urdf, progress);
  } else if (stage == Stage::kTrain) {
    run_train_job(plan, jobs.train[static_cast<size_t>(index)], out, urdf, progress, train_threads);
  } else {
    run_eval_job(plan, jobs, jobs.eval[static_cast<size_t>(index)], out, urdf, progress);
  }
}

int concurrent_train_threads(const Plan& plan, int cores) {
  if (plan.train_workers <= 1) return 0;
  return std::max(1, cores / plan.train_workers);
}

std::vector<fs::path> eval_runs(const fs::path& out, const Jobs& jobs) {
  std::vector<fs::path> runs;
  for (const auto& e : jobs.eval)
    if (fs::exists(eval_dir(out, e) / "episodes.jsonl")) runs.push_back(eval_dir(out, e));
  return runs;
}

std::string training_job_id(const std::string& policy, Setting setting, const json& resolved,
                            const std::vector<std::string>& tasks) {
  json differs = without_defaults(resolved);
  // the other method's section trains nothing here
  const policy::Method other =
      policy::parse_method(policy) == policy::Method::kTudp ? policy::Method::kDdpm : policy::Method::kTudp;
  if (differs.is_object()) differs.erase(policy::to_string(other));
  std::string key = differs.dump();
  for (const auto& t : tasks) key += "|" + t;
  return policy + "_" + to_string(setting) + "_" + hex64(fnv1a(key)).substr(0, 8);
}

}  // namespace tudp::eval
