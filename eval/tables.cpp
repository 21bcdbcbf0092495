#include "eval/tables.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "eval/policies.h"
#include "eval/stats.h"
#include "tasks/registry.h"

namespace tudp::eval {
namespace {

using nlohmann::json;

const std::string kDash = "—";

// the shortest text that reads back as the same double
std::string exact(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

Emphasis emphasis_of(int place) {
  return place == 1 ? Emphasis::kBold : place == 2 ? Emphasis::kUnderline : Emphasis::kNone;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csv_line(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) line += ',';
    line += csv_field(fields[i]);
  }
  return line + "\n";
}

// mean, std, ci95 low, ci95 high, repeats, episodes, successes (empty where absent)
std::vector<std::string> stat_fields(const std::optional<SuccessStat>& s) {
  if (!s) return {"", "", "", "", "", "", ""};
  return {exact(s->mean),
          s->std ? exact(*s->std) : "",
          s->ci95 ? exact(s->ci95->low) : "",
          s->ci95 ? exact(s->ci95->high) : "",
          std::to_string(s->repeats.size()),
          std::to_string(s->episodes),
          std::to_string(s->successes)};
}

GridCell check(const json& params, const char* key) {
  if (!params.contains(key) || !params[key].is_boolean()) return {kDash};
  return {params[key].get<bool>() ? "✓" : "✗"};
}

std::string param_text(const json& params, const char* key) {
  if (!params.contains(key) || !params[key].is_number()) return "";
  return exact(params[key].get<double>());
}

std::string header_title(const Table& t, const std::string& what) {
  return what + " (" + view_name(t.setting) + ")";
}

}  // namespace

std::string format_stat(const std::optional<SuccessStat>& s) {
  if (!s) return kDash;
  return s->std ? fixed(s->mean, 1) + " ± " + fixed(*s->std, 1) : fixed(s->mean, 1);
}

std::string method_name(const std::string& method) {
  return display_name(method);
}

// a registered task's reason not to compare it with RLBench's figures ("" if none or not registered)
std::string not_comparable(const std::string& task) {
  for (const tasks::Task* r : tasks::all_tasks()) {
    if (r->name() == task) return r->not_comparable();
  }
  return {};
}

Grid success_grid(const Table& t) {
  Grid g;
  g.title = header_title(t, "Success rate (%) per task, mean ± std over repeats");
  g.header.push_back({"method"});
  for (const auto& task : t.tasks) {
    const std::string why = not_comparable(task);
    g.header.push_back({why.empty() ? task : task + " †"});
    if (!why.empty()) g.notes.push_back("† " + task + " is not comparable with RLBench's: " + why + ".");
  }
  g.header.push_back({"Avg"});
  g.header.push_back({"Avg rank"});
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const Row& row = t.rows[i];
    if (row.reference() && g.references_from == SIZE_MAX) g.references_from = i;
    std::vector<GridCell> cells = {{row.label}};
    for (const auto& task : t.tasks) {
      const auto it = row.tasks.find(task);
      const auto place = row.place.find(task);
      cells.push_back({it == row.tasks.end() ? kDash : format_stat(it->second),
                       emphasis_of(place == row.place.end() ? 0 : place->second)});
    }
    cells.push_back({format_stat(row.average), emphasis_of(row.average_place)});
    cells.push_back(
        {row.average_rank ? fixed(*row.average_rank, 2) : kDash, emphasis_of(row.average_rank_place)});
    g.rows.push_back(std::move(cells));
  }
  return g;
}

Grid components_grid(const Table& t) {
  Grid g;
  g.title = header_title(t, "Components ablation: average success (%) and inference time per action (s)");
  g.header = {{"method"},  {"action-wise"}, {"velocity limit"}, {"early termination"},
              {"success"}, {"time (s)"}};
  for (const Row& row : t.rows) {
    g.rows.push_back({{row.label},
                      check(row.params, "action_wise"),
                      check(row.params, "velocity_limit"),
                      check(row.params, "early_termination"),
                      {format_stat(row.average)},
                      {row.steps > 0 ? fixed(row.inference_s_per_action, 3) : kDash}});
  }
  return g;
}

Grid param_grid(const Table& t, const std::string& key, const std::string& symbol) {
  Grid g;
  g.title = header_title(t, "Ablation of " + key + " " + symbol + ": average success (%)");
  g.header = {{symbol}, {"method"}, {"success"}};
  g.align = "ll";
  for (const Row* row : rows_by_param(t, key, true))
    g.rows.push_back({{exact(row->params[key].get<double>())}, {row->label}, {format_stat(row->average)}});
  return g;
}

Grid iterations_grid(const Table& t) {
  Grid g;
  g.title = header_title(t, "Success (%) and inference time per action (s) vs denoising iterations");
  g.header = {{"method"}, {"label"}, {"iterations"}, {"success"}, {"time (s)"}};
  g.align = "ll";
  std::vector<std::string> methods;
  for (const Row& row : t.rows)
    if (std::find(methods.begin(), methods.end(), row.method) == methods.end()) methods.push_back(row.method);
  for (const auto& m : methods)
    for (const Row* row : rows_by_param(t, "iterations", false)) {
      if (row->method != m) continue;
      g.rows.push_back({{method_name(m)},
                        {row->label},
                        {exact(row->params["iterations"].get<double>())},
                        {format_stat(row->average)},
                        {row->steps > 0 ? fixed(row->inference_s_per_action, 3) : kDash}});
    }
  return g;
}

std::optional<GroupGrid> group_grid(const Table& t) {
  switch (t.group) {
    case Group::kMain:
      return std::nullopt;
    case Group::kComponents:
      return GroupGrid{components_grid(t), true};
    case Group::kRadius:
      return GroupGrid{param_grid(t, group_param(t.group), "l"), true};
    case Group::kVariance:
      return GroupGrid{param_grid(t, group_param(t.group), "σ"), true};
    case Group::kIterations:
      return GroupGrid{iterations_grid(t), false};
  }
  throw std::logic_error("group_grid: a group without its grid");
}

namespace {
// "3 / 10": failed episodes that held a part, of those whose records say; a dash when none say
std::string held_cell(const FailureCounts& f) {
  if (f.held_known == 0) return kDash;
  return std::to_string(f.held) + " / " + std::to_string(f.held_known);
}
}  // namespace

Grid failures_grid(const Table& t) {
  Grid g;
  g.title = header_title(t, "Failure reasons of unsuccessful episodes per task");
  g.header = {{"task"}, {"method"}, {"failed"}};
  for (const auto& task : t.tasks) {
    const std::string why = not_comparable(task);
    if (!why.empty()) g.notes.push_back("† " + task + " is not comparable with RLBench's: " + why + ".");
  }
  for (const auto& [f, name] : kFailureNames)
    if (f != Failure::kNone) g.header.push_back({name});
  g.header.push_back({"held a part"});
  g.header.push_back({"unmet conditions"});
  g.align = "ll" + std::string(g.header.size() - 3, 'r') + "l";
  g.notes.push_back(
      "held a part: of the failed episodes, those in which a close took hold of a part at some step (of "
      "those whose records say: — where none do).");
  for (const auto& task : t.tasks)
    for (const Row& row : t.rows) {
      const auto it = row.failures.find(task);
      if (it == row.failures.end()) continue;
      const FailureCounts& f = it->second;
      std::vector<GridCell> cells = {{not_comparable(task).empty() ? task : task + " †"},
                                     {row.label},
                                     {std::to_string(f.unsuccessful) + " / " + std::to_string(f.episodes)}};
      for (const auto& [reason, name] : kFailureNames) {
        if (reason == Failure::kNone) continue;
        const auto n = f.reasons.find(name);
        cells.push_back({n == f.reasons.end() ? "0" : std::to_string(n->second)});
      }
      cells.push_back({held_cell(f)});
      std::string unmet;
      for (const auto& [name, n] : f.unmet)
        unmet += (unmet.empty() ? "" : ", ") + name + " (" + std::to_string(n) + ")";
      cells.push_back({unmet.empty() ? kDash : unmet});
      g.rows.push_back(std::move(cells));
    }
  return g;
}

Grid training_grid(const Report& report) {
  Grid g;
  g.title = "Keyframe position error at the end of training (median cm; p90 in brackets)";
  g.header = {{"task"}};
  std::set<std::string> tasks;
  for (const TrainingSummary& t : report.training) {
    const std::string name =
        method_name(t.method) + (t.setting ? std::string(" ") + to_string(*t.setting) : "");
    g.header.push_back({name + " train"});
    g.header.push_back({name + " val"});
    for (const auto& [task, f] : t.train) tasks.insert(task);
    for (const auto& [task, f] : t.validation) tasks.insert(task);
  }
  g.align = "l";
  auto cell = [](const std::map<std::string, policy::KeyframeErrors>& m,
                 const std::string& task) -> GridCell {
    const auto it = m.find(task);
    if (it == m.end()) return {kDash};
    return {fixed(it->second.position_median_cm, 2) + " (" + fixed(it->second.position_p90_cm, 1) + ")"};
  };
  std::vector<std::string> order;
  for (const auto& task : tasks)
    if (task != "all") order.push_back(task);
  if (tasks.count("all")) order.push_back("all");
  for (const auto& task : order) {
    std::vector<GridCell> cells = {{task}};
    for (const TrainingSummary& t : report.training) {
      cells.push_back(cell(t.train, task));
      cells.push_back(cell(t.validation, task));
    }
    g.rows.push_back(std::move(cells));
  }
  for (const TrainingSummary& t : report.training) {
    g.notes.push_back(method_name(t.method) + ": " + std::to_string(t.steps) + " steps on " +
                      std::to_string(t.samples) + " samples, " + fixed(t.ms_per_step, 1) + " ms per step (" +
                      t.file.string() + ")");
  }
  return g;
}

LinePlot iterations_plot(const Table& t, bool time_per_action) {
  LinePlot p;
  const std::string view = view_name(t.setting);
  p.title = (time_per_action ? "Inference time per action vs iterations (" : "Success vs iterations (") +
            view + ")";
  p.x_label = "denoising iterations (N for TUDP, K for DDPM)";
  p.y_label = time_per_action ? "time per action (s)" : "average success (%)";
  if (!time_per_action) {
    p.y_lo = 0;
    p.y_hi = 100;
  }
  for (const Row* row : rows_by_param(t, "iterations", false)) {
    if (!row->average) continue;
    auto it = std::find_if(p.series.begin(), p.series.end(),
                           [&](const Series& s) { return s.name == method_name(row->method); });
    if (it == p.series.end()) {
      p.series.push_back({method_name(row->method), {}, {}, {}});
      it = std::prev(p.series.end());
    }
    it->x.push_back(row->params["iterations"].get<double>());
    it->y.push_back(time_per_action ? row->inference_s_per_action : row->average->mean);
    if (!time_per_action) it->err.push_back(row->average->std.value_or(0.0));
  }
  return p;
}

std::string success_csv(const Table& t) {
  std::string out = csv_line({"setting", "group", "label", "method", "task", "mean", "std", "ci95_low",
                              "ci95_high", "repeats", "episodes", "successes", "rank"});
  for (const Row& row : t.rows) {
    for (const auto& task : t.tasks) {
      const auto it = row.tasks.find(task);
      if (it == row.tasks.end()) continue;
      std::vector<std::string> f = {to_string(row.setting), to_string(row.group), row.label, row.method,
                                    task};
      for (auto& s : stat_fields(it->second)) f.push_back(s);
      const auto rank = row.rank.find(task);
      f.push_back(rank == row.rank.end() ? "" : exact(rank->second));
      out += csv_line(f);
    }
    std::vector<std::string> f = {to_string(row.setting), to_string(row.group), row.label, row.method, "Avg"};
    for (auto& s : stat_fields(row.average)) f.push_back(s);
    f.push_back(row.average_rank ? exact(*row.average_rank) : "");
    out += csv_line(f);
  }
  return out;
}

std::string ablations_csv(const Report& report) {
  std::string out =
      csv_line({"setting", "group", "label", "method", "action_wise", "velocity_limit", "early_termination",
                "radius", "sigma", "iterations", "mean", "std", "ci95_low", "ci95_high", "repeats",
                "episodes", "successes", "inference_s_per_action", "steps"});
  for (const Table& t : report.tables) {
    if (t.group == Group::kMain) continue;
    for (const Row& row : t.rows) {
      std::vector<std::string> f = {to_string(row.setting), to_string(row.group), row.label, row.method};
      for (const char* key : {"action_wise", "velocity_limit", "early_termination"})
        f.push_back(row.params.contains(key) && row.params[key].is_boolean() ? row.params[key].dump() : "");
      for (const char* key : {"radius", "sigma", "iterations"}) f.push_back(param_text(row.params, key));
      for (auto& s : stat_fields(row.average)) f.push_back(s);
      f.push_back(exact(row.inference_s_per_action));
      f.push_back(std::to_string(row.steps));
      out += csv_line(f);
    }
  }
  return out;
}

std::string failures_csv(const Report& report) {
  std::vector<std::string> header = {"setting", "group",    "label",       "method",
                                     "task",    "episodes", "unsuccessful"};
  for (const auto& [f, name] : kFailureNames)
    if (f != Failure::kNone) header.push_back(name);
  header.push_back("held_known");
  header.push_back("held");
  header.push_back("unmet_conditions");
  std::string out = csv_line(header);
  for (const Table& t : report.tables)
    for (const Row& row : t.rows)
      for (const auto& [task, f] : row.failures) {
        std::vector<std::string> fields = {
            to_string(row.setting),     to_string(row.group),          row.label, row.method, task,
            std::to_string(f.episodes), std::to_string(f.unsuccessful)};
        for (const auto& [reason, name] : kFailureNames) {
          if (reason == Failure::kNone) continue;
          const auto n = f.reasons.find(name);
          fields.push_back(std::to_string(n == f.reasons.end() ? 0 : n->second));
        }
        fields.push_back(std::to_string(f.held_known));
        fields.push_back(std::to_string(f.held));
        std::string unmet;
        for (const auto& [name, n] : f.unmet)
          unmet += (unmet.empty() ? "" : ";") + name + "=" + std::to_string(n);
        fields.push_back(unmet);
        out += csv_line(fields);
      }
  return out;
}

}  // namespace tudp::eval
