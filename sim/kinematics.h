// Forward kinematics and the geometric Jacobian of a serial chain of a RobotModel, computed from the
// parsed joint origins and axes (no hard-coded DH). A Chain is built once (const); the functions are
// free and take the chain const, as Pinocchio's algorithms take their Model.
//
// Frames: R is the model's root link frame (for the Panda, link0 = the robot base). The chain's
// coordinates q are the movable joints from the root to the tip, root first.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim/pose.h"
#include "sim/robot_model.h"

namespace tudp::sim {

using VecX = Eigen::VectorXd;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

struct ChainJoint {
  JointIndex joint;
  JointType type = JointType::kRevolute;
  Pose X_prev_J = Pose::Identity();  // this joint's frame in the previous joint's moved frame (or R)
  Vec3 axis = Vec3::UnitZ();         // unit, in the joint frame
  JointLimits limits;
};

class Chain {
 public:
  // The chain from the root to `tip`, ending at the point X_tip_point of the tip link's frame.
  Chain(const RobotModel& model, LinkIndex tip, const Pose& X_tip_point = Pose::Identity());

  int dof() const { return static_cast<int>(joints_.size()); }
  const std::vector<ChainJoint>& joints() const { return joints_; }
  const Pose& X_last_tip() const { return X_last_tip_; }
  const VecX& lower() const { return lower_; }
  const VecX& upper() const { return upper_; }
  const VecX& velocity_limits() const { return velocity_; }
  // q clamped into [lower, upper].
  VecX clamp(const VecX& q) const { return q.cwiseMax(lower_).cwiseMin(upper_); }
  bool within_limits(const VecX& q, double tolerance = 1e-9) const;

 private:
  std::vector<ChainJoint> joints_;
  Pose X_last_tip_ = Pose::Identity();
  VecX lower_, upper_, velocity_;
};

// X_RT: the tip frame in the root frame for coordinates q (size dof()).
Pose forward_kinematics(const Chain& chain, const VecX& q);

// The geometric Jacobian of the tip point in the root frame: rows 0-2 linear velocity, rows 3-5
// angular velocity, so [v; w] = J(q) qdot.
Jacobian geometric_jacobian(const Chain& chain, const VecX& q);

// forward kinematics and Jacobian together (one pass).
void forward_kinematics_and_jacobian(const Chain& chain, const VecX& q, Pose* X_RT, Jacobian* J);

// the 6-vector pose error [p_target - p; rotation vector of R_target R^T], both in the root frame.
Eigen::Matrix<double, 6, 1> pose_error(const Pose& X_RT, const Pose& X_RTarget);

}  // namespace tudp::sim
