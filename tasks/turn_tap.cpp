// turn_tap
//
// Description: a tap with two lever handles on vertical revolute joints, one on each side of the
// spout. The robot grasps the handle the variation names and turns it by a quarter turn and more.
//
// Randomizations: the tap's frame F (its base centre, the spout pointing towards -x_F) at a uniform
// position with x in [0.05, 0.35] and y in [-0.15, 0.15], yaw uniform in [-pi, pi]. Variation v picks
// the handle: 0 left (+y_F), 1 right (-y_F), left and right as seen facing the tap from -x_F.
//
// Success: the chosen handle's joint turned more than 1.57 rad from its start, either way
// (RLBench's JointCondition on |q - q0|) ("handle turned"). Each handle turns over [-pi, pi].
#include <numbers>

#include "sim/ik.h"
#include "tasks/scene_util.h"

namespace tudp::tasks {
namespace {

struct TurnTapParams {
  double base_half = 0.05, base_h = 0.03;  // the tap's foot
  double post_r = 0.018, post_h = 0.10;    // the column
  double handle_y = 0.075;                 // handles' distance from the column (m)
  double hub_r = 0.014, hub_h = 0.03;      // each handle's hub on its riser
  double riser_h = 0.09;                   // handle hubs stand on risers this tall
  double lever_half_len = 0.045, lever_half_w = 0.009, lever_half_h = 0.009;
  double handle_mass = 0.1, handle_friction = 0.25, handle_damping = 0.05;
  double turn = 1.8;            // rad, the scripted turn (success at 1.57)
  double success_angle = 1.57;  // |q - q0|, either way
  double joint_lower = -kPi, joint_upper = kPi;
  SpawnSpec spawn{0.05, 0.35, -0.15, 0.15, -kPi, kPi};
};

const char* kSides[] = {"left", "right"};

struct TurnTapScene : TaskScene {
  sim::ArticulationId tap;
};

sim::ArticulationSpec tap_spec(const TurnTapParams& p) {
  sim::ArticulationSpec a;
  a.name = "tap";
  const sim::Rgba chrome{0.72F, 0.74F, 0.78F, 1.0F};
  a.base_shapes = {
      box(Vec3(p.base_half, p.handle_y + 0.03, p.base_h / 2), Vec3(0, 0, p.base_h / 2), kMetal),
      cylinder(p.post_r, p.post_h, sim::make_pose(Vec3(0, 0, p.base_h + p.post_h / 2)), chrome),
      // the spout, reaching towards -x
      box(Vec3(0.04, 0.012, 0.012), Vec3(-0.04, 0, p.base_h + p.post_h - 0.012), chrome),
  };
  for (int side = 0; side < 2; ++side) {
    const double y = (side == 0 ? 1 : -1) * p.handle_y;
    a.base_shapes.push_back(
        cylinder(0.012, p.riser_h, sim::make_pose(Vec3(0, y, p.base_h + p.riser_h / 2)), chrome));
    sim::ArticulationLinkSpec l;
    l.name = std::string(kSides[side]) + "_handle";
    l.joint = sim::JointType::kRevolute;
    l.X_PJ = sim::make_pose(Vec3(0, y, p.base_h + p.riser_h));  // the hub's bottom, on the riser
    l.axis = Vec3::UnitZ();
    l.lower = p.joint_lower;
    l.upper = p.joint_upper;
    l.friction = p.handle_friction;
    l.damping = p.handle_damping;
    l.mass_kg = p.handle_mass;
    l.graspable = true;
    const sim::Rgba color =
        side == 0 ? sim::Rgba{0.85F, 0.15F, 0.15F, 1.0F} : sim::Rgba{0.15F, 0.25F, 0.85F, 1.0F};
    l.shapes = {
        cylinder(p.hub_r, p.hub_h, sim::make_pose(Vec3(0, 0, p.hub_h / 2)), chrome),
        box(Vec3(p.lever_half_len, p.lever_half_w, p.lever_half_h), Vec3(0, 0, p.hub_h + p.lever_half_h),
            color),
    };
    a.links.push_back(l);
  }
  return a;
}

class TurnTap : public Task {
 public:
  std::string name() const override { return "turn_tap"; }
  int variations() const override { return 2; }
  std::vector<std::string> templates() const override {
    return {"turn {} tap", "rotate the {} tap", "grasp the {} tap and turn it"};
  }
  std::vector<std::string> instructions(int v) const override { return fill_all(templates(), kSides[v]); }
  bool single_view() const override { return true; }
  double reference_keyframes() const override { return 2.0; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    auto s = std::make_unique<TurnTapScene>();
    s->tap = world.add_articulation(tap_spec(params_));
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int /*variation*/, const Pose& X_WF,
                    Rng& /*rng*/) const override {
    auto& s = static_cast<TurnTapScene&>(scene);
    world.set_articulation_pose(s.tap, X_WF);
    for (int i = 0; i < 2; ++i) world.set_joint_position(s.tap, i, 0.0);
  }

  std::vector<Waypoint> waypoints(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const TurnTapScene&>(scene);
    const Pose X_WH = world.part_pose(world.articulation_part(s.tap, s.variation));  // the hub, joint frame
    // grasp the lever across its width, the TCP on the joint axis at the lever's mid-height
    const Vec3 grip = X_WH * Vec3(0, 0, params_.hub_h + params_.lever_half_h);
    const double lever_yaw = std::atan2(X_WH.linear()(1, 0), X_WH.linear()(0, 0));
    // fingers close along the lever's width (its local y): tcp_down(yaw) closes along yaw's y axis.
    // The lever and the gripper are symmetric under a half turn; of the two grasps take the one whose
    // joint 7 has room for the turn (turning about +z_W turns joint 7 the other way).
    Pose grasp = sim::make_pose(grip, sim::Quat(tcp_down(lever_yaw)));
    const sim::Chain& chain = world.tcp_chain();
    const Pose X_BW = world.robot_config().X_WB.inverse();
    sim::IkOptions ik;  // as the executor solves it: every solution, the nearest to the arm
    ik.rest = world.robot_state().q;
    ik.pick_nearest = true;
    double best_room = -1e9;
    for (double flip : {0.0, kPi}) {
      const Pose candidate = sim::make_pose(grip, sim::Quat(tcp_down(lever_yaw + flip)));
      const sim::IkResult r = sim::solve_ik(chain, X_BW * candidate, world.robot_state().q, ik);
      const double room = r.success ? r.q[6] - chain.lower()[6] : -1e9;
      if (room > best_room) {
        best_room = room;
        grasp = candidate;
      }
    }
    Pose turned = grasp;
    turned.linear() = (Eigen::AngleAxisd(params_.turn, Vec3::UnitZ()) * grasp.linear()).eval();
    Waypoint g{"grasp handle", grasp, false, false, false, {}};
    Waypoint t{"turn handle", turned, false, true, true, {}};
    return {g, t};
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const TurnTapScene&>(scene);
    const bool turned = std::abs(world.joint_position(s.tap, s.variation)) > params_.success_angle;
    return {turned, {{"handle turned", turned}}};
  }

 private:
  TurnTapParams params_;
};

}  // namespace

std::unique_ptr<Task> make_turn_tap() {
  return std::make_unique<TurnTap>();
}

}  // namespace tudp::tasks
