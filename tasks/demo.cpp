#include "tasks/demo.h"

#include <cmath>
#include <cstdlib>

namespace tudp::tasks {
namespace {

// one try: the episode reset, every waypoint, the tail; the demo with success filled in
Demo run_once(TaskEnv& env, int variation, Seed seed, const DemoOptions& options, std::string* failure) {
  Demo d;
  d.episode = env.reset(variation, seed);
  if (!d.episode.placed) {
    *failure = "no valid placement: " + d.episode.placement_problem;
    return d;
  }
  sim::World& world = env.world();
  sim::FrameRecorder recorder;
  auto record = [&](const sim::World& w) {
    const size_t before = recorder.frames().size();
    recorder.record(w);
    if (recorder.frames().size() > before) d.states.push_back(w.save_state());
  };
  record(world);
  sim::ExecutionHooks hooks;
  hooks.on_control_step = record;
  const std::vector<Waypoint> waypoints = env.task().waypoints(world, env.scene());
  Rng perturb(options.perturb_draw == 0
                  ? seed_hash(seed, "perturb")
                  : seed_hash(seed, "perturb", {static_cast<std::uint64_t>(options.perturb_draw)}));
  bool open = recorder.frames().back().gripper_open;
  for (size_t i = 0; i < waypoints.size(); ++i) {
    const Waypoint& w = waypoints[i];
    Pose X = w.refine ? w.refine(world) : w.X_WT;
    sim::Vec3 offset = sim::Vec3::Zero();
    if (options.perturb_m > 0 && w.gripper_open == open && i + 1 < waypoints.size() &&
        waypoints[i + 1].gripper_open != w.gripper_open) {
      for (int k = 0; k < 3; ++k) offset[k] = perturb.uniform(-options.perturb_m, options.perturb_m);
      X.translation() += offset;
    }
    open = w.gripper_open;
    const sim::Action a = sim::Action::from_pose(X, w.gripper_open, w.ignore_collisions);
    sim::MoveOptions move;
    move.linear = w.linear;
    const sim::ActionResult r = env.step(a, hooks, move, /*stop_on_success=*/false);
    if (!r.ok()) {
      *failure = "waypoint '" + w.name + "': " + sim::to_string(r.failure) + " " + r.detail;
      return d;
    }
    d.waypoint_names.push_back(w.name);
    d.waypoint_ignore_collisions.push_back(w.ignore_collisions);
    d.waypoint_offsets.push_back(offset);
    d.boundaries.push_back(static_cast<int>(recorder.frames().size()) - 1);
  }
  d.success = env.evaluate();
  if (!d.success.success) {
    // a little more physics: things may still be settling into place
    const int tail = static_cast<int>(std::ceil(options.tail_s / world.physics_config().time_step_s));
    for (int k = 0; k < tail && !d.success.success; ++k) {
      if (!world.step().ok) break;
      env.task().update(world, env.scene());
      d.success = env.evaluate();
    }
  }
  if (!d.success.success) {
    std::string unmet;
    for (const Condition& c : d.success.conditions) {
      if (!c.met) unmet += (unmet.empty() ? "" : ", ") + c.name;
    }
    *failure = "not solved after the last waypoint (unmet: " + unmet + ")";
  }
  d.frames = std::move(recorder.frames());
  return d;
}

}  // namespace

Seed demo_try_seed(Seed episode_seed, int t) {
  return t == 0 ? episode_seed : seed_hash(episode_seed, "retry", {static_cast<std::uint64_t>(t)});
}

bool Demo::keyframes_match_boundaries() const {
  if (keyframes.size() != boundaries.size()) return false;
  for (size_t i = 0; i < keyframes.size(); ++i) {
    if (std::abs(keyframes[i] - boundaries[i]) > 1) return false;
  }
  return true;
}

std::optional<Demo> record_demo(TaskEnv& env, int variation, Seed seed, const DemoOptions& options,
                                std::vector<std::string>* failures) {
  std::vector<std::string> why;
  for (int t = 0; t < options.max_tries; ++t) {
    std::string failure;
    Demo d = run_once(env, variation, demo_try_seed(seed, t), options, &failure);
    if (!failure.empty()) {
      why.push_back("try " + std::to_string(t + 1) + ": " + failure);
      continue;
    }
    d.tries = t + 1;
    d.failures = why;
    const std::vector<int> ends = d.boundaries;  // one per waypoint
    drop_adjacent_last(d.boundaries);
    d.keyframes = discover_keyframes(d.frames);
    // each keyframe's action: the TCP pose there, its gripper state, and the flag of the waypoint
    // that led to it (the first waypoint ending at or after it, within a frame)
    for (int k : d.keyframes) {
      size_t w = 0;
      while (w + 1 < ends.size() && ends[w] + 1 < k) ++w;
      const sim::RobotFrame& f = d.frames[static_cast<size_t>(k)];
      sim::Action a = sim::Action::from_pose(f.X_WT, f.gripper_open, d.waypoint_ignore_collisions[w]);
      // the keyframe where a perturbed waypoint ended (not one PerAct's rule found on the way there)
      if (options.perturb_label == PerturbLabel::kIntended && std::abs(k - ends[w]) <= 1)
        a.position -= d.waypoint_offsets[w];
      d.keyframe_actions.push_back(a);
    }
    if (failures) *failures = why;
    return d;
  }
  if (failures) *failures = why;
  return std::nullopt;
}

}  // namespace tudp::tasks
