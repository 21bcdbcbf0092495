// Inverse kinematics of a Chain's tip pose: damped least squares (Levenberg-Marquardt with an
// error-dependent damping, after Sugihara 2011), a null-space pull toward a rest posture, and the
// joint limits enforced by clamping. Restarts from deterministic seeds: first the given start, then
// the rest posture, then configurations drawn from Rng(options.seed). The same inputs always give the
// same answer; no global state is used.
#pragma once

#include <vector>

#include "sim/kinematics.h"
#include "sim/rng.h"

namespace tudp::sim {

struct IkOptions {
  int max_iterations = 100;          // per start
  int restarts = 12;                 // random starts after q_start and the rest posture
  double position_tolerance = 1e-4;  // m
  double rotation_tolerance = 1e-3;  // rad
  double rotation_weight = 0.3;      // m per rad in the error norm
  double damping = 1e-3;             // the constant part of the LM damping
  double max_step = 0.4;             // rad (or m): the largest joint change per iteration
  double nullspace_gain = 0.05;      // pull toward `rest` within the null space, per iteration
  VecX rest;                         // the rest posture; empty = the middle of the limits
  bool pick_nearest = false;         // run every start and keep the success nearest q_start
  Seed seed{0x1C0FFEE};
};

struct IkResult {
  bool success = false;
  VecX q;                       // the best configuration found (within limits), even on failure
  double position_error = 0.0;  // m
  double rotation_error = 0.0;  // rad
  int iterations = 0;           // summed over all starts tried
  int starts = 0;               // how many starts were tried
  // with pick_nearest: every distinct solution found, nearest to q_start first
  std::vector<VecX> solutions;
};

// Solves for q such that forward_kinematics(chain, q) = X_RTarget (both in the root frame R).
IkResult solve_ik(const Chain& chain, const Pose& X_RTarget, const VecX& q_start,
                  const IkOptions& options = {});

}  // namespace tudp::sim
