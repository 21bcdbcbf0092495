// put_item_in_drawer
//
// Description: the chest of three drawers of open_drawer (prismatic drawers, a bar handle each) with
// a 5 cm block (the item, graspable) on its top. The robot opens the drawer the variation names
// (approach its handle, grip it, pull it out, let go and back off), then picks the block off the
// chest's top (above it, down, grasp, lift), carries it above the opened drawer, lowers it into the
// drawer's tray and releases it 1 cm over the tray's floor, and backs off upwards.
//
// Randomizations: the chest's frame F (its front face, handles towards -x_F) at a uniform position
// with x in [0.23, 0.29] and y in [-0.15, 0.25], yaw uniform in [-pi/8, pi/8]; for the bottom drawer
// the chest stands 5 cm further back along x_F (see PutItemInDrawerParams::back); the block on the
// chest's top at a fixed place in F, square with it. Variation v picks the drawer: 0 bottom,
// 1 middle, 2 top.
//
// Keyposes: x down to about 0.035 m against PerAct's 0.07: the pulled drawer and the hand backing off
// from it lie nearer the robot than in PerAct's data (the chest's spawn box is ours).
//
// Success: the block overlaps the success volume of the chosen drawer, a box inside its tray that
// moves with the drawer (the tray's inside shrunk by 5 mm a side, from its floor to 2 cm over its
// walls) ("item in the {bottom|middle|top} drawer").
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "sim/angles.h"
#include "sim/collision.h"
#include "tasks/chest.h"

namespace tudp::tasks {

using sim::kPi;
namespace {

struct PutItemInDrawerParams {
  ChestParams chest;  // open_drawer's chest of drawers, its frame F
  // the item: a cube on the chest's top, its centre at (item_x, item_y) of F
  double item_half = 0.025, item_mass = 0.1, item_friction = 0.8;
  double item_x = 0.035, item_y = 0.0;  // near the front edge: the back of the top is out of reach
  sim::Rgba item_color{0.85F, 0.15F, 0.15F, 1.0F};
  // the success volume: the tray's inside shrunk by `volume_inset` a side, up to `volume_over`
  // above the walls
  double volume_inset = 0.005, volume_over = 0.02;
  // waypoints (m): opening the drawer
  double approach = 0.10;     // in front of the handle before gripping it
  double pull = 0.15;         // the handle pulled out by this much (the drawer open by about as much)
  double handle_back = 0.03;  // straight back from the released handle, the lower finger clear of the bar
  double handle_up = 0.10;    // then straight up
  double over_front = 0.02;   // then to this far in front of the handles, over the top, before turning
  // waypoints (m): the item. The pads span +-9 mm around the TCP
  double grasp_dz = 0.012;   // the TCP over the item's centre at the grasp
  double above_item = 0.06;  // the TCP over the grasp before it
  double lift = 0.06;        // the TCP over the grasp after it
  double drop_x = 0.09;      // the release point: this far in front of the carcass's face (the
                             // middle of the opened tray's exposed part), clear of the handle above
  double above_top = 0.04;   // the held item's bottom over the chest's top before lowering
  double clear_top = 0.10;   // the TCP over the chest's top, raised after the handle
  double drop_gap = 0.01;    // the held item's bottom over the tray's floor at the release
  double retreat = 0.12;     // straight up after the release
  SpawnSpec spawn{0.23, 0.29, -0.15, 0.25, -kPi / 8, kPi / 8};
  // the chest moved back along x_F (away from the robot) by this much per drawer: opening the bottom
  // drawer holds the hand level, low and close to the robot's base, and at the spawn's near end the
  // elbow then runs into its limit (-3.07 rad) while pulling and backing off: the straight lines fail,
  // the fallback joint paths swing the arm, which squeezes the open fingers (gripper-state keyframes
  // off the waypoint ends) or pushes the drawer shut again. 5 cm keeps the item on the chest's top
  // within reach pointing down (7 cm does not)
  double back[3] = {0.05, 0.0, 0.0};
};

struct PutItemInDrawerScene : TaskScene {
  sim::ArticulationId chest;
  sim::BodyId item;
};

class PutItemInDrawer : public Task {
 public:
  std::string name() const override { return "put_item_in_drawer"; }
  int variations() const override { return 3; }
  std::vector<std::string> templates() const override {
    return {"put the item in the {} drawer", "put the block away in the {} drawer",
            "open the {} drawer and place the block inside of it", "leave the block in the {} drawer"};
  }
  std::vector<std::string> instructions(int v) const override {
    return fill_all(templates(), kDrawerNames[v]);
  }
  bool single_view() const override { return true; }
  double reference_keyframes() const override { return 12.0; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    const PutItemInDrawerParams& p = params_;
    auto s = std::make_unique<PutItemInDrawerScene>();
    s->chest = world.add_articulation(chest_of_drawers(p.chest, "drawer_chest"));
    sim::BodySpec item;
    item.name = "drawer_item";
    item.shapes = {box(Vec3::Constant(p.item_half), Vec3::Zero(), p.item_color)};
    item.mass_kg = p.item_mass;
    item.friction = p.item_friction;
    item.graspable = true;
    item.X_W = sim::make_pose(Vec3(0.5, 0.5, 0.2));  // parked under the table until an episode places it
    s->item = world.add_body(item);
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int variation, const Pose& X_WF,
                    Rng& /*rng*/) const override {
    const PutItemInDrawerParams& p = params_;
    auto& s = static_cast<PutItemInDrawerScene&>(scene);
    const Pose X_WC = X_WF * sim::make_pose(Vec3(p.back[variation], 0, 0));
    world.set_articulation_pose(s.chest, X_WC);
    for (int i = 0; i < 3; ++i) world.set_joint_position(s.chest, i, 0.0);
    world.set_body_pose(s.item, X_WC * sim::make_pose(Vec3(p.item_x, p.item_y, top() + p.item_half + 1e-4)));
  }

  std::vector<Waypoint> waypoints(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const PutItemInDrawerScene&>(scene);
    const PutItemInDrawerParams& p = params_;
    const int v = s.variation;
    const sim::ArticulationId chest = s.chest;
    const sim::BodyId item = s.item;

    // opening the drawer: as open_drawer, from the drawer's pose at the start of the demo
    const Pose X_WD = world.part_pose(world.articulation_part(chest, v));  // its front face
    const Vec3 out = -(X_WD.linear() * Vec3::UnitX());                     // the pull direction
    const Vec3 handle = X_WD * Vec3(-p.chest.handle_offset, 0, 0);
    const Pose grasp = sim::make_pose(handle, sim::Quat(tcp_horizontal(-out)));
    auto at = [&](double along, double up) {
      Pose X = grasp;
      X.translation() += along * out + up * Vec3::UnitZ();
      return X;
    };

    // the TCP `dz` over the item where it is now, the fingers along y of the chest
    auto over_item = [item, chest](double dz) {
      return [item, chest, dz](const sim::World& w) {
        const Pose X_WB = w.part_pose(w.articulation_part(chest, -1));
        return sim::make_pose(w.body_pose(item).translation() + Vec3(0, 0, dz),
                              sim::Quat(tcp_down(yaw_of(X_WB))));
      };
    };
    // the TCP that puts the held item's bottom `dz` above the floor of the chosen drawer where it is
    // now, `drop_x` in front of the carcass's face, level at its own yaw (the squeeze tilts the item a
    // little in the hand: the hand goes where that puts it level). Not held (the
    // placement check at reset): the item at its nominal place in the hand, the drawer pulled out
    // by `pull`.
    auto over_tray = [this, item, chest, v](double dz) {
      return [this, item, chest, v, dz](const sim::World& w) { return tray_pose(w, item, chest, v, dz); };
    };

    std::vector<Waypoint> wps;
    wps.push_back({"approach handle", at(p.approach, 0), true, false, false, {}});
    wps.push_back({"grasp handle", grasp, false, true, true, {}});
    // the gripper opens once the drawer is out (a separate release waypoint would end one frame after
    // the pull and merge with its keyframe)
    wps.push_back({"pull drawer and release the handle", at(p.pull, 0), true, true, true, {}});
    wps.push_back({"back off from the handle", at(p.pull + p.handle_back, 0), true, true, true, {}});
    // straight up, still level, the lower finger over the drawer's front panel (turning the hand down
    // near the handle would swing the upper finger into the bar, and the arm is cramped there), then
    // on a straight line up and forwards to over the chest's front edge
    wps.push_back({"raise the hand", at(p.pull + p.handle_back, p.handle_up), true, true, true, {}});
    Pose over = at(p.over_front, 0);
    over.translation().z() =
        world.part_pose(world.articulation_part(chest, -1)).translation().z() + top() + p.clear_top;
    wps.push_back({"over the chest", over, true, false, true, {}});
    wps.push_back(
        {"above the item", Pose::Identity(), true, false, false, over_item(p.grasp_dz + p.above_item)});
    wps.push_back({"grasp the item", Pose::Identity(), false, true, true, over_item(p.grasp_dz)});
    wps.push_back({"lift the item", Pose::Identity(), false, true, true, over_item(p.grasp_dz + p.lift)});
    wps.push_back(
        {"above the drawer", Pose::Identity(), false, true, true,
         over_tray(top() + p.above_top - (p.chest.plinth + (v + 0.5) * p.chest.drawer_h + floor()))});
    wps.push_back(
        {"lower the item into the drawer", Pose::Identity(), true, true, true, over_tray(p.drop_gap)});
    // straight up from the release, the hand as it is
    wps.push_back(
        {"back off", Pose::Identity(), true, true, true, [retreat = p.retreat](const sim::World& w) {
           Pose X = w.tcp_pose();
           X.translation().z() += retreat;
           return X;
         }});
    return wps;
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const PutItemInDrawerScene&>(scene);
    const sim::PartId drawer = world.articulation_part(s.chest, s.variation);
    const Pose X_WV = world.part_pose(drawer) * sim::make_pose(volume_centre());
    const bool in = sim::part_overlaps_box(world, world.body_part(s.item), X_WV, volume_half());
    return {in, {{std::string("item in the ") + kDrawerNames[s.variation] + " drawer", in}}};
  }

 private:
  // over_tray's TCP: the held item's bottom `dz` above drawer v's floor, `drop_x` in front of the
  // carcass's face, level at its own yaw
  Pose tray_pose(const sim::World& w, sim::BodyId item, sim::ArticulationId chest, int v, double dz) const {
    const PutItemInDrawerParams& q = params_;
    const double t = q.chest.wall;
    const Pose X_WB = w.part_pose(w.articulation_part(chest, -1));
    const bool held = w.is_attached(w.body_part(item));
    const double open = held ? w.joint_position(chest, v) : q.pull;
    // in the drawer's frame at q = 0 (the carcass's face): the tray's floor and the drop point
    const double x = std::max(-q.drop_x, -open + t + q.item_half + 0.01);
    const double z = q.chest.plinth + (v + 0.5) * q.chest.drawer_h + floor() + q.item_half + dz;
    const Vec3 c = X_WB * Vec3(x, q.item_y, z);
    if (!held) {
      return sim::make_pose(c + Vec3(0, 0, q.grasp_dz), sim::Quat(tcp_down(yaw_of(X_WB))));
    }
    const Pose X_WI = w.body_pose(item);
    return sim::yaw_pose(c, yaw_of(X_WI)) * X_WI.inverse() * w.tcp_pose();
  }

  // the chest's top in F
  double top() const {
    const ChestParams& c = params_.chest;
    return c.plinth + 3 * c.drawer_h + c.wall;
  }
  // the top of a tray's floor in its drawer's frame
  double floor() const {
    const ChestParams& c = params_.chest;
    return -(c.drawer_h - 2 * c.gap) / 2 + 2 * c.tray_floor;
  }
  // the success volume in the drawer's link frame: the tray's inside, from its floor to
  // `volume_over` above its walls, shrunk by `volume_inset` a side
  Vec3 volume_half() const {
    const PutItemInDrawerParams& p = params_;
    const ChestParams& c = p.chest;
    const double fh = c.drawer_h - 2 * c.gap, iw = c.width - 2 * c.wall - 2 * c.gap,
                 id = c.depth - 2 * c.wall;
    const double inner_w = iw - 0.02;  // between the side walls (1 cm each)
    const double lo = -fh / 2 + 2 * c.tray_floor, hi = 0.1 * fh + p.volume_over;
    return Vec3((id - 0.01) / 2 - p.volume_inset, inner_w / 2 - p.volume_inset, (hi - lo) / 2);
  }
  Vec3 volume_centre() const {
    const PutItemInDrawerParams& p = params_;
    const ChestParams& c = p.chest;
    const double fh = c.drawer_h - 2 * c.gap, id = c.depth - 2 * c.wall;
    const double lo = -fh / 2 + 2 * c.tray_floor, hi = 0.1 * fh + p.volume_over;
    // between the front panel (to x = wall) and the back wall (from x = id + wall - 0.01)
    return Vec3(c.wall + (id - 0.01) / 2, 0, (lo + hi) / 2);
  }
  PutItemInDrawerParams params_;
};

}  // namespace

std::unique_ptr<Task> make_put_item_in_drawer() {
  return std::make_unique<PutItemInDrawer>();
}

}  // namespace tudp::tasks
