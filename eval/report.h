// `tudp-bench report`: the paper's tables and plots from episode records alone.
//
// Call order: build_report(run directories) reads every run (records and config.json), merges them and
// aggregates; write_report(report, DIR) then renders every file into a temporary sibling of DIR and
// renames it into place, so DIR is untouched when reading fails and never holds half a report.
//
// Aggregation. Records form rows keyed by (setting, group, label); the rows of one (setting, group)
// form a table whose columns are the tasks any of its rows has, by name. A cell is a row's success on a
// task: per repeat the success rate (%) over that repeat's episodes, then the mean, sample standard
// deviation and 95 % interval (Student's t) over repeats. A row's average is the mean of its task means;
// its spread comes from the per-repeat averages over tasks (the repeats every task of the row has).
// A row missing a task of its table has no average and no average rank (a warning says so).
//
// Ranks. Per task, the rows of a table that are not references (methods oracle and random) are ranked
// by mean success, 1 = best, ties sharing the mean rank; a row's average rank is the mean over the
// table's tasks. The references are shown in every table but excluded from ranks, places and emphasis:
// they bound the methods from above and below and would otherwise take first and last place.
// Emphasis follows competition places: place 1 bold (so tied best are all bold), place 2 underlined
// (none when two or more share the first place). A success of 0 % takes no place (its place is 0 and
// null in summary.json): rows tied at nothing are not the best.
//
// Group tables. "main" (or no group) gives the per-task table of each setting (`single` is the
// single-view table); "components" reads params action_wise, velocity_limit, early_termination;
// "radius" and "variance" read params radius and sigma; "iterations" reads params iterations and plots
// each method's average success and inference time per action against it. A row of such a group that
// lacks its numeric param is left out of that table with a warning.
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eval/policies.h"
#include "eval/records.h"
#include "eval/stats.h"
#include "policy/probe.h"

namespace tudp::eval {

inline constexpr const char* kReportVersion = "tudp-bench report 1";

// success over repeats (all numbers in %)
struct SuccessStat {
  double mean = 0;                 // mean over repeats of each repeat's success rate
  std::optional<double> std;       // sample standard deviation over repeats; none with one repeat
  std::optional<Interval> ci95;    // 95 % interval of the mean; none with one repeat
  std::vector<int> repeats;        // the repeat indices, ascending
  std::vector<double> per_repeat;  // the success rate of each of `repeats`
  int episodes = 0, successes = 0;
};
// a stat's 95 % interval in %: over its repeats, else Wilson's over its episodes
Interval percent_ci95(const SuccessStat& s);

// why a row's unsuccessful episodes of a task failed
struct FailureCounts {
  int episodes = 0, unsuccessful = 0;
  std::map<std::string, int> reasons;  // failure name -> count, the reasons that occurred
  std::map<std::string, int> unmet;    // condition name -> unsuccessful episodes where it was unmet
  // of the unsuccessful episodes whose records say what the hand held (EpisodeRecord::grasped;
  // records written before the field do not), how many say, and in how many a close held a part at
  // some step: a policy that never takes hold of what it must move shows here
  int held_known = 0, held = 0;
};

struct Row {
  Setting setting = Setting::kMulti;
  Group group = Group::kMain;
  std::string label, method;
  nlohmann::json params = nlohmann::json::object();  // of the row's first record
  std::map<std::string, SuccessStat> tasks;
  std::map<std::string, FailureCounts> failures;
  int records = 0;
  int steps = 0;                      // over all episodes
  double inference_s_per_action = 0;  // the mean of every step's inference time, s
  // filled against the row's table
  std::optional<SuccessStat> average;
  std::map<std::string, double> rank;  // per task, ranked rows only
  std::map<std::string, int> place;    // per task competition place, ranked rows only (0: no success)
  std::optional<double> average_rank;
  int average_place = 0, average_rank_place = 0;  // 0 = unplaced

  bool reference() const { return is_reference_method(method); }
};

struct Table {
  Setting setting = Setting::kMulti;
  Group group = Group::kMain;
  std::vector<std::string> tasks;  // by name
  std::vector<Row> rows;           // ranked rows in order of first appearance, then the references
};

// the params key a group's table reads and is ordered by: radius, sigma, iterations (nullptr for
// main and components, whose rows are not a family of one param)
const char* group_param(Group g);

struct RunSummary {
  std::filesystem::path dir;
  int records = 0;        // records used from this run
  nlohmann::json config;  // its config.json (null when absent)
};

// A training whose checkpoint a run evaluated, read from the done.json beside the checkpoint (sweeps and
// `run` write one per training job); per task, and "all", the errors on its training and validation
// samples (validation only when the plan had val demos).
struct TrainingSummary {
  std::filesystem::path file;  // the done.json
  std::string job, method;
  std::optional<Setting> setting;  // none: a training outside a sweep (its done.json names none)
  int steps = 0, samples = 0;
  double ms_per_step = 0;
  std::map<std::string, policy::KeyframeErrors> train, validation;  // per task, as policy/probe.h gives them
  // the velocity-field figure a sweep draws beside done.json (field.png and field.svg; empty if none),
  // copied into the report as fields/<job>.png and .svg
  std::filesystem::path field;
};

// A filmed episode (eval --video, RUN/videos): of each row and task, the first successful and the
// first unsuccessful filmed episode are copied into the report (`path`, relative to it) with their stills
struct Video {
  Setting setting = Setting::kMulti;
  Group group = Group::kMain;
  std::string label, task;
  int episode = 0;
  bool success = false;
  std::string outcome;         // "success" or the failure's name
  std::filesystem::path file;  // the run's RUN/videos/<task>/episode<k>.mp4
  std::filesystem::path path;  // in the report: videos/<setting>_<group>_<label>/<task>_episode<k>.mp4
};

struct Report {
  std::vector<RunSummary> runs;
  std::vector<Video> videos;  // in the order of the rows' first appearance, then task, success first
  std::vector<TrainingSummary> training;  // in order of first appearance over the runs
  int records = 0;                        // records used, over all runs
  int skipped_lines = 0;                  // corrupt record lines, skipped
  int duplicates = 0;                     // records whose key an earlier record had, skipped
  std::vector<std::string> warnings;      // every skipped line and every table caveat, "file:line: what"
  std::vector<Table> tables;  // multi before single; main, components, radius, variance, iterations

  const Table* find(Setting setting, Group group) const;  // nullptr if absent
};

// Reads and merges the run directories (in order; a record key seen before is a duplicate, skipped
// with a warning). InputError when a run cannot be read (read_run) or when no valid record remains.
Report build_report(const std::vector<std::filesystem::path>& runs);

// the rows of a group table that have a numeric `key` in params, sorted by it (descending for radius
// and variance as in the paper, ascending for iterations)
std::vector<const Row*> rows_by_param(const Table& table, const std::string& key, bool descending);

// every number of the report as JSON (summary.json)
nlohmann::json summary_json(const Report& report);

// Writes the report's files into `out` (see the README's "Reports"): per setting success_<s>.{md,csv,tex},
// per setting and ablation components_/radius_/variance_<s>.{md,tex}, training.md (the keyframe
// errors of the trainings the runs evaluated, when their done.json is found), iterations_<s>.md with
// iterations_{success,time}_<s>.{svg,png}, failures_<s>.md, ablations.csv, failures.csv,
// summary.json and index.html, and the runs' chosen videos under videos/ (Report::videos). InputError
// when `out` cannot be written.
void write_report(const Report& report, const std::filesystem::path& out);

}  // namespace tudp::eval
