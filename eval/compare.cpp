#include "eval/compare.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include "eval/report.h"
#include "eval/stats.h"
#include "sim/error.h"
#include "sim/names.h"

namespace tudp::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using RowKey = std::tuple<Setting, Group, std::string>;  // setting, group, label

std::map<RowKey, const Row*> rows_of(const Report& r, const std::string& label) {
  std::map<RowKey, const Row*> rows;
  for (const Table& t : r.tables)
    for (const Row& row : t.rows)
      if (label.empty() || row.label == label) rows[{row.setting, row.group, row.label}] = &row;
  return rows;
}

std::string key_text(const RowKey& k) {
  return table_name(std::get<0>(k), std::get<1>(k)) + " '" + std::get<2>(k) + "'";
}

void check_options(const CompareOptions& o) {
  if (!(o.margin_pp >= 0 && o.margin_pp <= 100))
    throw InputError("--margin " + fixed(o.margin_pp, 2) + ": expected percentage points from 0 to 100");
  if (!(o.alpha > 0 && o.alpha < 1))
    throw InputError("--alpha " + fixed(o.alpha, 4) + ": expected a level in (0, 1)");
}

Verdict verdict_of(double diff_pp, double p, const CompareOptions& o) {
  if (diff_pp < -o.margin_pp) return p < o.alpha ? Verdict::kRegression : Verdict::kDropNotSignificant;
  if (diff_pp > o.margin_pp && p < o.alpha) return Verdict::kImproved;
  return Verdict::kSame;
}

Comparison compare_rows(const Row& base, const Row& next, const CompareOptions& o) {
  Comparison c{base.setting, base.group, base.label, next.label, {}, {}, {}, {}};
  std::vector<Stratum> strata;
  for (const auto& [task, b] : base.tasks) {
    const auto it = next.tasks.find(task);
    if (it == next.tasks.end()) {
      c.only_base.push_back(task);
      continue;
    }
    const SuccessStat& n = it->second;
    Difference d;
    d.task = task;
    d.base_successes = b.successes;
    d.base_episodes = b.episodes;
    d.new_successes = n.successes;
    d.new_episodes = n.episodes;
    d.base_pct = b.mean;
    d.new_pct = n.mean;
    d.diff_pp = n.mean - b.mean;
    d.p = fisher_exact_p(b.successes, b.episodes, n.successes, n.episodes);
    d.verdict = verdict_of(d.diff_pp, d.p, o);
    c.tasks.push_back(d);
    strata.push_back({b.successes, b.episodes, n.successes, n.episodes});
  }
  for (const auto& [task, n] : next.tasks)
    if (!base.tasks.count(task)) c.only_new.push_back(task);
  Difference& a = c.average;
  a.task = "Avg";
  for (const Difference& d : c.tasks) {
    a.base_successes += d.base_successes;
    a.base_episodes += d.base_episodes;
    a.new_successes += d.new_successes;
    a.new_episodes += d.new_episodes;
    a.base_pct += d.base_pct / static_cast<double>(c.tasks.size());
    a.new_pct += d.new_pct / static_cast<double>(c.tasks.size());
  }
  a.diff_pp = a.new_pct - a.base_pct;
  a.p = cmh_p(strata);
  a.verdict = c.tasks.empty() ? Verdict::kSame : verdict_of(a.diff_pp, a.p, o);
  return c;
}

json difference_json(const Difference& d) {
  return {
      {"task", d.task},
      {"base", {{"success_pct", d.base_pct}, {"successes", d.base_successes}, {"episodes", d.base_episodes}}},
      {"new", {{"success_pct", d.new_pct}, {"successes", d.new_successes}, {"episodes", d.new_episodes}}},
      {"diff_pp", d.diff_pp},
      {"p", d.p},
      {"verdict", to_string(d.verdict)},
      {"regression", d.verdict == Verdict::kRegression}};
}

}  // namespace

const char* to_string(Verdict v) {
  static constexpr NameTable<Verdict, 4> kVerdictNames = {
      {{Verdict::kSame, "ok"},
       {Verdict::kImproved, "improved"},
       {Verdict::kDropNotSignificant, "drop, not significant"},
       {Verdict::kRegression, "REGRESSION"}}};
  return name_in(kVerdictNames, v);
}

bool CompareResult::regression() const {
  for (const Comparison& c : comparisons) {
    if (c.average.verdict == Verdict::kRegression) return true;
    for (const Difference& d : c.tasks)
      if (d.verdict == Verdict::kRegression) return true;
  }
  return false;
}

namespace {

std::optional<SuccessStat> stat_from_json(const json& j) {
  if (!j.is_object()) return std::nullopt;
  SuccessStat s;
  s.mean = j.value("mean", 0.0);
  if (j.contains("std") && j["std"].is_number()) s.std = j["std"].get<double>();
  if (j.contains("ci95") && j["ci95"].is_array() && j["ci95"].size() == 2)
    s.ci95 = Interval{j["ci95"][0].get<double>(), j["ci95"][1].get<double>()};
  s.repeats = j.value("repeats", std::vector<int>{});
  s.per_repeat = j.value("per_repeat", std::vector<double>{});
  s.episodes = j.value("episodes", 0);
  s.successes = j.value("successes", 0);
  return s;
}

// a report's summary.json read back into its tables and rows (counts and intervals, no records)
Report report_from_summary(const fs::path& file) {
  std::ifstream in(file);
  const json j = json::parse(in, nullptr, false);
  if (!j.is_object() || !j.contains("tables") || !j["tables"].is_array())
    throw InputError("'" + file.string() + "': expected a report's summary.json (tudp-bench report --out)");
  Report r;
  try {
    r.records = j.value("records", 0);
    for (const json& t : j["tables"]) {
      Table table;
      table.setting = parse_setting(t.at("setting").get<std::string>());
      table.group = parse_group(t.at("group").get<std::string>());
      table.tasks = t.at("tasks").get<std::vector<std::string>>();
      for (const json& row : t.at("rows")) {
        Row x;
        x.setting = table.setting;
        x.group = table.group;
        x.label = row.at("label").get<std::string>();
        x.method = row.value("method", "");
        x.params = row.value("params", json::object());
        x.records = row.value("records", 0);
        x.inference_s_per_action = row.value("inference_s_per_action", 0.0);
        for (const auto& [task, stat] : row.at("tasks").items())
          if (auto st = stat_from_json(stat)) x.tasks[task] = *st;
        x.average = stat_from_json(row.value("average", json()));
        table.rows.push_back(std::move(x));
      }
      r.tables.push_back(std::move(table));
    }
  } catch (const json::exception& e) {
    throw InputError("'" + file.string() + "': not a report's summary.json (" + e.what() + ")");
  }
  return r;
}

}  // namespace

Report load_results(const fs::path& dir) {
  if (fs::exists(dir / "episodes.jsonl")) return build_report({dir});
  if (fs::is_directory(dir / "eval")) {
    std::vector<fs::path> runs;
    for (const auto& e : fs::directory_iterator(dir / "eval"))
      if (fs::exists(e.path() / "episodes.jsonl")) runs.push_back(e.path());
    std::sort(runs.begin(), runs.end());
    if (!runs.empty()) return build_report(runs);
  }
  if (fs::exists(dir / "summary.json")) return report_from_summary(dir / "summary.json");
  throw InputError("run '" + dir.string() +
                   "': expected an evaluation run (episodes.jsonl), a sweep's output (eval/*/episodes.jsonl) "
                   "or a report (summary.json)");
}

CompareResult compare_runs(const fs::path& base, const fs::path& new_run, const CompareOptions& o) {
  check_options(o);
  return compare_reports(load_results(base), load_results(new_run), o, base, new_run);
}

CompareResult compare_reports(const Report& b, const Report& n, const CompareOptions& o, const fs::path& base,
                              const fs::path& new_run) {
  check_options(o);
  CompareResult result{base, new_run, o, {}, {}};
  for (const auto& w : b.warnings) result.warnings.push_back("BASE: " + w);
  for (const auto& w : n.warnings) result.warnings.push_back("NEW: " + w);
  const auto base_rows = rows_of(b, o.label), new_rows = rows_of(n, o.label);
  if (!o.label.empty() && (base_rows.empty() || new_rows.empty()))
    throw InputError("--label '" + o.label + "': expected rows of that label in both BASE '" + base.string() +
                     "' and NEW '" + new_run.string() + "'");
  for (const auto& [key, row] : base_rows) {
    const auto it = new_rows.find(key);
    if (it == new_rows.end()) {
      result.warnings.push_back(key_text(key) + ": only in BASE; not compared");
      continue;
    }
    result.comparisons.push_back(compare_rows(*row, *it->second, o));
  }
  for (const auto& [key, row] : new_rows)
    if (!base_rows.count(key)) result.warnings.push_back(key_text(key) + ": only in NEW; not compared");
  // two single-row runs under different labels are still one comparison
  if (result.comparisons.empty() && base_rows.size() == 1 && new_rows.size() == 1) {
    result.comparisons.push_back(compare_rows(*base_rows.begin()->second, *new_rows.begin()->second, o));
  }
  if (result.comparisons.empty())
    throw InputError("compare: BASE '" + base.string() + "' and NEW '" + new_run.string() +
                     "' share no (setting, group, label); pass --label to pick one");
  for (const Comparison& c : result.comparisons)
    if (c.tasks.empty())
      throw InputError("compare: " + table_name(c.setting, c.group) + " '" + c.base_label +
                       "': BASE and NEW share no task");
  return result;
}

std::string compare_text(const CompareResult& r) {
  std::string out = "BASE " + r.base.string() + "\nNEW  " + r.new_run.string() +
                    "\nregression: a drop of more than " + fixed(r.options.margin_pp, 1) +
                    " points with p < " + fixed(r.options.alpha, 3) +
                    " (Fisher's exact test per task, Cochran-Mantel-Haenszel over tasks for Avg)\n";
  for (const Comparison& c : r.comparisons) {
    out += "\n" + table_name(c.setting, c.group) + " '" + c.base_label + "'" +
           (c.new_label != c.base_label ? " vs '" + c.new_label + "'" : "") + "\n";
    std::size_t w = 4;
    for (const Difference& d : c.tasks) w = std::max(w, d.task.size());
    char line[512];
    std::snprintf(line, sizeof line, "  %-*s %10s %10s %9s %9s  %s\n", static_cast<int>(w), "task", "base %",
                  "new %", "diff pp", "p", "verdict");
    out += line;
    auto print = [&](const Difference& d) {
      const std::string counts_b = std::to_string(d.base_successes) + "/" + std::to_string(d.base_episodes);
      const std::string counts_n = std::to_string(d.new_successes) + "/" + std::to_string(d.new_episodes);
      std::snprintf(line, sizeof line, "  %-*s %10s %10s %+9.1f %9s  %-21s  (%s vs %s)\n",
                    static_cast<int>(w), d.task.c_str(), fixed(d.base_pct, 1).c_str(),
                    fixed(d.new_pct, 1).c_str(), d.diff_pp, p_value_text(d.p).c_str(), to_string(d.verdict),
                    counts_b.c_str(), counts_n.c_str());
      out += line;
    };
    for (const Difference& d : c.tasks) print(d);
    print(c.average);
    if (!c.only_base.empty() || !c.only_new.empty()) {
      std::string s;
      for (const auto& t : c.only_base) s += " " + t + " (BASE only)";
      for (const auto& t : c.only_new) s += " " + t + " (NEW only)";
      out += "  not compared:" + s + "\n";
    }
  }
  for (const auto& w : r.warnings) out += "warning: " + w + "\n";
  out += r.regression() ? "\nREGRESSION: exit code 3\n" : "\nno regression beyond the margin\n";
  return out;
}

json compare_json(const CompareResult& r) {
  json comparisons = json::array();
  for (const Comparison& c : r.comparisons) {
    json tasks = json::array();
    for (const Difference& d : c.tasks) tasks.push_back(difference_json(d));
    comparisons.push_back({{"setting", to_string(c.setting)},
                           {"group", to_string(c.group)},
                           {"base_label", c.base_label},
                           {"new_label", c.new_label},
                           {"tasks", tasks},
                           {"average", difference_json(c.average)},
                           {"only_base", c.only_base},
                           {"only_new", c.only_new}});
  }
  return {{"base", r.base.string()},          {"new", r.new_run.string()},
          {"margin_pp", r.options.margin_pp}, {"alpha", r.options.alpha},
          {"regression", r.regression()},     {"exit_code", r.regression() ? kRegressionExitCode : 0},
          {"comparisons", comparisons},       {"warnings", r.warnings}};
}

}  // namespace tudp::eval
