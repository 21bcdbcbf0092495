#include "sim/kinematics.h"

#include <gtest/gtest.h>

#include <numbers>

#include "sim/ik.h"
#include "tests/sim/test_assets.h"

namespace tudp::sim {
namespace {

constexpr double kPi = std::numbers::pi;

class KinematicsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new RobotModel(RobotModel::from_urdf_file(testing::panda_urdf())); }
  static void TearDownTestSuite() { delete model_; }
  Chain tcp_chain() const { return Chain(*model_, model_->find_link("panda_hand_tcp")); }
  static RobotModel* model_;
};
RobotModel* KinematicsTest::model_ = nullptr;

VecX q7(std::initializer_list<double> v) {
  VecX q(7);
  int i = 0;
  for (double x : v) q[i++] = x;
  return q;
}

// the three rows of PANDA.md's forward-kinematics table, to 0.1 mm and 0.1 degree
TEST_F(KinematicsTest, TcpMatchesPandaTable) {
  const Chain chain = tcp_chain();
  ASSERT_EQ(chain.dof(), 7);
  const Mat3 down = Vec3(1, -1, -1).asDiagonal();
  struct Row {
    VecX q;
    Vec3 p;
  };
  const Row rows[] = {
      {q7({0, 0, 0, 0, 0, 0, 0}), Vec3(0.0880, 0, 0.8226)},
      {q7({0, -kPi / 4, 0, -3 * kPi / 4, 0, kPi / 2, kPi / 4}), Vec3(0.3069, 0, 0.4869)},
      {q7({0, 0, 0, -kPi / 2, 0, kPi / 2, -kPi / 4}), Vec3(0.5545, 0, 0.5211)},
  };
  for (const Row& row : rows) {
    const Pose X = forward_kinematics(chain, row.q);
    EXPECT_LT((X.translation() - row.p).norm(), 1e-4) << X.translation().transpose();
    // tool z points down in all three rows
    EXPECT_LT(std::acos(std::clamp(-X.linear().col(2).z(), -1.0, 1.0)), 0.1 * kPi / 180) << X.linear();
  }
  // the ready pose has the full rotation diag(1, -1, -1)
  const Pose ready = forward_kinematics(chain, rows[1].q);
  EXPECT_LT(rotation_angle(ready.linear(), down), 0.1 * kPi / 180) << ready.linear();
}

// the Jacobian agrees with finite differences of forward kinematics
TEST_F(KinematicsTest, JacobianMatchesFiniteDifferences) {
  const Chain chain = tcp_chain();
  Rng rng(Seed{7});
  for (int trial = 0; trial < 20; ++trial) {
    VecX q(7);
    for (int i = 0; i < 7; ++i) q[i] = rng.uniform(chain.lower()[i], chain.upper()[i]);
    const Jacobian J = geometric_jacobian(chain, q);
    const Pose X0 = forward_kinematics(chain, q);
    const double h = 1e-6;
    for (int i = 0; i < 7; ++i) {
      VecX qh = q;
      qh[i] += h;
      const Eigen::Matrix<double, 6, 1> d = pose_error(X0, forward_kinematics(chain, qh)) / h;
      EXPECT_LT((d - J.col(i)).norm(), 1e-5) << "joint " << i;
    }
  }
}

// FK of any link: the flange sits 0.107 beyond link7 and the fingers 0.0584 beyond the hand
TEST_F(KinematicsTest, ForwardKinematicsOfAnyLink) {
  const VecX q = q7({0.3, -0.5, 0.2, -2.0, 0.1, 1.8, 0.4});
  const Pose X7 = forward_kinematics(Chain(*model_, model_->find_link("panda_link7")), q);
  const Pose X8 = forward_kinematics(Chain(*model_, model_->find_link("panda_link8")), q);
  EXPECT_LT((X8.translation() - (X7 * Vec3(0, 0, 0.107))).norm(), 1e-12);
  const Chain finger(*model_, model_->find_link("panda_leftfinger"));
  ASSERT_EQ(finger.dof(), 8);
  VecX qf(8);
  qf << q, 0.03;
  const Pose Xh = forward_kinematics(Chain(*model_, model_->find_link("panda_hand")), q);
  const Pose Xf = forward_kinematics(finger, qf);
  EXPECT_LT((Xf.translation() - (Xh * Vec3(0, 0.03, 0.0584))).norm(), 1e-12);
}

// 200 seeded random reachable TCP poses in the task workspace solve to 1 mm and 0.5 degree
TEST_F(KinematicsTest, IkRoundTrip200Poses) {
  const Chain chain = tcp_chain();
  const Pose X_WB = make_pose(Vec3(-0.30, 0, 0.752));
  const VecX ready = q7({0, -kPi / 4, 0, -3 * kPi / 4, 0, kPi / 2, kPi / 4});
  Rng rng(Seed{2026});
  IkOptions options;
  options.rest = ready;
  int solved = 0;
  int tried = 0;
  while (tried < 200) {
    VecX q(7);
    for (int i = 0; i < 7; ++i) q[i] = rng.uniform(chain.lower()[i], chain.upper()[i]);
    const Pose X_BT = forward_kinematics(chain, q);
    const Vec3 p_W = X_WB * X_BT.translation();
    // the workspace of PROTOCOL.md: spawn area grown by 0.2 m, from the table up to +1.0 m
    if (p_W.x() < -0.2 || p_W.x() > 0.7 || std::abs(p_W.y()) > 0.6 || p_W.z() < 0.77 || p_W.z() > 1.75)
      continue;
    ++tried;
    const IkResult r = solve_ik(chain, X_BT, ready, options);
    const Pose X = forward_kinematics(chain, r.q);
    const double dp = (X.translation() - X_BT.translation()).norm();
    const double dr = rotation_angle(X.linear(), X_BT.linear());
    EXPECT_TRUE(chain.within_limits(r.q));
    if (r.success && dp < 1e-3 && dr < 0.5 * kPi / 180) {
      ++solved;
    } else {
      ADD_FAILURE() << "pose " << tried << ": error " << dp << " m, " << dr << " rad after " << r.starts
                    << " starts; generated from q = " << q.transpose();
    }
  }
  EXPECT_EQ(solved, 200);
}

TEST_F(KinematicsTest, IkIsDeterministic) {
  const Chain chain = tcp_chain();
  const VecX ready = q7({0, -kPi / 4, 0, -3 * kPi / 4, 0, kPi / 2, kPi / 4});
  const Pose target = forward_kinematics(chain, q7({0.5, 0.2, -0.3, -1.5, 0.4, 2.0, -0.5}));
  const IkResult a = solve_ik(chain, target, ready);
  const IkResult b = solve_ik(chain, target, ready);
  ASSERT_TRUE(a.success);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.iterations, b.iterations);
}

}  // namespace
}  // namespace tudp::sim
