// Joint-space path planning for one arm motion: the straight segment when it is collision-free,
// else OMPL's RRT-Connect followed by path simplification. Deterministic: the planner, its state
// sampler and the simplifier draw from generators seeded by PlannerOptions::seed, and planning stops
// after a fixed number of iterations (never a wall-clock limit), so the same inputs give the same path.
#pragma once

#include <string>
#include <vector>

#include "sim/collision.h"
#include "sim/rng.h"

namespace tudp::sim {

struct PlannerOptions {
  double resolution_rad = 0.02;  // collision checks along a segment, at most this far apart per joint
  int max_iterations = 4000;     // RRT-Connect iterations before giving up
  double range_rad = 0.6;        // RRT-Connect's largest step
  int simplify_passes = 2;
  int smooth_passes = 3;  // B-spline smoothing of a planned path (validity kept)
  Seed seed{0x5EED0F0AA7};
};

struct PlanResult {
  bool ok = false;
  std::vector<VecX> path;  // start ... goal
  bool straight = false;   // the direct segment was free
  // a planned path, smoothed and densely sampled: it is meant to be followed without stopping at
  // its points (JointTrajectory::continuous)
  bool dense = false;
  std::string detail;  // why not, when !ok
  long checks = 0;     // configurations checked
};

// A collision-free path from start to goal at the given finger opening. `checker` may be null: then
// the straight segment is returned unchecked (ignore_collisions).
PlanResult plan_path(const CollisionChecker* checker, const Chain& chain, const VecX& start, const VecX& goal,
                     double opening, const PlannerOptions& options = {});

}  // namespace tudp::sim
