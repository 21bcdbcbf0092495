#include "eval/rollout.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include "eval/observations.h"
#include "eval/policies.h"
#include "eval/video.h"
#include "policy/policy.h"
#include "sim/error.h"
#include "sim/files.h"
#include "sim/progress.h"
#include "sim/renderer.h"
#include "sim/worker_pool.h"
#include "tasks/dataset.h"
#include "tasks/env.h"
#include "tasks/registry.h"

namespace tudp::eval {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;

struct Job {
  std::string task;
  int episode = 0;
  int repeat = 0;
  bool video = false;    // filmed (eval --video)
  std::string expected;  // filming an episode recorded before: its recorded outcome
};

EpisodeRecord blank_record(const EvalOptions& o, const std::string& method, const Job& j) {
  EpisodeRecord r;
  r.run = o.out.filename().string();
  r.method = method;
  r.label = o.label.empty() ? method : o.label;
  r.setting = o.setting;
  r.group = o.group;
  r.params = o.params;
  r.task = j.task;
  r.episode = j.episode;
  r.repeat = j.repeat;
  return r;
}

// one episode of one job in a worker's environment, filmed into `video` when there is one
EpisodeRecord run_episode(const EvalOptions& o, const Job& job, tasks::TaskEnv& env, EvalPolicy& policy,
                          sim::Renderer* renderer, const sim::CameraRig& rig, EpisodeVideo* video) {
  const auto t0 = Clock::now();
  const tasks::Task& task = env.task();
  EpisodeRecord r = blank_record(o, policy.method(), job);
  const Seed seed = tasks::episode_seed(o.base_seed, job.task, o.split, job.episode);
  r.seed = seed;
  r.variation = tasks::episode_variation(seed, task.variations());
  const tasks::EpisodeInfo info = env.reset(r.variation, seed);
  r.instruction = info.instructions.front();
  auto finish = [&](bool success, Failure f) {
    r.success = success;
    r.failure = success ? Failure::kNone : f;
    if (success) r.failure_detail.clear();
    for (const auto& c : env.evaluate().conditions) r.conditions.push_back({c.name, c.met});
    r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (video) video->finish(r.outcome(), success);
    return r;
  };
  auto caption = [&](int step) {
    if (video) {
      video->set_caption(r.instruction, job.task + ", episode " + std::to_string(job.episode) + ", step " +
                                            std::to_string(step) + " / " + std::to_string(o.max_steps));
    }
  };
  caption(0);
  sim::World& world = env.world();
  if (video) video->frame(world);
  if (!info.placed) return finish(false, Failure::kPlanning);
  std::vector<sim::Pose> history = {world.tcp_pose()};
  policy.begin(env, seed, job.repeat);
  std::vector<sim::CameraFrame> frames;
  for (int step = 0; step < o.max_steps; ++step) {
    std::optional<policy::Observation> obs;
    if (renderer) {
      renderer->render(world, rig, frames);
      // every pose so far (the policy keeps the last of them its model was trained with), as the
      // training samples hold them (eval/observations.cpp)
      obs = observation_from_frames(frames, history, world.gripper_opening() > 0.95 * 0.08, r.instruction);
    }
    const std::optional<PolicyAction> next =
        policy.act({env, obs ? &*obs : nullptr,
                    seed_hash(seed, "policy",
                              {static_cast<std::uint64_t>(job.repeat), static_cast<std::uint64_t>(step)}),
                    step});
    if (!next) break;
    caption(step + 1);
    sim::MoveOptions move = next->move;
    if (o.path == PathRule::kLineFirst && !next->scripted_move) move.linear = true;
    const sim::ActionResult res = env.step(next->action, video ? video->hooks() : sim::ExecutionHooks{}, move,
                                           /*stop_on_success=*/true);
    r.actions.push_back(next->recorded.value_or(next->action).to_array());
    r.iterations_used.push_back(next->iterations);
    r.inference_ms.push_back(next->inference_ms);
    std::vector<std::string>& held = r.grasped.emplace_back();
    for (const sim::Attachment& a : world.attachments()) held.push_back(world.part(a.part).name);
    r.steps = step + 1;
    history.push_back(world.tcp_pose());
    if (env.evaluate().success) return finish(true, Failure::kNone);
    r.failure_detail = res.ok() ? std::string() : res.detail;
    // PerAct: an invalid action or a failed plan ends the episode; a physics fault too
    if (res.failure == sim::MotionFailure::kInvalidAction) return finish(false, Failure::kInvalidAction);
    if (res.failure == sim::MotionFailure::kUnreachable || res.failure == sim::MotionFailure::kNoPath) {
      return finish(false, Failure::kPlanning);
    }
    if (res.failure == sim::MotionFailure::kPhysicsFault) return finish(false, Failure::kPhysicsFault);
  }
  if (policy.settles()) {
    // physics settles what the last action set in motion (the scripted expert's tail)
    const int period = env.config().motion.control_period_steps;
    for (int k = 0; k < 240 && !env.evaluate().success; ++k) {
      world.step();
      env.task().update(world, env.scene());
      if (video && (k + 1) % period == 0) video->frame(world);
    }
    if (env.evaluate().success) return finish(true, Failure::kNone);
  }
  return finish(false, Failure::kMaxSteps);
}

PolicySpec policy_spec(const EvalOptions& o) {
  PolicySpec p;
  p.policy = o.policy;
  p.iterations = o.iterations;
  p.early_termination = o.early_termination;
  p.tudp_step = o.tudp_step;
  p.anchor_window = o.anchor_window;
  p.clamp_position = o.clamp_position;
  p.candidates = o.candidates;
  p.ensemble_choice = o.ensemble_choice;
  p.method = o.method;
  return p;
}

fs::path marker_path(const fs::path& out, const Job& j) {
  return out / (".working." + j.task + "." + std::to_string(j.episode) + "." + std::to_string(j.repeat));
}

// what a worker process keeps between its episodes: the robot, the policy and its renderer, a world
// per task
struct WorkerState {
  explicit WorkerState(const EvalOptions& o)
      : robot(std::make_shared<const sim::RobotModel>(sim::RobotModel::from_urdf_file(o.urdf))) {
    policy = make_policy(policy_spec(o));
    if (o.follow_expert) policy = following_the_expert(std::move(policy));
    if (!policy->cameras().empty()) rig = sim::make_camera_rig(policy->cameras(), policy->image_size());
    if (!policy->cameras().empty() || o.video.episodes > 0) renderer = std::make_unique<sim::Renderer>();
  }
  std::shared_ptr<const sim::RobotModel> robot;
  std::unique_ptr<EvalPolicy> policy;
  std::unique_ptr<sim::Renderer> renderer;
  sim::CameraRig rig;
  std::map<std::string, std::unique_ptr<tasks::TaskEnv>> envs;
};

// a job's episode in worker state `w`: its record appended to the run's records, or (`append` false:
// filming an episode recorded before) checked against the recorded outcome
void run_job(const EvalOptions& o, const Job& job, WorkerState& w, bool append) {
  auto& env = w.envs[job.task];
  if (!env) {
    tasks::EnvConfig config;
    config.motion.grasp = o.grasp;
    env = std::make_unique<tasks::TaskEnv>(tasks::find_task(job.task), w.robot, config);
  }
  if (w.renderer) w.renderer->load(env->world());
  std::unique_ptr<EpisodeVideo> video;
  if (job.video) {
    VideoOptions v = o.video;
    v.fps = env->config().control_rate_hz();
    video = std::make_unique<EpisodeVideo>(episode_video_path(o.out, job.task, job.episode), *w.renderer, v);
  }
  // the observation renderer, when the policy has one, has no cameras while filming only
  sim::Renderer* observer = w.policy->cameras().empty() ? nullptr : w.renderer.get();
  const EpisodeRecord r = run_episode(o, job, *env, *w.policy, observer, w.rig, video.get());
  if (append) {
    append_record(o.out / "episodes.jsonl", r);
  } else if (r.outcome() != job.expected) {
    std::fprintf(stderr, "eval: filmed again, %s episode %d ended in %s; its record says %s\n",
                 job.task.c_str(), job.episode, r.outcome().c_str(), job.expected.c_str());
  }
}

int count_lines(const fs::path& file) {
  std::ifstream in(file);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.empty() ? 0 : 1;
  return n;
}

// whether two config values name the same checkpoint by other paths: "sw/train/a/last.ckpt" written by
// a sweep run from one directory, "/abs/sw/train/a/last.ckpt" by its Slurm job run from another
bool same_file(const json& a, const json& b) {
  if (!a.is_string() || !b.is_string()) return false;
  const fs::path pa = a.get<std::string>(), pb = b.get<std::string>();
  std::error_code ec;
  if (fs::exists(pa, ec) && fs::exists(pb, ec) && fs::equivalent(pa, pb, ec)) return true;
  auto ends_with = [](const fs::path& whole, const fs::path& tail) {
    const std::string w = whole.lexically_normal().string(), t = tail.lexically_normal().string();
    return tail.is_relative() && w.size() > t.size() && w.compare(w.size() - t.size(), t.size(), t) == 0 &&
           w[w.size() - t.size() - 1] == '/';
  };
  return ends_with(pa, pb) || ends_with(pb, pa);
}

// the grasp and path rules a run's config.json names: both fingers and joint paths for one written
// before the keys
std::string grasp_of(const json& config) {
  return config.value("grasp", std::string(sim::to_string(sim::GraspRule::kBothFingers)));
}
std::string path_of(const json& config) {
  return config.value("path", std::string(to_string(PathRule::kJoint)));
}

// A run directory holds one configuration: its records mean what its config.json says. More tasks,
// episodes or repeats extend a run (the config written back holds the union of the tasks and the
// larger counts); any other difference (another policy, setting, step limit, seed, ...) is refused
// with the keys named, before anything is written. Keys an older config.json lacks are not compared.
json merged_config(const fs::path& file, json mine) {
  if (!fs::exists(file)) return mine;
  json theirs;
  try {
    std::ifstream in(file);
    theirs = json::parse(in);
  } catch (const json::exception&) {
    throw InputError("run directory '" + file.parent_path().string() +
                     "' has a corrupt config.json; choose another --out or remove it");
  }
  std::string differ;
  // absent means false: a run of the expert's states never mixes with a run of the policy's own
  if (theirs.value("follow_expert", false) != mine.value("follow_expert", false)) {
    differ = std::string("follow_expert (") + (theirs.value("follow_expert", false) ? "true" : "false") +
             " there, " + (mine.value("follow_expert", false) ? "true" : "false") + " now)";
  }
  for (const auto& [key, rule] : {std::pair{"grasp", &grasp_of}, std::pair{"path", &path_of}}) {
    if (rule(theirs) != rule(mine)) {
      differ += std::string(differ.empty() ? "" : ", ") + key + " (" + rule(theirs) + " there, " +
                rule(mine) + " now)";
    }
  }
  for (const auto& [key, value] : mine.items()) {
    if (key == "tasks" || key == "episodes" || key == "repeats" || key == "follow_expert" || key == "grasp" ||
        key == "path" || !theirs.contains(key))
      continue;
    if (theirs[key] != value && !(key == "policy" && same_file(theirs[key], value))) {
      differ += (differ.empty() ? "" : ", ") + key + " (" + theirs[key].dump() + " there, " + value.dump() +
                " now)";
    }
  }
  if (!differ.empty()) {
    throw InputError("run directory '" + file.parent_path().string() +
                     "' holds another evaluation: " + differ + "; choose another --out or remove it");
  }
  if (theirs.contains("tasks") && theirs["tasks"].is_array()) {
    std::vector<std::string> tasks = mine["tasks"].get<std::vector<std::string>>();
    for (const auto& t : theirs["tasks"]) {
      if (t.is_string() && std::find(tasks.begin(), tasks.end(), t.get<std::string>()) == tasks.end()) {
        tasks.push_back(t.get<std::string>());
      }
    }
    mine["tasks"] = tasks;
  }
  for (const char* key : {"episodes", "repeats"}) {
    if (theirs.contains(key) && theirs[key].is_number_integer()) {
      mine[key] = std::max(mine[key].get<int>(), theirs[key].get<int>());
    }
  }
  return mine;
}

// the options and the policy checked before any work; the policy's method. A checkpoint is loaded
// here and let go: workers make their own
std::string checked_method(const EvalOptions& o) {
  if (o.episodes < 1 || o.repeats < 1 || o.max_steps < 1 || o.workers < 1) {
    throw InputError("--episodes, --repeats, --max-steps and --workers must be at least 1");
  }
  check_video_options(o.video);
  for (const auto& t : o.tasks) tasks::find_task(t);
  const std::unique_ptr<EvalPolicy> chosen = make_policy(policy_spec(o));
  const std::vector<std::string> want = setting_cameras(o.setting);
  if (!chosen->cameras().empty() && chosen->cameras() != want) {
    throw InputError("policy '" + o.policy + "' observes " + std::to_string(chosen->cameras().size()) +
                     " camera(s); the " + to_string(o.setting) + " setting gives " +
                     std::to_string(want.size()));
  }
  return chosen->method();
}

// what RUN/config.json says of this evaluation
json run_config(const EvalOptions& o, const std::string& method) {
  json j = {{"policy", o.policy},
            {"method", method},
            {"tasks", o.tasks},
            {"setting", to_string(o.setting)},
            {"episodes", o.episodes},
            {"repeats", o.repeats},
            {"max_steps", o.max_steps},
            {"iterations", o.iterations},
            {"early_termination", o.early_termination},
            {"base_seed", o.base_seed.value},
            {"split", tasks::to_string(o.split)},
            {"label", o.label},
            {"group", group_field(o.group)},
            {"params", o.params},
            // PROTOCOL.md: an unreachable target or a failed plan ends the episode (PerAct)
            {"failed_step", "ends the episode"},
            {"grasp", sim::to_string(o.grasp)},
            {"path", to_string(o.path)}};
  // only when set, so that the config.json of every other run keeps its bytes
  if (o.follow_expert) j["follow_expert"] = true;
  if (o.tudp_step) j["tudp_step"] = policy::to_string(*o.tudp_step);
  if (o.anchor_window) j["anchor_window"] = *o.anchor_window;
  if (o.clamp_position) j["clamp_position"] = *o.clamp_position;
  if (o.candidates > 1) j["candidates"] = o.candidates;
  if (o.ensemble_choice != policy::EnsembleChoice::kMedoid)
    j["ensemble_choice"] = policy::to_string(o.ensemble_choice);
  return j;
}

// whether `eval --video` films this job's episode: the first K of each task, repeat 0
bool filmed(const EvalOptions& o, const Job& j) {
  return j.episode < o.video.episodes && j.repeat == 0;
}

struct Pending {
  std::vector<Job> record;  // episodes not yet recorded (filmed where filmed())
  int recorded_before = 0;
};

std::map<RecordKey, EpisodeRecord> read_done(const fs::path& records, bool report_problems) {
  std::map<RecordKey, EpisodeRecord> done;
  if (!fs::exists(records)) return done;
  RecordFile f = read_records(records);
  if (report_problems)
    for (const auto& p : f.problems)
      std::fprintf(stderr, "eval: skipping a corrupt record: %s\n", p.str().c_str());
  for (auto& r : f.records) {
    const RecordKey key = record_key(r);
    done.emplace(key, std::move(r));
  }
  return done;
}

// the jobs not yet recorded (resume: a corrupt line is reported and its episode rerun)
Pending pending_jobs(const EvalOptions& o, const std::string& method, const fs::path& records) {
  const std::map<RecordKey, EpisodeRecord> done = read_done(records, true);
  Pending p;
  for (const auto& t : o.tasks) {
    for (int k = 0; k < o.episodes; ++k) {
      for (int rep = 0; rep < o.repeats; ++rep) {
        Job j{t, k, rep, false, {}};
        j.video = filmed(o, j);
        if (done.count(record_key(blank_record(o, method, j)))) {
          ++p.recorded_before;
        } else {
          p.record.push_back(j);
        }
      }
    }
  }
  return p;
}

// Once every episode is recorded, the episodes to film again: of each task, those of the first K
// without a video (recorded before this --video), and, where the first K hold no success (or no
// failure) and a later episode does, the first such episode
std::vector<Job> film_jobs(const EvalOptions& o, const std::string& method, const fs::path& records) {
  std::vector<Job> film;
  if (o.video.episodes == 0) return film;
  const std::map<RecordKey, EpisodeRecord> done = read_done(records, false);
  for (const auto& t : o.tasks) {
    bool filmed_success = false, filmed_failure = false;
    std::optional<Job> first_success, first_failure;
    for (int k = 0; k < o.episodes; ++k) {
      Job j{t, k, 0, true, {}};
      const auto it = done.find(record_key(blank_record(o, method, j)));
      if (it == done.end()) continue;
      j.expected = it->second.outcome();
      const bool success = it->second.success;
      if (filmed(o, j)) {
        (success ? filmed_success : filmed_failure) = true;
        if (!fs::exists(episode_video_path(o.out, t, k))) film.push_back(j);
      } else if (success && !first_success) {
        first_success = j;
      } else if (!success && !first_failure) {
        first_failure = j;
      }
    }
    if (!filmed_success && first_success && !fs::exists(episode_video_path(o.out, t, first_success->episode)))
      film.push_back(*first_success);
    if (!filmed_failure && first_failure && !fs::exists(episode_video_path(o.out, t, first_failure->episode)))
      film.push_back(*first_failure);
  }
  return film;
}

// the jobs through the worker pool, each record appended as its episode ends (`append`), or each
// episode filmed again for its missing video
void run_pool(const EvalOptions& o, const std::string& method, const std::vector<Job>& jobs, bool append,
              const fs::path& records, Progress& progress) {
  std::unique_ptr<WorkerState> state;  // made in each worker process on its first episode
  auto video_done = [&](const Job& j) { return fs::exists(episode_video_path(o.out, j.task, j.episode)); };
  WorkerPool pool;
  pool.workers = o.workers;
  pool.name = "eval";
  pool.marker = [&](size_t i) { return marker_path(o.out, jobs[i]); };
  pool.run = [&](size_t i) {
    if (!state) state = std::make_unique<WorkerState>(o);
    run_job(o, jobs[i], *state, append);
  };
  pool.unfinished = [&](const std::vector<size_t>& round) {
    std::set<RecordKey> now;
    if (append)
      for (const auto& r : read_records(records).records) now.insert(record_key(r));
    std::vector<size_t> left;
    for (size_t i : round) {
      const bool done =
          append ? now.count(record_key(blank_record(o, method, jobs[i]))) > 0 : video_done(jobs[i]);
      if (!done) left.push_back(i);
    }
    return left;
  };
  pool.crashed = [&](size_t i) {
    if (!append) {  // its record stands; only the video is lost
      std::fprintf(stderr, "eval: the worker filming %s episode %d crashed; no video\n", jobs[i].task.c_str(),
                   jobs[i].episode);
      return;
    }
    // a crashed worker's episode is a physics fault
    EpisodeRecord r = blank_record(o, method, jobs[i]);
    r.failure = Failure::kPhysicsFault;
    r.seed = tasks::episode_seed(o.base_seed, jobs[i].task, o.split, jobs[i].episode);
    append_record(records, r);
  };
  pool.poll = [&] {
    if (!progress.due()) return;
    if (append) {
      progress.update(count_lines(records));
    } else {
      progress.update(static_cast<int>(std::count_if(jobs.begin(), jobs.end(), video_done)));
    }
  };
  run_jobs(pool, jobs.size());
}

}  // namespace

std::vector<std::string> setting_cameras(Setting setting) {
  if (setting == Setting::kSingle) return {"front"};
  return sim::default_camera_names();
}

EvalSummary run_evaluation(const EvalOptions& o) {
  const std::string method = checked_method(o);
  const json cfg = merged_config(o.out / "config.json", run_config(o, method));
  create_output_directory(o.out, "run directory (--out)");
  const fs::path records = o.out / "episodes.jsonl";
  EvalSummary s;
  const Pending pending = pending_jobs(o, method, records);
  const std::vector<Job>& jobs = pending.record;
  s.recorded_before = pending.recorded_before;
  write_file_atomic(o.out / "config.json", cfg.dump(2) + "\n");
  const auto t0 = Clock::now();
  const int total = static_cast<int>(jobs.size()) + s.recorded_before;
  Progress progress("eval", "episodes", total, s.recorded_before, progress_options(o.progress));
  run_pool(o, method, jobs, /*append=*/true, records, progress);
  progress.update(count_lines(records));
  progress.finish();
  const std::vector<Job> film = film_jobs(o, method, records);
  if (!film.empty()) {
    Progress filming("eval", "videos", static_cast<int>(film.size()), 0, progress_options(o.progress));
    run_pool(o, method, film, /*append=*/false, records, filming);
    filming.update(static_cast<int>(film.size()));
    filming.finish();
  }
  std::set<RecordKey> recorded_now;
  for (const Job& j : jobs) recorded_now.insert(record_key(blank_record(o, method, j)));
  for (const auto& r : read_records(records).records) {
    ++s.episodes;
    s.successes += r.success ? 1 : 0;
    if (recorded_now.count(record_key(r))) s.steps += r.steps;
  }
  s.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  s.episodes_per_min = s.wall_s > 0 ? 60.0 * static_cast<double>(jobs.size()) / s.wall_s : 0.0;
  s.steps_per_min = s.wall_s > 0 ? 60.0 * static_cast<double>(s.steps) / s.wall_s : 0.0;
  return s;
}

std::optional<EvalSummary> copy_evaluation(const EvalOptions& o, const fs::path& from) {
  const std::string method = checked_method(o);
  const fs::path records = o.out / "episodes.jsonl";
  if (fs::exists(records) && fs::file_size(records) > 0)
    throw InputError("run directory '" + o.out.string() +
                     "' already holds records; they are not overwritten");
  json theirs;
  {
    std::ifstream in(from / "config.json");
    if (!in) return std::nullopt;
    theirs = json::parse(in, nullptr, false);
  }
  const json mine = run_config(o, method);
  for (const char* key : {"method", "setting", "max_steps", "base_seed", "split", "failed_step"}) {
    if (!theirs.is_object() || theirs.value(key, json()) != mine[key])
      throw InputError("evaluation '" + from.string() + "' is another evaluation than " + o.out.string() +
                       " asks for (" + key + ")");
  }
  for (const auto& [key, rule] : {std::pair{"grasp", &grasp_of}, std::pair{"path", &path_of}}) {
    if (!theirs.is_object() || rule(theirs) != rule(mine))
      throw InputError("evaluation '" + from.string() + "' is another evaluation than " + o.out.string() +
                       " asks for (" + key + ")");
  }
  if (theirs.value("policy", json()) != mine["policy"] &&
      !same_file(theirs.value("policy", json()), mine["policy"]))
    throw InputError("evaluation '" + from.string() + "' rolled out another policy than " + o.out.string());
  if (!fs::exists(from / "episodes.jsonl")) return std::nullopt;
  const RecordFile source = read_records(from / "episodes.jsonl");
  const std::set<std::string> wanted(o.tasks.begin(), o.tasks.end());
  std::set<std::tuple<std::string, int, int>> have;
  std::string text;
  EvalSummary s;
  for (EpisodeRecord r : source.records) {
    if (!wanted.count(r.task) || r.episode >= o.episodes || r.repeat >= o.repeats) continue;
    if (!have.insert({r.task, r.episode, r.repeat}).second) continue;  // a rerun's second record
    r.run = o.out.filename().string();
    r.label = o.label;
    r.group = o.group;
    r.params = o.params;
    text += json(r).dump() + "\n";
    ++s.episodes;
    s.successes += r.success ? 1 : 0;
  }
  if (have.size() != wanted.size() * static_cast<size_t>(o.episodes) * static_cast<size_t>(o.repeats))
    return std::nullopt;  // not finished
  create_output_directory(o.out, "run directory (--out)");
  write_file_atomic(o.out / "config.json", merged_config(o.out / "config.json", mine).dump(2) + "\n");
  write_file_atomic(records, text);
  return s;
}

}  // namespace tudp::eval
