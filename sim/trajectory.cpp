#include "sim/trajectory.h"

#include <algorithm>
#include <cmath>

#include "sim/error.h"

namespace tudp::sim {

Trapezoid::Trapezoid(double length_, double v_, double a_) : length(length_), v(v_), a(a_) {
  TUDP_DEMAND(length >= 0 && v > 0 && a > 0, "a trapezoid needs length >= 0, v > 0, a > 0");
  t_ramp = v / a;
  if (a * t_ramp * t_ramp >= length) {
    // too short to reach the peak rate: a triangle
    t_ramp = std::sqrt(length / a);
    v = a * t_ramp;
    duration = 2 * t_ramp;
  } else {
    duration = 2 * t_ramp + (length - a * t_ramp * t_ramp) / v;
  }
}

void Trapezoid::eval(double t, double* s, double* ds) const {
  if (t <= 0 || duration <= 0) {
    *s = t <= 0 ? 0.0 : length;
    *ds = 0.0;
    return;
  }
  if (t >= duration) {
    *s = length;
    *ds = 0.0;
    return;
  }
  if (t < t_ramp) {
    *s = 0.5 * a * t * t;
    *ds = a * t;
  } else if (t <= duration - t_ramp) {
    *s = 0.5 * a * t_ramp * t_ramp + v * (t - t_ramp);
    *ds = v;
  } else {
    const double r = duration - t;
    *s = length - 0.5 * a * r * r;
    *ds = a * r;
  }
}

JointTrajectory::JointTrajectory(std::vector<VecX> path, const VecX& velocity_limits,
                                 const VecX& acceleration_limits, double velocity_scale)
    : path_(std::move(path)) {
  TUDP_DEMAND(!path_.empty(), "a trajectory needs at least one configuration");
  TUDP_DEMAND(velocity_scale > 0 && velocity_scale <= 1, "velocity scale must be in (0, 1]");
  times_.push_back(0.0);
  for (size_t i = 1; i < path_.size(); ++i) {
    // the normalised profile s in [0, 1]: its rate and acceleration bound every joint's
    const VecX d = (path_[i] - path_[i - 1]).cwiseAbs();
    double v = 1e9, a = 1e9;
    for (Eigen::Index j = 0; j < d.size(); ++j) {
      if (d[j] <= 0) continue;
      v = std::min(v, velocity_scale * velocity_limits[j] / d[j]);
      a = std::min(a, acceleration_limits[j] / d[j]);
    }
    profiles_.emplace_back(d.maxCoeff() > 0 ? 1.0 : 0.0, v, a);
    times_.push_back(times_.back() + profiles_.back().duration);
  }
}

JointTrajectory JointTrajectory::continuous(std::vector<VecX> path, const VecX& velocity_limits,
                                            const VecX& acceleration_limits, double velocity_scale) {
  TUDP_DEMAND(!path.empty(), "a trajectory needs at least one configuration");
  TUDP_DEMAND(velocity_scale > 0 && velocity_scale <= 1, "velocity scale must be in (0, 1]");
  JointTrajectory t;
  t.continuous_ = true;
  t.path_ = std::move(path);
  t.sigma_.push_back(0.0);
  for (size_t i = 1; i < t.path_.size(); ++i) {
    const VecX d = (t.path_[i] - t.path_[i - 1]).cwiseAbs();
    t.sigma_.push_back(t.sigma_.back() + d.cwiseQuotient(velocity_limits).maxCoeff());
  }
  // at sigma rate 1 the fastest joint of each segment runs at its limit; its acceleration is then
  // at most v * d2sigma, so d2sigma is bounded by the tightest a / v
  const double a_sigma = acceleration_limits.cwiseQuotient(velocity_limits).minCoeff();
  t.sigma_profile_ = Trapezoid(t.sigma_.back(), velocity_scale, a_sigma);
  t.times_ = {0.0, t.sigma_profile_.duration};
  return t;
}

void JointTrajectory::sample(double t, VecX* q, VecX* qd) const {
  const auto n = path_.front().size();
  if (path_.size() == 1 || t <= 0) {
    *q = path_.front();
    *qd = VecX::Zero(n);
    return;
  }
  if (t >= duration()) {
    *q = path_.back();
    *qd = VecX::Zero(n);
    return;
  }
  if (continuous_) {
    double sigma = 0, dsigma = 0;
    sigma_profile_.eval(t, &sigma, &dsigma);
    size_t i = static_cast<size_t>(std::upper_bound(sigma_.begin(), sigma_.end(), sigma) - sigma_.begin());
    i = std::clamp<size_t>(i, 1, path_.size() - 1);
    const double c = sigma_[i] - sigma_[i - 1];
    const double w = c > 0 ? (sigma - sigma_[i - 1]) / c : 1.0;
    *q = path_[i - 1] + w * (path_[i] - path_[i - 1]);
    *qd = c > 0 ? VecX((path_[i] - path_[i - 1]) * (dsigma / c)) : VecX::Zero(n);
    return;
  }
  const size_t i = static_cast<size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin());
  double s = 0, ds = 0;
  profiles_[i - 1].eval(t - times_[i - 1], &s, &ds);
  *q = path_[i - 1] + s * (path_[i] - path_[i - 1]);
  *qd = ds * (path_[i] - path_[i - 1]);
}

}  // namespace tudp::sim
