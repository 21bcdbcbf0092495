// `tudp-bench dashboard POINT... --out DIR`: success over a series of results (a lab's CI runs in
// commit or date order, as given), for regression dashboards. Each point is what compare reads
// (compare.h load_results: an evaluation run, a sweep's output or a report). Per main table (setting):
// the average success of every row at each point with its 95 % interval (Student's t over repeats,
// else Wilson's over the episodes), each point's regressions against the one before it as `compare`
// flags them (same margin and test), and per row a task-by-point table. DIR gets index.html (one
// self-contained page), dashboard.json (every number) and average_<setting>.{svg,png}; it is replaced
// whole once everything is written.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/compare.h"

namespace tudp::eval {

struct DashboardOptions {
  CompareOptions compare;          // what counts as a regression between consecutive points
  std::vector<std::string> names;  // one per point; empty: each directory's name
  std::string title = "tudp-bench dashboard";
};

struct DashboardResult {
  nlohmann::json summary;  // what dashboard.json holds
  int regressions = 0;     // averages and tasks flagged over all consecutive pairs
};

// InputError naming the point for an unreadable one, fewer than one point, or names of another count;
// nothing is written then.
DashboardResult write_dashboard(const std::vector<std::filesystem::path>& points,
                                const std::filesystem::path& out, const DashboardOptions& options);

}  // namespace tudp::eval
