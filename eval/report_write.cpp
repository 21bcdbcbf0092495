// summary.json and the files of a report, written into a temporary directory renamed into place.
#include <unistd.h>

#include <fstream>

#include "eval/html.h"
#include "eval/report.h"
#include "eval/tables.h"
#include "eval/video.h"
#include "sim/error.h"
#include "sim/files.h"

namespace tudp::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json stat_json(const std::optional<SuccessStat>& s) {
  if (!s) return nullptr;
  return {{"mean", s->mean},
          {"std", s->std ? json(*s->std) : json(nullptr)},
          {"ci95", s->ci95 ? json::array({s->ci95->low, s->ci95->high}) : json(nullptr)},
          {"repeats", s->repeats},
          {"per_repeat", s->per_repeat},
          {"episodes", s->episodes},
          {"successes", s->successes}};
}

json row_json(const Row& row) {
  json tasks = json::object();
  for (const auto& [task, s] : row.tasks) {
    json t = stat_json(s);
    const auto rank = row.rank.find(task);
    t["rank"] = rank == row.rank.end() ? json(nullptr) : json(rank->second);
    const int place = rank == row.rank.end() ? 0 : row.place.at(task);
    t["place"] = place > 0 ? json(place) : json(nullptr);
    tasks[task] = t;
  }
  json failures = json::object();
  for (const auto& [task, f] : row.failures)
    failures[task] = {{"episodes", f.episodes}, {"unsuccessful", f.unsuccessful}, {"reasons", f.reasons},
                      {"unmet", f.unmet},       {"held_known", f.held_known},     {"held", f.held}};
  return {{"label", row.label},
          {"method", row.method},
          {"reference", row.reference()},
          {"params", row.params},
          {"records", row.records},
          {"steps", row.steps},
          {"inference_s_per_action", row.inference_s_per_action},
          {"tasks", tasks},
          {"average", stat_json(row.average)},
          {"average_rank", row.average_rank ? json(*row.average_rank) : json(nullptr)},
          {"average_place", row.average_place > 0 ? json(row.average_place) : json(nullptr)},
          {"failures", failures}};
}

void write_file(const fs::path& file, const std::string& text) {
  write_file_atomic(file, text);
}

std::string markdown_file(const Grid& g) {
  return "**" + g.title + "**\n\n" + to_markdown(g);
}

void write_grid(const fs::path& dir, const std::string& stem, const Grid& g, bool latex,
                std::string& all_markdown) {
  write_file(dir / (stem + ".md"), markdown_file(g));
  if (latex) write_file(dir / (stem + ".tex"), to_latex(g));
  all_markdown += markdown_file(g) + "\n";
}

void write_files(const Report& report, const fs::path& dir) {
  std::string all = "# tudp-bench report\n\n";
  bool ablations = false;
  for (const Table& t : report.tables) {
    const std::string s = file_part(to_string(t.setting));
    const std::string stem =
        t.group == Group::kMain ? "success_" + s : "success_" + s + "_" + file_part(to_string(t.group));
    write_grid(dir, stem, success_grid(t), true, all);
    write_file(dir / (stem + ".csv"), success_csv(t));
    if (t.group != Group::kMain) ablations = true;
    if (t.group == Group::kMain) write_grid(dir, "failures_" + s, failures_grid(t), false, all);
    if (const auto g = group_grid(t))
      write_grid(dir, file_part(to_string(t.group)) + "_" + s, g->grid, g->latex, all);
    if (t.group == Group::kIterations) {
      for (const bool time : {false, true}) {
        const LinePlot plot = iterations_plot(t, time);
        const std::string name = std::string(time ? "iterations_time_" : "iterations_success_") + s;
        write_file(dir / (name + ".svg"), plot_svg(plot));
        write_plot_png(plot, dir / (name + ".png"));
      }
    }
  }
  if (!report.training.empty()) write_grid(dir, "training", training_grid(report), false, all);
  std::string fields;
  for (const TrainingSummary& t : report.training)
    if (!t.field.empty()) fields += "![the velocity field of " + t.job + "](fields/" + t.job + ".png)\n\n";
  if (!fields.empty())
    all += "\n## Velocity fields (tudp-bench field, the first validation sample)\n\n" + fields;
  if (ablations) write_file(dir / "ablations.csv", ablations_csv(report));
  write_file(dir / "failures.csv", failures_csv(report));
  write_file(dir / "report.md", all);
  write_file(dir / "summary.json", summary_json(report).dump(2) + "\n");
  write_file(dir / "index.html", index_html(report));
  for (const TrainingSummary& t : report.training) {
    if (t.field.empty()) continue;
    fs::create_directories(dir / "fields");
    for (const char* ext : {".png", ".svg"}) {
      const fs::path from = fs::path(t.field).replace_extension(ext);
      if (fs::exists(from))
        fs::copy_file(from, dir / "fields" / (t.job + ext), fs::copy_options::overwrite_existing);
    }
  }
  for (const Video& v : report.videos) {
    fs::create_directories((dir / v.path).parent_path());
    fs::copy_file(v.file, dir / v.path);
    const fs::path still = video_still_path(v.file);
    if (fs::exists(still)) fs::copy_file(still, dir / video_still_path(v.path));
  }
}

}  // namespace

json summary_json(const Report& report) {
  json runs = json::array();
  for (const RunSummary& r : report.runs)
    runs.push_back({{"dir", r.dir.string()}, {"records", r.records}, {"config", r.config}});
  json tables = json::array();
  for (const Table& t : report.tables) {
    json rows = json::array();
    for (const Row& row : t.rows) rows.push_back(row_json(row));
    tables.push_back({{"setting", to_string(t.setting)},
                      {"group", to_string(t.group)},
                      {"tasks", t.tasks},
                      {"rows", rows}});
  }
  return {{"generator", kReportVersion},
          {"records", report.records},
          {"skipped_lines", report.skipped_lines},
          {"duplicates", report.duplicates},
          {"warnings", report.warnings},
          {"runs", runs},
          {"tables", tables}};
}

void write_report(const Report& report, const fs::path& out) {
  replace_directory(out, "report", [&](const fs::path& tmp) { write_files(report, tmp); });
}

}  // namespace tudp::eval
