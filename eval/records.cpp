#include "eval/records.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "eval/policies.h"
#include "sim/error.h"

namespace tudp::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const json& need(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end()) throw InputError(std::string("missing key '") + key + "'");
  return *it;
}

std::string need_string(const json& j, const char* key) {
  const json& v = need(j, key);
  if (!v.is_string()) throw InputError(std::string("'") + key + "': expected a string, got " + v.dump());
  return v.get<std::string>();
}

bool need_bool(const json& j, const char* key) {
  const json& v = need(j, key);
  if (!v.is_boolean())
    throw InputError(std::string("'") + key + "': expected true or false, got " + v.dump());
  return v.get<bool>();
}

int count_value(const json& v, const std::string& what) {
  if (!v.is_number_integer() || v.get<std::int64_t>() < 0 || v.get<std::int64_t>() > INT32_MAX)
    throw InputError(what + ": expected an integer >= 0, got " + v.dump());
  return v.get<int>();
}

int need_count(const json& j, const char* key) {
  return count_value(need(j, key), std::string("'") + key + "'");
}

double need_number(const json& v, const std::string& what) {
  if (!v.is_number()) throw InputError(what + ": expected a number, got " + v.dump());
  return v.get<double>();
}

const json& need_array(const json& j, const char* key, int steps) {
  const json& v = need(j, key);
  if (!v.is_array()) throw InputError(std::string("'") + key + "': expected an array, got " + v.dump());
  if (steps >= 0 && static_cast<int>(v.size()) != steps)
    throw InputError(std::string("'") + key + "': expected one entry per step (" + std::to_string(steps) +
                     "), got " + std::to_string(v.size()));
  return v;
}

std::string errno_text() {
  return std::strerror(errno);
}

}  // namespace

std::string EpisodeRecord::outcome() const {
  return success ? "success" : to_string(failure);
}

void to_json(json& j, const EpisodeRecord& r) {
  json conditions = json::array();
  for (const auto& c : r.conditions) conditions.push_back({{"name", c.name}, {"met", c.met}});
  json actions = json::array();
  for (const auto& a : r.actions) {
    json numbers = json::array();
    for (double v : a) numbers.push_back(v);
    actions.push_back(std::move(numbers));
  }
  j = {{"run", r.run},
       {"method", r.method},
       {"label", r.label},
       {"setting", to_string(r.setting)},
       {"group", group_field(r.group)},
       {"params", r.params},
       {"task", r.task},
       {"variation", r.variation},
       {"episode", r.episode},
       {"repeat", r.repeat},
       {"seed", r.seed.value},
       {"instruction", r.instruction},
       {"success", r.success},
       {"conditions", conditions},
       {"steps", r.steps},
       {"failure", to_string(r.failure)},
       {"actions", actions},
       {"iterations_used", r.iterations_used},
       {"inference_ms", r.inference_ms},
       {"wall_s", r.wall_s}};
  if (!r.failure_detail.empty()) j["failure_detail"] = r.failure_detail;
  if (r.says_what_was_held()) j["grasped"] = r.grasped;
}

void from_json(const json& j, EpisodeRecord& r) {
  if (!j.is_object()) throw InputError("expected a JSON object, got " + j.dump());
  r.run = need_string(j, "run");
  r.method = need_string(j, "method");
  if (!valid_method_name(r.method)) {
    throw InputError("method '" + r.method + "': expected a policy's name (" + kMethodNameRule + ")");
  }
  r.label = need_string(j, "label");
  if (r.label.empty()) throw InputError("'label': expected a non-empty display name");
  r.setting = parse_setting(need_string(j, "setting"));
  const std::string group = j.contains("group") && !j["group"].is_null() ? need_string(j, "group") : "";
  r.group = group.empty() ? Group::kMain : parse_group(group);
  r.params = j.contains("params") && !j["params"].is_null() ? need(j, "params") : json::object();
  if (!r.params.is_object()) throw InputError("'params': expected an object, got " + r.params.dump());
  r.task = need_string(j, "task");
  if (r.task.empty()) throw InputError("'task': expected a task name");
  r.variation = need_count(j, "variation");
  r.episode = need_count(j, "episode");
  r.repeat = need_count(j, "repeat");
  const json& seed = need(j, "seed");
  if (!seed.is_number_integer() || (!seed.is_number_unsigned() && seed.get<std::int64_t>() < 0))
    throw InputError("'seed': expected an unsigned 64-bit integer, got " + seed.dump());
  r.seed = Seed{seed.get<std::uint64_t>()};
  r.instruction = need_string(j, "instruction");
  r.success = need_bool(j, "success");
  r.conditions.clear();
  for (const json& c : need_array(j, "conditions", -1)) {
    if (!c.is_object())
      throw InputError("'conditions': expected {\"name\", \"met\"} objects, got " + c.dump());
    r.conditions.push_back({need_string(c, "name"), need_bool(c, "met")});
  }
  r.steps = need_count(j, "steps");
  r.failure = parse_failure(need_string(j, "failure"));
  if (r.success != (r.failure == Failure::kNone))
    throw InputError(std::string("'failure' ") + to_string(r.failure) + " with success " +
                     (r.success ? "true" : "false") + ": expected \"none\" exactly for successful episodes");
  r.actions.clear();
  for (const json& a : need_array(j, "actions", r.steps)) {
    if (!a.is_array() || a.size() != 9)
      throw InputError(
          "'actions': expected arrays of 9 numbers [x y z qx qy qz qw open ignore_collisions], got " +
          a.dump());
    std::array<double, 9> v{};
    for (std::size_t i = 0; i < 9; ++i) v[i] = need_number(a[i], "'actions'");
    r.actions.push_back(v);
  }
  r.iterations_used.clear();
  for (const json& n : need_array(j, "iterations_used", r.steps))
    r.iterations_used.push_back(count_value(n, "'iterations_used'"));
  r.inference_ms.clear();
  for (const json& t : need_array(j, "inference_ms", r.steps))
    r.inference_ms.push_back(need_number(t, "'inference_ms'"));
  r.grasped.clear();
  if (j.contains("grasped")) {
    for (const json& held : need_array(j, "grasped", r.steps)) {
      if (!held.is_array())
        throw InputError("'grasped': expected one array of part names per step, got " + held.dump());
      std::vector<std::string> names;
      for (const json& n : held) {
        if (!n.is_string() || n.get<std::string>().empty())
          throw InputError("'grasped': expected part names, got " + n.dump());
        names.push_back(n.get<std::string>());
      }
      r.grasped.push_back(std::move(names));
    }
  }
  r.wall_s = need_number(need(j, "wall_s"), "'wall_s'");
  if (r.wall_s < 0) throw InputError("'wall_s': expected seconds >= 0, got " + std::to_string(r.wall_s));
  r.failure_detail = j.contains("failure_detail") ? need_string(j, "failure_detail") : "";
  if (!r.failure_detail.empty() && r.success)
    throw InputError("'failure_detail' on a successful episode: expected it only with a failure");
}

RecordKey record_key(const EpisodeRecord& r) {
  return {r.run, r.setting, r.group, r.label, r.params.dump(), r.task, r.episode, r.repeat};
}

void append_record(const fs::path& file, const EpisodeRecord& r) {
  std::string line = json(r).dump() + "\n";
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError("cannot open record file '" + file.string() + "' for appending: " + errno_text());
  // one writer at a time (eval's workers append to one file): without the lock a worker could read
  // another's line half-written and take it for one cut short
  while (::flock(fd, LOCK_EX) != 0 && errno == EINTR) {
  }
  // a line cut short by a killed writer is closed first, so it stays one corrupt line
  struct stat st {};
  char last = '\n';
  if (::fstat(fd, &st) == 0 && st.st_size > 0 && ::pread(fd, &last, 1, st.st_size - 1) == 1 && last != '\n')
    line.insert(line.begin(), '\n');
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = errno_text();
      ::close(fd);
      throw InputError("cannot append to record file '" + file.string() + "': " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
}

std::string RecordProblem::str() const {
  return line > 0 ? file.string() + ":" + std::to_string(line) + ": " + what : file.string() + ": " + what;
}

RecordFile read_records(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError("cannot read record file '" + file.string() + "': " + errno_text());
  RecordFile out;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (std::all_of(text.begin(), text.end(),
                    [](char c) { return std::isspace(static_cast<unsigned char>(c)); }))
      continue;
    try {
      out.records.push_back(json::parse(text).get<EpisodeRecord>());
      out.lines.push_back(line);
    } catch (const json::exception& e) {
      out.problems.push_back({file, line, std::string("not JSON (") + e.what() + "); line skipped"});
    } catch (const InputError& e) {
      out.problems.push_back({file, line, std::string("not a valid record: ") + e.what() + "; line skipped"});
    }
  }
  return out;
}

Run read_run(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError("run '" + dir.string() + "': expected a run directory");
  const fs::path records = dir / "episodes.jsonl";
  if (!fs::is_regular_file(records))
    throw InputError("run '" + dir.string() + "': expected its records in '" + records.string() + "'");
  Run run;
  run.dir = dir;
  run.records = read_records(records);
  const fs::path config = dir / "config.json";
  if (std::ifstream f(config); f) {
    try {
      run.config = json::parse(f);
    } catch (const json::parse_error& e) {
      throw InputError("run config '" + config.string() + "': expected a JSON object (" + e.what() + ")");
    }
    if (!run.config.is_object())
      throw InputError("run config '" + config.string() + "': expected a JSON object, got " +
                       run.config.type_name());
  } else {
    run.records.problems.push_back({config, 0, "missing: the report has no resolved config for this run"});
  }
  return run;
}

}  // namespace tudp::eval
