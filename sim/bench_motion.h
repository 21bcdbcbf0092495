// The motion benchmark of `tudp-bench bench motion`: seeded random reachable targets, each executed
// from the ready pose through IK, planning and physics.
#pragma once

#include <filesystem>
#include <vector>

#include "sim/action.h"
#include "sim/rng.h"
#include "sim/world.h"

namespace tudp::sim {

// `n` TCP poses (world frame) of random arm configurations that lie in `workspace`, at least
// `min_height_m` above the table top, with the arm collision-free in `world`'s current scene.
std::vector<Pose> random_reachable_targets(const World& world, int n, Seed seed,
                                           const Workspace& workspace = {}, double min_height_m = 0.05);

struct MotionBenchOptions {
  std::filesystem::path urdf;
  int targets = 200;
  Seed seed{2027};
};

struct MotionBenchResult {
  int targets = 0;
  double reach_success = 0;       // fraction reached within 5 mm and 3 degrees
  double ms_per_action = 0;       // median wall time of IK + planning + physics execution
  double plan_ms_per_action = 0;  // median of planning alone (collision model, straight check, RRT)
  double ik_ms_per_action = 0;    // median of IK alone
  double p90_ms_per_action = 0;
  double straight_fraction = 0;       // actions whose straight joint path was collision-free
  double sim_s_per_action = 0;        // mean simulated time per action
  std::vector<std::string> failures;  // "target k: reason"
};

MotionBenchResult bench_motion(const MotionBenchOptions& options);

}  // namespace tudp::sim
