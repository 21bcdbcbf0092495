#include "eval/report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "eval/tables.h"
#include "sim/error.h"
#include "tests/eval/fixtures/fixture_runs.h"

namespace tudp::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("tudp_report_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

fs::path fixture(const std::string& name, const fs::path& root) {
  const fs::path dir = root / name;
  fixtures::write_run(name, dir);
  return dir;
}

std::string read_text(const fs::path& file) {
  std::ifstream f(file, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

const Row& row_of(const Table& t, const std::string& label) {
  for (const Row& r : t.rows)
    if (r.label == label) return r;
  throw std::runtime_error("no row " + label);
}

// the per-task table of the main fixture, by hand: TUDP repeats (3/4, 4/4) on open_drawer -> 75, 100 ->
// 87.5 +- 17.7, tied with DDPM's (4/4, 3/4): both bold; averages over repeats of the per-repeat task
// averages, e.g. TUDP (75 + 50 + 100) / 3 = 75 and (100 + 75 + 100) / 3 = 91.7 -> 83.3 +- 11.8; ranks
// TUDP (1.5 + 1 + 1) / 3 = 1.17, DDPM (1.5 + 2 + 2) / 3 = 1.83; the references are not ranked.
const char* kMainTable =
    "| method |     open_drawer |      push_buttons |           turn_tap |                Avg |    Avg rank "
    "|\n"
    "|:-------|----------------:|------------------:|-------------------:|-------------------:|------------:|"
    "\n"
    "| TUDP   | **87.5 ± 17.7** |   **62.5 ± 17.7** |    **100.0 ± 0.0** |    **83.3 ± 11.8** |    **1.17** "
    "|\n"
    "| DDPM   | **87.5 ± 17.7** | <u>25.0 ± 0.0</u> | <u>62.5 ± 17.7</u> | <u>58.3 ± 11.8</u> | <u>1.83</u> "
    "|\n"
    "| Oracle |     100.0 ± 0.0 |       100.0 ± 0.0 |        100.0 ± 0.0 |        100.0 ± 0.0 |           — "
    "|\n"
    "| Random |       0.0 ± 0.0 |       12.5 ± 17.7 |          0.0 ± 0.0 |          4.2 ± 5.9 |           — "
    "|\n";

TEST(ReportTest, GoldenPerTaskTableOfTheMainFixture) {
  const fs::path root = scratch("golden");
  const Report report = build_report({fixture("main", root)});
  const Table* t = report.find(Setting::kMulti, Group::kMain);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->tasks, (std::vector<std::string>{"open_drawer", "push_buttons", "turn_tap"}));
  EXPECT_EQ(to_markdown(success_grid(*t)), kMainTable);
  EXPECT_EQ(report.records, 96);
  EXPECT_EQ(report.skipped_lines, 0);
  EXPECT_TRUE(report.warnings.empty());

  write_report(report, root / "out");
  EXPECT_EQ(
      read_text(root / "out" / "success_multi.md"),
      "**Success rate (%) per task, mean ± std over repeats (multi-view)**\n\n" + std::string(kMainTable));
  for (const char* f : {"success_multi.csv", "success_multi.tex", "failures_multi.md", "failures.csv",
                        "report.md", "summary.json", "index.html"})
    EXPECT_TRUE(fs::is_regular_file(root / "out" / f)) << f;
}

TEST(ReportTest, SummaryJsonHoldsTheNumbers) {
  const fs::path root = scratch("summary");
  write_report(build_report({fixture("main", root)}), root / "out");
  const json s = json::parse(read_text(root / "out" / "summary.json"));
  EXPECT_EQ(s["records"], 96);
  EXPECT_EQ(s["generator"], kReportVersion);
  EXPECT_EQ(s["runs"][0]["config"]["preset"], "fixture");
  const json& rows = s["tables"][0]["rows"];
  ASSERT_EQ(rows.size(), 4u);
  const json& tudp = rows[0];
  EXPECT_EQ(tudp["label"], "TUDP");
  const json& od = tudp["tasks"]["open_drawer"];
  EXPECT_DOUBLE_EQ(od["mean"].get<double>(), 87.5);
  EXPECT_NEAR(od["std"].get<double>(), 17.677669529663689, 1e-9);
  const double half = 12.7062 * 17.677669529663689 / std::sqrt(2.0);
  EXPECT_NEAR(od["ci95"][0].get<double>(), 87.5 - half, 1e-9);
  EXPECT_NEAR(od["ci95"][1].get<double>(), 87.5 + half, 1e-9);
  EXPECT_EQ(od["per_repeat"], json::array({75.0, 100.0}));
  EXPECT_EQ(od["successes"], 7);
  EXPECT_EQ(od["episodes"], 8);
  EXPECT_DOUBLE_EQ(od["rank"].get<double>(), 1.5);
  EXPECT_NEAR(tudp["average"]["mean"].get<double>(), 250.0 / 3, 1e-9);
  EXPECT_NEAR(tudp["average_rank"].get<double>(), 3.5 / 3, 1e-12);
  EXPECT_NEAR(tudp["inference_s_per_action"].get<double>(), 0.4, 1e-12);
  EXPECT_NEAR(rows[1]["average_rank"].get<double>(), 5.5 / 3, 1e-12);
  EXPECT_TRUE(rows[2]["reference"].get<bool>());
  EXPECT_TRUE(rows[2]["average_rank"].is_null());
  EXPECT_TRUE(rows[2]["tasks"]["turn_tap"]["rank"].is_null());
  // TUDP on push_buttons: 2 of 4 and 3 of 4 succeed, the failures are episodes 2, 3 (repeat 0) and 3
  const json& f = tudp["failures"]["push_buttons"];
  EXPECT_EQ(f["episodes"], 8);
  EXPECT_EQ(f["unsuccessful"], 3);
  EXPECT_EQ(f["reasons"], (json{{"max_steps", 1}, {"planning", 2}}));
  EXPECT_EQ(f["unmet"], (json{{"goal reached", 3}}));
}

TEST(ReportTest, LatexIsBooktabsWithBestBoldAndSecondUnderlined) {
  const fs::path root = scratch("latex");
  const Report report = build_report({fixture("main", root)});
  const std::string tex = to_latex(success_grid(*report.find(Setting::kMulti, Group::kMain)));
  EXPECT_NE(
      tex.find(
          "\\begin{tabular}{lrrrrr}\n\\toprule\nmethod & open\\_drawer & push\\_buttons & turn\\_tap & Avg & "
          "Avg rank \\\\\n\\midrule\n"),
      std::string::npos)
      << tex;
  EXPECT_NE(
      tex.find(
          "TUDP & \\textbf{87.5 $\\pm$ 17.7} & \\textbf{62.5 $\\pm$ 17.7} & \\textbf{100.0 $\\pm$ 0.0} & "
          "\\textbf{83.3 $\\pm$ 11.8} & \\textbf{1.17} \\\\\n"),
      std::string::npos)
      << tex;
  EXPECT_NE(tex.find("DDPM & \\textbf{87.5 $\\pm$ 17.7} & \\underline{25.0 $\\pm$ 0.0}"), std::string::npos)
      << tex;
  // the references sit below a rule, unranked
  EXPECT_NE(tex.find("\\\\\n\\midrule\nOracle & 100.0 $\\pm$ 0.0"), std::string::npos) << tex;
  EXPECT_NE(tex.find("& -- \\\\\n\\bottomrule\n\\end{tabular}\n"), std::string::npos) << tex;
}

TEST(ReportTest, CsvCarriesTheIntervalAndTheRank) {
  const fs::path root = scratch("csv");
  const std::string csv =
      success_csv(*build_report({fixture("main", root)}).find(Setting::kMulti, Group::kMain));
  std::istringstream in(csv);
  std::string header, line, tudp_od, ddpm_avg;
  std::getline(in, header);
  EXPECT_EQ(header,
            "setting,group,label,method,task,mean,std,ci95_low,ci95_high,repeats,episodes,successes,rank");
  while (std::getline(in, line)) {
    if (line.rfind("multi,main,TUDP,tudp,open_drawer,", 0) == 0) tudp_od = line;
    if (line.rfind("multi,main,DDPM,ddpm,Avg,", 0) == 0) ddpm_avg = line;
  }
  EXPECT_EQ(tudp_od.rfind("multi,main,TUDP,tudp,open_drawer,87.5,17.67766952966369,", 0), 0u) << tudp_od;
  EXPECT_EQ(tudp_od.substr(tudp_od.size() - 10), ",2,8,7,1.5") << tudp_od;
  EXPECT_NE(ddpm_avg.find(",2,24,14,1.8333333333333333"), std::string::npos) << ddpm_avg;
}

// the failure breakdown says in how many failed episodes a close took hold of a part, of those
// whose records say: one held the drawer, one held nothing, one was written before the field
TEST(ReportTest, TheFailuresSayHowManyEpisodesHeldAPart) {
  const fs::path dir = scratch("held") / "run";
  fs::create_directories(dir);
  std::ofstream(dir / "config.json") << "{}";
  for (int e = 0; e < 4; ++e) {
    EpisodeRecord r = fixtures::make_record("held", "tudp", "TUDP", "multi", "", "open_drawer", e, 0, e == 3);
    r.grasped.assign(static_cast<size_t>(r.steps), {});
    if (e == 0) r.grasped[1] = {"chest/top_drawer"};
    if (e == 2) r.grasped.clear();  // a record written before the field
    append_record(dir / "episodes.jsonl", r);
  }
  const Report report = build_report({dir});
  const Table& t = *report.find(Setting::kMulti, Group::kMain);
  const FailureCounts& f = row_of(t, "TUDP").failures.at("open_drawer");
  EXPECT_EQ(f.unsuccessful, 3);
  EXPECT_EQ(f.held_known, 2);
  EXPECT_EQ(f.held, 1);
  const std::string md = to_markdown(failures_grid(t));
  EXPECT_NE(md.find("held a part"), std::string::npos) << md;
  EXPECT_NE(md.find(" 1 / 2 | goal reached (3) |"), std::string::npos) << md;
  const std::string csv = failures_csv(report);
  EXPECT_NE(csv.find(",held_known,held,unmet_conditions"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",3,0,0,0,0,3,2,1,"), std::string::npos) << csv;
}

// three ranked methods where two tie for the best on the one task: ranks 1.5, 1.5, 3
TEST(ReportTest, AverageRankSharesTiedRanks) {
  const fs::path dir = scratch("ties") / "run";
  fs::create_directories(dir);
  std::ofstream(dir / "config.json") << "{}";
  const std::vector<std::tuple<std::string, std::string, int>> rows = {
      {"tudp", "A", 3}, {"ddpm", "B", 3}, {"tudp", "C", 1}, {"oracle", "Oracle", 4}};
  for (const auto& [method, label, successes] : rows)
    for (int e = 0; e < 4; ++e)
      append_record(dir / "episodes.jsonl", fixtures::make_record("ties", method, label, "multi", "",
                                                                  "turn_tap", e, 0, e < successes));
  const Report report = build_report({dir});
  const Table& t = *report.find(Setting::kMulti, Group::kMain);
  EXPECT_DOUBLE_EQ(*row_of(t, "A").average_rank, 1.5);
  EXPECT_DOUBLE_EQ(*row_of(t, "B").average_rank, 1.5);
  EXPECT_DOUBLE_EQ(*row_of(t, "C").average_rank, 3.0);
  EXPECT_FALSE(row_of(t, "Oracle").average_rank);
  EXPECT_EQ(row_of(t, "A").average_place, 1);
  EXPECT_EQ(row_of(t, "B").average_place, 1);
  EXPECT_EQ(row_of(t, "C").average_place, 3);
  // one repeat: no spread to show
  EXPECT_EQ(format_stat(row_of(t, "A").tasks.at("turn_tap")), "75.0");
}

// rows tied at 0 % are not the best: no place, no emphasis, null in summary.json; the page opens with
// the average chart (Wilson's intervals with one repeat), then the per-task chart, the failures folded
TEST(ReportTest, TiesAtZeroAreNotBestAndThePageLeadsWithCharts) {
  const fs::path dir = scratch("zero") / "run";
  fs::create_directories(dir);
  std::ofstream(dir / "config.json") << "{}";
  // A and B solve nothing on open_drawer; C solves 2 of 4 turn_tap episodes
  const std::vector<std::tuple<std::string, std::string, int, int>> rows = {
      {"tudp", "A", 0, 0}, {"ddpm", "B", 0, 0}, {"tudp", "C", 0, 2}};
  for (const auto& [method, label, drawer, tap] : rows)
    for (int e = 0; e < 4; ++e) {
      append_record(dir / "episodes.jsonl", fixtures::make_record("zero", method, label, "multi", "",
                                                                  "open_drawer", e, 0, e < drawer));
      append_record(dir / "episodes.jsonl",
                    fixtures::make_record("zero", method, label, "multi", "", "turn_tap", e, 0, e < tap));
    }
  const Report report = build_report({dir});
  const Table& t = *report.find(Setting::kMulti, Group::kMain);
  for (const char* label : {"A", "B", "C"}) EXPECT_EQ(row_of(t, label).place.at("open_drawer"), 0) << label;
  EXPECT_EQ(row_of(t, "C").place.at("turn_tap"), 1);
  EXPECT_EQ(row_of(t, "A").place.at("turn_tap"), 0);
  EXPECT_EQ(row_of(t, "A").average_place, 0);
  EXPECT_EQ(row_of(t, "C").average_place, 1);
  const std::string md = to_markdown(success_grid(t));
  EXPECT_EQ(md.find("**0.0**"), std::string::npos) << md;
  EXPECT_NE(md.find("**50.0**"), std::string::npos) << md;
  const fs::path out = scratch("zero") / "out";
  write_report(report, out);
  const nlohmann::json summary = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_TRUE(summary["tables"][0]["rows"][0]["tasks"]["open_drawer"]["place"].is_null());
  const std::string html = read_text(out / "index.html");
  const size_t averages = html.find("Average success (%) per row"),
               tasks = html.find("Success (%) per task, the rows");
  const size_t table = html.find("<table>"), failures = html.find("<details><summary>Failure breakdown");
  ASSERT_NE(averages, std::string::npos);
  ASSERT_NE(tasks, std::string::npos);
  ASSERT_NE(failures, std::string::npos);
  EXPECT_LT(averages, tasks);
  EXPECT_LT(tasks, table);
  EXPECT_LT(table, failures);
  EXPECT_NE(html.find("Wilson"), std::string::npos);
  // C's turn_tap: 2 of 4, Wilson's [15.0, 85.0] %
  EXPECT_NE(html.find("C, turn_tap: 50.0 % [15.0, 85.0], 2 of 4"), std::string::npos);
  EXPECT_NE(html.find("max-width:1100px"), std::string::npos);
}

// a learned run's checkpoint with a done.json beside it (as sweeps write): the report carries that
// training's keyframe errors per task, train and validation, in training.md, report.md and index.html
TEST(ReportTest, TrainingErrorsOfTheEvaluatedCheckpoints) {
  const fs::path root = scratch("training");
  const fs::path run = root / "run", train = root / "train" / "tudp_multi_1";
  fs::create_directories(run);
  fs::create_directories(train);
  const std::string checkpoint = (train / "last.ckpt").string();
  std::ofstream(run / "config.json") << json{
      {"policy", checkpoint},
      {"method", "tudp"},
      {"setting", "multi"}}.dump();
  for (int e = 0; e < 2; ++e)
    append_record(run / "episodes.jsonl", fixtures::make_record("training", "tudp", "TUDP", "multi", "",
                                                                "open_drawer", e, 0, e == 0));
  const json errors = {{"open_drawer",
                        {{"samples", 30},
                         {"position_median_cm", 1.234},
                         {"position_p90_cm", 9.87},
                         {"rotation_median_deg", 0.5}}},
                       {"all",
                        {{"samples", 30},
                         {"position_median_cm", 1.234},
                         {"position_p90_cm", 9.87},
                         {"rotation_median_deg", 0.5}}}};
  json train_errors = errors;
  train_errors["open_drawer"]["position_median_cm"] = 0.25;
  std::ofstream(train / "done.json") << json{
      {"job", "tudp_multi_1"},
      {"setting", "multi"},
      {"steps", 1000},
      {"samples", 32},
      {"ms_per_step", 86.5},
      {"train_errors", train_errors},
      {"validation_errors", errors}}.dump();
  const Report report = build_report({run});
  ASSERT_EQ(report.training.size(), 1U);
  EXPECT_EQ(report.training[0].method, "tudp");
  EXPECT_DOUBLE_EQ(report.training[0].validation.at("open_drawer").position_median_cm, 1.234);
  EXPECT_DOUBLE_EQ(report.training[0].train.at("open_drawer").position_median_cm, 0.25);
  const Grid g = training_grid(report);
  ASSERT_EQ(g.rows.size(), 2U) << "the task, then all";
  EXPECT_EQ(g.rows[0][0].text, "open_drawer");
  EXPECT_EQ(g.rows[1][0].text, "all");
  EXPECT_EQ(g.rows[0][1].text, "0.25 (9.9)");
  EXPECT_EQ(g.rows[0][2].text, "1.23 (9.9)");
  const fs::path out = root / "report";
  write_report(report, out);
  EXPECT_NE(read_text(out / "training.md").find("1.23 (9.9)"), std::string::npos);
  EXPECT_NE(read_text(out / "report.md").find("TUDP multi val"), std::string::npos);
  EXPECT_NE(read_text(out / "index.html").find("<h2>Training</h2>"), std::string::npos);
  // a run without a done.json beside its checkpoint has no training table
  fs::remove(train / "done.json");
  const Report without = build_report({run});
  EXPECT_TRUE(without.training.empty());
  write_report(without, root / "report2");
  EXPECT_FALSE(fs::exists(root / "report2" / "training.md"));
  EXPECT_TRUE(fs::exists(root / "report2" / "report.md"));
}

// a row that lacks a task of its table gets no average, a row whose records disagree on params is
// one row, a row of the iterations family without params.iterations stays out of its table: each
// with a warning
TEST(ReportTest, RowCaveatsAreWarnings) {
  const fs::path dir = scratch("caveats") / "run";
  fs::create_directories(dir);
  std::ofstream(dir / "config.json") << "{}";
  auto add = [&](const std::string& label, const std::string& task, const nlohmann::json& params, int e) {
    EpisodeRecord r =
        fixtures::make_record("caveats", "tudp", label, "multi", "iterations", task, e, 0, true);
    r.params = params;
    append_record(dir / "episodes.jsonl", r);
  };
  add("TUDP", "open_drawer", {{"iterations", 1}}, 0);
  add("TUDP", "open_drawer", {{"iterations", 5}}, 0);  // another params: not a duplicate
  add("TUDP", "turn_tap", {{"iterations", 1}}, 0);
  add("Partial", "open_drawer", {{"iterations", 2}}, 0);
  add("Bare", "open_drawer", json::object(), 0);
  add("Bare", "turn_tap", json::object(), 0);
  const Report report = build_report({dir});
  EXPECT_EQ(report.duplicates, 0);
  EXPECT_EQ(report.records, 6);
  ASSERT_EQ(report.warnings.size(), 3u);
  EXPECT_EQ(report.warnings[0],
            "multi/iterations 'TUDP': records with different params; the first record's are shown");
  EXPECT_EQ(report.warnings[1],
            "multi/iterations 'Partial': no records for turn_tap; no average and no average rank");
  EXPECT_EQ(report.warnings[2],
            "multi/iterations 'Bare': no numeric params.iterations; left out of the iterations table");
  const Table& t = *report.find(Setting::kMulti, Group::kIterations);
  EXPECT_FALSE(row_of(t, "Partial").average);
  EXPECT_FALSE(row_of(t, "Partial").average_rank);
  EXPECT_EQ(row_of(t, "TUDP").tasks.at("open_drawer").episodes, 2);
  EXPECT_EQ(rows_by_param(t, "iterations", false).size(), 2u);
  EXPECT_NE(to_markdown(success_grid(t)).find("| Partial |"), std::string::npos);
}

TEST(ReportTest, AblationTablesAndPlots) {
  const fs::path root = scratch("ablations");
  const Report report = build_report({fixture("ablations", root)});
  EXPECT_TRUE(report.warnings.empty()) << report.warnings.front();
  // the full TUDP is a row of its own in the components family and in the single-view table
  EXPECT_EQ(report.duplicates, 0);
  EXPECT_EQ(report.find(Setting::kSingle, Group::kMain)->rows.size(), 2u);

  const std::string components =
      to_markdown(components_grid(*report.find(Setting::kMulti, Group::kComponents)));
  // TUDP: repeats (4 + 4) / 8 and (3 + 4) / 8 -> 100 and 87.5 -> 93.8 +- 8.8
  EXPECT_NE(
      components.find(
          "| TUDP                       |           ✓ |              ✓ |                 ✓ |  93.8 ± 8.8 "
          "|    0.430 |"),
      std::string::npos)
      << components;
  EXPECT_NE(
      components.find(
          "| TUDP w/o velocity limit    |           ✓ |              ✗ |                 ✓ |  87.5 ± 0.0 "
          "|    0.380 |"),
      std::string::npos)
      << components;

  // radius rows descend as in the paper: 0.4, 0.2, 0.1, 0.05
  const std::vector<const Row*> radius =
      rows_by_param(*report.find(Setting::kMulti, Group::kRadius), "radius", true);
  ASSERT_EQ(radius.size(), 4u);
  EXPECT_EQ(radius[0]->label, "TUDP l=0.4");
  EXPECT_EQ(radius[3]->label, "TUDP l=0.05");
  EXPECT_DOUBLE_EQ(radius[0]->average->mean, 50.0);
  EXPECT_DOUBLE_EQ(radius[2]->average->mean, 87.5);
  const std::string variance =
      to_markdown(param_grid(*report.find(Setting::kMulti, Group::kVariance), "sigma", "σ"));
  EXPECT_EQ(variance.substr(0, variance.find('\n')), "| σ    | method          |     success |");

  // iterations: both methods at every count, TUDP above DDPM at one iteration
  const LinePlot success = iterations_plot(*report.find(Setting::kMulti, Group::kIterations), false);
  ASSERT_EQ(success.series.size(), 2u);
  EXPECT_EQ(success.series[0].name, "TUDP");
  EXPECT_EQ(success.series[1].name, "DDPM");
  EXPECT_EQ(success.series[0].x, (std::vector<double>{1, 2, 5, 10, 50}));
  EXPECT_DOUBLE_EQ(success.series[0].y[0], 75.0);
  EXPECT_DOUBLE_EQ(success.series[1].y[0], 12.5);
  const LinePlot time = iterations_plot(*report.find(Setting::kMulti, Group::kIterations), true);
  EXPECT_NEAR(time.series[1].y[4], (45.0 * 50 + 20) / 1000, 1e-12);

  const fs::path out = root / "out";
  write_report(report, out);
  for (const char* f :
       {"components_multi.md", "components_multi.tex", "radius_multi.md", "variance_multi.tex",
        "iterations_multi.md", "ablations.csv", "success_single.md", "success_multi_radius.csv"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  for (const char* stem : {"iterations_success_multi", "iterations_time_multi"}) {
    const cv::Mat png = cv::imread((out / (std::string(stem) + ".png")).string());
    EXPECT_EQ(png.cols, 1200) << stem;
    EXPECT_EQ(png.rows, 720) << stem;
    const std::string svg = read_text(out / (std::string(stem) + ".svg"));
    EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
    EXPECT_NE(svg.find(">TUDP</text>"), std::string::npos);
    EXPECT_NE(svg.find(">DDPM</text>"), std::string::npos);
    EXPECT_NE(svg.find("(log scale)"), std::string::npos);
  }
  const std::string html = read_text(out / "index.html");
  EXPECT_NE(html.find("<style>"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("src="), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("Components ablation"), std::string::npos);
  EXPECT_NE(html.find("single-view"), std::string::npos);
}

// a chart's legend gives each entry its name's room: long names (a training curve's four errors) do
// not run into the next entry, and the row ends inside the plot's right edge (770 of 800 units)
TEST(ReportTest, LegendEntriesMakeRoomForLongNames) {
  LinePlot p{"errors", "step", "cm", {}, {}, {}, false};
  for (const char* name : {"train", "val", "train, first keyframe", "val, first keyframe"})
    p.series.push_back({name, {1, 2}, {1, 2}, {}});
  const std::string svg = plot_svg(p);
  std::array<double, 4> x{};  // each legend name's x
  for (size_t k = 0; k < x.size(); ++k) {
    const size_t end = svg.find(">" + p.series[k].name + "</text>");
    ASSERT_NE(end, std::string::npos) << p.series[k].name;
    x[k] = std::stod(svg.substr(svg.rfind("<text x=\"", end) + 9));
  }
  const std::array<double, 4> chars = {5, 3, 21, 19};  // the names' lengths
  for (size_t k = 1; k < x.size(); ++k) {
    // a name, then the next entry's swatch (34 units before its text)
    EXPECT_GE(x[k] - 34 - x[k - 1], 7.0 * chars[k - 1]) << p.series[k - 1].name;
  }
  EXPECT_LE(x[3] + 7.0 * chars[3], 770.0);
  // two short names keep the 150 units apart they always had
  p.series.resize(2);
  const std::string two = plot_svg(p);
  const double a = std::stod(two.substr(two.rfind("<text x=\"", two.find(">train</text>")) + 9));
  const double b = std::stod(two.substr(two.rfind("<text x=\"", two.find(">val</text>")) + 9));
  EXPECT_DOUBLE_EQ(b - a, 150.0);
}

TEST(ReportTest, CorruptLinesAreSkippedCountedAndNamed) {
  const fs::path root = scratch("corrupt");
  const fs::path run = fixture("main", root);
  const int n = fixtures::add_corrupt_lines(run);
  const Report report = build_report({run});
  EXPECT_EQ(report.records, 96);
  EXPECT_EQ(report.skipped_lines, 3);
  ASSERT_EQ(report.warnings.size(), 3u);
  const std::string file = (run / "episodes.jsonl").string();
  EXPECT_EQ(report.warnings[0].rfind(file + ":" + std::to_string(n + 1) + ": not JSON", 0), 0u)
      << report.warnings[0];
  EXPECT_NE(report.warnings[1].find(":" + std::to_string(n + 2) + ": not a valid record: failure 'exploded'"),
            std::string::npos)
      << report.warnings[1];
  // the numbers are those of the intact records
  EXPECT_EQ(to_markdown(success_grid(*report.find(Setting::kMulti, Group::kMain))), kMainTable);
  write_report(report, root / "out");
  const json s = json::parse(read_text(root / "out" / "summary.json"));
  EXPECT_EQ(s["skipped_lines"], 3);
  EXPECT_EQ(s["warnings"].size(), 3u);
  EXPECT_NE(read_text(root / "out" / "index.html").find("3 corrupt line(s)"), std::string::npos);
}

TEST(ReportTest, MergedRunsAndDuplicates) {
  const fs::path root = scratch("merge");
  const fs::path main = fixture("main", root), ablations = fixture("ablations", root);
  const Report both = build_report({main, ablations});
  EXPECT_EQ(both.records, 96 + build_report({ablations}).records);
  EXPECT_NE(both.find(Setting::kMulti, Group::kMain), nullptr);
  EXPECT_NE(both.find(Setting::kSingle, Group::kMain), nullptr);
  EXPECT_NE(both.find(Setting::kMulti, Group::kIterations), nullptr);
  // the tables come in a fixed order: multi first, main before the ablations
  EXPECT_EQ(both.tables.front().group, Group::kMain);
  EXPECT_EQ(both.tables.front().setting, Setting::kMulti);
  EXPECT_EQ(both.tables.back().setting, Setting::kSingle);

  const Report twice = build_report({main, main});
  EXPECT_EQ(twice.records, 96);
  EXPECT_EQ(twice.duplicates, 96);
  EXPECT_NE(twice.warnings[0].find("duplicate of the record at " + (main / "episodes.jsonl").string() + ":1"),
            std::string::npos)
      << twice.warnings[0];
  EXPECT_EQ(to_markdown(success_grid(*twice.find(Setting::kMulti, Group::kMain))), kMainTable);
}

TEST(ReportTest, BadInputNamesTheRunAndWritesNothing) {
  const fs::path root = scratch("bad");
  const fs::path out = root / "out";
  fs::create_directories(out);
  std::ofstream(out / "keep.txt") << "previous report";
  try {
    build_report({fixture("main", root), root / "missing"});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((root / "missing").string() + "': expected a run directory"),
              std::string::npos)
        << e.what();
  }
  fs::create_directories(root / "empty");
  EXPECT_THROW(build_report({root / "empty"}), InputError);
  std::ofstream(root / "empty" / "episodes.jsonl") << "garbage\n";
  try {
    build_report({root / "empty"});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no valid episode record"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_text(out / "keep.txt"), "previous report");
}

TEST(ReportTest, AReportReplacesThePreviousOneWhole) {
  const fs::path root = scratch("replace");
  const fs::path out = root / "reports" / "latest";
  fs::create_directories(out);
  std::ofstream(out / "stale.md") << "old";
  write_report(build_report({fixture("main", root)}), out);
  EXPECT_FALSE(fs::exists(out / "stale.md"));
  EXPECT_TRUE(fs::is_regular_file(out / "summary.json"));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(root / "reports")) ++entries;
  EXPECT_EQ(entries, 1);  // no temporary or old directory left beside it
}

}  // namespace
}  // namespace tudp::eval
