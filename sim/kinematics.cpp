#include "sim/kinematics.h"

#include "sim/error.h"

namespace tudp::sim {
namespace {

Pose joint_motion(const ChainJoint& j, double q) {
  Pose M = Pose::Identity();
  if (j.type == JointType::kRevolute) {
    M.linear() = Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
  } else {
    M.translation() = j.axis * q;
  }
  return M;
}

}  // namespace

Chain::Chain(const RobotModel& model, LinkIndex tip, const Pose& X_tip_point) {
  Pose X_acc = Pose::Identity();
  for (JointIndex ji : model.path_to(tip)) {
    const Joint& j = model.joint(ji);
    if (j.type == JointType::kFixed) {
      X_acc = X_acc * j.X_PJ;
      continue;
    }
    joints_.push_back(ChainJoint{ji, j.type, X_acc * j.X_PJ, j.axis, j.limits});
    X_acc = Pose::Identity();
  }
  X_last_tip_ = X_acc * X_tip_point;
  const int n = dof();
  lower_.resize(n);
  upper_.resize(n);
  velocity_.resize(n);
  for (int i = 0; i < n; ++i) {
    lower_[i] = joints_[static_cast<size_t>(i)].limits.lower;
    upper_[i] = joints_[static_cast<size_t>(i)].limits.upper;
    velocity_[i] = joints_[static_cast<size_t>(i)].limits.velocity;
  }
}

bool Chain::within_limits(const VecX& q, double tolerance) const {
  return q.size() == dof() && (q.array() >= lower_.array() - tolerance).all() &&
         (q.array() <= upper_.array() + tolerance).all();
}

Pose forward_kinematics(const Chain& chain, const VecX& q) {
  TUDP_DEMAND(q.size() == chain.dof(), "forward_kinematics: q has the wrong size");
  Pose X = Pose::Identity();
  for (int i = 0; i < chain.dof(); ++i) {
    const ChainJoint& j = chain.joints()[static_cast<size_t>(i)];
    X = X * j.X_prev_J * joint_motion(j, q[i]);
  }
  return X * chain.X_last_tip();
}

void forward_kinematics_and_jacobian(const Chain& chain, const VecX& q, Pose* X_RT, Jacobian* J) {
  TUDP_DEMAND(q.size() == chain.dof(), "forward_kinematics_and_jacobian: q has the wrong size");
  const int n = chain.dof();
  // joint axes and origins in R, then the tip
  Eigen::Matrix<double, 3, Eigen::Dynamic> axes(3, n), origins(3, n);
  Pose X = Pose::Identity();
  for (int i = 0; i < n; ++i) {
    const ChainJoint& j = chain.joints()[static_cast<size_t>(i)];
    X = X * j.X_prev_J;
    axes.col(i) = X.linear() * j.axis;
    origins.col(i) = X.translation();
    X = X * joint_motion(j, q[i]);
  }
  X = X * chain.X_last_tip();
  if (X_RT != nullptr) *X_RT = X;
  if (J == nullptr) return;
  J->resize(6, n);
  const Vec3 p = X.translation();
  for (int i = 0; i < n; ++i) {
    if (chain.joints()[static_cast<size_t>(i)].type == JointType::kRevolute) {
      J->col(i).head<3>() = axes.col(i).cross(p - origins.col(i));
      J->col(i).tail<3>() = axes.col(i);
    } else {
      J->col(i).head<3>() = axes.col(i);
      J->col(i).tail<3>().setZero();
    }
  }
}

Jacobian geometric_jacobian(const Chain& chain, const VecX& q) {
  Jacobian J;
  forward_kinematics_and_jacobian(chain, q, nullptr, &J);
  return J;
}

Eigen::Matrix<double, 6, 1> pose_error(const Pose& X_RT, const Pose& X_RTarget) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = X_RTarget.translation() - X_RT.translation();
  const Eigen::AngleAxisd aa(X_RTarget.linear() * X_RT.linear().transpose());
  e.tail<3>() = aa.axis() * aa.angle();
  return e;
}

}  // namespace tudp::sim
