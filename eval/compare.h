// `tudp-bench compare BASE NEW`: did NEW lose success against BASE beyond noise? For regression
// dashboards in CI.
//
// BASE and NEW are run directories (RUN/episodes.jsonl, as `report` reads them; corrupt lines are
// skipped and listed as warnings), sweep outputs or reports (load_results below). Their records are
// aggregated as the report does (report.h), and the rows with the same (setting, group, label) in both are
// compared; when the runs share no such row but each has exactly one, those two are compared. `label`
// restricts both sides to one label.
//
// Per task: the difference of the report's success (%, mean over repeats), NEW minus BASE, in
// percentage points, with Fisher's exact test on the success counts pooled over repeats (two-sided).
// The average: the difference of the means over the tasks both sides have, with the
// Cochran-Mantel-Haenszel test stratified by those tasks (stats.h). A task or an average is a
// regression when it drops by more than `margin_pp` AND its p-value is below `alpha`. Tasks that only
// one side has are listed and not compared.
//
// Exit codes of the command: 0 no regression, 1 bad input, 2 usage, kRegressionExitCode (3) a regression.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/records.h"

namespace tudp::eval {

inline constexpr int kRegressionExitCode = 3;

struct CompareOptions {
  double margin_pp = 5.0;  // percentage points, >= 0
  double alpha = 0.05;     // in (0, 1)
  std::string label;       // "" = every common label
};

enum class Verdict { kSame, kImproved, kDropNotSignificant, kRegression };
const char* to_string(Verdict v);  // "ok", "improved", "drop, not significant", "REGRESSION"

struct Difference {
  std::string task;  // "Avg" for the average
  int base_successes = 0, base_episodes = 0, new_successes = 0, new_episodes = 0;
  double base_pct = 0, new_pct = 0;  // %
  double diff_pp = 0;                // new - base, percentage points
  double p = 1;                      // Fisher (task) or Cochran-Mantel-Haenszel (average)
  Verdict verdict = Verdict::kSame;
};

struct Comparison {
  Setting setting = Setting::kMulti;
  Group group = Group::kMain;
  std::string base_label, new_label;
  std::vector<Difference> tasks;  // the tasks both sides have, by name
  Difference average;
  std::vector<std::string> only_base, only_new;  // tasks one side lacks
};

struct CompareResult {
  std::filesystem::path base, new_run;
  CompareOptions options;
  std::vector<Comparison> comparisons;
  std::vector<std::string> warnings;  // skipped lines of either run, rows without a partner
  bool regression() const;
};

// The results a directory holds, as the report aggregates them: an evaluation run (episodes.jsonl), a
// sweep's or `run`'s output (its eval/*/episodes.jsonl, in name order), or a report (`report --out`,
// read back from its summary.json: rows, per-task success counts and intervals, no records). InputError
// naming the directory and what was expected otherwise.
struct Report;
Report load_results(const std::filesystem::path& dir);

// The rows of BASE and NEW compared (the rules above); InputError for a margin or alpha out of range
// or nothing to compare. `base_name` and `new_name` name the sides in messages.
CompareResult compare_reports(const Report& base, const Report& next, const CompareOptions& options,
                              const std::filesystem::path& base_name, const std::filesystem::path& new_name);

// load_results of both, then compare_reports
CompareResult compare_runs(const std::filesystem::path& base, const std::filesystem::path& new_run,
                           const CompareOptions& options);

std::string compare_text(const CompareResult& result);     // the table printed by the command
nlohmann::json compare_json(const CompareResult& result);  // the same for --json

}  // namespace tudp::eval
