// Evaluation rollouts: the references behave as references, records survive a kill, and do not
// depend on the number of workers.
#include "eval/rollout.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <optional>
#include <thread>

#include "sim/error.h"
#include "tasks/registry.h"
#include "tests/sim/test_assets.h"

namespace tudp::eval {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("tudp_rollout_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  return p;
}

EvalOptions options(const std::string& policy, const fs::path& out, int episodes, int workers) {
  EvalOptions o;
  o.policy = policy;
  for (const tasks::Task* t : tasks::all_tasks()) o.tasks.push_back(t->name());
  o.episodes = episodes;
  o.workers = workers;
  o.out = out;
  o.urdf = testing::panda_urdf();
  o.progress = false;
  return o;
}

// the records without their timings, keyed and sorted: what must not depend on workers or kills
std::map<RecordKey, nlohmann::json> contents(const fs::path& run) {
  std::map<RecordKey, nlohmann::json> out;
  const RecordFile f = read_records(run / "episodes.jsonl");
  EXPECT_TRUE(f.problems.empty());
  for (const auto& r : f.records) {
    nlohmann::json j = r;
    j.erase("wall_s");
    j.erase("inference_ms");
    EXPECT_TRUE(out.emplace(record_key(r), j).second) << "a duplicate record";
  }
  return out;
}

TEST(RolloutTest, OracleSucceedsOnEveryTaskAndRandomAlmostNever) {
  const fs::path o = scratch("oracle"), r = scratch("random");
  run_evaluation(options("oracle", o, 20, 2));
  run_evaluation(options("random", r, 4, 2));
  std::map<std::string, std::pair<int, int>> oracle, random;  // task -> (successes, episodes)
  for (const auto& rec : read_records(o / "episodes.jsonl").records) {
    oracle[rec.task].first += rec.success;
    ++oracle[rec.task].second;
    EXPECT_EQ(rec.grasped.size(), static_cast<size_t>(rec.steps)) << rec.task;
    // open_drawer's expert: the approach holds nothing, the grasp and the pull hold the drawer it names
    if (rec.task == "open_drawer" && rec.success) {
      const std::string drawer = std::string("chest/") +
                                 (rec.variation == 0   ? "bottom"
                                  : rec.variation == 1 ? "middle"
                                                       : "top") +
                                 "_drawer";
      EXPECT_EQ(rec.grasped, (std::vector<std::vector<std::string>>{{}, {drawer}, {drawer}}))
          << "episode " << rec.episode;
    }
  }
  int random_successes = 0, random_episodes = 0;
  for (const auto& rec : read_records(r / "episodes.jsonl").records) {
    random_successes += rec.success;
    ++random_episodes;
    EXPECT_EQ(rec.method, "random");
  }
  ASSERT_EQ(oracle.size(), tasks::all_tasks().size());
  for (const auto& [task, c] : oracle) {
    EXPECT_EQ(c.second, 20) << task;
    EXPECT_GE(c.first, 19) << task << ": the scripted expert on the test seeds (at least 95 %)";
  }
  EXPECT_EQ(random_episodes, 4 * static_cast<int>(tasks::all_tasks().size()));
  EXPECT_LE(random_successes, 1) << "random workspace poses solve almost nothing";
  fs::remove_all(o);
  fs::remove_all(r);
}

TEST(RolloutTest, RecordsDoNotDependOnWorkersAndSurviveAKill) {
  const fs::path one = scratch("one"), two = scratch("two"), killed = scratch("killed");
  EvalOptions a = options("oracle", one, 4, 1);
  a.tasks = {"open_drawer", "push_buttons", "turn_tap"};
  EvalOptions b = a, k = a;
  b.out = two;
  b.workers = 2;
  k.out = killed;
  k.workers = 2;
  run_evaluation(a);
  run_evaluation(b);
  const auto reference = contents(one);
  EXPECT_EQ(reference.size(), 12U);
  auto rename_runs = [](std::map<RecordKey, nlohmann::json> m) {
    std::map<std::tuple<std::string, int, int>, nlohmann::json> out;  // the run name differs by folder
    for (auto& [key, j] : m) {
      j.erase("run");
      out[{key.task, key.episode, key.repeat}] = j;
    }
    return out;
  };
  EXPECT_EQ(rename_runs(contents(two)), rename_runs(reference)) << "1 and 2 workers give other records";
  // killed after the first records, then rerun
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    run_evaluation(k);
    _exit(0);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while ((!fs::exists(killed / "episodes.jsonl") || fs::file_size(killed / "episodes.jsonl") == 0) &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const size_t before = read_records(killed / "episodes.jsonl").records.size();
  EXPECT_LT(before, 12U) << "the kill came too late to test anything";
  run_evaluation(k);
  EXPECT_EQ(rename_runs(contents(killed)), rename_runs(reference))
      << "a killed and rerun eval gives other records";
  fs::remove_all(one);
  fs::remove_all(two);
  fs::remove_all(killed);
}

TEST(RolloutTest, ACopiedEvaluationIsTheSourcesRecordsRelabelled) {
  const fs::path source = scratch("copy_source"), copy = scratch("copy"), part = scratch("copy_part");
  EvalOptions a = options("oracle", source, 2, 1);
  a.tasks = {"open_drawer", "turn_tap"};
  run_evaluation(a);
  EvalOptions c = a;
  c.out = copy;
  c.label = "oracle N=10";
  c.group = Group::kIterations;
  c.params = {{"iterations", 10}};
  const std::optional<EvalSummary> s = copy_evaluation(c, source);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->episodes, 4);
  const RecordFile from = read_records(source / "episodes.jsonl"), to = read_records(copy / "episodes.jsonl");
  ASSERT_EQ(to.records.size(), from.records.size());
  for (size_t i = 0; i < from.records.size(); ++i) {
    nlohmann::json want = from.records[i];
    want["run"] = copy.filename().string();
    want["label"] = "oracle N=10";
    want["group"] = "iterations";
    want["params"] = {{"iterations", 10}};
    EXPECT_EQ(nlohmann::json(to.records[i]), want) << i;  // timings included: the source's
  }
  std::ifstream config(copy / "config.json");
  const nlohmann::json cfg = nlohmann::json::parse(config);
  EXPECT_EQ(cfg["label"], "oracle N=10");
  EXPECT_EQ(cfg["group"], "iterations");
  EXPECT_EQ(cfg["episodes"], 2);
  EXPECT_THROW(copy_evaluation(c, source), InputError);  // records there are never overwritten
  // a subset: one task; more episodes than the source has: nothing
  EvalOptions one = c;
  one.out = part;
  one.tasks = {"turn_tap"};
  ASSERT_TRUE(copy_evaluation(one, source).has_value());
  EXPECT_EQ(read_records(part / "episodes.jsonl").records.size(), 2u);
  fs::remove_all(part);
  one.episodes = 3;
  EXPECT_FALSE(copy_evaluation(one, source).has_value());
  EXPECT_FALSE(fs::exists(part));
  // another evaluation is refused, named
  one.episodes = 2;
  one.max_steps = 5;
  try {
    copy_evaluation(one, source);
    ADD_FAILURE() << "a copy with another step limit was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(max_steps)"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(part / "episodes.jsonl"));
  fs::remove_all(source);
  fs::remove_all(copy);
  fs::remove_all(part);
}

TEST(RolloutTest, BadInputIsNamed) {
  EvalOptions o = options("oracle", scratch("bad"), 1, 1);
  o.tasks = {"no_such_task"};
  try {
    run_evaluation(o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_task"), std::string::npos) << e.what();
  }
  o.tasks = {"open_drawer"};
  o.policy = (scratch("bad") / "missing.ckpt").string();
  try {
    run_evaluation(o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.ckpt"), std::string::npos) << e.what();
  }
}

// teacher forcing: the expert acts (every episode succeeds), the records hold the policy's own
// predictions (random poses here: its first step's prediction is the plain run's first action), and
// such a run never mixes with a plain one
TEST(RolloutTest, FollowingTheExpertRecordsThePredictionsAndTheExpertsOutcome) {
  const fs::path plain = scratch("plain_random"), forced = scratch("forced_random");
  EvalOptions a = options("random", plain, 3, 1);
  a.tasks = {"open_drawer"};
  EvalOptions b = a;
  b.out = forced;
  b.follow_expert = true;
  run_evaluation(a);
  run_evaluation(b);
  std::map<int, EpisodeRecord> first, teacher;
  for (const auto& r : read_records(plain / "episodes.jsonl").records) first[r.episode] = r;
  for (const auto& r : read_records(forced / "episodes.jsonl").records) teacher[r.episode] = r;
  ASSERT_EQ(teacher.size(), 3U);
  for (const auto& [k, r] : teacher) {
    EXPECT_TRUE(r.success) << "episode " << k << ": the expert acted";
    EXPECT_FALSE(first.at(k).success);
    ASSERT_FALSE(r.actions.empty());
    EXPECT_EQ(r.actions.front(), first.at(k).actions.front()) << "episode " << k;
    EXPECT_EQ(r.method, "random");
  }
  EvalOptions again = a;
  again.out = forced;
  try {
    run_evaluation(again);
    FAIL() << "a plain run went into a run of the expert's states";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("follow_expert (true there, false now)"), std::string::npos)
        << e.what();
  }
  fs::remove_all(plain);
  fs::remove_all(forced);
}

// the grasp rule is the run's: config.json names it, a run of the other rule never goes into it, and
// a run written before the key (held by both fingers) takes only both-finger episodes
TEST(RolloutTest, TheGraspRuleIsPartOfTheRunAndOneWrittenBeforeItHeldByBothFingers) {
  const fs::path run = scratch("grasp_rule");
  EvalOptions o = options("oracle", run, 1, 1);
  o.tasks = {"open_drawer"};
  run_evaluation(o);
  auto config = [&] {
    std::ifstream in(run / "config.json");
    return nlohmann::json::parse(in);
  };
  EXPECT_EQ(config()["grasp"], "one_pad");
  EXPECT_EQ(config()["path"], "line_first");
  auto refused = [&](const EvalOptions& e, const std::string& why) {
    try {
      run_evaluation(e);
      ADD_FAILURE() << "accepted into " << run;
    } catch (const InputError& err) {
      EXPECT_NE(std::string(err.what()).find(why), std::string::npos) << err.what();
    }
  };
  EvalOptions strict = o;
  strict.grasp = sim::GraspRule::kBothFingers;
  strict.episodes = 2;
  refused(strict, "grasp (one_pad there, both_fingers now)");
  nlohmann::json before = config();
  before.erase("grasp");
  std::ofstream(run / "config.json") << before.dump(2) << "\n";
  EvalOptions more = o;
  more.episodes = 2;
  refused(more, "grasp (both_fingers there, one_pad now)");
  const EvalSummary added = run_evaluation(strict);
  EXPECT_EQ(added.recorded_before, 1);
  EXPECT_EQ(added.episodes, 2) << "the second episode added, held by both fingers";
  {
    const auto written = read_records(run / "episodes.jsonl").records;
    ASSERT_EQ(written.size(), 2u);
    EXPECT_EQ(added.steps, written[1].steps)
        << "the actions of the episode this call rolled out, not the first's";
    EXPECT_GT(added.steps_per_min, 0);
  }
  EXPECT_EQ(config()["grasp"], "both_fingers");
  // the path rule the same way: a run before the key moved the actions in joint space
  EvalOptions joint = strict;
  joint.path = PathRule::kJoint;
  joint.episodes = 3;
  refused(joint, "path (line_first there, joint now)");
  before = config();
  before.erase("path");
  std::ofstream(run / "config.json") << before.dump(2) << "\n";
  EvalOptions line = strict;
  line.episodes = 3;
  refused(line, "path (joint there, line_first now)");
  EXPECT_EQ(run_evaluation(joint).recorded_before, 2);
  EXPECT_EQ(config()["path"], "joint");
  fs::remove_all(run);
}

// The expert's poses sent as a policy's actions (oracle_planned): sweep_to_dustpan_of_size's sweep
// needs the script's straight line, which the line-first path gives a policy's action and the joint
// path does not; the scripted expert's own moves are the same under either rule
TEST(RolloutTest, TheLineFirstPathMovesAPolicysSweepAlongTheLine) {
  std::map<std::pair<std::string, PathRule>, int> successes;
  for (const std::string policy : {"oracle", "oracle_planned"}) {
    for (PathRule path : {PathRule::kJoint, PathRule::kLineFirst}) {
      const fs::path run = scratch(policy + "_" + to_string(path));
      EvalOptions o = options(policy, run, 6, 2);
      o.tasks = {"sweep_to_dustpan_of_size"};
      o.path = path;
      successes[{policy, path}] = run_evaluation(o).successes;
      fs::remove_all(run);
    }
  }
  auto got = [&](const std::string& policy, PathRule path) { return successes.at({policy, path}); };
  EXPECT_EQ(got("oracle", PathRule::kJoint), 6);
  EXPECT_EQ(got("oracle", PathRule::kLineFirst), 6);
  EXPECT_EQ(got("oracle_planned", PathRule::kLineFirst), 6);
  EXPECT_LE(got("oracle_planned", PathRule::kJoint), 4);
}

}  // namespace
}  // namespace tudp::eval
