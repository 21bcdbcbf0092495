// open_drawer
//
// Description: a chest of three drawers on prismatic joints, each with a bar handle. The robot
// grips the handle of the drawer the variation names and pulls it open.
//
// Randomizations: the chest's frame F (its front face, handles towards -x_F) at a uniform position
// with x in [0.28, 0.40] and y in [-0.20, 0.30], yaw uniform in [-pi/8, pi/8]. Variation v picks the
// drawer: 0 bottom, 1 middle, 2 top.
//
// Success: the chosen drawer's joint opened more than 0.15 m ("drawer opened").
#include <numbers>

#include "tasks/scene_util.h"

namespace tudp::tasks {
namespace {

struct OpenDrawerParams {
  double depth = 0.26, width = 0.34;  // carcass (x along F's +x, y)
  double plinth = 0.10, drawer_h = 0.11, gap = 0.005, wall = 0.012;
  double drawer_travel = 0.22;  // joint limit (m)
  double drawer_mass = 0.5, drawer_damping = 2.0, drawer_friction = 0.5;
  double handle_len = 0.10, handle_r = 0.01, handle_offset = 0.035;  // bar in front of the face
  double approach = 0.10, pull = 0.20;                               // waypoint distances (m)
  double success_open = 0.15;
  SpawnSpec spawn{0.28, 0.40, -0.20, 0.30, -std::numbers::pi / 8, std::numbers::pi / 8};
};

const char* kPositions[] = {"bottom", "middle", "top"};

struct OpenDrawerScene : TaskScene {
  sim::ArticulationId chest;
};

// a chest of drawers: the carcass as the fixed base, each drawer a prismatic link opening along -x
sim::ArticulationSpec chest_spec(const OpenDrawerParams& p) {
  sim::ArticulationSpec a;
  a.name = "chest";
  const double h = p.plinth + 3 * p.drawer_h + p.wall;
  const double d = p.depth, w = p.width, t = p.wall;
  a.base_shapes = {
      box(Vec3(d / 2, w / 2, p.plinth / 2), Vec3(d / 2, 0, p.plinth / 2), kWood),  // plinth
      box(Vec3(d / 2, t / 2, h / 2), Vec3(d / 2, (w - t) / 2, h / 2), kWood),      // sides
      box(Vec3(d / 2, t / 2, h / 2), Vec3(d / 2, -(w - t) / 2, h / 2), kWood),
      box(Vec3(d / 2, w / 2, t / 2), Vec3(d / 2, 0, h - t / 2), kWood),  // top
      box(Vec3(t / 2, w / 2, h / 2), Vec3(d - t / 2, 0, h / 2), kWood),  // back
  };
  for (int i = 1; i < 3; ++i) {  // dividers
    a.base_shapes.push_back(
        box(Vec3(d / 2, w / 2 - t, 0.003), Vec3(d / 2, 0, p.plinth + i * p.drawer_h), kWood));
  }
  for (int i = 0; i < 3; ++i) {
    sim::ArticulationLinkSpec l;
    l.name = std::string(kPositions[i]) + "_drawer";
    l.joint = sim::JointType::kPrismatic;
    // the link frame: the centre of the drawer's front face
    l.X_PJ = sim::make_pose(Vec3(0, 0, p.plinth + (i + 0.5) * p.drawer_h));
    l.axis = -Vec3::UnitX();
    l.lower = 0.0;
    l.upper = p.drawer_travel;
    l.damping = p.drawer_damping;
    l.friction = p.drawer_friction;
    l.mass_kg = p.drawer_mass;
    l.graspable = true;
    const double fh = p.drawer_h - 2 * p.gap, iw = w - 2 * t - 2 * p.gap, id = d - 2 * t;
    l.shapes = {
        box(Vec3(t / 2, iw / 2, fh / 2), Vec3(t / 2, 0, 0), kLightWood),                     // front panel
        box(Vec3(id / 2, iw / 2, 0.004), Vec3(id / 2 + t, 0, -fh / 2 + 0.004), kLightWood),  // tray bottom
        box(Vec3(id / 2, 0.005, fh * 0.3), Vec3(id / 2 + t, iw / 2 - 0.005, -fh * 0.2), kLightWood),
        box(Vec3(id / 2, 0.005, fh * 0.3), Vec3(id / 2 + t, -iw / 2 + 0.005, -fh * 0.2), kLightWood),
        box(Vec3(0.005, iw / 2, fh * 0.3), Vec3(id + t - 0.005, 0, -fh * 0.2), kLightWood),
        // the handle: a bar on two posts
        cylinder(p.handle_r, p.handle_len,
                 sim::make_pose(Vec3(-p.handle_offset, 0, 0),
                                sim::Quat(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitX()))),
                 kMetal),
        box(Vec3(p.handle_offset / 2, 0.006, 0.006), Vec3(-p.handle_offset / 2, 0.04, 0), kMetal),
        box(Vec3(p.handle_offset / 2, 0.006, 0.006), Vec3(-p.handle_offset / 2, -0.04, 0), kMetal),
    };
    a.links.push_back(l);
  }
  return a;
}

class OpenDrawer : public Task {
 public:
  std::string name() const override { return "open_drawer"; }
  int variations() const override { return 3; }
  std::vector<std::string> templates() const override {
    return {"open the {} drawer", "grip the {} handle and pull the {} drawer open",
            "slide the {} drawer open"};
  }
  std::vector<std::string> instructions(int v) const override {
    return fill_all(templates(), kPositions[v]);
  }
  bool single_view() const override { return true; }
  double reference_keyframes() const override { return 3.0; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    auto s = std::make_unique<OpenDrawerScene>();
    s->chest = world.add_articulation(chest_spec(params_));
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
    const Vec3 handle = X_WD * Vec3(-params_.handle_offset, 0, 0);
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
