#include "eval/html.h"

#include "eval/tables.h"

namespace tudp::eval {
namespace {

constexpr const char* kStyle =
    R"(body{font-family:Helvetica,Arial,sans-serif;margin:2em auto;max-width:1400px;color:#222;padding:0 1em}
h1{font-size:1.6em}h2{font-size:1.3em;margin-top:2em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:1em 0;font-size:.9em}
caption{text-align:left;font-weight:bold;padding:.3em 0}
th,td{padding:.25em .6em;text-align:right;border-top:1px solid #eee;white-space:nowrap}
th{border-bottom:2px solid #333;border-top:2px solid #333}
.l{text-align:left}tbody tr:last-child td{border-bottom:2px solid #333}
tr.reference td{color:#666;font-style:italic}tr:not(.reference)+tr.reference td{border-top:1px solid #333}
.warn{color:#a40}.plots{display:flex;flex-wrap:wrap;gap:1em}.plots svg{max-width:100%;height:auto}
pre{background:#f6f6f6;padding:.6em;overflow:auto;font-size:.8em}
)";

std::string view_of(const std::string& setting) {
  return setting == "single" ? "single-view" : setting == "multi" ? "multi-view" : setting;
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
       "repeats; bold is the best and underlined the second per column; the oracle and random references are "
       "shown in grey and excluded from ranks. " +
       kReportVersion + ".</p>\n";
  if (!report.warnings.empty()) {
    h += "<h2>Warnings</h2>\n<ul class=\"warn\">\n";
    for (const auto& w : report.warnings) h += "<li>" + escape_html(w) + "</li>\n";
    h += "</ul>\n";
  }
  for (const Table& t : report.tables) {
    h += "<h2>" + escape_html(view_of(t.setting)) + ": " + escape_html(t.group) + "</h2>\n";
    if (t.group == "components") h += to_html(components_grid(t));
    if (t.group == "radius") h += to_html(param_grid(t, "radius", "l"));
    if (t.group == "variance") h += to_html(param_grid(t, "sigma", "σ"));
    if (t.group == "iterations") {
      h += "<div class=\"plots\">\n" + plot_svg(iterations_plot(t, false)) +
           plot_svg(iterations_plot(t, true)) + "</div>\n" + to_html(iterations_grid(t));
    }
    h += to_html(success_grid(t));
    if (t.group == "main") h += to_html(failures_grid(t));
  }
  if (!report.training.empty()) h += "<h2>Training</h2>\n" + to_html(training_grid(report));
  h += "<h2>Runs</h2>\n";
  for (const RunSummary& r : report.runs) {
    h += "<details><summary>" + escape_html(r.dir.string()) + ": " + std::to_string(r.records) +
         " records</summary>\n<pre>" +
         escape_html(r.config.is_null() ? "(no config.json)" : r.config.dump(2)) + "</pre></details>\n";
  }
  return h + "</body>\n</html>\n";
}

}  // namespace tudp::eval
