// open_drawer
//
// Description: a chest of three drawers on prismatic joints, each with a bar handle. The robot
// grips the handle of the drawer the variation names and pulls it open.
//
// Randomizations: the chest's frame F (its front face, handles towards -x_F) at a uniform position
// with x in [0.28, 0.40] and y in [-0.04, 0.30] (PerAct's keyposes span y in [-0.06, 0.44]), yaw
// uniform in [-pi/8, pi/8]. Variation v picks the drawer: 0 bottom, 1 middle, 2 top.
//
// Success: the chosen drawer's joint opened more than 0.15 m ("drawer opened").
#include <numbers>

#include "tasks/chest.h"

namespace tudp::tasks {
namespace {

struct OpenDrawerParams {
  ChestParams chest;                    // the chest of drawers, its frame F
  double approach = 0.10, pull = 0.20;  // waypoint distances (m)
  double success_open = 0.15;
  SpawnSpec spawn{0.28, 0.40, -0.04, 0.30, -std::numbers::pi / 8, std::numbers::pi / 8};
};

struct OpenDrawerScene : TaskScene {
  sim::ArticulationId chest;
};

class OpenDrawer : public Task {
 public:
  std::string name() const override { return "open_drawer"; }
  int variations() const override { return 3; }
  std::vector<std::string> templates() const override {
    return {"open the {} drawer", "grip the {} handle and pull the {} drawer open",
            "slide the {} drawer open"};
  }
  std::vector<std::string> instructions(int v) const override {
    return fill_all(templates(), kDrawerNames[v]);
  }
  bool single_view() const override { return true; }
  double reference_keyframes() const override { return 3.0; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    auto s = std::make_unique<OpenDrawerScene>();
    s->chest = world.add_articulation(chest_of_drawers(params_.chest, "chest"));
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int /*variation*/, const Pose& X_WF,
                    Rng& /*rng*/) const override {
    auto& s = static_cast<OpenDrawerScene&>(scene);
    world.set_articulation_pose(s.chest, X_WF);
    for (int i = 0; i < 3; ++i) world.set_joint_position(s.chest, i, 0.0);
  }

  std::vector<Waypoint> waypoints(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const OpenDrawerScene&>(scene);
    const int v = s.variation;
    const Pose X_WD = world.part_pose(world.articulation_part(s.chest, v));  // the drawer's front face
    const Vec3 out = -(X_WD.linear() * Vec3::UnitX());                       // the pull direction
    const Vec3 handle = X_WD * Vec3(-params_.chest.handle_offset, 0, 0);
    const Pose grasp = sim::make_pose(handle, sim::Quat(tcp_horizontal(-out)));
    auto at = [&](double along) {
      Pose X = grasp;
      X.translation() += along * out;
      return X;
    };
    Waypoint approach{"approach handle", at(params_.approach), true, false, false, {}};
    Waypoint grip{"grasp handle", grasp, false, true, true, {}};
    Waypoint pull{"pull drawer", at(params_.pull), false, true, true, {}};
    return {approach, grip, pull};
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const OpenDrawerScene&>(scene);
    const bool open = world.joint_position(s.chest, s.variation) > params_.success_open;
    return {open, {{"drawer opened", open}}};
  }

 private:
  OpenDrawerParams params_;
};

}  // namespace

std::unique_ptr<Task> make_open_drawer() {
  return std::make_unique<OpenDrawer>();
}

}  // namespace tudp::tasks
