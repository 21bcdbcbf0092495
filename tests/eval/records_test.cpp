#include "eval/records.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <string>
#include <vector>

#include "sim/error.h"
#include "tests/eval/fixtures/fixture_runs.h"

namespace tudp::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("tudp_records_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

EpisodeRecord sample() {
  EpisodeRecord r = fixtures::make_record("run1", "tudp", "TUDP", "multi", "radius", "open_drawer", 3, 1,
                                          false, Failure::kPhysicsFault);
  r.params = {{"radius", 0.1}, {"velocity_limit", true}};
  r.seed = Seed{(1ULL << 63) + 5};
  r.actions[1] = {0.1, -0.2, 0.9, 0.0, 0.7071, 0.0, 0.7071, 0.0, 1.0};
  r.iterations_used = {5, 3, 2};
  r.inference_ms = {410.5, 399.0, 388.25};
  r.grasped = {{}, {"chest/top_drawer"}, {"chest/top_drawer", "block"}};
  return r;
}

void expect_same(const EpisodeRecord& a, const EpisodeRecord& b) {
  EXPECT_EQ(json(a), json(b));
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.failure, b.failure);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(a.iterations_used, b.iterations_used);
  EXPECT_EQ(a.inference_ms, b.inference_ms);
  EXPECT_EQ(a.grasped, b.grasped);
}

TEST(RecordsTest, JsonRoundTripKeepsEveryField) {
  const EpisodeRecord r = sample();
  const json j = r;
  EXPECT_EQ(j["failure"], "physics_fault");
  EXPECT_EQ(j["seed"].get<std::uint64_t>(), (1ULL << 63) + 5);
  EXPECT_EQ(j["actions"].size(), 3u);
  EXPECT_EQ(j["actions"][1].size(), 9u);
  expect_same(json::parse(j.dump()).get<EpisodeRecord>(), r);
}

// what the hand held after each step: absent in records written before the field, which read as
// not known and are written back without it; present, one list of part names per step
TEST(RecordsTest, WhatTheHandHeldIsOneListOfPartNamesPerStepAndOptional) {
  json j = sample();
  EXPECT_EQ(j["grasped"], json::parse(R"([[], ["chest/top_drawer"], ["chest/top_drawer", "block"]])"));
  j.erase("grasped");
  const EpisodeRecord old = j.get<EpisodeRecord>();
  EXPECT_TRUE(old.grasped.empty());
  EXPECT_FALSE(json(old).contains("grasped"));
  auto refused = [&](const json& grasped, const std::string& why) {
    json bad = sample();
    bad["grasped"] = grasped;
    try {
      bad.get<EpisodeRecord>();
      ADD_FAILURE() << "accepted " << grasped.dump();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  refused(json::parse(R"([[], []])"), "'grasped': expected one entry per step (3), got 2");
  refused(json::parse(R"([[], "block", []])"), "'grasped': expected one array of part names per step");
  refused(json::parse(R"([[], [7], []])"), "'grasped': expected part names, got 7");
  refused(json::parse(R"([[], [""], []])"), "'grasped': expected part names");
}

TEST(RecordsTest, AppendWritesOneLinePerRecordAndReadsThemBack) {
  const fs::path file = scratch("append") / "episodes.jsonl";
  EpisodeRecord a = sample(), b = sample();
  b.episode = 4;
  b.success = true;
  b.failure = Failure::kNone;
  append_record(file, a);
  append_record(file, b);
  std::ifstream in(file);
  int lines = 0;
  for (std::string s; std::getline(in, s);) ++lines;
  EXPECT_EQ(lines, 2);
  const RecordFile f = read_records(file);
  ASSERT_EQ(f.records.size(), 2u);
  EXPECT_TRUE(f.problems.empty());
  EXPECT_EQ(f.lines, (std::vector<int>{1, 2}));
  expect_same(f.records[0], a);
  expect_same(f.records[1], b);
}

TEST(RecordsTest, CorruptLinesAreReportedWithFileAndLineAndSkipped) {
  const fs::path run = scratch("corrupt") / "main";
  fixtures::write_run("main", run);
  const int n = fixtures::add_corrupt_lines(run);
  const fs::path file = run / "episodes.jsonl";
  const RecordFile f = read_records(file);
  EXPECT_EQ(static_cast<int>(f.records.size()), n);
  ASSERT_EQ(f.problems.size(), 3u);
  EXPECT_EQ(f.problems[0].line, n + 1);
  EXPECT_EQ(f.problems[1].line, n + 2);
  EXPECT_EQ(f.problems[2].line, n + 3);
  EXPECT_EQ(f.problems[0].str().rfind(file.string() + ":" + std::to_string(n + 1) + ": not JSON", 0), 0u)
      << f.problems[0].str();
  EXPECT_NE(
      f.problems[1].what.find("failure 'exploded': expected one of none, planning, invalid_action, timeout, "
                              "physics_fault, max_steps"),
      std::string::npos)
      << f.problems[1].what;
  EXPECT_NE(f.problems[2].what.find("missing key 'task'"), std::string::npos) << f.problems[2].what;
}

TEST(RecordsTest, ALineCutShortByAKilledWriterStaysOneCorruptLine) {
  const fs::path file = scratch("cut") / "episodes.jsonl";
  append_record(file, sample());
  {
    std::ofstream out(file, std::ios::app);
    out << json(sample()).dump().substr(0, 40);  // killed mid-line: no newline
  }
  EpisodeRecord next = sample();
  next.episode = 7;
  append_record(file, next);
  const RecordFile f = read_records(file);
  ASSERT_EQ(f.records.size(), 2u);
  EXPECT_EQ(f.records[1].episode, 7);
  EXPECT_EQ(f.lines, (std::vector<int>{1, 3}));
  ASSERT_EQ(f.problems.size(), 1u);
  EXPECT_EQ(f.problems[0].line, 2);
}

// eval's workers append to one file at once: every record is one whole line, and no writer takes
// another's line in progress for one cut short (a blank line was found in a round-10 run's records)
TEST(RecordsTest, WritersAppendingAtOnceLeaveOneWholeLinePerRecord) {
  const fs::path file = scratch("concurrent") / "episodes.jsonl";
  constexpr int kWriters = 4, kEach = 150;
  std::vector<pid_t> pids;
  for (int w = 0; w < kWriters; ++w) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      for (int k = 0; k < kEach; ++k) {
        EpisodeRecord r = sample();
        r.episode = w * kEach + k;
        append_record(file, r);
      }
      _exit(0);
    }
    pids.push_back(pid);
  }
  for (const pid_t pid : pids) {
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  std::ifstream in(file);
  std::string line;
  int lines = 0, blank = 0;
  while (std::getline(in, line)) {
    ++lines;
    blank += line.empty() ? 1 : 0;
  }
  EXPECT_EQ(blank, 0);
  EXPECT_EQ(lines, kWriters * kEach);
  const RecordFile f = read_records(file);
  EXPECT_EQ(f.records.size(), static_cast<size_t>(kWriters * kEach));
  EXPECT_TRUE(f.problems.empty());
}

TEST(RecordsTest, InvalidRecordsNameTheKeyAndTheExpectation) {
  auto error_of = [](const json& j) {
    try {
      (void)j.get<EpisodeRecord>();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const json good = sample();
  json j = good;
  j["success"] = true;
  EXPECT_NE(error_of(j).find("expected \"none\" exactly for successful episodes"), std::string::npos)
      << error_of(j);
  j = good;
  j["method"] = "PPO 2";
  EXPECT_EQ(error_of(j),
            "method 'PPO 2': expected a policy's name (lower case letters, digits and '_', starting with a "
            "letter)");
  j = good;
  j["setting"] = "stereo";
  EXPECT_EQ(error_of(j), "setting 'stereo': expected one of multi, single");
  j = good;
  j["inference_ms"].push_back(1.0);
  EXPECT_EQ(error_of(j), "'inference_ms': expected one entry per step (3), got 4");
  j = good;
  j["actions"][0].erase(8);
  EXPECT_NE(error_of(j).find("'actions': expected arrays of 9 numbers"), std::string::npos);
  j = good;
  j["episode"] = -1;
  EXPECT_EQ(error_of(j), "'episode': expected an integer >= 0, got -1");
  j = good;
  j["repeat"] = 1.5;
  EXPECT_EQ(error_of(j), "'repeat': expected an integer >= 0, got 1.5");
  j = good;
  j["seed"] = "abc";
  EXPECT_NE(error_of(j).find("'seed': expected an unsigned 64-bit integer"), std::string::npos);
  // group and params may be absent
  j = good;
  j.erase("group");
  j.erase("params");
  const EpisodeRecord r = j.get<EpisodeRecord>();
  EXPECT_EQ(r.group, Group::kMain);
  EXPECT_TRUE(r.params.empty());
}

TEST(RecordsTest, RecordKeyIdentifiesAnEpisodeOfARun) {
  const EpisodeRecord a = sample();
  EpisodeRecord b = a;
  b.success = true;  // another outcome, the same episode
  EXPECT_EQ(record_key(a), record_key(b));
  b.repeat = 2;
  EXPECT_NE(record_key(a), record_key(b));
  b = a;
  b.label = "DDPM";
  EXPECT_NE(record_key(a), record_key(b));
  // the same label in another family, setting or configuration is another episode
  b = a;
  b.group = Group::kMain;
  EXPECT_NE(record_key(a), record_key(b));
  b = a;
  b.setting = Setting::kSingle;
  EXPECT_NE(record_key(a), record_key(b));
  b = a;
  b.params["radius"] = 0.2;
  EXPECT_NE(record_key(a), record_key(b));
  // "", "main" and no group are the main table's, written as ""; another name is refused
  json j = a;
  j["group"] = "";
  const EpisodeRecord empty = j.get<EpisodeRecord>();
  j["group"] = "main";
  const EpisodeRecord main = j.get<EpisodeRecord>();
  EXPECT_EQ(empty.group, Group::kMain);
  EXPECT_EQ(record_key(empty), record_key(main));
  EXPECT_EQ(json(main)["group"], "");
  EXPECT_EQ(json(a)["group"], "radius");
  j["group"] = "speed";
  try {
    j.get<EpisodeRecord>();
    ADD_FAILURE() << "group 'speed' accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "group 'speed': expected one of main, components, radius, variance, iterations");
  }
}

TEST(RecordsTest, ReadRunNamesWhatIsMissing) {
  const fs::path dir = scratch("run");
  EXPECT_THROW(
      {
        try {
          read_run(dir / "nope");
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("nope': expected a run directory"), std::string::npos);
          throw;
        }
      },
      InputError);
  EXPECT_THROW(
      {
        try {
          read_run(dir);
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("episodes.jsonl"), std::string::npos);
          throw;
        }
      },
      InputError);
  append_record(dir / "episodes.jsonl", sample());
  const eval::Run run = read_run(dir);
  EXPECT_EQ(run.records.records.size(), 1u);
  ASSERT_EQ(run.records.problems.size(), 1u);
  EXPECT_EQ(run.records.problems[0].line, 0);
  EXPECT_NE(run.records.problems[0].str().find("config.json: missing"), std::string::npos);
  std::ofstream(dir / "config.json") << "{not json";
  EXPECT_THROW(read_run(dir), InputError);
  std::ofstream(dir / "config.json") << R"({"episodes": 25})";
  EXPECT_EQ(read_run(dir).config["episodes"], 25);
  EXPECT_TRUE(read_run(dir).records.problems.empty());
}

}  // namespace
}  // namespace tudp::eval
