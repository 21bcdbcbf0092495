// push_buttons
//
// Description: three push buttons on spring-loaded prismatic joints, each on a coloured base. The
// robot presses the buttons the instruction names, in order, with the closed gripper.
//
// Randomizations: the task frame F at a uniform position with x in [0.10, 0.35] and y in
// [-0.25, 0.25], yaw uniform in [-pi, pi]; the three buttons re-sampled in a 0.30 x 0.30 m box around
// F (centres at least 0.10 m apart, yaw in [-pi, pi]). Variation v: the colours are permutation v / 3
// (in lexicographic order) of 3 of the 18 colours RLBench uses here (its list without red and lime),
// N = 1 + v % 3 buttons are to be pressed; the first N buttons take the permutation's colours, the
// others random colours from the rest (episode rng).
//
// Success: the N buttons pressed (cap down more than 0.001 m) in the named order, with RLBench's
// ConditionSet(order_matters=True): every control step, while the next button of the order is down,
// progress moves on to the one after it (latched); a press of another button, or of a button already
// counted, neither fails nor advances anything ("button k pressed in order", for k = 1..N). A pressed
// cap turns green (any button, as RLBench's step() does).
#include <algorithm>
#include <array>
#include <numbers>

#include "tasks/colors.h"
#include "tasks/scene_util.h"
#include "tasks/spawn.h"

namespace tudp::tasks {
namespace {

struct PushButtonsParams {
  double base_half = 0.035, base_h = 0.02;  // each button's coloured base
  double cap_r = 0.02, cap_h = 0.012;       // the cap, sitting on the base
  double travel = 0.012;                    // how far a cap can go down (m)
  double spring = 300.0;                    // N/m
  double preload = 0.01;                    // the spring's rest lies this far above the cap's top stop
  double cap_mass = 0.02, cap_damping = 1.0;
  double pressed_at = 0.001;            // m
  double above = 0.083;                 // the waypoint above a button (m, from the cap top)
  double press_depth = 0.006;           // how far the fingertips go below the cap top
  double fingertip_below_tcp = 0.0095;  // the pads' lower edge under the TCP (PANDA.md)
  double boundary_half = 0.15, min_distance = 0.10;
  SpawnSpec spawn{0.10, 0.35, -0.25, 0.25, -kPi, kPi};
};

// RLBench's list without red and lime: index 0 = maroon
std::vector<NamedColor> button_colors() {
  std::vector<NamedColor> out;
  for (const auto& c : colors()) {
    if (c.name != "red" && c.name != "lime") out.push_back(c);
  }
  return out;
}

// the p-th ordered triple of distinct indices in [0, n), lexicographic
std::array<int, 3> permutation(int p, int n) {
  int count = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        if (i == j || j == k || i == k) continue;
        if (count++ == p) return {i, j, k};
      }
    }
  }
  return {0, 1, 2};
}

struct PushButtonsScene : TaskScene {
  std::array<sim::ArticulationId, 3> buttons;
  int progress = 0;                     // how many buttons of the order have been pressed in turn (latched)
  std::array<bool, 3> shown_pressed{};  // caps turned green
};

sim::ArticulationSpec button_spec(const PushButtonsParams& p, int i) {
  sim::ArticulationSpec a;
  a.name = "button" + std::to_string(i);
  a.base_shapes = {box(Vec3(p.base_half, p.base_half, p.base_h / 2), Vec3(0, 0, p.base_h / 2), kMetal)};
  sim::ArticulationLinkSpec cap;
  cap.name = "cap";
  cap.joint = sim::JointType::kPrismatic;
  cap.X_PJ = sim::make_pose(Vec3(0, 0, p.base_h + p.cap_h / 2));
  cap.axis = -Vec3::UnitZ();  // q > 0: pressed down
  cap.lower = 0.0;
  cap.upper = p.travel;
  cap.spring_stiffness = p.spring;
  cap.spring_rest_q = -p.preload;
  cap.damping = p.cap_damping;
  cap.mass_kg = p.cap_mass;
  cap.shapes = {cylinder(p.cap_r, p.cap_h, Pose::Identity(), sim::Rgba{1, 0, 0, 1})};
  a.links.push_back(cap);
  return a;
}

class PushButtons : public Task {
 public:
  std::string name() const override { return "push_buttons"; }
  int variations() const override { return 50; }
  std::vector<std::string> templates() const override {
    return {"push the {} button", "press the {} button", "push down the button with the {}"};
  }
  std::vector<std::string> instructions(int v) const override {
    const auto names = target_names(v);
    std::string push = "push the " + names[0] + " button", press = "press the " + names[0] + " button",
                down = "push down the button with the " + names[0] + " base";
    for (size_t k = 1; k < names.size(); ++k) {
      push += ", then push the " + names[k] + " button";
      press += ", then press the " + names[k] + " button";
      down += ", then the " + names[k] + " one";
    }
    return {push, press, down};
  }
  bool single_view() const override { return true; }
  double reference_keyframes() const override { return 3.8; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    auto s = std::make_unique<PushButtonsScene>();
    for (int i = 0; i < 3; ++i)
      s->buttons[static_cast<size_t>(i)] = world.add_articulation(button_spec(params_, i));
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int v, const Pose& X_WF, Rng& rng) const override {
    auto& s = static_cast<PushButtonsScene&>(scene);
    s.progress = 0;
    s.shown_pressed = {};
    const auto palette = button_colors();
    const auto perm = permutation(v / 3, static_cast<int>(palette.size()));
    const int n = 1 + v % 3;
    std::array<int, 3> color = perm;
    for (int i = n; i < 3; ++i) {
      // a colour used by no other button
      int c = 0;
      do {
        c = static_cast<int>(rng.below(palette.size()));
      } while (std::find(color.begin(), color.begin() + i, c) != color.begin() + i ||
               std::find(perm.begin(), perm.begin() + n, c) != perm.begin() + n);
      color[static_cast<size_t>(i)] = c;
    }
    BoundarySampler sampler(params_.boundary_half, params_.boundary_half, params_.min_distance);
    for (int i = 0; i < 3; ++i) {
      const auto id = s.buttons[static_cast<size_t>(i)];
      const auto place = sampler.sample(rng, params_.base_half * std::numbers::sqrt2, -kPi, kPi);
      const Placement p = place.value_or(Placement{Vec3(0.12 * (i - 1), 0, 0), 0.0});
      world.set_articulation_pose(id, X_WF * sim::yaw_pose(p.position, p.yaw));
      world.set_joint_position(id, 0, 0.0);
      world.set_part_color(world.articulation_part(id, -1),
                           palette[static_cast<size_t>(color[static_cast<size_t>(i)])].rgba);
      world.set_part_color(world.articulation_part(id, 0), sim::Rgba{1, 0, 0, 1});
    }
  }

  std::vector<Waypoint> waypoints(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const PushButtonsScene&>(scene);
    std::vector<Waypoint> out;
    for (int i = 0; i < 1 + s.variation % 3; ++i) {
      const Pose X_WC = world.part_pose(world.articulation_part(s.buttons[static_cast<size_t>(i)], 0));
      const Vec3 top = X_WC * Vec3(0, 0, params_.cap_h / 2);
      const double yaw = std::atan2(X_WC.linear()(1, 0), X_WC.linear()(0, 0));
      const sim::Quat down(tcp_down(yaw));
      const Vec3 press = top + Vec3(0, 0, params_.fingertip_below_tcp - params_.press_depth);
      out.push_back({"above button " + std::to_string(i + 1),
                     sim::make_pose(top + Vec3(0, 0, params_.above), down),
                     false,
                     false,
                     false,
                     {}});
      out.push_back(
          {"press button " + std::to_string(i + 1), sim::make_pose(press, down), false, true, true, {}});
    }
    return out;
  }

  void update(sim::World& world, TaskScene& scene) const override {
    auto& s = static_cast<PushButtonsScene&>(scene);
    const int n = 1 + s.variation % 3;
    for (int i = 0; i < 3; ++i) {
      const auto id = s.buttons[static_cast<size_t>(i)];
      if (!s.shown_pressed[static_cast<size_t>(i)] && world.joint_position(id, 0) > params_.pressed_at) {
        s.shown_pressed[static_cast<size_t>(i)] = true;
        world.set_part_color(world.articulation_part(id, 0), sim::Rgba{0, 1, 0, 1});  // pressed shows green
      }
    }
    // the ordered condition set: wait for the next button of the order; in one step it may move on
    // over several buttons held down at once
    while (s.progress < n &&
           world.joint_position(s.buttons[static_cast<size_t>(s.progress)], 0) > params_.pressed_at)
      ++s.progress;
  }

  Success evaluate(const sim::World& /*world*/, const TaskScene& scene) const override {
    const auto& s = static_cast<const PushButtonsScene&>(scene);
    const int n = 1 + s.variation % 3;
    Success r;
    r.success = s.progress >= n;
    for (int k = 0; k < n; ++k)
      r.conditions.push_back({"button " + std::to_string(k + 1) + " pressed in order", s.progress > k});
    return r;
  }

 private:
  std::vector<std::string> target_names(int v) const {
    const auto palette = button_colors();
    const auto perm = permutation(v / 3, static_cast<int>(palette.size()));
    std::vector<std::string> names;
    for (int k = 0; k < 1 + v % 3; ++k)
      names.emplace_back(palette[static_cast<size_t>(perm[static_cast<size_t>(k)])].name);
    return names;
  }
  PushButtonsParams params_;
};

}  // namespace

std::unique_ptr<Task> make_push_buttons() {
  return std::make_unique<PushButtons>();
}

}  // namespace tudp::tasks
