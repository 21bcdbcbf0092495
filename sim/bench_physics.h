// The physics benchmark of `tudp-bench bench physics`: the Panda and N free boxes on the table at the
// world's time step, one thread, stepped once through World::step (the harness) and once by calling
// Bullet's stepSimulation directly on an identical world (no harness code around it).
#pragma once

#include <filesystem>

namespace tudp::sim {

struct PhysicsBenchOptions {
  std::filesystem::path urdf;
  int boxes = 20;
  int warmup_steps = 240;
  int steps = 4800;  // 20 s of simulated time at 240 Hz
  int repeats = 3;   // the best of this many timed runs is reported
};

struct PhysicsBenchResult {
  double steps_per_s = 0;       // through World::step
  double raw_steps_per_s = 0;   // bare btMultiBodyDynamicsWorld::stepSimulation on the same bodies
  double real_time_factor = 0;  // simulated seconds per wall second, through World::step
  double time_step_s = 0;
  int bodies = 0;
  int steps = 0;
  bool deterministic = false;  // both worlds ended in the same state
};

PhysicsBenchResult bench_physics(const PhysicsBenchOptions& options);

}  // namespace tudp::sim
