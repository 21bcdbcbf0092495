#include "eval/charts.h"

#include <algorithm>
#include <cstdio>

#include "eval/stats.h"
#include "eval/tables.h"

namespace tudp::eval {
namespace {

constexpr int kWidth = 760, kLabel = 190, kPlotLeft = 200, kPlotRight = 700;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

double x_of(double percent) {
  return kPlotLeft + (kPlotRight - kPlotLeft) * std::clamp(percent, 0.0, 100.0) / 100.0;
}

// a row's colour: the compared rows from a palette in order, the references in greys
std::string colour(const Table& t, const Row& row) {
  static const char* palette[] = {"#3b6fb6", "#e08a2e", "#4a9a5b", "#b04a8f",
                                  "#7a6bb8", "#a0522d", "#2a9d9d"};
  if (row.reference()) return row.method == "oracle" ? "#9a9a9a" : "#cfcfcf";
  int k = 0;
  for (const Row& r : t.rows) {
    if (&r == &row) break;
    if (!r.reference()) ++k;
  }
  return palette[k % 7];
}

bool over_repeats(const Table& t) {
  for (const Row& r : t.rows)
    for (const auto& [task, s] : r.tasks)
      if (!s.ci95) return false;
  return true;
}

std::string axis(int top, int bottom) {
  std::string h;
  for (int p = 0; p <= 100; p += 25) {
    const std::string x = num(x_of(p));
    h += "<line x1=\"" + x + "\" y1=\"" + std::to_string(top) + "\" x2=\"" + x + "\" y2=\"" +
         std::to_string(bottom) + "\" stroke=\"#e4e4e4\"/>";
    h += "<text x=\"" + x + "\" y=\"" + std::to_string(top - 4) + "\" text-anchor=\"middle\">" +
         std::to_string(p) + "</text>";
  }
  return h;
}

// one bar with its whisker at (y, height)
std::string bar(double y, double height, double mean, const Interval& ci, const std::string& fill,
                const std::string& title) {
  const std::string ys = num(y), hs = num(height), mid = num(y + height / 2);
  std::string h = "<g><title>" + escape_html(title) + "</title><rect x=\"" + num(kPlotLeft) + "\" y=\"" + ys +
                  "\" width=\"" + num(std::max(0.0, x_of(mean) - kPlotLeft)) + "\" height=\"" + hs +
                  "\" fill=\"" + fill + "\"/>";
  h += "<line x1=\"" + num(x_of(ci.low)) + "\" y1=\"" + mid + "\" x2=\"" + num(x_of(ci.high)) + "\" y2=\"" +
       mid + "\" stroke=\"#666\" stroke-width=\"0.8\"/>";
  for (double e : {ci.low, ci.high}) {
    h += "<line x1=\"" + num(x_of(e)) + "\" y1=\"" + num(y + 1) + "\" x2=\"" + num(x_of(e)) + "\" y2=\"" +
         num(y + height - 1) + "\" stroke=\"#666\" stroke-width=\"0.8\"/>";
  }
  return h + "</g>";
}

std::string svg_open(int height) {
  return "<figure class=\"chart\"><svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " +
         std::to_string(kWidth) + " " + std::to_string(height) + "\" width=\"" + std::to_string(kWidth) +
         "\" font-family=\"Helvetica,Arial,sans-serif\" font-size=\"12\">";
}

std::string svg_close(const std::string& caption) {
  return "</svg><figcaption>" + escape_html(caption) + "</figcaption></figure>\n";
}

}  // namespace

std::string averages_chart_svg(const Table& t) {
  std::vector<const Row*> rows;
  for (const Row& r : t.rows)
    if (r.average) rows.push_back(&r);
  if (rows.empty()) return "";
  const int top = 24, step = 24, height = top + step * static_cast<int>(rows.size()) + 8;
  std::string h = svg_open(height) + axis(top - 6, height - 4);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = *rows[i];
    const double y = top + step * static_cast<double>(i);
    const Interval ci = percent_ci95(*r.average);
    h += "<text x=\"" + std::to_string(kLabel) + "\" y=\"" + num(y + 13) + "\" text-anchor=\"end\">" +
         escape_html(r.label) + "</text>";
    h += bar(y + 2, 16, r.average->mean, ci, colour(t, r),
             r.label + ": " + num(r.average->mean) + " % [" + num(ci.low) + ", " + num(ci.high) + "], " +
                 std::to_string(r.average->successes) + " of " + std::to_string(r.average->episodes) +
                 " episodes");
    h += "<text x=\"" + num(std::min(x_of(ci.high) + 6, kWidth - 58.0)) + "\" y=\"" + num(y + 14) + "\">" +
         num(r.average->mean) + " %</text>";
  }
  return h +
         svg_close("Average success (%) per row over " + std::to_string(t.tasks.size()) +
                   " tasks; whiskers: 95 % interval, " +
                   (over_repeats(t) ? "Student's t over repeats" : "Wilson's over the row's episodes") + ".");
}

std::string tasks_chart_svg(const Table& t) {
  if (t.rows.empty() || t.tasks.empty()) return "";
  const int k = static_cast<int>(t.rows.size()), bar_h = 9, gap = 10, legend = 22, top = legend + 20;
  const int group = k * bar_h + gap;
  const int height = top + group * static_cast<int>(t.tasks.size()) + 4;
  std::string h = svg_open(height);
  // the legend: a swatch and the label of every row
  int lx = kPlotLeft;
  for (const Row& r : t.rows) {
    h += "<rect x=\"" + std::to_string(lx) + "\" y=\"4\" width=\"12\" height=\"12\" fill=\"" + colour(t, r) +
         "\"/>";
    h += "<text x=\"" + std::to_string(lx + 16) + "\" y=\"14\">" + escape_html(r.label) + "</text>";
    lx += 28 + 7 * static_cast<int>(r.label.size());
  }
  h += axis(top - 6, height - 2);
  for (std::size_t ti = 0; ti < t.tasks.size(); ++ti) {
    const std::string& task = t.tasks[ti];
    const double y0 = top + group * static_cast<double>(ti);
    h += "<text x=\"" + std::to_string(kLabel) + "\" y=\"" + num(y0 + k * bar_h / 2.0 + 4) +
         "\" text-anchor=\"end\">" + escape_html(task) + "</text>";
    for (int ri = 0; ri < k; ++ri) {
      const Row& r = t.rows[static_cast<std::size_t>(ri)];
      const auto it = r.tasks.find(task);
      if (it == r.tasks.end()) continue;
      const Interval ci = percent_ci95(it->second);
      h += bar(y0 + ri * bar_h, bar_h - 1, it->second.mean, ci, colour(t, r),
               r.label + ", " + task + ": " + num(it->second.mean) + " % [" + num(ci.low) + ", " +
                   num(ci.high) + "], " + std::to_string(it->second.successes) + " of " +
                   std::to_string(it->second.episodes));
    }
  }
  return h +
         svg_close("Success (%) per task, the rows side by side; whiskers: 95 % interval, " +
                   std::string(over_repeats(t) ? "Student's t over repeats" : "Wilson's over the episodes") +
                   ". Hover a bar for its figures.");
}

}  // namespace tudp::eval
