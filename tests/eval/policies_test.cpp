// The policy registry: a policy added here, through register_policy alone, runs through eval and
// shows in the report; the builtins are registered; bad names and bad values are refused by name.
#include "eval/policies.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "eval/report.h"
#include "eval/rollout.h"
#include "sim/error.h"
#include "tasks/env.h"
#include "tasks/registry.h"
#include "tests/sim/test_assets.h"

namespace tudp::eval {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("tudp_policies_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  return p;
}

std::string read_text(const fs::path& file) {
  std::ifstream f(file, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// a new policy in this file alone: it moves to the task script's first waypoint (privileged, as the
// oracle is) and then stops, so it never succeeds
class FirstWaypointPolicy final : public EvalPolicy {
 public:
  std::string method() const override { return "first_waypoint"; }
  void begin(tasks::TaskEnv& env, Seed, int) override {
    first_ = env.task().waypoints(env.world(), env.scene()).front();
  }
  std::optional<PolicyAction> act(const PolicyStep& s) override {
    if (s.step > 0) return std::nullopt;
    EXPECT_EQ(s.observation, nullptr) << "a policy that names no cameras is not rendered for";
    PolicyAction a;
    a.action = sim::Action::from_pose(first_.X_WT, first_.gripper_open, first_.ignore_collisions);
    return a;
  }

 private:
  tasks::Waypoint first_;
};

PolicySpec named(const std::string& policy) {
  PolicySpec p;
  p.policy = policy;
  return p;
}

void register_once() {
  if (find_policy("first_waypoint")) return;
  register_policy(
      {"first_waypoint", "First waypoint", "the script's first waypoint, then nothing", false, false},
      [](const PolicySpec&) { return std::make_unique<FirstWaypointPolicy>(); });
}

TEST(PoliciesTest, TheBuiltinsAreRegistered) {
  EXPECT_EQ(named_policies(), (std::vector<std::string>{"oracle", "oracle_planned", "random"}));
  ASSERT_NE(find_policy("tudp"), nullptr);
  EXPECT_TRUE(find_policy("tudp")->checkpoint);
  EXPECT_EQ(display_name("ddpm"), "DDPM");
  EXPECT_EQ(display_name("unheard_of"), "unheard_of");
  EXPECT_TRUE(is_reference_method("oracle"));
  EXPECT_TRUE(is_reference_method("random"));
  EXPECT_TRUE(is_reference_method("oracle_planned"));
  EXPECT_EQ(display_name("oracle_planned"), "Oracle (planned)");
  EXPECT_FALSE(is_reference_method("tudp"));
  EXPECT_EQ(make_policy(named("oracle"))->method(), "oracle");
  EXPECT_TRUE(make_policy(named("random"))->cameras().empty());
}

TEST(PoliciesTest, ThePlannedOracleMovesToTheExpertsPosesWithoutItsCartesianLines) {
  // open_drawer's script: approach (planned), grasp and pull (the Cartesian line); the planned oracle
  // asks for the same actions with no line
  tasks::TaskEnv env(
      tasks::find_task("open_drawer"),
      std::make_shared<const sim::RobotModel>(sim::RobotModel::from_urdf_file(testing::panda_urdf())));
  env.reset(1, Seed{3});
  const auto oracle = make_policy(named("oracle")), planned = make_policy(named("oracle_planned"));
  EXPECT_EQ(planned->method(), "oracle_planned");
  oracle->begin(env, Seed{3}, 0);
  planned->begin(env, Seed{3}, 0);
  int lines = 0;
  for (int step = 0;; ++step) {
    const PolicyStep s{env, nullptr, Seed{3}, step};
    const auto a = oracle->act(s), b = planned->act(s);
    ASSERT_EQ(a.has_value(), b.has_value()) << "step " << step;
    if (!a) break;
    EXPECT_EQ(a->action.to_array(), b->action.to_array()) << "step " << step;
    lines += a->move.linear ? 1 : 0;
    EXPECT_FALSE(b->move.linear) << "step " << step;
  }
  EXPECT_EQ(lines, 2) << "the grasp and the pull";
}

TEST(PoliciesTest, BadRegistrationsAndMissingCheckpointsAreNamed) {
  auto error_of = [](auto f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of([] {
              register_policy({"oracle", "Again", "", false, false},
                              [](const PolicySpec&) { return std::unique_ptr<EvalPolicy>(); });
            }),
            "policy 'oracle' is already registered");
  EXPECT_EQ(error_of([] {
              register_policy({"Bad Name", "", "", false, false},
                              [](const PolicySpec&) { return std::unique_ptr<EvalPolicy>(); });
            }),
            "policy name 'Bad Name': expected lower case letters, digits and '_', starting with a letter");
  EXPECT_EQ(error_of([] {
              register_policy({"no_factory", "", "", false, false});
            }),
            "policy 'no_factory' is registered without a factory");
  EXPECT_NE(error_of([] { make_policy(named("/nonexistent/x.ckpt")); }).find("/nonexistent/x.ckpt"),
            std::string::npos);
  EXPECT_FALSE(valid_method_name(""));
  EXPECT_FALSE(valid_method_name("1st"));
  EXPECT_TRUE(valid_method_name("first_waypoint2"));
}

TEST(PoliciesTest, APolicyAddedThroughTheRegistryRunsThroughEvalAndReport) {
  register_once();
  const fs::path root = scratch("added");
  EvalOptions o;
  o.policy = "first_waypoint";
  o.tasks = {"open_drawer", "turn_tap"};
  o.episodes = 2;
  o.workers = 2;  // forked workers inherit the registry
  o.out = root / "fw";
  o.urdf = testing::panda_urdf();
  o.progress = false;
  const EvalSummary s = run_evaluation(o);
  EXPECT_EQ(s.episodes, 4);
  EXPECT_EQ(s.successes, 0);
  const RecordFile f = read_records(o.out / "episodes.jsonl");
  ASSERT_EQ(f.records.size(), 4u);
  for (const auto& r : f.records) {
    EXPECT_EQ(r.method, "first_waypoint");
    EXPECT_EQ(r.steps, 1) << r.task << " " << r.episode;
    EXPECT_EQ(r.failure, Failure::kMaxSteps);
  }

  // beside the oracle, in one report (rows are named by their labels, here the method's name)
  EvalOptions oracle = o;
  oracle.policy = "oracle";
  oracle.out = root / "oracle";
  run_evaluation(oracle);
  const Report rep = build_report({o.out, oracle.out});
  write_report(rep, root / "report");
  const std::string md = read_text(root / "report" / "success_multi.md");
  EXPECT_NE(md.find("| first_waypoint "), std::string::npos) << md;
  EXPECT_NE(md.find("| oracle "), std::string::npos) << md;
  EXPECT_FALSE(rep.tables.front().rows.empty());
  for (const Row& row : rep.tables.front().rows)
    EXPECT_EQ(row.reference(), row.method == "oracle") << row.label;
  fs::remove_all(root);
}

}  // namespace
}  // namespace tudp::eval
