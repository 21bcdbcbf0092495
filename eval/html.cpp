#include "eval/html.h"

#include <algorithm>
#include <map>
#include <vector>

#include "eval/charts.h"
#include "eval/tables.h"
#include "eval/video.h"

namespace tudp::eval {
namespace {

constexpr const char* kStyle =
    R"(body{font-family:Helvetica,Arial,sans-serif;margin:2em auto;max-width:1100px;color:#222;padding:0 1em}
h1{font-size:1.6em}h2{font-size:1.3em;margin-top:2em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:1em 0;font-size:.9em}
caption{text-align:left;font-weight:bold;padding:.3em 0}
th,td{padding:.25em .6em;text-align:right;border-top:1px solid #eee;white-space:nowrap}
th{border-bottom:2px solid #333;border-top:2px solid #333}
.l{text-align:left}tbody tr:last-child td{border-bottom:2px solid #333}
tr.reference td{color:#666;font-style:italic}tr:not(.reference)+tr.reference td{border-top:1px solid #333}
.warn{color:#a40}.plots{display:flex;flex-wrap:wrap;gap:1em}.plots svg{max-width:100%;height:auto}
pre{background:#f6f6f6;padding:.6em;overflow:auto;font-size:.8em}
.wide{overflow-x:auto;max-width:100%}figure.chart{margin:1em 0}figure.chart svg{max-width:100%;height:auto}
figcaption{font-size:.85em;color:#555}details>summary{cursor:pointer;margin:.6em 0;font-weight:bold}
.videos td{vertical-align:middle}.videos a{text-decoration:none;margin-right:.5em}a.ok{color:#2a7}a.no{color:#c33}
)";

// the filmed episodes of a setting: per task the still of its first filmed episode and, per row
// with videos, a link to its first successful and its first unsuccessful one
std::string videos_html(const Report& report, Setting setting) {
  std::vector<std::string> rows, tasks;
  std::map<std::pair<std::string, std::string>, std::string> cell;  // (task, row) -> links
  std::map<std::string, std::string> still;
  for (const Video& v : report.videos) {
    if (v.setting != setting) continue;
    const std::string row = v.group == Group::kMain ? v.label : v.label + " (" + to_string(v.group) + ")";
    if (std::find(rows.begin(), rows.end(), row) == rows.end()) rows.push_back(row);
    if (std::find(tasks.begin(), tasks.end(), v.task) == tasks.end()) tasks.push_back(v.task);
    still.emplace(v.task, video_still_path(v.path).string());
    std::string& c = cell[{v.task, row}];
    c += std::string(c.empty() ? "" : " ") + "<a class=\"" + (v.success ? "ok" : "no") + "\" href=\"" +
         escape_html(v.path.string()) + "\" title=\"episode " + std::to_string(v.episode) + ": " +
         escape_html(v.outcome) + "\">" + (v.success ? "&#10003; " : "&#10007; ") +
         std::to_string(v.episode) + (v.success ? "" : " " + escape_html(v.outcome)) + "</a>";
  }
  if (rows.empty()) return "";
  std::sort(tasks.begin(), tasks.end());
  std::string h =
      "<h2>" + escape_html(view_name(setting)) +
      ": videos</h2>\n<p>Of each row and task the first filmed episode that succeeded (&#10003;) and "
      "the first that did not (&#10007;, with its failure), from <code>eval --video</code>; the still is "
      "the task's first filmed observation.</p>\n<table class=\"videos\">\n<thead><tr><th "
      "class=\"l\">task</th><th class=\"l\">first observation</th>";
  for (const auto& r : rows) h += "<th class=\"l\">" + escape_html(r) + "</th>";
  h += "</tr></thead>\n<tbody>\n";
  for (const auto& t : tasks) {
    h += "<tr><td class=\"l\">" + escape_html(t) + "</td><td class=\"l\"><img src=\"" +
         escape_html(still[t]) + "\" alt=\"" + escape_html(t) + "\" width=\"96\" loading=\"lazy\"></td>";
    for (const auto& r : rows) {
      const auto it = cell.find({t, r});
      h += "<td class=\"l\">" + (it == cell.end() ? std::string("—") : it->second) + "</td>";
    }
    h += "</tr>\n";
  }
  return h + "</tbody>\n</table>\n";
}

// each training job's velocity-field figure (tudp-bench field), when its sweep drew one
std::string fields_html(const Report& report) {
  std::string h;
  for (const TrainingSummary& t : report.training) {
    if (t.field.empty()) continue;
    const std::string png = "fields/" + t.job + ".png";
    h += "<figure><a href=\"fields/" + escape_html(t.job) + ".svg\"><img src=\"" + escape_html(png) +
         "\" alt=\"the velocity field of " + escape_html(t.job) +
         "\" style=\"max-width:100%\"></a><figcaption>" + escape_html(t.job) + " (" + escape_html(t.method) +
         ")</figcaption></figure>\n";
  }
  if (h.empty()) return h;
  return "<h2>Velocity fields</h2>\n<p>Each training job's field over the horizontal plane through the "
         "label action of the first validation sample (<code>tudp-bench field</code>): |eps| red where "
         "small, "
         "blue where large; arrows where an iterate moves; the label a blue star, the checkpoint's own "
         "action a cross. TUDP's is time-unified; the baseline's is shown at its first and its last "
         "timestep.</p>\n" +
         h;
}

}  // namespace

std::string index_html(const Report& report) {
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>tudp-bench "
      "report</title>\n<style>\n";
  h += kStyle;
  h += "</style>\n</head>\n<body>\n<h1>tudp-bench report</h1>\n";
  h += "<p>" + std::to_string(report.records) + " episode records from " +
       std::to_string(report.runs.size()) + " run(s); " + std::to_string(report.skipped_lines) +
       " corrupt line(s) and " + std::to_string(report.duplicates) +
       " duplicate(s) skipped. Success rates are in %, mean ± std over "
       "repeats; bold is the best and underlined the second per column (no success is no place); the oracle "
       "and random references are shown in grey and excluded from ranks. " +
       kReportVersion + ".</p>\n";
  if (!report.warnings.empty()) {
    h += "<details class=\"warn\"" + std::string(report.warnings.size() <= 3 ? " open" : "") + "><summary>" +
         std::to_string(report.warnings.size()) + " warning(s)</summary>\n<ul>\n";
    for (const auto& w : report.warnings) h += "<li>" + escape_html(w) + "</li>\n";
    h += "</ul></details>\n";
  }
  for (const Table& t : report.tables) {
    h += "<h2>" + escape_html(view_name(t.setting)) + ": " + escape_html(to_string(t.group)) + "</h2>\n";
    if (t.group == Group::kMain) h += averages_chart_svg(t) + tasks_chart_svg(t);
    if (t.group == Group::kIterations) {
      h += "<div class=\"plots\">\n" + plot_svg(iterations_plot(t, false)) +
           plot_svg(iterations_plot(t, true)) + "</div>\n";
    }
    if (const auto g = group_grid(t)) h += to_html(g->grid);
    h += "<div class=\"wide\">" + to_html(success_grid(t)) + "</div>\n";
    if (t.group == Group::kMain) {
      h += "<details><summary>Failure breakdown</summary>\n<div class=\"wide\">" + to_html(failures_grid(t)) +
           "</div></details>\n";
    }
  }
  for (const auto& [setting, name] : kSettingNames) h += videos_html(report, setting);
  if (!report.training.empty()) h += "<h2>Training</h2>\n" + to_html(training_grid(report));
  h += fields_html(report);
  h += "<h2>Runs</h2>\n";
  for (const RunSummary& r : report.runs) {
    h += "<details><summary>" + escape_html(r.dir.string()) + ": " + std::to_string(r.records) +
         " records</summary>\n<pre>" +
         escape_html(r.config.is_null() ? "(no config.json)" : r.config.dump(2)) + "</pre></details>\n";
  }
  return h + "</body>\n</html>\n";
}

}  // namespace tudp::eval
