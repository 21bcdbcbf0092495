#include "sim/trajectory.h"

#include <algorithm>
#include <cmath>

#include "sim/error.h"

namespace tudp::sim {
namespace {

// quintic s(u) = 10u^3 - 15u^4 + 6u^5 peaks at 15/8 in velocity and 10/sqrt(3) in acceleration
constexpr double kPeakVelocity = 1.875;
constexpr double kPeakAcceleration = 5.773502691896258;

}  // namespace

JointTrajectory::JointTrajectory(std::vector<VecX> path, const VecX& velocity_limits,
                                 const VecX& acceleration_limits, double velocity_scale)
    : path_(std::move(path)) {
  TUDP_DEMAND(!path_.empty(), "a trajectory needs at least one configuration");
  TUDP_DEMAND(velocity_scale > 0 && velocity_scale <= 1, "velocity scale must be in (0, 1]");
  times_.push_back(0.0);
  for (size_t i = 1; i < path_.size(); ++i) {
    const VecX d = (path_[i] - path_[i - 1]).cwiseAbs();
    double T = 0.0;
    for (Eigen::Index j = 0; j < d.size(); ++j) {
      T = std::max(T, kPeakVelocity * d[j] / (velocity_scale * velocity_limits[j]));
      T = std::max(T, std::sqrt(kPeakAcceleration * d[j] / acceleration_limits[j]));
    }
    times_.push_back(times_.back() + T);
  }
}

void JointTrajectory::sample(double t, VecX* q, VecX* qd) const {
  if (t <= 0.0 || path_.size() == 1) {
    *q = path_.front();
    *qd = VecX::Zero(q->size());
    if (path_.size() == 1 || t <= 0.0) return;
  }
  if (t >= duration()) {
    *q = path_.back();
    *qd = VecX::Zero(path_.back().size());
    return;
  }
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const size_t i = static_cast<size_t>(it - times_.begin());  // segment i-1 -> i
  const double T = times_[i] - times_[i - 1];
  if (T <= 0) {
    *q = path_[i];
    *qd = VecX::Zero(q->size());
    return;
  }
  const double u = (t - times_[i - 1]) / T;
  const double s = u * u * u * (10 - 15 * u + 6 * u * u);
  const double ds = 30 * u * u * (1 - 2 * u + u * u) / T;
  *q = path_[i - 1] + s * (path_[i] - path_[i - 1]);
  *qd = ds * (path_[i] - path_[i - 1]);
}

}  // namespace tudp::sim
