// Time parametrisation of a joint-space path: each segment between waypoints follows a quintic
// time scaling (zero velocity and acceleration at both ends), timed so that no joint exceeds its
// velocity or acceleration limit. Simple and exact; the arm stops briefly at each waypoint, and the
// simplified paths of the planner have few.
#pragma once

#include <vector>

#include "sim/kinematics.h"

namespace tudp::sim {

class JointTrajectory {
 public:
  JointTrajectory() = default;
  // `path` has at least one configuration; limits are per joint (rad/s, rad/s^2), scaled by
  // `velocity_scale` in (0, 1].
  JointTrajectory(std::vector<VecX> path, const VecX& velocity_limits, const VecX& acceleration_limits,
                  double velocity_scale);

  // One quintic time scaling over the whole path instead of one per segment: the arm does not stop
  // at the waypoints (for dense paths, such as a straight Cartesian line sampled every centimetre).
  static JointTrajectory continuous(std::vector<VecX> path, const VecX& velocity_limits,
                                    const VecX& acceleration_limits, double velocity_scale);

  double duration() const { return times_.empty() ? 0.0 : times_.back(); }
  const std::vector<VecX>& waypoints() const { return path_; }
  const std::vector<double>& times() const { return times_; }
  // the reference position and velocity at time t (clamped to [0, duration]).
  void sample(double t, VecX* q, VecX* qd) const;

 private:
  std::vector<VecX> path_;
  std::vector<double> times_;  // cumulative, times_[0] = 0
  // continuous mode: the path parameter at each waypoint (seconds at full speed), and the total time
  bool continuous_ = false;
  std::vector<double> sigma_;
  double total_ = 0.0;
};

}  // namespace tudp::sim
