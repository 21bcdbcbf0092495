// slide_block_to_color_target
//
// Description: a block (not graspable) sits among four coloured target squares, one on each side.
// The robot pushes it with the closed gripper onto the target the variation names.
//
// Randomizations: the task frame F (the block's starting centre) at a uniform position with x in
// [0.09, 0.40] and y in [-0.22, 0.22], yaw uniform in [-pi, pi]. Variation v picks the target:
// 0 green (+x_F), 1 blue (+y_F), 2 pink (-y_F), 3 yellow (-x_F), each 0.15 m from the block.
//
// Success: any part of the block inside the chosen target's success volume, a thin box as wide as
// the square from the table up to 1 cm over it (RLBench's proximity sensor on the target: the
// block is detected as soon as it reaches over the square, not only with its centre there) ("block
// on the target"). The block is pushed, never grasped.
#include <numbers>

#include "sim/collision.h"
#include "tasks/scene_util.h"

namespace tudp::tasks {
namespace {

struct SlideBlockParams {
  double block_half = 0.025, block_mass = 0.15, block_friction = 0.5;
  double target_half = 0.05, target_thickness = 0.002, target_distance = 0.15;
  double volume_height = 0.01;  // the success volume: the square's footprint, the table to this over it
  double clearance = 0.04;      // between the fingers and the block before the push (m)
  double pad_half = 0.0152;     // half the closed pads' thickness along the push (PANDA.md)
  // the approach and retreat height above the push (m): low, as RLBench's keyposes (within 3 cm of
  // the table's top)
  double above = 0.02;
  SpawnSpec spawn{0.09, 0.40, -0.22, 0.22, -kPi, kPi};
};

struct Target {
  const char* name;
  sim::Rgba color;
  Vec3 direction;  // in F
};
const Target kTargets[] = {
    {"green", {0.0F, 0.75F, 0.0F, 1.0F}, Vec3(1, 0, 0)},
    {"blue", {0.0F, 0.0F, 1.0F, 1.0F}, Vec3(0, 1, 0)},
    {"pink", {1.0F, 0.45F, 0.7F, 1.0F}, Vec3(0, -1, 0)},
    {"yellow", {1.0F, 1.0F, 0.0F, 1.0F}, Vec3(-1, 0, 0)},
};

struct SlideBlockScene : TaskScene {
  sim::BodyId block;
  std::array<sim::BodyId, 4> targets;
};

class SlideBlockToColorTarget : public Task {
 public:
  std::string name() const override { return "slide_block_to_color_target"; }
  int variations() const override { return 4; }
  std::vector<std::string> templates() const override {
    return {"slide the block to {} target", "slide the block onto the {} square",
            "push the block until it is sitting on top of the {} target",
            "slide the block towards the {} plane",
            "cover the {} target with the block by pushing the block in its direction"};
  }
  std::vector<std::string> instructions(int v) const override {
    return fill_all(templates(), kTargets[v].name);
  }
  bool single_view() const override { return true; }
  double reference_keyframes() const override { return 4.7; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    auto s = std::make_unique<SlideBlockScene>();
    const auto& p = params_;
    for (int i = 0; i < 4; ++i) {
      sim::BodySpec t;
      t.name = std::string(kTargets[i].name) + "_target";
      t.shapes = {
          box(Vec3(p.target_half, p.target_half, p.target_thickness / 2), Vec3::Zero(), kTargets[i].color)};
      s->targets[static_cast<size_t>(i)] = world.add_body(t);
    }
    sim::BodySpec b;
    b.name = "block";
    b.mass_kg = p.block_mass;
    b.friction = p.block_friction;
    b.shapes = {box(Vec3::Constant(p.block_half), Vec3::Zero(), sim::Rgba{0.9F, 0.1F, 0.1F, 1.0F})};
    s->block = world.add_body(b);
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int /*variation*/, const Pose& X_WF,
                    Rng& /*rng*/) const override {
    auto& s = static_cast<SlideBlockScene&>(scene);
    const auto& p = params_;
    for (int i = 0; i < 4; ++i) {
      const Vec3 c = kTargets[i].direction * p.target_distance + Vec3(0, 0, p.target_thickness / 2);
      world.set_body_pose(s.targets[static_cast<size_t>(i)], X_WF * sim::make_pose(c));
    }
    world.set_body_pose(s.block, X_WF * sim::make_pose(Vec3(0, 0, p.block_half + 0.0005)));
  }

  std::vector<Waypoint> waypoints(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const SlideBlockScene&>(scene);
    const auto& p = params_;
    const Vec3 c = world.body_pose(s.block).translation();
    const Vec3 target = world.body_pose(s.targets[static_cast<size_t>(s.variation)]).translation();
    Vec3 u = target - c;
    u.z() = 0;
    u.normalize();
    // the closed pads face the push: their wide side across it
    const sim::Quat R(tcp_down(std::atan2(u.y(), u.x())));
    const double back = p.block_half + p.clearance + p.pad_half;
    const Vec3 start(c.x() - u.x() * back, c.y() - u.y() * back, c.z());
    const Vec3 end = Vec3(target.x(), target.y(), c.z()) - u * (p.block_half + p.pad_half);
    const Vec3 up(0, 0, p.above);
    return {
        {"above the push", sim::make_pose(start + up, R), false, false, false, {}},
        {"behind the block", sim::make_pose(start, R), false, true, true, {}},
        {"push", sim::make_pose(end, R), false, true, true, {}},
        {"retreat", sim::make_pose(end + up, R), false, true, false, {}},
    };
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const SlideBlockScene&>(scene);
    const auto& p = params_;
    // the target's frame is at its mid-thickness, its bottom on the table
    const Pose X_WV = world.body_pose(s.targets[static_cast<size_t>(s.variation)]) *
                      sim::make_pose(Vec3(0, 0, p.volume_height / 2 - p.target_thickness / 2));
    const bool on =
        body_in_volume(world, s.block, X_WV, Vec3(p.target_half, p.target_half, p.volume_height / 2));
    return {on, {{"block on the target", on}}};
  }

 private:
  SlideBlockParams params_;
};

}  // namespace

std::unique_ptr<Task> make_slide_block_to_color_target() {
  return std::make_unique<SlideBlockToColorTarget>();
}

}  // namespace tudp::tasks
