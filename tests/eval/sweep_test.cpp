// Plans and their expansion into jobs (eval/sweep.h): one training per distinct training config,
// labels and params that the report's tables need, the shipped plans all valid, and bad plans refused
// with a message that names the plan and the offending key.
#include "eval/sweep.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "policy/config.h"
#include "sim/error.h"
#include "tasks/registry.h"
#include "tests/sim/test_assets.h"

namespace tudp::eval {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = TUDP_SOURCE_DIR;

const EvalJob& find_eval(const Jobs& jobs, const std::string& label, Setting setting = Setting::kMulti) {
  for (const auto& e : jobs.eval)
    if (e.label == label && e.setting == setting) return e;
  throw std::runtime_error("no eval job labelled " + label + " in " + to_string(setting));
}

std::string error_of(const std::string& yaml) {
  try {
    parse_plan(yaml, "'test.yaml'");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kHead = R"(name: t
tasks: [open_drawer, turn_tap, push_buttons]
data: {episodes: 2, size: 64}
eval: {episodes: 1}
)";

// found by tests/fuzz's plan target: a policy section that YAML reads as a string, not a mapping
TEST(SweepTest, APolicySectionThatIsNoMappingIsANamedError) {
  const std::string msg = error_of(
      std::string(kHead) + "policy:\n  model:\n    encoder_size:i 32\nrows: [{label: T, policy: tudp}]\n");
  EXPECT_NE(msg.find("policy section 'model' must be a mapping"), std::string::npos) << msg;
}

TEST(SweepTest, ThePaperPresetTrainsOncePerDistinctConfig) {
  const Plan plan = load_plan_file(kSource / "eval" / "presets" / "paper.yaml");
  const Jobs jobs = expand(plan);
  // distinct trainings: TUDP and DDPM in both settings; w/o action-wise; w/o velocity limit (shared
  // by the row that also drops early termination); radius 0.4, 0.2, 0.05 (0.1 is the default);
  // sigma 1, 0.25, 0.15, 0.05 (0.5 is the default)
  EXPECT_EQ(jobs.train.size(), 4u + 2u + 3u + 4u);
  std::set<std::string> ids;
  for (const auto& e : jobs.eval) EXPECT_TRUE(ids.insert(e.id).second) << "duplicate eval id " << e.id;
  const EvalJob& main = find_eval(jobs, "TUDP");
  EXPECT_EQ(main.group, Group::kMain);
  // the components row of the full model, the radius 0.1 row, sigma 0.5 and every N share its training
  for (const auto& e : jobs.eval) {
    if (e.policy != "tudp" || e.setting != Setting::kMulti) continue;
    const bool shares = e.label == "TUDP" || e.label == "TUDP l=0.1" || e.label == "TUDP σ=0.5" ||
                        e.group == Group::kIterations || e.label == "w/o early termination";
    EXPECT_EQ(e.train == main.train, shares) << e.label;
  }
  EXPECT_EQ(find_eval(jobs, "w/o velocity limit").train,
            find_eval(jobs, "w/o velocity limit and early termination").train);
  // the components table's params come from the resolved config and the row
  const EvalJob& no_aw = find_eval(jobs, "w/o action-wise training");
  EXPECT_EQ(no_aw.params["action_wise"], false);
  EXPECT_EQ(no_aw.params["velocity_limit"], true);
  EXPECT_EQ(no_aw.params["early_termination"], true);
  const EvalJob& no_et = find_eval(jobs, "w/o early termination");
  EXPECT_FALSE(no_et.early_termination);
  EXPECT_EQ(no_et.params["early_termination"], false);
  EXPECT_EQ(jobs.train[no_aw.train].config["tudp"]["action_wise"], false);
  // families: a label and a numeric param per value
  EXPECT_EQ(find_eval(jobs, "TUDP l=0.4").params["radius"], 0.4);
  EXPECT_EQ(jobs.train[find_eval(jobs, "TUDP l=0.4").train].config["tudp"]["radius"], 0.4);
  EXPECT_EQ(find_eval(jobs, "TUDP N=25").iterations, 25);
  EXPECT_EQ(find_eval(jobs, "3D Diffuser Actor (DDPM) K=3").params["iterations"], 3);
  // the single setting: the front camera, the single-view tasks only
  const EvalJob& single = find_eval(jobs, "TUDP", Setting::kSingle);
  EXPECT_EQ(jobs.train[single.train].config["model"]["cameras"], nlohmann::json::array({"front"}));
  EXPECT_LT(single.tasks.size(), plan.tasks.size() + 1);
  EXPECT_EQ(jobs.train[main.train].config["train"]["steps"], 40000);
}

// A training job is named by its config's fields that differ from the defaults: a row that spells a
// default out trains the same job (and a setting added later, at its default, renames no job of an
// existing run directory), while a row that changes it trains another
TEST(SweepTest, AJobsIdIgnoresSettingsLeftAtTheirDefaults) {
  auto train_id = [](const std::string& config) {
    const Plan p = parse_plan(std::string(kHead) + "rows:\n  - {label: TUDP, policy: tudp" + config + "}\n",
                              "'test.yaml'");
    const Jobs jobs = expand(p);
    EXPECT_EQ(jobs.train.size(), 1u);
    return jobs.train.at(0).id;
  };
  const std::string plain = train_id("");
  EXPECT_EQ(train_id(", config: {tudp: {clip_sample: false, radius: 0.1}}"), plain);
  EXPECT_NE(train_id(", config: {tudp: {clip_sample: true}}"), plain);
  EXPECT_NE(train_id(", config: {tudp: {radius: 0.2}}"), plain);
  // a config written before a setting existed: the same job
  nlohmann::json resolved = policy::to_json(policy::PolicyConfig{});
  const std::string now = training_job_id("tudp", Setting::kMulti, resolved, {"open_drawer"});
  resolved["tudp"].erase("score_in_phase2");
  resolved["model"].erase("anchor_target");
  EXPECT_EQ(training_job_id("tudp", Setting::kMulti, resolved, {"open_drawer"}), now);
  resolved["tudp"]["radius"] = 0.3;
  EXPECT_NE(training_job_id("tudp", Setting::kMulti, resolved, {"open_drawer"}), now);
  EXPECT_NE(training_job_id("tudp", Setting::kMulti, policy::to_json(policy::PolicyConfig{}), {"turn_tap"}),
            now);
  // the other method's settings train nothing: the baseline's job keeps its name, TUDP's does not
  nlohmann::json ddpm = policy::to_json(policy::PolicyConfig{});
  const std::string ddpm_id = training_job_id("ddpm", Setting::kMulti, ddpm, {"open_drawer"});
  ddpm["tudp"]["target_loss"] = 1.0;
  EXPECT_EQ(training_job_id("ddpm", Setting::kMulti, ddpm, {"open_drawer"}), ddpm_id);
  EXPECT_NE(training_job_id("tudp", Setting::kMulti, ddpm, {"open_drawer"}), now);
  ddpm["ddpm"]["position_weight"] = 10.0;
  EXPECT_NE(training_job_id("ddpm", Setting::kMulti, ddpm, {"open_drawer"}), ddpm_id);
}

TEST(SweepTest, EveryShippedPlanAndPresetIsValid) {
  int n = 0;
  for (const char* dir : {"plans", "presets"}) {
    for (const auto& f : fs::directory_iterator(kSource / "eval" / dir)) {
      if (f.path().extension() != ".yaml") continue;
      const Plan p = load_plan_file(f.path());
      EXPECT_GT(expand(p).eval.size(), 0u) << f.path();
      ++n;
    }
  }
  EXPECT_GE(n, 6);
}

TEST(SweepTest, TheQuickPresetCoversEveryRegisteredTaskAndBothMethods) {
  const Plan p = load_plan_file(kSource / "eval" / "presets" / "quick.yaml");
  const Jobs jobs = expand(p);
  EXPECT_EQ(jobs.train.size(), 2u);
  std::set<std::string> policies;
  for (const auto& e : jobs.eval) {
    policies.insert(e.policy);
    EXPECT_EQ(e.tasks, p.tasks);
  }
  EXPECT_EQ(policies, (std::set<std::string>{"oracle", "random", "tudp", "ddpm"}));
}

TEST(SweepTest, TheStandardPresetHasBothMethodsTheComponentsAndTheIterationSweepOnEveryTask) {
  const Plan p = load_plan_file(kSource / "eval" / "presets" / "standard.yaml");
  EXPECT_EQ(p.tasks.size(), tasks::all_tasks().size());
  EXPECT_EQ(p.eval_episodes, 25);
  const Jobs jobs = expand(p);
  // TUDP, the baseline, and TUDP without action-wise training and without the velocity limit
  EXPECT_EQ(jobs.train.size(), 4u);
  std::set<Group> groups;
  std::set<std::string> policies;
  std::map<std::string, std::set<int>> iterations;
  for (const auto& e : jobs.eval) {
    EXPECT_EQ(e.tasks, p.tasks);
    groups.insert(e.group);
    policies.insert(e.policy);
    if (e.group == Group::kIterations) iterations[e.policy].insert(e.iterations);
  }
  EXPECT_EQ(policies, (std::set<std::string>{"oracle", "random", "tudp", "ddpm"}));
  EXPECT_TRUE(groups.count(Group::kComponents) && groups.count(Group::kIterations));
  EXPECT_EQ(iterations["tudp"], (std::set<int>{1, 2, 5, 10}));
  EXPECT_EQ(iterations["ddpm"], (std::set<int>{1, 2, 5, 100}));
}

// the job of `label` in `group` (the presets' rows are unique by the two)
const EvalJob& job_of(const Jobs& jobs, const std::string& label, Group group) {
  for (const auto& e : jobs.eval)
    if (e.label == label && e.group == group) return e;
  throw std::runtime_error("no job " + label);
}

TEST(SweepTest, AJobOfTheSameEpisodesAsAnEarlierOneIsItsCopy) {
  const Jobs q = expand(load_plan_file(kSource / "eval" / "presets" / "quick.yaml"));
  const int tudp = q.eval[static_cast<size_t>(job_of(q, "TUDP N=10", Group::kIterations).copy_of)].train;
  EXPECT_EQ(q.eval[static_cast<size_t>(job_of(q, "TUDP N=10", Group::kIterations).copy_of)].label, "TUDP");
  EXPECT_EQ(q.eval[static_cast<size_t>(job_of(q, "DDPM K=100", Group::kIterations).copy_of)].label, "DDPM");
  EXPECT_GE(tudp, 0);
  for (const char* label : {"TUDP N=1", "TUDP N=2", "TUDP N=5", "DDPM K=1", "DDPM K=5"})
    EXPECT_EQ(job_of(q, label, Group::kIterations).copy_of, -1) << label;
  // the main rows film (eval.video), so they are rolled out themselves
  EXPECT_EQ(job_of(q, "TUDP", Group::kMain).copy_of, -1);
  const Jobs st = expand(load_plan_file(kSource / "eval" / "presets" / "standard.yaml"));
  const EvalJob& full = job_of(st, "TUDP", Group::kComponents);
  ASSERT_GE(full.copy_of, 0);
  EXPECT_EQ(st.eval[static_cast<size_t>(full.copy_of)].label, "TUDP");
  EXPECT_EQ(st.eval[static_cast<size_t>(full.copy_of)].group, Group::kMain);
  // another training, or early termination off: episodes of their own
  for (const char* label : {"w/o action-wise training", "w/o velocity limit", "w/o early termination",
                            "w/o velocity limit and early termination"})
    EXPECT_EQ(job_of(st, label, Group::kComponents).copy_of, -1) << label;
  // iterations given equal to the checkpoint's default are the same episodes as none given
  const Plan p =
      parse_plan(std::string(kHead) +
                     "rows: [{label: a, policy: tudp, config: {tudp: {iterations: 4}}}, "
                     "{label: a, policy: tudp, group: iterations, config: {tudp: {iterations: 4}}, "
                     "iterations: [3, 4]}, {label: b, policy: oracle}, {label: c, policy: oracle}]\n",
                 "'t'");
  const Jobs jobs = expand(p);
  ASSERT_EQ(jobs.eval.size(), 5u);
  EXPECT_EQ(jobs.eval[1].copy_of, -1);  // N = 3
  EXPECT_EQ(jobs.eval[2].copy_of, 0);   // N = 4, the checkpoint's own
  EXPECT_EQ(jobs.eval[4].copy_of, -1);  // references are cheap: never copies
}

TEST(SweepTest, BadPlansAreRefusedNamingThePlanAndTheKey) {
  EXPECT_NE(error_of("name: t\ntasks: [open_drawer, nope]\nrows: [{label: a, policy: oracle}]\n")
                .find("plan 'test.yaml'.tasks: unknown task 'nope'"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kHead) + "rows: [{label: a, policy: ppo}]\n")
                .find("plan 'test.yaml'.rows[0] (a): policy must be one of tudp, ddpm, oracle, "
                      "oracle_planned, random"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kHead) + "rows: [{label: a, policy: tudp, colour: red}]\n")
                .find("plan 'test.yaml'.rows[0]: unknown key 'colour'"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kHead) + "rows: [{label: a, policy: tudp, config: {tudp: {radius: -1}}}]\n")
                .find("rows[0] (a)"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kHead) + "rows: [{label: a, policy: tudp, config: {tudp: {radious: 1}}}]\n")
                .find("radious"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kHead) + "rows: [{label: a, policy: oracle, iterations: [2]}]\n")
                .find("only tudp and ddpm rows take iterations"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kHead)).find("rows (a list of the table rows to fill) is required"),
            std::string::npos);
  EXPECT_NE(error_of("name: t\ndata: {cameras: [wrist]}\nrows: [{label: a, policy: tudp}]\n")
                .find("the multi setting needs camera 'front', which data.cameras lacks"),
            std::string::npos);
  EXPECT_NE(error_of("name: [unclosed\n").find("plan 'test.yaml' is not valid YAML"), std::string::npos);
  EXPECT_NE(
      error_of(std::string(kHead) + "rows: [{label: a, policy: tudp, group: speed}]\n").find("group 'speed'"),
      std::string::npos);
  try {
    load_plan_file("/nonexistent/plan.yaml");
    ADD_FAILURE() << "an unreadable plan was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read plan '/nonexistent/plan.yaml'"), std::string::npos);
  }
}

TEST(SweepTest, TrainingsSideBySideShareTheCores) {
  const std::string rows = "rows: [{label: a, policy: tudp}]\n";
  const Plan one = parse_plan(std::string(kHead) + rows, "'t'");
  EXPECT_EQ(one.train_workers, 1);
  EXPECT_EQ(concurrent_train_threads(one, 2), 0);  // one at a time: the config's threads
  const Plan two = parse_plan(std::string(kHead) + "train_workers: 2\n" + rows, "'t'");
  EXPECT_EQ(two.train_workers, 2);
  EXPECT_EQ(concurrent_train_threads(two, 2), 1);
  EXPECT_EQ(concurrent_train_threads(two, 16), 8);
  const Plan three = parse_plan(std::string(kHead) + "train_workers: 3\n" + rows, "'t'");
  EXPECT_EQ(concurrent_train_threads(three, 2), 1);  // never 0 threads
  EXPECT_NE(error_of(std::string(kHead) + "train_workers: 0\n" + rows)
                .find("plan 'test.yaml'.train_workers must be an integer of at least 1"),
            std::string::npos);
  // the threads given change neither the job's name nor its config
  EXPECT_EQ(expand(one).train[0].id, expand(two).train[0].id);
}

TEST(SweepTest, PerturbedApproachesInAPlanAreCheckedWhenItIsRead) {
  const Plan p = parse_plan(
      "name: t\ntasks: [open_drawer]\ndata: {episodes: 6, perturb: 0.03, approaches: 3}\n"
      "rows: [{label: a, policy: oracle}]\n",
      "'t'");
  EXPECT_DOUBLE_EQ(p.data_perturb_m, 0.03);
  EXPECT_EQ(p.data_approaches, 3);
  const Plan plain = parse_plan(std::string(kHead) + "rows: [{label: a, policy: oracle}]\n", "'t'");
  EXPECT_EQ(plain.data_perturb_m, 0.0);
  EXPECT_EQ(plain.data_approaches, 1);
  const std::string rows = "rows: [{label: a, policy: oracle}]\n";
  EXPECT_NE(error_of("name: t\ndata: {perturb: 0.5}\n" + rows)
                .find("plan 'test.yaml'.data.perturb must be a number in [0, 0.1], got 0.5"),
            std::string::npos);
  EXPECT_NE(error_of("name: t\ndata: {perturb: far}\n" + rows).find("data.perturb must be a number"),
            std::string::npos);
  EXPECT_NE(error_of("name: t\ndata: {episodes: 10, approaches: 5}\n" + rows)
                .find("data.approaches: 5 approaches per scene need data.perturb (m) above 0"),
            std::string::npos);
  EXPECT_NE(error_of("name: t\ndata: {episodes: 10, perturb: 0.03, approaches: 3}\n" + rows)
                .find("data.episodes (10) must be a multiple of data.approaches (3)"),
            std::string::npos);
  EXPECT_NE(error_of("name: t\ndata: {episodes: 200, perturb: 0.03, approaches: 200}\n" + rows)
                .find("data.approaches must be at most 100"),
            std::string::npos);
  // the label of a perturbed approach: executed (the default) or intended, and only with perturb
  EXPECT_EQ(p.data_perturb_label, tasks::PerturbLabel::kExecuted);
  EXPECT_EQ(parse_plan("name: t\ndata: {perturb: 0.03, perturb_label: intended}\n" + rows, "'t'")
                .data_perturb_label,
            tasks::PerturbLabel::kIntended);
  EXPECT_NE(error_of("name: t\ndata: {perturb: 0.03, perturb_label: planned}\n" + rows)
                .find("data.perturb_label 'planned': expected one of executed, intended"),
            std::string::npos);
  EXPECT_NE(error_of("name: t\ndata: {perturb: 0.03, perturb_label: 1}\n" + rows)
                .find("data.perturb_label must be one of executed, intended"),
            std::string::npos);
  EXPECT_NE(
      error_of("name: t\ndata: {perturb_label: intended}\n" + rows)
          .find(
              "data.perturb_label: intended labels perturbed approaches: it needs data.perturb (m) above 0"),
      std::string::npos);
}

// a demo that fails every try costs its episode, not the run; a task without any train demo stops it
TEST(SweepTest, AFailedDemoIsLeftOutWithAWarningAndATaskWithoutDemosStopsTheRun) {
  std::ostringstream warnings;
  check_demos({{"train", "open_drawer", 50, {}}, {"val", "open_drawer", 10, {}}}, warnings);
  EXPECT_EQ(warnings.str(), "");
  check_demos({{"train", "place_cups", 49, {"episode 44: every try of the scripted demo failed"}},
               {"train", "open_drawer", 50, {}},
               {"val", "push_buttons", 0, {"episode 0: the worker process crashed"}}},
              warnings);
  EXPECT_EQ(warnings.str(),
            "warning: 2 demo episode(s) failed and are left out (the others are used):\n"
            "  train place_cups episode 44: every try of the scripted demo failed\n"
            "  val push_buttons episode 0: the worker process crashed\n");
  try {
    check_demos({{"train", "place_cups", 0, {"episode 0: every try of the scripted demo failed"}},
                 {"train", "open_drawer", 3, {}},
                 {"train", "stack_blocks", 0, {}}},
                warnings);
    FAIL() << "a task without train demos was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "no train demo of place_cups, stack_blocks succeeded: nothing to train on\n"
              "  train place_cups episode 0: every try of the scripted demo failed");
  }
}

TEST(SweepTest, ThePlansDataJobPerturbsTheTrainSplitOnlyScenesTimesApproaches) {
  const fs::path out = fs::temp_directory_path() / ("tudp_sweep_perturb_" + std::to_string(getpid()));
  fs::remove_all(out);
  const Plan p = parse_plan(
      "name: t\nworkers: 1\ntasks: [open_drawer]\n"
      "data: {episodes: 2, val_episodes: 1, size: 32, perturb: 0.03, perturb_label: intended, approaches: "
      "2}\n"
      "rows: [{label: a, policy: oracle}]\n",
      "'t'");
  const Jobs jobs = expand(p);
  run_job(p, jobs, out, testing::panda_urdf(), Stage::kData, 0, false);
  auto config_of = [](const fs::path& episode) {
    std::ifstream f(episode / "meta.json");
    return nlohmann::json::parse(f).at("config");
  };
  for (int k = 0; k < 2; ++k) {
    const nlohmann::json c = config_of(data_dir(out) / "open_drawer" / ("episode" + std::to_string(k)));
    EXPECT_DOUBLE_EQ(c.at("demo_perturb_m").get<double>(), 0.03);
    EXPECT_EQ(c.at("demo_perturb_approaches"), 2);
    EXPECT_EQ(c.at("demo_perturb_label"), "intended");
  }
  // one scene shown twice: the same seed, two approaches
  std::ifstream m0(data_dir(out) / "open_drawer" / "episode0" / "meta.json");
  std::ifstream m1(data_dir(out) / "open_drawer" / "episode1" / "meta.json");
  const nlohmann::json a = nlohmann::json::parse(m0), b = nlohmann::json::parse(m1);
  EXPECT_EQ(a.at("seed"), b.at("seed"));
  const nlohmann::json val = config_of(val_data_dir(out) / "open_drawer" / "episode0");
  EXPECT_FALSE(val.contains("demo_perturb_m")) << val.dump();
  EXPECT_FALSE(val.contains("demo_perturb_approaches"));
  EXPECT_FALSE(val.contains("demo_perturb_label"));
  fs::remove_all(out);
}

TEST(SweepTest, AJobOutsideItsStageIsRefused) {
  const Plan p = parse_plan(std::string(kHead) + "rows: [{label: a, policy: oracle}]\n", "'t'");
  const Jobs jobs = expand(p);
  EXPECT_EQ(jobs.count(Stage::kTrain), 0);
  EXPECT_THROW(run_job(p, jobs, "/tmp/unused", "/tmp/unused.urdf", Stage::kTrain, 0), InputError);
  for (const Stage s : {Stage::kData, Stage::kTrain, Stage::kEval})
    EXPECT_EQ(stage_from_name(stage_name(s)), s);
  try {
    stage_from_name("deploy");
    ADD_FAILURE() << "stage 'deploy' was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "stage 'deploy': expected one of data, train, eval (sweep --stage also takes report)");
  }
}

}  // namespace
}  // namespace tudp::eval
