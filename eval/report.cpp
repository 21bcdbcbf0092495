#include "eval/report.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

#include "eval/tables.h"
#include "eval/video.h"
#include "sim/error.h"

namespace tudp::eval {

Interval percent_ci95(const SuccessStat& s) {
  if (s.ci95) return {std::max(0.0, s.ci95->low), std::min(100.0, s.ci95->high)};
  const Interval w = wilson_ci95(s.successes, s.episodes);
  return {100 * w.low, 100 * w.high};
}

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// ranks compare means rounded to 1e-6 %, so equal counts reached by different sums still tie
double rank_key(double percent) {
  return std::round(percent * 1e6) / 1e6;
}

// the episodes of one (row, task, repeat)
struct Tally {
  int episodes = 0, successes = 0;
};

// a row while records are added
struct RowBuilder {
  Row row;
  std::map<std::string, std::map<int, Tally>> tallies;  // task -> repeat -> counts
  double inference_ms_sum = 0;
  bool params_differ = false;
};

SuccessStat stat_of(const std::map<int, Tally>& by_repeat) {
  SuccessStat s;
  for (const auto& [repeat, t] : by_repeat) {
    s.repeats.push_back(repeat);
    s.per_repeat.push_back(100.0 * t.successes / t.episodes);
    s.episodes += t.episodes;
    s.successes += t.successes;
  }
  s.mean = mean(s.per_repeat);
  if (s.per_repeat.size() >= 2) s.std = sample_std(s.per_repeat);
  s.ci95 = ci95_of_mean(s.per_repeat);
  return s;
}

void add_record(RowBuilder& b, const EpisodeRecord& r) {
  Row& row = b.row;
  if (row.records == 0) {
    row.setting = r.setting;
    row.group = r.group;
    row.label = r.label;
    row.method = r.method;
    row.params = r.params;
  } else if (r.params != row.params) {
    b.params_differ = true;
  }
  ++row.records;
  Tally& t = b.tallies[r.task][r.repeat];
  ++t.episodes;
  t.successes += r.success ? 1 : 0;
  FailureCounts& f = row.failures[r.task];
  ++f.episodes;
  if (!r.success) {
    ++f.unsuccessful;
    ++f.reasons[to_string(r.failure)];
    for (const auto& c : r.conditions)
      if (!c.met) ++f.unmet[c.name];
    if (r.says_what_was_held()) {
      ++f.held_known;
      if (std::any_of(r.grasped.begin(), r.grasped.end(), [](const auto& parts) { return !parts.empty(); }))
        ++f.held;
    }
  }
  row.steps += static_cast<int>(r.inference_ms.size());
  for (double ms : r.inference_ms) b.inference_ms_sum += ms;
}

// the row's average over the table's tasks, or none when it lacks one
std::optional<SuccessStat> average_of(const Row& row, const std::vector<std::string>& tasks) {
  if (tasks.empty()) return std::nullopt;
  std::vector<double> means;
  std::optional<std::set<int>> common;
  SuccessStat avg;
  for (const std::string& task : tasks) {
    const auto it = row.tasks.find(task);
    if (it == row.tasks.end()) return std::nullopt;
    means.push_back(it->second.mean);
    avg.episodes += it->second.episodes;
    avg.successes += it->second.successes;
    const std::set<int> repeats(it->second.repeats.begin(), it->second.repeats.end());
    if (!common) {
      common = repeats;
    } else {
      std::set<int> both;
      std::set_intersection(common->begin(), common->end(), repeats.begin(), repeats.end(),
                            std::inserter(both, both.end()));
      common = both;
    }
  }
  avg.mean = mean(means);
  // the spread over repeats: per repeat the average over tasks
  for (int repeat : *common) {
    double sum = 0;
    for (const std::string& task : tasks) {
      const SuccessStat& s = row.tasks.at(task);
      const auto at = std::find(s.repeats.begin(), s.repeats.end(), repeat) - s.repeats.begin();
      sum += s.per_repeat[static_cast<std::size_t>(at)];
    }
    avg.repeats.push_back(repeat);
    avg.per_repeat.push_back(sum / static_cast<double>(tasks.size()));
  }
  if (avg.per_repeat.size() >= 2) avg.std = sample_std(avg.per_repeat);
  avg.ci95 = ci95_of_mean(avg.per_repeat);
  return avg;
}

// averages, per-task ranks and places, average ranks and their places
void rank_table(Table& table, std::vector<std::string>& warnings) {
  for (Row& row : table.rows) {
    row.average = average_of(row, table.tasks);
    if (!row.average) {
      std::string missing;
      for (const auto& task : table.tasks)
        if (!row.tasks.count(task)) missing += (missing.empty() ? "" : ", ") + task;
      warnings.push_back(table_name(table.setting, table.group) + " '" + row.label + "': no records for " +
                         missing + "; no average and no average rank");
    }
  }
  std::vector<Row*> ranked;
  for (Row& row : table.rows)
    if (!row.reference()) ranked.push_back(&row);
  for (const std::string& task : table.tasks) {
    std::vector<Row*> with;
    std::vector<double> keys;
    for (Row* row : ranked)
      if (row->tasks.count(task)) {
        with.push_back(row);
        keys.push_back(rank_key(row->tasks.at(task).mean));
      }
    const std::vector<double> ranks = fractional_ranks(keys);
    const std::vector<int> places = competition_places(keys);
    for (std::size_t i = 0; i < with.size(); ++i) {
      with[i]->rank[task] = ranks[i];
      // no success is no place: rows tied at 0 % are not the best
      with[i]->place[task] = with[i]->tasks.at(task).mean > 0 ? places[i] : 0;
    }
  }
  std::vector<Row*> complete;
  std::vector<double> averages, negated_ranks;
  for (Row* row : ranked) {
    if (!row->average) continue;
    double sum = 0;
    for (const std::string& task : table.tasks) sum += row->rank.at(task);
    row->average_rank = sum / static_cast<double>(table.tasks.size());
    complete.push_back(row);
    averages.push_back(rank_key(row->average->mean));
    negated_ranks.push_back(-rank_key(*row->average_rank));
  }
  const std::vector<int> average_places = competition_places(averages);
  const std::vector<int> rank_places = competition_places(negated_ranks);
  for (std::size_t i = 0; i < complete.size(); ++i) {
    const bool some = complete[i]->average->mean > 0;
    complete[i]->average_place = some ? average_places[i] : 0;
    complete[i]->average_rank_place = some ? rank_places[i] : 0;
  }
}

std::string row_name(const Row& row) {
  return table_name(row.setting, row.group) + " '" + row.label + "'";
}

}  // namespace

const char* group_param(Group g) {
  switch (g) {
    case Group::kRadius:
      return "radius";
    case Group::kVariance:
      return "sigma";
    case Group::kIterations:
      return "iterations";
    default:
      return nullptr;
  }
}

const Table* Report::find(Setting setting, Group group) const {
  for (const Table& t : tables)
    if (t.setting == setting && t.group == group) return &t;
  return nullptr;
}

namespace {

std::map<std::string, policy::KeyframeErrors> figures_of(const nlohmann::json& j) {
  std::map<std::string, policy::KeyframeErrors> out;
  if (!j.is_object()) return out;
  for (const auto& [task, e] : j.items())
    if (e.is_object()) out[task] = policy::keyframe_errors_from_json(task, e);
  return out;
}

// the done.json beside a learned run's checkpoint, once per file; a run without one adds nothing
void read_training(const nlohmann::json& config, Report& report) {
  if (!config.is_object() || !config.contains("policy") || !config["policy"].is_string()) return;
  const fs::path checkpoint = config["policy"].get<std::string>();
  if (checkpoint.extension() != ".ckpt") return;
  const fs::path file = (checkpoint.parent_path() / "done.json").lexically_normal();
  for (const TrainingSummary& t : report.training)
    if (t.file == file) return;
  std::ifstream in(file);
  if (!in) return;
  const nlohmann::json done = nlohmann::json::parse(in, nullptr, false);
  if (!done.is_object()) {
    report.warnings.push_back(file.string() + ": not valid JSON; its training figures are left out");
    return;
  }
  TrainingSummary t;
  t.file = file;
  t.job = done.value("job", checkpoint.parent_path().filename().string());
  t.method = config.value("method", "");
  // a sweep's done.json names its setting, an eval's config.json its own; a plain training neither
  t.setting = find_name(kSettingNames, done.value("setting", config.value("setting", std::string())));
  t.steps = done.value("steps", 0);
  t.samples = done.value("samples", 0);
  t.ms_per_step = done.value("ms_per_step", 0.0);
  t.train = figures_of(done.value("train_errors", nlohmann::json()));
  t.validation = figures_of(done.value("validation_errors", nlohmann::json()));
  if (const fs::path field = file.parent_path() / "field.png"; fs::exists(field)) t.field = field;
  report.training.push_back(std::move(t));
}

// a record's video, when its run has one, as the first of its row, task and outcome if it is
void add_video(const fs::path& dir, const EpisodeRecord& r, std::size_t row,
               std::map<std::tuple<std::size_t, std::string, bool>, Video>& videos) {
  const fs::path file = episode_video_path(dir, r.task, r.episode);
  if (!fs::exists(file)) return;
  const auto key = std::make_tuple(row, r.task, !r.success);  // success sorts first
  const auto it = videos.find(key);
  if (it != videos.end() && it->second.episode <= r.episode) return;
  Video v{r.setting, r.group, r.label, r.task, r.episode, r.success, r.outcome(), file, {}};
  v.path =
      fs::path("videos") /
      (file_part(to_string(r.setting)) + "_" + file_part(to_string(r.group)) + "_" + file_part(r.label)) /
      (r.task + "_episode" + std::to_string(r.episode) + ".mp4");
  videos[key] = std::move(v);
}

}  // namespace

namespace {

// the rows into tables (ranked rows in order of appearance, then the references), the tables in the
// report's order, and a warning for each ablation row without its group's numeric param
void tabulate(std::vector<RowBuilder>& builders, Report& report) {
  std::map<std::pair<Setting, Group>, Table> tables;
  for (RowBuilder& b : builders) {
    for (const auto& [task, by_repeat] : b.tallies) b.row.tasks[task] = stat_of(by_repeat);
    b.row.inference_s_per_action = b.row.steps > 0 ? b.inference_ms_sum / b.row.steps / 1000.0 : 0.0;
    if (b.params_differ)
      report.warnings.push_back(row_name(b.row) +
                                ": records with different params; the first record's are shown");
    Table& t = tables[{b.row.setting, b.row.group}];
    t.setting = b.row.setting;
    t.group = b.row.group;
    t.rows.push_back(std::move(b.row));
  }
  for (auto& [key, t] : tables) {
    std::set<std::string> tasks;
    for (const Row& row : t.rows)
      for (const auto& [task, s] : row.tasks) tasks.insert(task);
    t.tasks.assign(tasks.begin(), tasks.end());
    std::stable_partition(t.rows.begin(), t.rows.end(), [](const Row& row) { return !row.reference(); });
    rank_table(t, report.warnings);
    report.tables.push_back(std::move(t));
  }
  std::stable_sort(report.tables.begin(), report.tables.end(), [](const Table& a, const Table& b) {
    const auto ka = std::make_tuple(a.setting != Setting::kMulti, a.group);
    const auto kb = std::make_tuple(b.setting != Setting::kMulti, b.group);
    return ka < kb;
  });

  // the param of each ablation group
  for (const Table& t : report.tables) {
    const char* param = group_param(t.group);
    if (!param) continue;
    for (const Row& row : t.rows)
      if (!row.params.contains(param) || !row.params[param].is_number())
        report.warnings.push_back(row_name(row) + ": no numeric params." + param + "; left out of the " +
                                  to_string(t.group) + " table");
  }
}

}  // namespace

Report build_report(const std::vector<fs::path>& dirs) {
  if (dirs.empty()) throw InputError("report: expected at least one run directory");
  Report report;
  // rows in order of first appearance over the runs in order
  std::vector<RowBuilder> builders;
  std::map<std::tuple<Setting, Group, std::string>, std::size_t> row_index;
  std::map<RecordKey, std::string> seen;  // key -> where it was first
  // (row, task, success) -> the first filmed episode
  std::map<std::tuple<std::size_t, std::string, bool>, Video> videos;
  for (const fs::path& dir : dirs) {
    const Run run = read_run(dir);
    RunSummary summary{dir, 0, run.config};
    read_training(run.config, report);
    for (const RecordProblem& p : run.records.problems) {
      report.warnings.push_back(p.str());
      if (p.line > 0) ++report.skipped_lines;
    }
    const fs::path file = dir / "episodes.jsonl";
    for (std::size_t i = 0; i < run.records.records.size(); ++i) {
      const EpisodeRecord& r = run.records.records[i];
      const std::string where = file.string() + ":" + std::to_string(run.records.lines[i]);
      const auto [it, fresh] = seen.emplace(record_key(r), where);
      if (!fresh) {
        report.warnings.push_back(where + ": duplicate of the record at " + it->second + " (run '" + r.run +
                                  "', " + table_name(r.setting, r.group) + " '" + r.label + "', task " +
                                  r.task + ", episode " + std::to_string(r.episode) + ", repeat " +
                                  std::to_string(r.repeat) + "); skipped");
        ++report.duplicates;
        continue;
      }
      const auto key = std::make_tuple(r.setting, r.group, r.label);
      auto [at, added] = row_index.emplace(key, builders.size());
      if (added) builders.emplace_back();
      add_record(builders[at->second], r);
      if (r.repeat == 0) add_video(dir, r, at->second, videos);
      ++summary.records;
      ++report.records;
    }
    report.runs.push_back(std::move(summary));
  }
  for (auto& [key, v] : videos) report.videos.push_back(std::move(v));
  if (report.records == 0)
    throw InputError("report: no valid episode record in the runs given (" +
                     std::to_string(report.skipped_lines) + " corrupt lines skipped)");

  tabulate(builders, report);
  return report;
}

std::vector<const Row*> rows_by_param(const Table& table, const std::string& key, bool descending) {
  std::vector<const Row*> rows;
  for (const Row& row : table.rows)
    if (row.params.contains(key) && row.params[key].is_number()) rows.push_back(&row);
  std::stable_sort(rows.begin(), rows.end(), [&](const Row* a, const Row* b) {
    const double va = a->params[key].get<double>(), vb = b->params[key].get<double>();
    return descending ? va > vb : va < vb;
  });
  return rows;
}

}  // namespace tudp::eval
