// Episode records: one JSON object per evaluated episode, one line each in RUN/episodes.jsonl.
//
// A run directory holds
//   RUN/episodes.jsonl   one record per line, appended and flushed as each episode ends
//   RUN/config.json      the resolved config of the run (whatever the producer resolved; report copies it)
// and every table of `tudp-bench report` is derived from these two files alone.
//
// Call order: the producer (`eval`) builds an EpisodeRecord per finished episode and calls
// append_record(); before it starts it may read_records() the file and skip every record_key() already
// there. The readers (`report`, `compare`) call read_run() per directory and look at `problems` as
// well as `records`: a corrupt line is never silently counted.
//
// The record as JSON (every key is written; `group` and `params` may be absent when read):
//   run              string   the run's name (usually the run directory's name)
//   method           string   the policy's name (eval/policies.h): "tudp", "ddpm", "oracle", "random", ...
//   label            string   the row's display name ("TUDP", "TUDP w/o velocity limit", "DDPM K=10")
//   setting          string   "multi" (four cameras) or "single" (the front camera)
//   group            string   ablation family: "components", "radius", "variance", "iterations", or
//                             "" for the main table (written so; "main" and absent read as it too)
//   params           object   the ablation switches and values, e.g. {"action_wise": true,
//                             "velocity_limit": true, "early_termination": true, "radius": 0.1,
//                             "sigma": 0.5, "iterations": 5}
//   task             string   the task's registered name
//   variation        int      >= 0
//   episode          int      >= 0, the index of the test episode within the task
//   repeat           int      >= 0, the evaluation repeat (a different policy-noise seed)
//   seed             uint64   the episode's seed
//   instruction      string
//   success          bool     the task's condition held after some step
//   conditions       array    [{"name": string, "met": bool}], the task's named sub-conditions at the end
//   steps            int      keyframe steps used, >= 0
//   failure          string   "none" exactly when success; else "planning", "invalid_action", "timeout",
//                             "physics_fault" or "max_steps"
//   actions          array    one [x, y, z, qx, qy, qz, qw, open, ignore_collisions] per step (m, world
//                             frame, quaternion xyzw); `steps` entries
//   iterations_used  array    denoising iterations actually used per step (int); `steps` entries
//   inference_ms     array    policy inference time per step (ms); `steps` entries
//   wall_s           number   the episode's wall time (s), >= 0
//   failure_detail   string   optional, only on failures: what ended the episode, e.g. "action position
//                             x = 0.74 m is above the workspace's x bound 0.7 (...)"
#pragma once

#include <array>
#include <compare>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/names.h"
#include "sim/rng.h"

namespace tudp::eval {

// Why an unsuccessful episode ended. kNone belongs to successful episodes only.
enum class Failure { kNone, kPlanning, kInvalidAction, kTimeout, kPhysicsFault, kMaxSteps };
inline constexpr NameTable<Failure, 6> kFailureNames = {{{Failure::kNone, "none"},
                                                         {Failure::kPlanning, "planning"},
                                                         {Failure::kInvalidAction, "invalid_action"},
                                                         {Failure::kTimeout, "timeout"},
                                                         {Failure::kPhysicsFault, "physics_fault"},
                                                         {Failure::kMaxSteps, "max_steps"}}};
inline const char* to_string(Failure f) {
  return name_in(kFailureNames, f);
}
// InputError "failure 'x': expected one of none, planning, ..."
inline Failure parse_failure(const std::string& name) {
  return parse_name(kFailureNames, name, "failure");
}

// The settings of PROTOCOL.md: four cameras ("multi") or the front camera alone ("single").
enum class Setting { kMulti, kSingle };
inline constexpr NameTable<Setting, 2> kSettingNames = {
    {{Setting::kMulti, "multi"}, {Setting::kSingle, "single"}}};
inline const char* to_string(Setting s) {
  return name_in(kSettingNames, s);
}
// InputError "setting 'x': expected one of multi, single"
inline Setting parse_setting(const std::string& name) {
  return parse_name(kSettingNames, name, "setting");
}
// what tables and pages call it: "multi-view" or "single-view"
inline std::string view_name(Setting s) {
  return std::string(to_string(s)) + "-view";
}
// The table families of a report, in the order their tables come: the main table and the four
// ablations of the paper (TUDP.md)
enum class Group { kMain, kComponents, kRadius, kVariance, kIterations };
inline constexpr NameTable<Group, 5> kGroupNames = {{{Group::kMain, "main"},
                                                     {Group::kComponents, "components"},
                                                     {Group::kRadius, "radius"},
                                                     {Group::kVariance, "variance"},
                                                     {Group::kIterations, "iterations"}}};
inline const char* to_string(Group g) {
  return name_in(kGroupNames, g);
}
// InputError "group 'x': expected one of main, components, radius, variance, iterations"
inline Group parse_group(const std::string& name) {
  return parse_name(kGroupNames, name, "group");
}
// a group as records and run configs write it: "" for the main table (sweeps always wrote that),
// else its name
inline const char* group_field(Group g) {
  return g == Group::kMain ? "" : to_string(g);
}
// "multi/main": a table's (or a row's) setting and group in messages. Appended piece by piece:
// GCC 12 warns, falsely, with -Wrestrict on "/" + std::string here
inline std::string table_name(Setting s, Group g) {
  std::string name = to_string(s);
  name += '/';
  name += to_string(g);
  return name;
}

struct ConditionRecord {
  std::string name;
  bool met = false;
};

struct EpisodeRecord {
  std::string run;
  std::string method;  // the policy's name (eval/policies.h): tudp, ddpm, oracle, random, ...
  std::string label;   // the row's display name
  Setting setting = Setting::kMulti;
  Group group = Group::kMain;
  nlohmann::json params = nlohmann::json::object();
  std::string task;
  int variation = 0;
  int episode = 0;
  int repeat = 0;
  Seed seed;
  std::string instruction;
  bool success = false;
  std::vector<ConditionRecord> conditions;
  int steps = 0;
  Failure failure = Failure::kNone;
  std::vector<std::array<double, 9>> actions;  // per step, [x y z qx qy qz qw open ignore_collisions]
  std::vector<int> iterations_used;            // per step
  std::vector<double> inference_ms;            // per step, ms
  // per step, the parts held by the hand when the step ended (attached by a close, sim/world.h), by
  // name: whether a grasp took hold. Records written before this field read as none known (empty)
  std::vector<std::vector<std::string>> grasped;
  double wall_s = 0;           // s
  std::string failure_detail;  // the motion layer's reason, for a failure ("" if none)

  // "success" or the failure's name (what a video's last second and the report's video list say)
  std::string outcome() const;
  // whether the record says what the hand held (`grasped`: one entry per step, which records written
  // before the field lack)
  bool says_what_was_held() const { return !grasped.empty() || steps == 0; }
};

// The JSON adapter. from_json throws InputError naming the key and what was expected for a missing
// key, a wrong type or a value outside the schema above (an unknown failure, method or setting, a
// per-step array whose length is not `steps`, success with a failure or a failure without one).
void to_json(nlohmann::json& j, const EpisodeRecord& r);
void from_json(const nlohmann::json& j, EpisodeRecord& r);

// What identifies an episode of a run, for resume-skipping and for de-duplicating merged runs. Beside
// (run, task, episode, repeat, label) it holds the setting, the group and the params: one run may
// evaluate the same label in both settings, the full TUDP in the main table and in an ablation
// family, or (against the advice above) one label at several iteration counts.
struct RecordKey {
  std::string run;
  Setting setting = Setting::kMulti;
  Group group = Group::kMain;
  std::string label;
  std::string params;  // params as compact JSON (keys sorted)
  std::string task;
  int episode = 0;
  int repeat = 0;
  auto operator<=>(const RecordKey&) const = default;
};
RecordKey record_key(const EpisodeRecord& r);

// Appends `r` as one line to `file` (created if absent) with a single write, so a killed writer loses
// at most the episode in flight and concurrent appenders never interleave within a line. A file whose
// last line was cut short by a killed writer first gets a newline, so that line stays one corrupt line
// instead of swallowing this record. InputError when the file cannot be opened or written.
void append_record(const std::filesystem::path& file, const EpisodeRecord& r);

// A line of a record file that could not be used, or a whole file (line 0).
struct RecordProblem {
  std::filesystem::path file;
  int line = 0;  // 1-based; 0 = the file as a whole
  std::string what;
  std::string str() const;  // "FILE:LINE: WHAT"
};

struct RecordFile {
  std::vector<EpisodeRecord> records;
  std::vector<int> lines;               // the 1-based line of each record
  std::vector<RecordProblem> problems;  // corrupt lines, skipped
};

// Reads a JSON Lines record file. Blank lines are ignored; a line that is not JSON or not a valid
// record is skipped and reported in `problems` with its line number. InputError when the file cannot
// be opened.
RecordFile read_records(const std::filesystem::path& file);

struct Run {
  std::filesystem::path dir;
  nlohmann::json config;  // RUN/config.json, null when the file is absent (then a problem says so)
  RecordFile records;
};

// Reads RUN/episodes.jsonl and RUN/config.json. InputError when `dir` is not a directory, has no
// episodes.jsonl or holds a config.json that is not a JSON object.
Run read_run(const std::filesystem::path& dir);

}  // namespace tudp::eval
