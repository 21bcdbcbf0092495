#include "eval/compare.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "eval/dashboard.h"
#include "eval/report.h"
#include "sim/error.h"
#include "tests/eval/fixtures/fixture_runs.h"

namespace tudp::eval {
namespace {

namespace fs = std::filesystem;

class CompareTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("tudp_compare_test_" + std::to_string(getpid()));
    fs::remove_all(root_);
    for (const char* name : {"base", "same", "drop20", "main", "ablations"})
      fixtures::write_run(name, root_ / name);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path run(const std::string& name) const { return root_ / name; }

  fs::path root_;
};

const Difference& task_of(const Comparison& c, const std::string& task) {
  for (const Difference& d : c.tasks)
    if (d.task == task) return d;
  throw std::runtime_error("no task " + task);
}

TEST_F(CompareTest, FlagsAPlantedTwentyPointDrop) {
  const CompareResult r = compare_runs(run("base"), run("drop20"), {});
  ASSERT_EQ(r.comparisons.size(), 1u);
  const Comparison& c = r.comparisons[0];
  EXPECT_EQ(c.base_label, "TUDP");
  const Difference& od = task_of(c, "open_drawer");
  EXPECT_DOUBLE_EQ(od.base_pct, 90.0);
  EXPECT_DOUBLE_EQ(od.new_pct, 70.0);
  EXPECT_DOUBLE_EQ(od.diff_pp, -20.0);
  EXPECT_EQ(od.base_successes, 90);
  EXPECT_EQ(od.new_episodes, 100);
  EXPECT_NEAR(od.p, 0.000650410707603421, 1e-12);  // Fisher, 90/100 vs 70/100
  EXPECT_EQ(od.verdict, Verdict::kRegression);
  EXPECT_EQ(task_of(c, "turn_tap").verdict, Verdict::kSame);
  EXPECT_DOUBLE_EQ(task_of(c, "turn_tap").p, 1.0);
  // the average drops by 20 / 3 points; Cochran-Mantel-Haenszel over the three tasks
  EXPECT_NEAR(c.average.diff_pp, -20.0 / 3, 1e-12);
  EXPECT_NEAR(c.average.p, 0.027059560243662392, 1e-12);
  EXPECT_EQ(c.average.verdict, Verdict::kRegression);
  EXPECT_TRUE(r.regression());
  const std::string text = compare_text(r);
  EXPECT_NE(text.find("open_drawer"), std::string::npos);
  EXPECT_NE(text.find("REGRESSION: exit code 3"), std::string::npos) << text;
  const auto j = compare_json(r);
  EXPECT_EQ(j["exit_code"], kRegressionExitCode);
  EXPECT_EQ(j["comparisons"][0]["tasks"][0]["verdict"], "REGRESSION");
}

TEST_F(CompareTest, PassesTwoRunsOfTheSameSeeds) {
  const CompareResult r = compare_runs(run("base"), run("same"), {});
  ASSERT_EQ(r.comparisons.size(), 1u);
  const Comparison& c = r.comparisons[0];
  EXPECT_DOUBLE_EQ(task_of(c, "open_drawer").diff_pp, -2.0);
  EXPECT_DOUBLE_EQ(task_of(c, "push_buttons").diff_pp, 0.0);
  for (const Difference& d : c.tasks) EXPECT_NE(d.verdict, Verdict::kRegression) << d.task;
  EXPECT_NE(c.average.verdict, Verdict::kRegression);
  EXPECT_FALSE(r.regression());
  EXPECT_NE(compare_text(r).find("no regression beyond the margin"), std::string::npos);
  EXPECT_FALSE(compare_runs(run("base"), run("base"), {}).regression());
}

TEST_F(CompareTest, MarginAndAlphaDecide) {
  CompareOptions wide;
  wide.margin_pp = 25;
  EXPECT_FALSE(compare_runs(run("base"), run("drop20"), wide).regression());
  CompareOptions strict;
  strict.alpha = 1e-4;  // open_drawer's p = 6.5e-4 is no longer significant
  const CompareResult r = compare_runs(run("base"), run("drop20"), strict);
  EXPECT_FALSE(r.regression());
  EXPECT_EQ(task_of(r.comparisons[0], "open_drawer").verdict, Verdict::kDropNotSignificant);
  // the other way round the drop is an improvement
  EXPECT_EQ(task_of(compare_runs(run("drop20"), run("base"), {}).comparisons[0], "open_drawer").verdict,
            Verdict::kImproved);
}

TEST_F(CompareTest, BadInputIsNamed) {
  CompareOptions o;
  o.margin_pp = -1;
  EXPECT_THROW(compare_runs(run("base"), run("drop20"), o), InputError);
  o = {};
  o.alpha = 0;
  EXPECT_THROW(compare_runs(run("base"), run("drop20"), o), InputError);
  try {
    compare_runs(run("base"), run("nope"), {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(run("nope").string()), std::string::npos) << e.what();
  }
  // the ablations fixture has many rows and none is base's (multi/main 'TUDP'): nothing to pair
  try {
    compare_runs(run("ablations"), run("base"), {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("share no (setting, group, label)"), std::string::npos) << e.what();
  }
  o = {};
  o.label = "DDPM";
  EXPECT_THROW(compare_runs(run("main"), run("base"), o), InputError);
  // rows without a partner are named and left out
  const CompareResult partial = compare_runs(run("main"), run("base"), {});
  EXPECT_EQ(partial.comparisons.size(), 1u);
  ASSERT_EQ(partial.warnings.size(), 3u);
  EXPECT_EQ(partial.warnings[0], "multi/main 'DDPM': only in BASE; not compared");
}

TEST_F(CompareTest, LabelPicksTheRowsToCompare) {
  CompareOptions o;
  o.label = "TUDP";
  const CompareResult r = compare_runs(run("main"), run("base"), o);
  ASSERT_EQ(r.comparisons.size(), 1u);
  // main has push_buttons, open_drawer and turn_tap at 8 episodes each
  EXPECT_EQ(r.comparisons[0].tasks.size(), 3u);
  EXPECT_EQ(task_of(r.comparisons[0], "open_drawer").base_episodes, 8);
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// a report's summary.json compares as the runs it was made from
TEST_F(CompareTest, AReportComparesAsTheRunsItWasMadeFrom) {
  write_report(build_report({run("base")}), root_ / "base_report");
  const CompareResult from_runs = compare_runs(run("base"), run("drop20"), {});
  const CompareResult from_report = compare_runs(root_ / "base_report", run("drop20"), {});
  EXPECT_EQ(compare_json(from_report)["comparisons"], compare_json(from_runs)["comparisons"]);
  EXPECT_TRUE(from_report.regression());
  try {
    load_results(root_ / "nothing_here");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nothing_here"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("summary.json"), std::string::npos) << e.what();
  }
}

// three points: the same seeds twice, then the planted drop, flagged against the point before only
TEST_F(CompareTest, TheDashboardFlagsADropAgainstThePointBefore) {
  const fs::path out = root_ / "dash";
  DashboardOptions o;
  o.names = {"one", "two", "three"};
  const DashboardResult r = write_dashboard({run("base"), run("same"), run("drop20")}, out, o);
  EXPECT_EQ(r.regressions, 2) << "open_drawer and the average of the third point";
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "dashboard.json"));
  EXPECT_EQ(j["points"].size(), 3u);
  ASSERT_EQ(j["boards"].size(), 1u);
  const nlohmann::json& tudp = j["boards"][0]["rows"][0];
  EXPECT_EQ(tudp["label"], "TUDP");
  EXPECT_FALSE(tudp["points"][1]["regression"]);
  EXPECT_TRUE(tudp["points"][2]["regression"]);
  EXPECT_DOUBLE_EQ(tudp["points"][0]["tasks"]["open_drawer"]["mean"].get<double>(), 90.0);
  const std::string html = slurp(out / "index.html");
  EXPECT_NE(html.find("2 regression(s) flagged"), std::string::npos);
  EXPECT_NE(html.find("three vs two, TUDP: open_drawer 88.0 -&gt; 70.0 %"), std::string::npos)
      << html.substr(html.find("<ul"), 400);
  EXPECT_GT(fs::file_size(out / "average_multi.png"), 1000u);
  EXPECT_TRUE(fs::exists(out / "average_multi.svg"));
  // bad input writes nothing: the dashboard there stays as it was
  o.names = {"one", "two"};
  EXPECT_THROW(write_dashboard({run("base"), run("same"), run("drop20")}, out, o), InputError);
  const DashboardOptions defaults;
  EXPECT_THROW(write_dashboard({run("base"), root_ / "nothing_here"}, out, defaults), InputError);
  EXPECT_EQ(slurp(out / "index.html"), html);
}

}  // namespace
}  // namespace tudp::eval
