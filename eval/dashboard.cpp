#include "eval/dashboard.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "eval/canvas.h"
#include "eval/report.h"
#include "eval/stats.h"
#include "eval/tables.h"
#include "sim/angles.h"
#include "sim/error.h"
#include "sim/files.h"

namespace tudp::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::array<Rgb, 6> kPalette = {
    {{59, 111, 182}, {224, 138, 46}, {74, 154, 91}, {176, 74, 143}, {122, 107, 184}, {160, 82, 45}}};
constexpr Rgb kOracle{150, 150, 150}, kRandom{205, 205, 205}, kRed{200, 30, 30}, kBlack{0, 0, 0},
    kGrid{225, 225, 225};

struct Point {
  std::string name;
  fs::path dir;
  Report results;
};

// a row's value at each point (absent where the point has no such row)
struct RowSeries {
  std::string label;
  bool reference = false;
  std::vector<std::optional<SuccessStat>> average;        // per point
  std::vector<std::map<std::string, SuccessStat>> tasks;  // per point
  std::vector<bool> regressed;                            // the average, against the point before
  std::vector<std::set<std::string>> regressed_tasks;     // per point
  std::vector<std::vector<std::string>> notes;            // per point: the flagged differences
};

struct Board {
  Setting setting = Setting::kMulti;
  std::vector<RowSeries> series;
  std::vector<std::string> tasks;  // every task any point has, by name
};

const Table* main_table(const Report& r, Setting setting) {
  for (const Table& t : r.tables)
    if (t.setting == setting && t.group == Group::kMain) return &t;
  return nullptr;
}

Board board_of(const std::vector<Point>& points, Setting setting, const DashboardOptions& o,
               int& regressions) {
  Board b;
  b.setting = setting;
  std::set<std::string> tasks;
  auto series_of = [&](const Row& row) -> RowSeries& {
    for (RowSeries& s : b.series)
      if (s.label == row.label) return s;
    RowSeries s;
    s.label = row.label;
    s.reference = row.reference();
    s.average.resize(points.size());
    s.tasks.resize(points.size());
    s.regressed.assign(points.size(), false);
    s.regressed_tasks.resize(points.size());
    s.notes.resize(points.size());
    b.series.push_back(std::move(s));
    return b.series.back();
  };
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Table* t = main_table(points[k].results, setting);
    if (!t) continue;
    for (const Row& row : t->rows) {
      RowSeries& s = series_of(row);
      s.average[k] = row.average;
      s.tasks[k] = row.tasks;
      for (const auto& [task, stat] : row.tasks) tasks.insert(task);
    }
  }
  b.tasks.assign(tasks.begin(), tasks.end());
  // each point against the one before it, as compare does
  for (std::size_t k = 1; k < points.size(); ++k) {
    if (!main_table(points[k - 1].results, setting) || !main_table(points[k].results, setting)) continue;
    CompareOptions co = o.compare;
    co.label.clear();
    CompareResult r;
    try {
      r = compare_reports(points[k - 1].results, points[k].results, co, points[k - 1].dir, points[k].dir);
    } catch (const InputError&) {
      continue;  // nothing in common between the two: no flags
    }
    for (const Comparison& c : r.comparisons) {
      if (c.setting != setting || c.group != Group::kMain) continue;
      for (RowSeries& s : b.series) {
        if (s.label != c.new_label) continue;
        if (c.average.verdict == Verdict::kRegression) {
          s.regressed[k] = true;
          ++regressions;
          s.notes[k].push_back("Avg " + fixed(c.average.base_pct, 1) + " -> " + fixed(c.average.new_pct, 1) +
                               " % (p = " + p_value_text(c.average.p) + ")");
        }
        for (const Difference& d : c.tasks) {
          if (d.verdict != Verdict::kRegression) continue;
          s.regressed_tasks[k].insert(d.task);
          ++regressions;
          s.notes[k].push_back(d.task + " " + fixed(d.base_pct, 1) + " -> " + fixed(d.new_pct, 1) +
                               " % (p = " + p_value_text(d.p) + ")");
        }
      }
    }
  }
  return b;
}

// average success against the points, one line per row with its intervals; regressions ringed red
Canvas average_chart(const Board& b, const std::vector<Point>& points) {
  constexpr double kW = 820, kH = 440, kL = 70, kR = kW - 170, kT = 50, kB = kH - 70;
  Canvas c(kW, kH);
  c.text(
      kL, 28,
      "Average success, " + std::string(to_string(b.setting)) + " (95 % intervals; red ring: a regression)",
      15, Canvas::Anchor::kStart, true);
  const std::size_t n = points.size();
  auto px = [&](std::size_t k) {
    return n == 1 ? (kL + kR) / 2 : kL + 20 + (kR - kL - 40) * k / double(n - 1);
  };
  auto py = [&](double v) { return kB - (kB - kT) * std::clamp(v, 0.0, 100.0) / 100.0; };
  for (int v = 0; v <= 100; v += 20) {
    c.line(kL, py(v), kR, py(v), kGrid, 1);
    c.text(kL - 8, py(v) + 4, std::to_string(v), 12, Canvas::Anchor::kEnd);
  }
  c.frame(kL, kT, kR - kL, kB - kT, kBlack, 1);
  for (std::size_t k = 0; k < n; ++k) {
    c.line(px(k), kB, px(k), kB + 5, kBlack, 1);
    // a long name (a date and a commit, say) on two lines, split at its first '_'
    const std::string& name = points[k].name;
    const std::size_t cut = name.size() > 10 ? name.find('_') : std::string::npos;
    c.text(px(k), kB + 18, name.substr(0, cut), 11, Canvas::Anchor::kMiddle);
    if (cut != std::string::npos) c.text(px(k), kB + 32, name.substr(cut + 1), 11, Canvas::Anchor::kMiddle);
  }
  c.text((kL + kR) / 2, kH - 14, "point (in the order given)", 12, Canvas::Anchor::kMiddle);
  c.text(18, kT - 10, "%", 12);
  std::size_t colour = 0;
  for (std::size_t i = 0; i < b.series.size(); ++i) {
    const RowSeries& s = b.series[i];
    const Rgb col = !s.reference          ? kPalette[colour++ % kPalette.size()]
                    : s.label == "random" ? kRandom
                                          : kOracle;
    std::optional<std::pair<double, double>> last;
    for (std::size_t k = 0; k < n; ++k) {
      if (!s.average[k]) {
        last.reset();
        continue;
      }
      const double x = px(k) + (static_cast<double>(i) - 0.5 * static_cast<double>(b.series.size() - 1)) * 3;
      const double y = py(s.average[k]->mean);
      const Interval ci = percent_ci95(*s.average[k]);
      c.line(x, py(ci.low), x, py(ci.high), col, 1.5);
      c.line(x - 4, py(ci.low), x + 4, py(ci.low), col, 1.5);
      c.line(x - 4, py(ci.high), x + 4, py(ci.high), col, 1.5);
      if (last) c.line(last->first, last->second, x, y, col, 2.5);
      last = {x, y};
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (!s.average[k]) continue;
      const double x = px(k) + (static_cast<double>(i) - 0.5 * static_cast<double>(b.series.size() - 1)) * 3;
      const double y = py(s.average[k]->mean);
      std::vector<std::array<double, 2>> dot, ring;
      for (int a = 0; a < 16; ++a) {
        const double t = a * 2 * sim::kPi / 16;
        dot.push_back({x + 4.5 * std::cos(t), y + 4.5 * std::sin(t)});
        ring.push_back({x + 9 * std::cos(t), y + 9 * std::sin(t)});
      }
      if (s.regressed[k]) c.polygon(ring, {255, 255, 255}, kRed, 2.5);
      c.polygon(dot, col, col);
    }
    const double ly = kT + 10 + 20 * static_cast<double>(i);
    c.line(kR + 16, ly - 4, kR + 40, ly - 4, col, 2.5);
    c.text(kR + 46, ly, s.label, 12);
  }
  return c;
}

std::string cell_colour(double pct_value) {
  // white at 0 % to green at 100 %
  const double t = std::clamp(pct_value / 100.0, 0.0, 1.0);
  char b[16];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", static_cast<int>(255 - 155 * t), static_cast<int>(255 - 55 * t),
                static_cast<int>(255 - 135 * t));
  return b;
}

std::string tasks_table(const Board& b, const RowSeries& s, const std::vector<Point>& points) {
  std::string h = "<details" + std::string(s.reference ? "" : " open") + "><summary>" + escape_html(s.label) +
                  ": success per task</summary>\n<div class=\"wide\"><table><thead><tr><th>task</th>";
  for (const Point& p : points) h += "<th>" + escape_html(p.name) + "</th>";
  h += "</tr></thead><tbody>\n";
  for (const std::string& task : b.tasks) {
    h += "<tr><td>" + escape_html(task) + "</td>";
    for (std::size_t k = 0; k < points.size(); ++k) {
      const auto it = s.tasks[k].find(task);
      if (it == s.tasks[k].end()) {
        h += "<td class=\"none\">&ndash;</td>";
        continue;
      }
      const bool flagged = s.regressed_tasks[k].count(task) > 0;
      h += "<td style=\"background:" + cell_colour(it->second.mean) + "\"" +
           (flagged ? " class=\"reg\"" : "") + " title=\"" + std::to_string(it->second.successes) + "/" +
           std::to_string(it->second.episodes) + "\">" + fixed(it->second.mean, 1) +
           (flagged ? " &#9660;" : "") + "</td>";
    }
    h += "</tr>\n";
  }
  return h + "</tbody></table></div></details>\n";
}

json stat_json(const std::optional<SuccessStat>& s) {
  if (!s) return nullptr;
  const Interval ci = percent_ci95(*s);
  return {
      {"mean", s->mean}, {"ci95", {ci.low, ci.high}}, {"successes", s->successes}, {"episodes", s->episodes}};
}

// dashboard.json: the points, and per board each row's average and tasks at each point
json summary_json(const std::vector<Point>& points, const std::vector<Board>& boards,
                  const DashboardOptions& o, int regressions) {
  json jp = json::array();
  for (const Point& p : points) jp.push_back({{"name", p.name}, {"dir", p.dir.string()}});
  json jb = json::array();
  for (const Board& b : boards) {
    json rows = json::array();
    for (const RowSeries& s : b.series) {
      json at = json::array();
      for (std::size_t k = 0; k < points.size(); ++k) {
        json tasks = json::object();
        for (const auto& [task, stat] : s.tasks[k]) tasks[task] = stat_json(stat);
        at.push_back({{"average", stat_json(s.average[k])},
                      {"tasks", tasks},
                      {"regression", s.regressed[k] || !s.regressed_tasks[k].empty()},
                      {"flagged", s.notes[k]}});
      }
      rows.push_back({{"label", s.label}, {"reference", s.reference}, {"points", at}});
    }
    jb.push_back({{"setting", to_string(b.setting)}, {"tasks", b.tasks}, {"rows", rows}});
  }
  return {{"title", o.title}, {"margin_pp", o.compare.margin_pp}, {"alpha", o.compare.alpha}, {"points", jp},
          {"boards", jb},     {"regressions", regressions}};
}

}  // namespace

DashboardResult write_dashboard(const std::vector<fs::path>& dirs, const fs::path& out,
                                const DashboardOptions& o) {
  if (dirs.empty())
    throw InputError("dashboard: expected at least one point (a run, a sweep's output or a report)");
  if (!o.names.empty() && o.names.size() != dirs.size())
    throw InputError("--names: " + std::to_string(o.names.size()) + " names for " +
                     std::to_string(dirs.size()) + " points, expected one per point");
  std::vector<Point> points;
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    fs::path d = dirs[k].lexically_normal();
    if (d.filename().empty()) d = d.parent_path();
    points.push_back({o.names.empty() ? d.filename().string() : o.names[k], dirs[k], load_results(dirs[k])});
  }
  DashboardResult result;
  std::vector<Board> boards;
  for (const auto& [setting, name] : kSettingNames) {
    bool any = false;
    for (const Point& p : points) any = any || main_table(p.results, setting) != nullptr;
    if (any) boards.push_back(board_of(points, setting, o, result.regressions));
  }
  if (boards.empty()) throw InputError("dashboard: no point has a main table (rows of group main)");
  result.summary = summary_json(points, boards, o, result.regressions);
  // index.html
  std::string h =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + escape_html(o.title) +
      "</title>\n<style>body{font-family:Helvetica,Arial,sans-serif;max-width:1100px;margin:1em "
      "auto;padding:0 1em}table{border-collapse:collapse;font-size:13px}td,th{border:1px solid "
      "#ccc;padding:2px 6px;text-align:right}td:first-child{text-align:left}.wide{overflow-x:auto}"
      "td.reg{outline:2px solid #c81e1e;font-weight:bold}td.none{color:#aaa}.flag{color:#c81e1e}"
      "svg{max-width:100%;height:auto}</style></head><body>\n<h1>" +
      escape_html(o.title) + "</h1>\n<p>" + std::to_string(points.size()) +
      " points in the order given. A regression: a drop of more than " + fixed(o.compare.margin_pp, 1) +
      " points with p &lt; " + fixed(o.compare.alpha, 3) +
      " against the point before (Fisher's exact test per task, Cochran-Mantel-Haenszel over tasks "
      "for the average), as <code>tudp-bench compare</code> flags it.</p>\n";
  h += result.regressions == 0 ? "<p><b>No regression.</b></p>\n"
                               : "<p class=\"flag\"><b>" + std::to_string(result.regressions) +
                                     " regression(s) flagged.</b></p>\n";
  auto write = [&](const fs::path& tmp) {
    for (const Board& b : boards) {
      const Canvas chart = average_chart(b, points);
      const std::string setting = to_string(b.setting);
      write_file_atomic(tmp / ("average_" + setting + ".svg"), chart.svg());
      chart.write_png(tmp / ("average_" + setting + ".png"));
      h += "<h2>" + escape_html(setting) + "</h2>\n" + chart.svg();
      std::string flags;
      for (const RowSeries& s : b.series)
        for (std::size_t k = 0; k < points.size(); ++k)
          for (const std::string& note : s.notes[k])
            flags += "<li>" + escape_html(points[k].name) + " vs " + escape_html(points[k - 1].name) + ", " +
                     escape_html(s.label) + ": " + escape_html(note) + "</li>\n";
      if (!flags.empty()) h += "<ul class=\"flag\">\n" + flags + "</ul>\n";
      for (const RowSeries& s : b.series) h += tasks_table(b, s, points);
    }
    h += "<h2>Points</h2>\n<ol>\n";
    for (const Point& p : points)
      h += "<li>" + escape_html(p.name) + ": <code>" + escape_html(p.dir.string()) + "</code></li>\n";
    h += "</ol>\n</body></html>\n";
    write_file_atomic(tmp / "index.html", h);
    write_file_atomic(tmp / "dashboard.json", result.summary.dump(2) + "\n");
  };
  replace_directory(out, "dashboard", write);
  return result;
}

}  // namespace tudp::eval
