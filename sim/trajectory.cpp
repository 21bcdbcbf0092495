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
  const double C = t.sigma_.back();
  // sigma runs at most at rate velocity_scale (every joint within its limit), and accelerates within
  // the tightest acceleration limit
  const double a_ratio = velocity_limits.cwiseQuotient(acceleration_limits).maxCoeff();
  t.total_ = std::max(kPeakVelocity * C / velocity_scale, std::sqrt(kPeakAcceleration * C * a_ratio));
  t.times_ = {0.0, t.total_};
  return t;
}

void JointTrajectory::sample(double t, VecX* q, VecX* qd) const {
  if (continuous_) {
    if (path_.size() == 1 || total_ <= 0 || t <= 0) {
      *q = path_.front();
      *qd = VecX::Zero(path_.front().size());
      return;
    }
    if (t >= total_) {
      *q = path_.back();
      *qd = VecX::Zero(path_.back().size());
      return;
    }
    const double u = t / total_;
    const double sigma = sigma_.back() * u * u * u * (10 - 15 * u + 6 * u * u);
    const double dsigma = sigma_.back() * 30 * u * u * (1 - 2 * u + u * u) / total_;
    size_t i = static_cast<size_t>(std::upper_bound(sigma_.begin(), sigma_.end(), sigma) - sigma_.begin());
    i = std::clamp<size_t>(i, 1, path_.size() - 1);
    const double c = sigma_[i] - sigma_[i - 1];
    const double w = c > 0 ? (sigma - sigma_[i - 1]) / c : 1.0;
    *q = path_[i - 1] + w * (path_[i] - path_[i - 1]);
    *qd = c > 0 ? VecX((path_[i] - path_[i - 1]) * (dsigma / c)) : VecX::Zero(q->size());
    return;
  }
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
