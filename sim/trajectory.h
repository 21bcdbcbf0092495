// Time parametrisation of a joint-space path with trapezoidal velocity profiles: each segment
// accelerates at the acceleration limit, cruises at the (scaled) velocity limit of its slowest joint
// and decelerates, all joints synchronised. The ramps are short (a joint reaches 0.1 rad/s within
// ~13 ms at 8 rad/s^2), so the arm is slow only at real stops: the property PerAct's keyframe rule
// ("every joint under 0.1 rad/s") relies on.
#pragma once

#include <vector>

#include "sim/kinematics.h"

namespace tudp::sim {

// a normalised trapezoidal profile s(t) from 0 to `length` with peak rate `v` and acceleration `a`
struct Trapezoid {
  double length = 0, v = 1, a = 1;
  double t_ramp = 0, duration = 0;
  Trapezoid() = default;
  Trapezoid(double length, double v, double a);
  // s and ds/dt at time t (clamped)
  void eval(double t, double* s, double* ds) const;
};

class JointTrajectory {
 public:
  JointTrajectory() = default;
  // Stops at every waypoint (one profile per segment). `path` has at least one configuration;
  // limits are per joint (rad/s, rad/s^2); velocities are scaled by `velocity_scale` in (0, 1].
  JointTrajectory(std::vector<VecX> path, const VecX& velocity_limits, const VecX& acceleration_limits,
                  double velocity_scale);
  // One profile over the whole path: the arm does not stop at the waypoints (for dense paths, such
  // as a straight Cartesian line sampled every centimetre).
  static JointTrajectory continuous(std::vector<VecX> path, const VecX& velocity_limits,
                                    const VecX& acceleration_limits, double velocity_scale);

  double duration() const { return times_.empty() ? 0.0 : times_.back(); }
  const std::vector<VecX>& waypoints() const { return path_; }
  const std::vector<double>& times() const { return times_; }
  // the reference position and velocity at time t (clamped to [0, duration]).
  void sample(double t, VecX* q, VecX* qd) const;

 private:
  std::vector<VecX> path_;
  std::vector<double> times_;        // cumulative segment end times, times_[0] = 0
  std::vector<Trapezoid> profiles_;  // per segment (segment mode)
  // continuous mode: one profile over the path parameter sigma (seconds at full joint speed)
  bool continuous_ = false;
  std::vector<double> sigma_;
  Trapezoid sigma_profile_;
};

}  // namespace tudp::sim
