// Plans: the YAML a sweep runs (eval/sweep.h documents every key), parsed and checked.
#include <algorithm>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "eval/policies.h"
#include "eval/records.h"
#include "eval/rollout.h"
#include "eval/sweep.h"
#include "policy/config.h"
#include "sim/error.h"
#include "tasks/registry.h"

namespace tudp::eval {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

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

// a list of setting names (`where` is the key's path, for messages)
std::vector<Setting> setting_list(const json& v, const std::string& where) {
  std::vector<Setting> out;
  for (const std::string& s : string_list(v, where)) {
    const std::optional<Setting> setting = find_name(kSettingNames, s);
    if (!setting) throw InputError(where + ": '" + s + "' is not one of " + names_of(kSettingNames));
    out.push_back(*setting);
  }
  return out;
}

int int_field(const json& j, const char* key, int fallback, int lo, const std::string& where) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_number_integer() || j[key].get<long long>() < lo)
    throw InputError(where + "." + key + " must be an integer of at least " + std::to_string(lo));
  return j[key].get<int>();
}

// a number in [lo, hi] (`where` is the key's path, for messages)
double number_field(const json& j, const char* key, double fallback, double lo, double hi,
                    const std::string& where) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_number() || !(j[key].get<double>() >= lo && j[key].get<double>() <= hi)) {
    std::ostringstream m;
    m << where << "." << key << " must be a number in [" << lo << ", " << hi << "], got " << j[key].dump();
    throw InputError(m.str());
  }
  return j[key].get<double>();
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
  const std::string group = r.value("group", std::string("main"));
  const std::optional<Group> known = find_name(kGroupNames, group);
  if (!known)
    throw InputError(where + " (" + row.label + "): group '" + group + "' is not one of " +
                     names_of(kGroupNames));
  row.group = *known;
  row.settings = r.contains("settings") ? setting_list(r["settings"], where + ".settings") : plan.settings;
  const bool trained = is_checkpoint_method(row.policy);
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

}  // namespace

Plan parse_plan(const std::string& text, const std::string& source) {
  const json j = policy::yaml_text_to_json(text, "plan " + source);
  const std::string where = "plan " + source;
  check_keys(
      j, {"name", "seed", "workers", "train_workers", "tasks", "settings", "data", "policy", "eval", "rows"},
      where);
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
  p.train_workers = int_field(j, "train_workers", 1, 1, where);
  const std::vector<std::string> names =
      j.contains("tasks") ? string_list(j["tasks"], where + ".tasks") : std::vector<std::string>{"all"};
  try {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ",") + n;
    for (const tasks::Task* t : tasks::select_tasks(list)) p.tasks.push_back(t->name());
  } catch (const InputError& e) {
    throw InputError(where + ".tasks: " + e.what());
  }
  if (j.contains("settings")) p.settings = setting_list(j["settings"], where + ".settings");
  const json data = j.value("data", json::object());
  check_keys(data, {"episodes", "val_episodes", "size", "cameras", "perturb", "perturb_label", "approaches"},
             where + ".data");
  p.data_episodes = int_field(data, "episodes", 10, 1, where + ".data");
  p.data_val_episodes = int_field(data, "val_episodes", 0, 0, where + ".data");
  p.data_size = int_field(data, "size", 128, 16, where + ".data");
  p.data_perturb_m = number_field(data, "perturb", 0.0, 0.0, 0.1, where + ".data");
  p.data_approaches = int_field(data, "approaches", 1, 1, where + ".data");
  if (data.contains("perturb_label")) {
    if (!data["perturb_label"].is_string())
      throw InputError(where + ".data.perturb_label must be one of " + names_of(tasks::kPerturbLabelNames));
    p.data_perturb_label = parse_name(tasks::kPerturbLabelNames, data["perturb_label"].get<std::string>(),
                                      where + ".data.perturb_label");
    if (p.data_perturb_label != tasks::PerturbLabel::kExecuted && !(p.data_perturb_m > 0))
      throw InputError(where + ".data.perturb_label: " + tasks::to_string(p.data_perturb_label) +
                       " labels perturbed approaches: it needs data.perturb (m) above 0");
  }
  if (p.data_approaches > 100) throw InputError(where + ".data.approaches must be at most 100");
  if (p.data_approaches > 1 && !(p.data_perturb_m > 0))
    throw InputError(where + ".data.approaches: " + std::to_string(p.data_approaches) +
                     " approaches per scene need data.perturb (m) above 0");
  if (p.data_episodes % p.data_approaches != 0)
    throw InputError(where + ".data.episodes (" + std::to_string(p.data_episodes) +
                     ") must be a multiple of data.approaches (" + std::to_string(p.data_approaches) +
                     "): episodes per task are scenes x approaches");
  p.data_cameras = data.contains("cameras") ? string_list(data["cameras"], where + ".data.cameras")
                                            : setting_cameras(Setting::kMulti);
  if (j.contains("policy")) {
    if (!j["policy"].is_object())
      throw InputError(where + ".policy must be a mapping (policy/config.h's schema)");
    p.policy = j["policy"];
  }
  const json ev = j.value("eval", json::object());
  check_keys(ev, {"episodes", "repeats", "max_steps", "video"}, where + ".eval");
  p.eval_episodes = int_field(ev, "episodes", 25, 1, where + ".eval");
  p.eval_repeats = int_field(ev, "repeats", 1, 1, where + ".eval");
  p.eval_max_steps = int_field(ev, "max_steps", 25, 1, where + ".eval");
  p.eval_video = int_field(ev, "video", 0, 0, where + ".eval");
  if (!j.contains("rows") || !j["rows"].is_array() || j["rows"].empty())
    throw InputError(where + ": rows (a list of the table rows to fill) is required");
  for (size_t i = 0; i < j["rows"].size(); ++i)
    p.rows.push_back(parse_row(j["rows"][i], where + ".rows[" + std::to_string(i) + "]", p));
  // every camera a trained setting needs must be in the data
  for (const auto& row : p.rows) {
    if (!is_checkpoint_method(row.policy)) continue;
    for (const auto& s : row.settings)
      for (const auto& cam : setting_cameras(s))
        if (std::find(p.data_cameras.begin(), p.data_cameras.end(), cam) == p.data_cameras.end())
          throw InputError(where + ": the " + to_string(s) + " setting needs camera '" + cam +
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

}  // namespace tudp::eval
