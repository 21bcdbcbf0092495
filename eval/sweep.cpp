#include "eval/sweep.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "eval/curves.h"
#include "eval/observations.h"
#include "eval/policies.h"
#include "eval/rollout.h"
#include "policy/config.h"
#include "policy/train.h"
#include "sim/error.h"
#include "sim/files.h"
#include "tasks/generate.h"
#include "tasks/registry.h"

namespace tudp::eval {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// whether a plan row's policy is trained by the plan (a checkpoint method) rather than named
bool trained_policy(const std::string& policy) {
  const PolicyInfo* p = find_policy(policy);
  return p && p->checkpoint;
}

std::vector<std::string> string_list(const json& j, const std::string& what) {
  std::vector<std::string> v;
  if (j.is_string()) return {j.get<std::string>()};
  if (!j.is_array()) throw InputError(what + " must be a string or a list of strings");
  for (const auto& e : j) {
    if (!e.is_string()) throw InputError(what + " must be a list of strings");
    v.push_back(e.get<std::string>());
  }
  return v;
}

int int_field(const json& j, const char* key, int fallback, int lo, const std::string& where) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_number_integer() || j[key].get<long long>() < lo)
    throw InputError(where + "." + key + " must be an integer of at least " + std::to_string(lo));
  return j[key].get<int>();
}

void check_keys(const json& j, const std::set<std::string>& known, const std::string& where) {
  if (!j.is_object()) throw InputError(where + " must be a mapping");
  for (const auto& [k, v] : j.items()) {
    if (known.count(k)) continue;
    std::string list;
    for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
    throw InputError(where + ": unknown key '" + k + "' (known: " + list + ")");
  }
}

PlanRow parse_row(const json& r, const std::string& where, const Plan& plan) {
  check_keys(
      r,
      {"label", "policy", "group", "settings", "config", "iterations", "early_termination", "vary", "params"},
      where);
  PlanRow row;
  if (!r.contains("label") || !r["label"].is_string() || r["label"].get<std::string>().empty())
    throw InputError(where + ": a row needs a label (a string)");
  row.label = r["label"];
  if (!r.contains("policy") || !r["policy"].is_string() || !find_policy(r["policy"].get<std::string>())) {
    std::string names;
    for (const PolicyInfo& p : registered_policies()) names += (names.empty() ? "" : ", ") + p.name;
    throw InputError(where + " (" + row.label + "): policy must be one of " + names);
  }
  row.policy = r["policy"];
  row.group = r.value("group", std::string("main"));
  if (!is_known_group(row.group))
    throw InputError(where + " (" + row.label + "): group '" + row.group + "' is not one of " +
                     names_of(kGroups));
  row.settings = r.contains("settings") ? string_list(r["settings"], where + ".settings") : plan.settings;
  for (const auto& s : row.settings)
    if (!is_setting(s)) throw InputError(where + ".settings: '" + s + "' is not " + names_of(kSettings));
  const bool trained = trained_policy(row.policy);
  if (r.contains("config")) {
    if (!trained) throw InputError(where + " (" + row.label + "): only tudp and ddpm rows take a config");
    if (!r["config"].is_object()) throw InputError(where + ".config must be a mapping");
    row.config = r["config"];
  }
  if (r.contains("params")) {
    if (!r["params"].is_object()) throw InputError(where + ".params must be a mapping");
    row.params = r["params"];
  }
  if (r.contains("iterations")) {
    const json& it = r["iterations"];
    const json list = it.is_array() ? it : json::array({it});
    for (const auto& n : list) {
      if (!n.is_number_integer() || n.get<int>() < 1)
        throw InputError(where + ".iterations must be a positive integer or a list of them");
      row.iterations.push_back(n.get<int>());
    }
    if (!trained) throw InputError(where + " (" + row.label + "): only tudp and ddpm rows take iterations");
  }
  if (r.contains("early_termination")) {
    if (!r["early_termination"].is_boolean())
      throw InputError(where + ".early_termination must be true or false");
    row.early_termination = r["early_termination"];
  }
  if (r.contains("vary")) {
    const json& v = r["vary"];
    check_keys(v, {"param", "key", "symbol", "values"}, where + ".vary");
    if (!v.contains("param") || !v["param"].is_string() || !v.contains("key") || !v["key"].is_string() ||
        !v.contains("values") || !v["values"].is_array() || v["values"].empty())
      throw InputError(where +
                       ".vary needs param (a name), key (a config path such as tudp.radius) and values");
    if (!trained)
      throw InputError(where + " (" + row.label + "): only tudp and ddpm rows can vary a config key");
    row.vary_param = v["param"];
    row.vary_key = v["key"];
    if (v.contains("symbol") && !v["symbol"].is_string())
      throw InputError(where + ".vary.symbol must be a string");
    row.vary_symbol = v.contains("symbol") ? v["symbol"].get<std::string>() : row.vary_param;
    for (const auto& x : v["values"]) row.vary_values.push_back(x);
  }
  return row;
}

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

std::vector<std::string> setting_tasks(const Plan& plan, const std::string& setting) {
  if (setting == "multi") return plan.tasks;
  std::vector<std::string> out;
  for (const auto& t : plan.tasks)
    if (tasks::find_task(t).single_view()) out.push_back(t);
  return out;
}

fs::path report_file(const fs::path& out, const TrainJob& job) {
  return out / "train" / job.id / "done.json";
}

}  // namespace

Plan parse_plan(const std::string& text, const std::string& source) {
  const json j = policy::yaml_text_to_json(text, "plan " + source);
  const std::string where = "plan " + source;
  check_keys(j, {"name", "seed", "workers", "tasks", "settings", "data", "policy", "eval", "rows"}, where);
  Plan p;
  p.text = text;
  p.source = source;
  if (!j.contains("name") || !j["name"].is_string())
    throw InputError(where + ": name (a string) is required");
  p.name = j["name"];
  if (j.contains("seed")) {
    if (!j["seed"].is_number_integer() || j["seed"].get<long long>() < 0)
      throw InputError(where + ": seed must be a non-negative integer");
    p.seed = j["seed"].get<std::uint64_t>();
  }
  p.workers = int_field(j, "workers", 2, 1, where);
  const std::vector<std::string> names =
      j.contains("tasks") ? string_list(j["tasks"], where + ".tasks") : std::vector<std::string>{"all"};
  try {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ",") + n;
    for (const tasks::Task* t : tasks::select_tasks(list)) p.tasks.push_back(t->name());
  } catch (const InputError& e) {
    throw InputError(where + ".tasks: " + e.what());
  }
  if (j.contains("settings")) p.settings = string_list(j["settings"], where + ".settings");
  const json data = j.value("data", json::object());
  check_keys(data, {"episodes", "val_episodes", "size", "cameras"}, where + ".data");
  p.data_episodes = int_field(data, "episodes", 10, 1, where + ".data");
  p.data_val_episodes = int_field(data, "val_episodes", 0, 0, where + ".data");
  p.data_size = int_field(data, "size", 128, 16, where + ".data");
  p.data_cameras = data.contains("cameras") ? string_list(data["cameras"], where + ".data.cameras")
                                            : setting_cameras("multi");
  if (j.contains("policy")) {
    if (!j["policy"].is_object())
      throw InputError(where + ".policy must be a mapping (policy/config.h's schema)");
    p.policy = j["policy"];
  }
  const json ev = j.value("eval", json::object());
  check_keys(ev, {"episodes", "repeats", "max_steps"}, where + ".eval");
  p.eval_episodes = int_field(ev, "episodes", 25, 1, where + ".eval");
  p.eval_repeats = int_field(ev, "repeats", 1, 1, where + ".eval");
  p.eval_max_steps = int_field(ev, "max_steps", 25, 1, where + ".eval");
  if (!j.contains("rows") || !j["rows"].is_array() || j["rows"].empty())
    throw InputError(where + ": rows (a list of the table rows to fill) is required");
  for (size_t i = 0; i < j["rows"].size(); ++i)
    p.rows.push_back(parse_row(j["rows"][i], where + ".rows[" + std::to_string(i) + "]", p));
  // every camera a trained setting needs must be in the data
  for (const auto& row : p.rows) {
    if (!trained_policy(row.policy)) continue;
    for (const auto& s : row.settings)
      for (const auto& cam : setting_cameras(s))
        if (std::find(p.data_cameras.begin(), p.data_cameras.end(), cam) == p.data_cameras.end())
          throw InputError(where + ": the " + s + " setting needs camera '" + cam +
                           "', which data.cameras lacks");
  }
  expand(p);  // every config resolves, every setting has tasks
  return p;
}

Plan load_plan_file(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError("cannot read plan '" + file.string() + "' (expected a YAML file)");
  std::stringstream s;
  s << in.rdbuf();
  std::string source = "'";
  source += file.string();
  source += '\'';
  return parse_plan(s.str(), source);
}

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::kData:
      return "data";
    case Stage::kTrain:
      return "train";
    case Stage::kEval:
      return "eval";
  }
  return "?";
}

Stage stage_from_name(const std::string& n) {
  if (n == "data") return Stage::kData;
  if (n == "train") return Stage::kTrain;
  if (n == "eval") return Stage::kEval;
  throw InputError("stage '" + n + "' is not data, train or eval");
}

int Jobs::count(Stage s) const {
  if (s == Stage::kData) return 1;
  return static_cast<int>(s == Stage::kTrain ? train.size() : eval.size());
}

Jobs expand(const Plan& plan) {
  Jobs jobs;
  std::map<std::string, int> train_index;  // id -> index
  std::set<std::string> eval_ids;
  for (size_t ri = 0; ri < plan.rows.size(); ++ri) {
    const PlanRow& row = plan.rows[ri];
    const std::string where = "plan " + plan.source + ".rows[" + std::to_string(ri) + "] (" + row.label + ")";
    const bool trained = trained_policy(row.policy);
    const std::vector<json> values = row.vary_values.empty() ? std::vector<json>{nullptr} : row.vary_values;
    const std::vector<int> iterations = row.iterations.empty() ? std::vector<int>{0} : row.iterations;
    for (const std::string& setting : row.settings) {
      const std::vector<std::string> tasks = setting_tasks(plan, setting);
      if (tasks.empty())
        throw InputError(where + ": none of the plan's tasks is in the " + setting + " setting");
      for (const json& value : values) {
        int train = -1;
        json params = row.params;
        if (!value.is_null()) params[row.vary_param] = value;
        if (trained) {
          json overlay = plan.policy;
          overlay.merge_patch(row.config);
          if (!value.is_null()) overlay[pointer_of(row.vary_key)] = value;
          overlay["model"]["cameras"] = setting_cameras(setting);
          overlay["model"]["image_size"] = plan.data_size;
          overlay["train"]["method"] = row.policy;
          overlay["train"]["seed"] = plan.seed;
          const policy::PolicyConfig c = policy::config_from_json(overlay, where);
          policy::validate(c, where);
          const json resolved = policy::to_json(c);
          std::string key = resolved.dump();
          for (const auto& t : tasks) key += "|" + t;
          const std::string id = row.policy + "_" + setting + "_" + hex64(fnv1a(key)).substr(0, 8);
          auto it = train_index.find(id);
          if (it == train_index.end()) {
            it = train_index.emplace(id, static_cast<int>(jobs.train.size())).first;
            jobs.train.push_back({id, setting, tasks, resolved});
          }
          train = it->second;
          if (row.group == "components" && row.policy == "tudp") {
            params["action_wise"] = c.tudp.action_wise;
            params["velocity_limit"] = c.tudp.velocity_limited;
            params["early_termination"] = row.early_termination;
          }
        }
        for (int n : iterations) {
          EvalJob e;
          // each row of a family gets its value in its label: rows are keyed by label in the tables
          e.label = row.label;
          if (!value.is_null()) e.label += " " + row.vary_symbol + "=" + value_text(value);
          if (n > 0) e.label += std::string(row.policy == "ddpm" ? " K=" : " N=") + std::to_string(n);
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
               {setting, row.group == "main" ? std::string() : row.group,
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
          jobs.eval.push_back(std::move(e));
        }
      }
    }
  }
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

void run_job(const Plan& plan, const Jobs& jobs, const fs::path& out, const fs::path& urdf, Stage stage,
             int index) {
  if (index < 0 || index >= jobs.count(stage))
    throw InputError(std::string("job ") + std::to_string(index) + " of stage " + stage_name(stage) +
                     " does not exist (the plan has " + std::to_string(jobs.count(stage)) + ")");
  if (stage == Stage::kData) {
    tasks::GenerateOptions g;
    g.out = data_dir(out);
    g.urdf = urdf;
    g.tasks = plan.tasks;
    g.episodes = plan.data_episodes;
    g.workers = plan.workers;
    g.base_seed = Seed{plan.seed};
    g.write.image_size = plan.data_size;
    g.write.cameras = plan.data_cameras;
    int failed = 0;
    for (const auto& [task, tr] : tasks::generate_demos(g).tasks) failed += tr.failed;
    if (plan.data_val_episodes > 0) {
      // the validation split, for the keyframe errors training writes (never the test split)
      g.out = val_data_dir(out);
      g.split = tasks::Split::kVal;
      g.episodes = plan.data_val_episodes;
      for (const auto& [task, tr] : tasks::generate_demos(g).tasks) failed += tr.failed;
    }
    if (failed > 0) throw InputError(std::to_string(failed) + " demo episode(s) failed; rerun to retry them");
    return;
  }
  if (stage == Stage::kTrain) {
    const TrainJob& job = jobs.train[index];
    const policy::PolicyConfig c = policy::config_from_json(job.config, "training job " + job.id);
    SampleOptions so;
    so.tasks = job.tasks;
    so.cameras = c.model.cameras;
    so.image_size = c.model.image_size;
    so.history = c.model.history;
    if (!fs::exists(data_dir(out)))
      throw InputError("training job " + job.id + " needs the data of " + data_dir(out).string() +
                       " (stage data)");
    const auto samples = load_training_samples(data_dir(out), so);
    policy::TrainOptions to;
    to.out = out / "train" / job.id;
    to.resume = true;
    if (plan.data_val_episodes > 0) to.validation = load_training_samples(val_data_dir(out), so);
    const policy::TrainReport r = policy::train_policy(samples, task_vocabulary(), c, to);
    write_training_plots(to.out);
    json done = {{"job", job.id},
                 {"setting", job.setting},
                 {"steps", c.train.steps},
                 {"samples", samples.size()},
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
    write_file_atomic(report_file(out, job), done.dump(2) + "\n");
    return;
  }
  const EvalJob& job = jobs.eval[index];
  EvalOptions o;
  o.policy = job.policy;
  if (job.train >= 0) {
    const TrainJob& t = jobs.train[job.train];
    if (!fs::exists(report_file(out, t)))
      throw InputError("evaluation job " + job.id + " needs the finished training job " + t.id + " (" +
                       report_file(out, t).string() + " is missing)");
    o.policy = checkpoint_path(out, t).string();
    o.method = job.policy;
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
  o.urdf = urdf;
  o.label = job.label;
  o.group = job.group == "main" ? "" : job.group;
  o.params = job.params;
  run_evaluation(o);
}

std::vector<fs::path> eval_runs(const fs::path& out, const Jobs& jobs) {
  std::vector<fs::path> runs;
  for (const auto& e : jobs.eval)
    if (fs::exists(eval_dir(out, e) / "episodes.jsonl")) runs.push_back(eval_dir(out, e));
  return runs;
}

std::vector<fs::path> write_slurm(const Plan& plan, const Jobs& jobs, const fs::path& plan_file,
                                  const fs::path& out, const fs::path& binary) {
  const fs::path dir = out / "slurm";
  create_output_directory(dir / "logs", "Slurm directory");
  std::vector<fs::path> files;
  const fs::path abs_out = fs::absolute(out), abs_plan = fs::absolute(plan_file),
                 abs_bin = fs::absolute(binary);
  for (Stage s : {Stage::kData, Stage::kTrain, Stage::kEval}) {
    const int n = jobs.count(s);
    if (n == 0) continue;
    const fs::path f = dir / (std::string(stage_name(s)) + ".sbatch");
    std::ostringstream o;
    o << "#!/bin/bash\n"
      << "# " << stage_name(s) << " stage of plan '" << plan.name << "': " << n
      << " job(s), written by tudp-bench sweep --emit-slurm\n"
      << "#SBATCH --job-name=tudp-" << slug(plan.name) << "-" << stage_name(s) << "\n"
      << "#SBATCH --array=0-" << n - 1 << "\n"
      << "#SBATCH --cpus-per-task=" << plan.workers << "\n"
      << (s == Stage::kTrain ? "#SBATCH --gres=gpu:1\n" : "") << "#SBATCH --output="
      << (fs::absolute(dir) / "logs" / (std::string(stage_name(s)) + "_%a.log")).string() << "\n"
      << "set -euo pipefail\n"
      << "export OPENBLAS_NUM_THREADS=1\n"
      << "exec '" << abs_bin.string() << "' sweep '" << abs_plan.string() << "' --out '" << abs_out.string()
      << "' --stage " << stage_name(s) << " --job \"${SLURM_ARRAY_TASK_ID}\"\n";
    write_file_atomic(f, o.str());
    files.push_back(f);
  }
  const fs::path submit = dir / "submit.sh";
  {
    std::ostringstream o;
    o << "#!/bin/bash\n"
      << "# Submits the stages of plan '" << plan.name
      << "' as Slurm job arrays, each after the last succeeded.\n"
      << "# Afterwards: tudp-bench report " << (abs_out / "eval").string() << "/* --out "
      << (abs_out / "report").string() << "\n"
      << "set -euo pipefail\n"
      << "cd \"$(dirname \"$0\")\"\n"
      << "after=\"\"\n";
    for (Stage st : {Stage::kData, Stage::kTrain, Stage::kEval}) {
      if (jobs.count(st) == 0) continue;
      const std::string n = stage_name(st);
      o << n << "=$(sbatch --parsable ${after:+--dependency=afterok:${after}} " << n << ".sbatch)\n"
        << "echo \"submitted the " << n << " stage: job ${" << n << "}\"\n"
        << "after=${" << n << "}\n";
    }
    write_file_atomic(submit, o.str());
  }
  fs::permissions(submit, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
  files.push_back(submit);
  return files;
}

}  // namespace tudp::eval
