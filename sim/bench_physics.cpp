#include "sim/bench_physics.h"

#include <chrono>

#include "sim/world_impl.h"

namespace tudp::sim {
namespace {

std::unique_ptr<World> bench_world(const std::shared_ptr<const RobotModel>& model, int boxes) {
  auto world = std::make_unique<World>(PhysicsConfig{}, TableConfig{}, model);
  for (int i = 0; i < boxes; ++i) {
    // a 5 x 4 grid of 4 cm boxes resting on the table in the spawn area
    BodySpec b;
    b.name = "box" + std::to_string(i);
    b.mass_kg = 0.1;
    b.shapes.push_back(ShapeInstance{Box{Vec3::Constant(0.02)}, Pose::Identity(), Rgba{0.2F, 0.5F, 0.9F, 1}});
    b.X_W = make_pose(Vec3(0.05 + 0.1 * (i % 5), -0.3 + 0.2 * (i / 5 % 4), 0.752 + 0.02 + 0.0005));
    world->add_body(b);
  }
  world->reset();
  return world;
}

template <class F>
double best_rate(int steps, int repeats, F&& run) {
  double best = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    run(steps);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::max(best, steps / s);
  }
  return best;
}

}  // namespace

PhysicsBenchResult bench_physics(const PhysicsBenchOptions& options) {
  const auto model = std::make_shared<const RobotModel>(RobotModel::from_urdf_file(options.urdf));
  auto harness = bench_world(model, options.boxes);
  auto raw = bench_world(model, options.boxes);
  harness->step(options.warmup_steps);
  btMultiBodyDynamicsWorld& bullet = *raw->impl().world;
  const btScalar dt = btScalar(raw->physics_config().time_step_s);
  for (int i = 0; i < options.warmup_steps; ++i) bullet.stepSimulation(dt, 0, dt);

  PhysicsBenchResult r;
  r.time_step_s = harness->physics_config().time_step_s;
  r.bodies = options.boxes;
  r.steps = options.steps;
  // interleave the two so that machine noise hits both alike
  double best_harness = 0, best_raw = 0;
  for (int rep = 0; rep < options.repeats; ++rep) {
    best_harness = std::max(best_harness, best_rate(options.steps, 1, [&](int n) { harness->step(n); }));
    best_raw = std::max(best_raw, best_rate(options.steps, 1, [&](int n) {
                          for (int i = 0; i < n; ++i) bullet.stepSimulation(dt, 0, dt);
                        }));
  }
  r.steps_per_s = best_harness;
  r.raw_steps_per_s = best_raw;
  r.real_time_factor = best_harness * r.time_step_s;
  // the same bodies and steps: the harness adds no physics of its own
  const WorldState a = harness->save_state(), b = raw->save_state();
  r.deterministic = a.values.size() == b.values.size() &&
                    std::equal(a.values.begin() + 1, a.values.end(), b.values.begin() + 1);
  return r;
}

}  // namespace tudp::sim
