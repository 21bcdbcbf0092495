#include "sim/bench_motion.h"

#include <algorithm>
#include <chrono>

#include "sim/collision.h"
#include "sim/executor.h"

namespace tudp::sim {
namespace {

double median(std::vector<double> v, double q = 0.5) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

std::vector<Pose> random_reachable_targets(const World& world, int n, Seed seed, const Workspace& workspace,
                                           double min_height_m) {
  const Chain& chain = world.tcp_chain();
  const CollisionChecker checker(world, {});
  const double table_z = workspace.lo.z();
  Rng rng(seed);
  std::vector<Pose> out;
  while (static_cast<int>(out.size()) < n) {
    VecX q(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) q[i] = rng.uniform(chain.lower()[i], chain.upper()[i]);
    const Pose X_WT = world.robot_config().X_WB * forward_kinematics(chain, q);
    if (!workspace.contains(X_WT.translation()) || X_WT.translation().z() < table_z + min_height_m) continue;
    if (checker.in_collision(q, 0.08)) continue;
    out.push_back(X_WT);
  }
  return out;
}

MotionBenchResult bench_motion(const MotionBenchOptions& options) {
  const auto model = std::make_shared<const RobotModel>(RobotModel::from_urdf_file(options.urdf));
  World world(PhysicsConfig{}, TableConfig{}, model);
  const std::vector<Pose> targets = random_reachable_targets(world, options.targets, options.seed);
  MotionBenchResult r;
  r.targets = options.targets;
  std::vector<double> total, plan, ik;
  int reached = 0, straight = 0;
  double sim_s = 0;
  for (size_t i = 0; i < targets.size(); ++i) {
    world.reset();
    const auto t0 = std::chrono::steady_clock::now();
    const ActionResult a = execute_action(world, Action::from_pose(targets[i], true, false));
    total.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    plan.push_back(a.plan_ms);
    ik.push_back(a.ik_ms);
    sim_s += static_cast<double>(a.physics_steps) * world.physics_config().time_step_s;
    straight += a.straight ? 1 : 0;
    if (a.ok() && a.reached) {
      ++reached;
    } else {
      r.failures.push_back("target " + std::to_string(i) + ": " + to_string(a.failure) + " " + a.detail);
    }
  }
  const double n = static_cast<double>(targets.size());
  r.reach_success = reached / n;
  r.ms_per_action = median(total);
  r.p90_ms_per_action = median(total, 0.9);
  r.plan_ms_per_action = median(plan);
  r.ik_ms_per_action = median(ik);
  r.straight_fraction = straight / n;
  r.sim_s_per_action = sim_s / n;
  return r;
}

}  // namespace tudp::sim
