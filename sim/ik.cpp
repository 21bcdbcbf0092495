#include "sim/ik.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <limits>

#include "sim/error.h"

namespace tudp::sim {
namespace {

struct Attempt {
  VecX q;
  double position_error = std::numeric_limits<double>::infinity();
  double rotation_error = std::numeric_limits<double>::infinity();
  int iterations = 0;
  bool success = false;
};

Attempt descend(const Chain& chain, const Pose& X_target, VecX q, const VecX& rest, const IkOptions& o) {
  const int n = chain.dof();
  Eigen::Matrix<double, 6, 1> w;
  w << 1, 1, 1, o.rotation_weight, o.rotation_weight, o.rotation_weight;
  const Eigen::Matrix<double, 6, 1> w2 = w.cwiseProduct(w);
  Attempt a;
  Pose X;
  Jacobian J;
  for (int it = 0; it <= o.max_iterations; ++it) {
    forward_kinematics_and_jacobian(chain, q, &X, &J);
    const Eigen::Matrix<double, 6, 1> e = pose_error(X, X_target);
    a.q = q;
    a.position_error = e.head<3>().norm();
    a.rotation_error = e.tail<3>().norm();
    a.iterations = it;
    if (a.position_error <= o.position_tolerance && a.rotation_error <= o.rotation_tolerance) {
      a.success = true;
      return a;
    }
    if (it == o.max_iterations) break;
    // LM step: (J^T W J + (E + lambda) I) dq = J^T W e, E = e^T W e / 2; joints pinned at a limit
    // that the step pushes beyond are locked (their column removed) and the step solved again
    const double E = 0.5 * e.dot(w2.cwiseProduct(e));
    VecX dq;
    for (int pass = 0; pass < 2; ++pass) {
      const Eigen::MatrixXd JtW = J.transpose() * w2.asDiagonal();
      Eigen::MatrixXd H = JtW * J;
      H.diagonal().array() += E + o.damping;
      dq = H.ldlt().solve(JtW * e);
      // null-space pull toward the rest posture, (I - J+ J)(rest - q), while far from the target and in
      // the first half of the iterations: near the target it would stall convergence against the limits
      const bool far =
          a.position_error > 10 * o.position_tolerance || a.rotation_error > 10 * o.rotation_tolerance;
      if (o.nullspace_gain > 0 && far && 2 * it < o.max_iterations) {
        Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
        JJt.diagonal().array() += 1e-6;
        const Eigen::MatrixXd Jpinv =
            J.transpose() * JJt.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
        dq += o.nullspace_gain * (Eigen::MatrixXd::Identity(n, n) - Jpinv * J) * (rest - q);
      }
      bool locked = false;
      for (int i = 0; i < n; ++i) {
        const bool at_lower = q[i] <= chain.lower()[i] + 1e-9 && dq[i] < 0;
        const bool at_upper = q[i] >= chain.upper()[i] - 1e-9 && dq[i] > 0;
        if ((at_lower || at_upper) && J.col(i).squaredNorm() > 0) {
          J.col(i).setZero();
          locked = true;
        }
      }
      if (!locked) break;
    }
    const double step = dq.cwiseAbs().maxCoeff();
    if (step > o.max_step) dq *= o.max_step / step;
    q = chain.clamp(q + dq);
  }
  return a;
}

bool better(const Attempt& a, const Attempt& b, double rotation_weight) {
  return a.position_error + rotation_weight * a.rotation_error <
         b.position_error + rotation_weight * b.rotation_error;
}

}  // namespace

IkResult solve_ik(const Chain& chain, const Pose& X_RTarget, const VecX& q_start, const IkOptions& options) {
  TUDP_DEMAND(q_start.size() == chain.dof(), "solve_ik: q_start has the wrong size");
  const VecX rest =
      options.rest.size() == chain.dof() ? options.rest : VecX((chain.lower() + chain.upper()) / 2);
  // starts: q_start, rest, then seeded random configurations inside the limits (10 % margin)
  Rng rng(options.seed);
  const VecX margin = 0.1 * (chain.upper() - chain.lower());
  IkResult result;
  Attempt best;
  bool have_success = false;
  const int starts = 2 + options.restarts;
  for (int s = 0; s < starts; ++s) {
    VecX q0;
    if (s == 0) {
      q0 = chain.clamp(q_start);
    } else if (s == 1) {
      q0 = chain.clamp(rest);
    } else {
      q0.resize(chain.dof());
      for (int i = 0; i < chain.dof(); ++i)
        q0[i] = rng.uniform(chain.lower()[i] + margin[i], chain.upper()[i] - margin[i]);
    }
    Attempt a = descend(chain, X_RTarget, q0, rest, options);
    result.iterations += a.iterations;
    result.starts = s + 1;
    if (a.success) {
      if (!have_success || (a.q - q_start).squaredNorm() < (best.q - q_start).squaredNorm()) best = a;
      have_success = true;
      if (!options.pick_nearest) break;
      bool distinct = true;
      for (const VecX& other : result.solutions) distinct &= (other - a.q).cwiseAbs().maxCoeff() > 1e-3;
      if (distinct) result.solutions.push_back(a.q);
    } else if (!have_success && (best.q.size() == 0 || better(a, best, options.rotation_weight))) {
      best = a;
    }
  }
  std::stable_sort(result.solutions.begin(), result.solutions.end(), [&](const VecX& x, const VecX& y) {
    return (x - q_start).squaredNorm() < (y - q_start).squaredNorm();
  });
  result.success = have_success;
  result.q = best.q;
  result.position_error = best.position_error;
  result.rotation_error = best.rotation_error;
  return result;
}

}  // namespace tudp::sim
