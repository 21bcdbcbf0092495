// `tudp-bench report RUN... --out DIR`: tables, plots, summary.json and index.html from episode records;
// `tudp-bench compare BASE NEW`: per-task success differences with significance, exit code 3 on a
// regression (eval/compare.h); `tudp-bench versus-expert RUN --expert RUN`: each step's action against
// the scripted expert's (eval/versus_expert.h).
#include <iostream>
#include <memory>
#include <sstream>

#include "eval/compare.h"
#include "eval/dashboard.h"
#include "eval/report.h"
#include "eval/versus_expert.h"
#include "sim/error.h"
#include "tools/commands.h"

namespace tudp::tools {
namespace {

namespace fs = std::filesystem;

struct ReportArgs {
  std::vector<std::string> runs;
  std::string out;
};

int run_report(const ReportArgs& a) {
  std::vector<fs::path> runs(a.runs.begin(), a.runs.end());
  // everything is read before anything is written
  const eval::Report report = eval::build_report(runs);
  for (const auto& w : report.warnings) std::cerr << "warning: " << w << "\n";
  eval::write_report(report, a.out);
  std::cout << report.records << " records from " << report.runs.size() << " run(s), " << report.tables.size()
            << " tables";
  if (report.skipped_lines > 0) std::cout << ", " << report.skipped_lines << " corrupt line(s) skipped";
  if (report.duplicates > 0) std::cout << ", " << report.duplicates << " duplicate(s) skipped";
  std::cout << "; wrote " << (fs::path(a.out) / "index.html").string() << "\n";
  return 0;
}

struct CompareArgs {
  std::string base, next;
  eval::CompareOptions options;
  bool json = false;
};

int run_compare(const CompareArgs& a) {
  const eval::CompareResult r = eval::compare_runs(a.base, a.next, a.options);
  if (a.json) {
    std::cout << eval::compare_json(r).dump(2) << "\n";
  } else {
    std::cout << eval::compare_text(r);
  }
  return r.regression() ? eval::kRegressionExitCode : 0;
}

struct DashboardArgs {
  std::vector<std::string> points;
  std::string out, names;
  eval::DashboardOptions options;
  bool fail_on_regression = false;
};

int run_dashboard(DashboardArgs a) {
  if (!a.names.empty()) {
    std::stringstream in(a.names);
    for (std::string n; std::getline(in, n, ',');) a.options.names.push_back(n);
  }
  const std::vector<fs::path> points(a.points.begin(), a.points.end());
  const eval::DashboardResult r = eval::write_dashboard(points, a.out, a.options);
  std::cout << points.size() << " point(s), " << r.regressions << " regression(s) flagged; wrote "
            << (fs::path(a.out) / "index.html").string() << "\n";
  return a.fail_on_regression && r.regressions > 0 ? eval::kRegressionExitCode : 0;
}

struct VersusArgs {
  std::string run, expert;
  int steps = 3;
  bool json = false;
};

int run_versus(const VersusArgs& a) {
  const eval::VersusExpert v = eval::versus_expert(a.run, a.expert, a.steps);
  for (const auto& w : v.warnings) std::cerr << "warning: " << w << "\n";
  if (a.json) {
    std::cout << eval::versus_expert_json(v).dump(2) << "\n";
  } else {
    std::cout << eval::versus_expert_text(v);
  }
  return 0;
}

}  // namespace

void add_report_command(CLI::App& app, Action& action) {
  auto* report =
      app.add_subcommand("report", "success tables, plots, summary.json and index.html from run records");
  auto ra = std::make_shared<ReportArgs>();
  report->add_option("runs", ra->runs, "run directories (each with episodes.jsonl and config.json), merged")
      ->required();
  report->add_option("--out", ra->out, "the report directory (replaced as a whole once complete)")
      ->required();
  report->callback([&action, ra] { action = [ra] { return run_report(*ra); }; });

  auto* compare = app.add_subcommand(
      "compare", "per-task success of NEW against BASE with significance; exit code 3 on a regression");
  auto ca = std::make_shared<CompareArgs>();
  compare->add_option("base", ca->base, "the BASE run directory")->required();
  compare->add_option("new", ca->next, "the NEW run directory")->required();
  compare->add_option("--margin", ca->options.margin_pp,
                      "the tolerated drop in percentage points (default 5)");
  compare->add_option("--alpha", ca->options.alpha, "the significance level (default 0.05)");
  compare->add_option("--label", ca->options.label, "compare only the rows of this label");
  compare->add_flag("--json", ca->json, "print the comparison as JSON");
  compare->callback([&action, ca] { action = [ca] { return run_compare(*ca); }; });

  auto* dashboard = app.add_subcommand(
      "dashboard",
      "average and per-task success over a series of runs or reports, with compare's regressions");
  auto da = std::make_shared<DashboardArgs>();
  dashboard
      ->add_option("points", da->points,
                   "in commit or date order: evaluation runs, sweep outputs (RUN) or reports (report --out)")
      ->required();
  dashboard->add_option("--out", da->out, "the dashboard directory (replaced as a whole once complete)")
      ->required();
  dashboard->add_option("--names", da->names,
                        "a,b,...: one name per point (default: the directories' names)");
  dashboard->add_option("--title", da->options.title, "the page's title");
  dashboard->add_option("--margin", da->options.compare.margin_pp,
                        "the tolerated drop in percentage points (default 5)");
  dashboard->add_option("--alpha", da->options.compare.alpha, "the significance level (default 0.05)");
  dashboard->add_flag("--fail-on-regression", da->fail_on_regression,
                      "exit with code 3 when any point regressed against the one before");
  dashboard->callback([&action, da] { action = [da] { return run_dashboard(*da); }; });

  auto* versus = app.add_subcommand(
      "versus-expert", "each step's action of a run against the scripted expert's on the same episodes");
  auto va = std::make_shared<VersusArgs>();
  versus->add_option("run", va->run, "the run directory of a policy (tudp-bench eval --out)")->required();
  versus->add_option("--expert", va->expert, "the expert's run on the same episodes (eval --policy oracle)")
      ->required();
  versus->add_option("--steps", va->steps, "the first steps compared (default 3)")->check(CLI::Range(1, 100));
  versus->add_flag("--json", va->json, "print the figures as JSON");
  versus->callback([&action, va] { action = [va] { return run_versus(*va); }; });
}

}  // namespace tudp::tools
