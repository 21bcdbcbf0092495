// A policy's rollouts against the scripted expert's, step by step, on runs written here.
#include "eval/versus_expert.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "eval/records.h"
#include "sim/error.h"

namespace tudp::eval {
namespace {

namespace fs = std::filesystem;

// an episode of open_drawer whose actions are these positions (identity rotation, gripper open
// on the first only)
EpisodeRecord episode(const std::string& method, int k, std::uint64_t seed, bool success,
                      const std::vector<std::array<double, 3>>& positions) {
  EpisodeRecord r;
  r.run = method;
  r.method = method;
  r.label = method;
  r.setting = Setting::kMulti;
  r.task = "open_drawer";
  r.episode = k;
  r.seed = Seed{seed};
  r.instruction = "open the top drawer";
  r.success = success;
  r.failure = success ? Failure::kNone : Failure::kMaxSteps;
  for (size_t i = 0; i < positions.size(); ++i) {
    const auto& p = positions[i];
    r.actions.push_back({p[0], p[1], p[2], 0, 0, 0, 1, i == 0 ? 1.0 : 0.0, 0});
    r.iterations_used.push_back(1);
    r.inference_ms.push_back(1);
  }
  r.steps = static_cast<int>(positions.size());
  return r;
}

class VersusExpertTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("tudp_versus_test_" + std::to_string(getpid()));
    fs::remove_all(root_);
    for (const char* d : {"expert", "policy"}) {
      fs::create_directories(root_ / d);
      std::ofstream(root_ / d / "config.json") << "{}\n";
    }
    // the expert: approach, grasp, pull
    for (int k = 0; k < 3; ++k) {
      append_record(root_ / "expert" / "episodes.jsonl",
                    episode("oracle", k, 100 + k, true, {{0.2, 0.1, 1.0}, {0.3, 0.1, 1.0}, {0.1, 0.1, 1.0}}));
    }
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(VersusExpertTest, EachStepIsMeasuredAgainstTheExpertsAndSplitByOutcome) {
  const fs::path log = root_ / "policy" / "episodes.jsonl";
  // a success 1 cm off in y at every step; a failure whose grasp is 2 cm short in x
  append_record(log, episode("tudp", 0, 100, true, {{0.2, 0.11, 1.0}, {0.3, 0.11, 1.0}, {0.1, 0.11, 1.0}}));
  append_record(log, episode("tudp", 1, 101, false, {{0.2, 0.1, 1.0}, {0.28, 0.1, 1.0}}));
  // another seed: another episode, not compared
  append_record(log, episode("tudp", 2, 999, false, {{0.5, 0.1, 1.0}}));
  const VersusExpert v = versus_expert(root_ / "policy", root_ / "expert");
  EXPECT_EQ(v.matched, 2);
  ASSERT_EQ(v.rows.size(), 5u);  // succeeded: steps 1-3; failed: steps 1-2
  auto row = [&](int step, bool success) -> const StepErrors& {
    for (const auto& r : v.rows)
      if (r.step == step && r.success == success) return r;
    throw std::runtime_error("no row");
  };
  EXPECT_NEAR(row(1, false).signed_median_cm[0], -2.0, 1e-9) << "short of the expert's grasp";
  EXPECT_NEAR(row(1, false).position_median_cm, 2.0, 1e-9);
  EXPECT_NEAR(row(0, false).position_median_cm, 0.0, 1e-9);
  EXPECT_NEAR(row(2, true).signed_median_cm[1], 1.0, 1e-9);
  EXPECT_EQ(row(2, true).episodes, 1);
  EXPECT_DOUBLE_EQ(row(0, true).gripper_agreement, 1.0);
  EXPECT_NEAR(row(0, true).rotation_median_deg, 0.0, 1e-6);
  bool warned = false;
  for (const auto& w : v.warnings) warned = warned || w.find("another seed") != std::string::npos;
  EXPECT_TRUE(warned);
  const std::string text = versus_expert_text(v);
  EXPECT_NE(text.find("-2.0 / +0.0 / +0.0"), std::string::npos) << text;
  EXPECT_EQ(versus_expert_json(v)["rows"].size(), 5u);
}

TEST_F(VersusExpertTest, RunsWithoutACommonEpisodeAreRefusedNamingBoth) {
  append_record(root_ / "policy" / "episodes.jsonl", episode("tudp", 7, 7, false, {{0.2, 0.1, 1.0}}));
  try {
    versus_expert(root_ / "policy", root_ / "expert");
    FAIL() << "taken";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no episode of run"), std::string::npos) << m;
    EXPECT_NE(m.find("expert"), std::string::npos) << m;
  }
  EXPECT_THROW(versus_expert(root_ / "missing", root_ / "expert"), InputError);
}

}  // namespace
}  // namespace tudp::eval
