// light_bulb_in
//
// Description: two bulb holders (cups on a pedestal: a solid foot and a ring of 12 wall staves), each
// holding a light bulb upright (a screw base below a round glass, graspable), and a lamp (a foot, a
// post and an upward socket: a cup like a holder's). The robot grasps the bulb of the holder of the
// variation's colour by its glass (just above the glass's centre, the fingers across it), lifts it
// out, moves above the lamp, lowers the screw base into the socket, turns the bulb a quarter turn
// clockwise (seen from above) as if screwing it in, releases it there and backs off.
//
// Randomizations: the task frame F (the middle of the keyposes, on the table) at a uniform position
// with x in [0.13, 0.28] and y in [-0.15, 0.15], yaw uniform in [-pi, pi]; the lamp at (0.08, 0) in
// F. Per episode, as RLBench's init_episode does, both holders (their bulbs standing in them) are
// re-sampled by rejection sampling in the spawn boundary, the box x in [-0.14, 0.04], y in [-0.16,
// 0.16] of F: footprint discs of radius 0.034 m inside it, clear of each other (RLBench's minimum
// distance 0.01 m) and of the lamp (a disc of radius 0.10 m about it, the hand's room over the
// lamp's foot), yaw uniform in [-pi, pi] (the whole draw repeated, from the same generator, if a
// holder finds no room). Variation v: the target is holder v % 2, coloured colors[v]; the other
// holder gets a colour uniform among the 19 others. The grasp's yaw (the bulb is round) is the one
// of 12 (mod pi) whose fingers close most nearly at right angles to the other holder and the lamp.
//
// Success: the target bulb overlaps the success volume in the lamp's socket (a box of half size
// 4 x 4 x 6 mm centred 8 mm above the socket's floor: where the screw base of a bulb standing in the
// socket is) ("bulb in the lamp"), and nothing is attached to the gripper ("nothing grasped").
#include <cmath>
#include <numbers>

#include "sim/error.h"
#include "tasks/colors.h"
#include "tasks/scene_util.h"
#include "tasks/spawn.h"

namespace tudp::tasks {
namespace {

struct LightBulbParams {
  // the bulb (its frame at the bottom centre of its screw base, the glass up)
  double screw_r = 0.013, screw_len = 0.028;
  // the foot contact under the screw base: a small square plate inside the screw's footprint, its
  // lowest part (a cylinder standing on a face gets one contact point from Bullet and topples like a
  // pencil on its tip; a box on a box gets four). The screw's cylinder starts `lift_screw` above it
  double contact_half = 0.009, contact_h = 0.002, lift_screw = 0.001;
  double glass_r = 0.025, glass_at = 0.051;  // the glass's centre over the bulb's frame
  double bulb_mass = 0.05, bulb_friction = 0.6;
  sim::Rgba glass_color{0.96F, 0.95F, 0.82F, 1.0F};
  sim::Rgba screw_color{0.70F, 0.70F, 0.72F, 1.0F};
  // a cup (a holder's, the socket's): a solid foot `floor` high under a ring of staves `wall_h` high,
  // inner radius `cup_inner` (1.5 mm around the screw base), walls `cup_wall` thick. The walls stop
  // 4 mm under the glass of a bulb standing in the cup
  double cup_inner = 0.0145, cup_wall = 0.005, wall_h = 0.022;
  int cup_staves = 12;
  // the holder's foot, a square block `holder_floor` high: the grasp at a plausible height (0.83 m)
  double holder_floor = 0.026, holder_foot_half = 0.024;
  // the holders' spawn boundary in F (RLBench's: min distance 0.01 m, yaw over +-pi), the room kept
  // about the lamp, and the draws of both holders before giving up
  Vec3 boundary_at = Vec3(-0.05, 0.0, 0.0);
  double boundary_half_x = 0.09, boundary_half_y = 0.16, min_distance = 0.01;
  double lamp_room = 0.10;
  int layout_tries = 20;
  // grasp yaws tried (over a half turn)
  int grasp_yaws = 12;
  // the lamp in F: a foot disc, a post, the socket (a cup on a square plate: box on box, as under
  // the holders' bulbs) on top
  Vec3 lamp_at = Vec3(0.08, 0.0, 0.0);
  double lamp_foot_r = 0.05, lamp_foot_h = 0.012, post_r = 0.01;
  double socket_floor_z = 0.17, socket_floor = 0.006;  // the floor's top over the table, its thickness
  sim::Rgba lamp_color{0.15F, 0.15F, 0.17F, 1.0F};
  sim::Rgba socket_color{0.75F, 0.70F, 0.55F, 1.0F};
  // the success volume, in the lamp's frame over the socket's floor
  double volume_dz = 0.008;
  Vec3 volume_half = Vec3(0.004, 0.004, 0.006);
  // waypoints (m, rad)
  double grasp_dz = 0.005;    // the TCP over the glass's centre ("just above the glass")
  double approach = 0.08;     // above the grasp before it
  double lift = 0.08;         // above the grasp after it (the screw base 6 cm clear of the walls)
  double above_lamp = 0.06;   // the bulb's bottom over the socket's rim, before lowering
  double insert_gap = 0.003;  // the bulb's bottom over the socket's floor while it turns
  double turn = kPi / 2;      // clockwise
  double retreat = 0.06;
  SpawnSpec spawn{0.13, 0.28, -0.15, 0.15, -kPi, kPi};
};

struct LightBulbScene : TaskScene {
  sim::BodyId holders[2], bulbs[2];
  sim::BodyId lamp;
  int other_color = 0;
  Placement placed[2];  // the holders in F
};

// the staves of a cup whose floor's top is at `floor_z` in the part frame
void add_cup_wall(const LightBulbParams& p, double floor_z, const sim::Rgba& color,
                  std::vector<sim::ShapeInstance>& shapes) {
  const double r = p.cup_inner + p.cup_wall / 2;  // the staves' centre line
  const double half_w = (p.cup_inner + p.cup_wall) * std::tan(kPi / p.cup_staves);
  for (int k = 0; k < p.cup_staves; ++k) {
    const Pose X = sim::yaw_pose(Vec3::Zero(), 2 * kPi * k / p.cup_staves) *
                   sim::make_pose(Vec3(r, 0, floor_z + p.wall_h / 2));
    shapes.push_back(sim::ShapeInstance{sim::Box{Vec3(p.cup_wall / 2, half_w, p.wall_h / 2)}, X, color});
  }
}

class LightBulbIn : public Task {
 public:
  std::string name() const override { return "light_bulb_in"; }
  int variations() const override { return 20; }
  std::vector<std::string> templates() const override {
    return {"screw in the {} light bulb", "screw the light bulb from the {} holder into the lamp",
            "pick up the light bulb from the {} stand, lift it up to just above the lamp, then screw it "
            "down into the lamp in a clockwise fashion",
            "put the light bulb from the {} casing into the lamp"};
  }
  std::vector<std::string> instructions(int v) const override {
    return fill_all(templates(), std::string(colors()[static_cast<size_t>(v)].name));
  }
  bool single_view() const override { return false; }
  double reference_keyframes() const override { return 7.0; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    const LightBulbParams& p = params_;
    auto s = std::make_unique<LightBulbScene>();
    for (int i = 0; i < 2; ++i) {
      // a holder (its frame on the table at its centre), static, coloured per episode
      sim::BodySpec h;
      h.name = "bulb_holder" + std::to_string(i);
      h.shapes = {box(Vec3(p.holder_foot_half, p.holder_foot_half, p.holder_floor / 2),
                      Vec3(0, 0, p.holder_floor / 2), sim::Rgba{})};
      add_cup_wall(p, p.holder_floor, sim::Rgba{}, h.shapes);
      h.X_W = sim::make_pose(Vec3(0.2 * i, 0, -1.0));  // out of the way until an episode places it
      s->holders[i] = world.add_body(h);

      sim::BodySpec b;
      b.name = "bulb" + std::to_string(i);
      b.shapes = {
          box(Vec3(p.contact_half, p.contact_half, p.contact_h / 2), Vec3(0, 0, p.contact_h / 2),
              p.screw_color),
          cylinder(p.screw_r, p.screw_len - p.lift_screw,
                   sim::make_pose(Vec3(0, 0, (p.screw_len + p.lift_screw) / 2)), p.screw_color),
          sim::ShapeInstance{sim::Sphere{p.glass_r}, sim::make_pose(Vec3(0, 0, p.glass_at)), p.glass_color}};
      b.mass_kg = p.bulb_mass;
      b.friction = p.bulb_friction;
      b.graspable = true;
      b.X_W = sim::make_pose(Vec3(0.2 * i, 0.5, 0.2));  // parked under the table until an episode places it
      s->bulbs[i] = world.add_body(b);
    }
    // the lamp (its frame on the table under the socket), static
    sim::BodySpec lamp;
    lamp.name = "lamp";
    const double floor_lo = p.socket_floor_z - p.socket_floor;
    lamp.shapes = {
        cylinder(p.lamp_foot_r, p.lamp_foot_h, sim::make_pose(Vec3(0, 0, p.lamp_foot_h / 2)), p.lamp_color),
        cylinder(p.post_r, floor_lo - p.lamp_foot_h,
                 sim::make_pose(Vec3(0, 0, (floor_lo + p.lamp_foot_h) / 2)), p.lamp_color),
        box(Vec3(p.cup_inner + p.cup_wall, p.cup_inner + p.cup_wall, p.socket_floor / 2),
            Vec3(0, 0, floor_lo + p.socket_floor / 2), p.socket_color)};
    add_cup_wall(p, p.socket_floor_z, p.socket_color, lamp.shapes);
    lamp.X_W = sim::make_pose(Vec3(0, 0.5, -1.0));
    s->lamp = world.add_body(lamp);
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int v, const Pose& X_WF, Rng& rng) const override {
    const LightBulbParams& p = params_;
    auto& s = static_cast<LightBulbScene&>(scene);
    s.other_color = static_cast<int>(rng.below(19));
    if (s.other_color >= v) ++s.other_color;
    world.set_part_color(world.body_part(s.holders[v % 2]), colors()[static_cast<size_t>(v)].rgba);
    world.set_part_color(world.body_part(s.holders[1 - v % 2]),
                         colors()[static_cast<size_t>(s.other_color)].rgba);
    // both holders in the spawn boundary, clear of the lamp
    const double radius = p.holder_foot_half * std::sqrt(2.0);
    bool placed = false;
    for (int t = 0; t < p.layout_tries && !placed; ++t) {
      BoundarySampler sampler(p.boundary_half_x, p.boundary_half_y, p.min_distance);
      sampler.occupy(p.lamp_at - p.boundary_at, p.lamp_room);
      placed = true;
      for (int i = 0; i < 2 && placed; ++i) {
        const auto q = sampler.sample(rng, radius, -kPi, kPi);
        if (q) s.placed[i] = Placement{q->position + p.boundary_at, q->yaw};
        placed = q.has_value();
      }
    }
    TUDP_DEMAND(placed, "light_bulb_in: no room for the bulb holders");
    for (int i = 0; i < 2; ++i) {
      const Pose X_FH = sim::yaw_pose(s.placed[i].position, s.placed[i].yaw);
      world.set_body_pose(s.holders[i], X_WF * X_FH);
      world.set_body_pose(s.bulbs[i], X_WF * X_FH * sim::make_pose(Vec3(0, 0, p.holder_floor + 1e-4)));
    }
    world.set_body_pose(s.lamp, X_WF * sim::make_pose(p.lamp_at));
  }

  std::vector<Waypoint> waypoints(const sim::World& /*world*/, const TaskScene& scene) const override {
    const auto& s = static_cast<const LightBulbScene&>(scene);
    const LightBulbParams& p = params_;
    const sim::BodyId bulb = s.bulbs[s.variation % 2], lamp = s.lamp;
    const double grip = p.glass_at + p.grasp_dz;  // the TCP over the bulb's frame
    // the fingers close most nearly at right angles to the other holder and to the lamp (the bulb is
    // round), so that fingers and hand stay clear of both; the yaw in (turn/2 - pi/2, turn/2 + pi/2],
    // so that it ends in (-turn/2 - pi/2, -turn/2 + pi/2] after the clockwise turn
    const int k = s.variation % 2;
    const Vec3 at = s.placed[k].position;
    const Vec3 to_other = s.placed[1 - k].position - at, to_lamp = p.lamp_at - at;
    double best = 1e9, best_yaw = 0.0;
    for (int i = 0; i < p.grasp_yaws; ++i) {
      const double yaw_F = kPi * i / p.grasp_yaws;
      const Vec3 c(-std::sin(yaw_F), std::cos(yaw_F), 0.0);  // the fingers' closing direction in F
      // the nearer an obstacle, the more it weighs
      const double cost = std::abs(c.dot(to_other.normalized())) / to_other.norm() +
                          std::abs(c.dot(to_lamp.normalized())) / to_lamp.norm();
      if (cost < best - 1e-12) {
        best = cost;
        best_yaw = yaw_F;
      }
    }
    const double grasp_yaw = sim::wrap_angle(yaw_of(s.X_WF) + best_yaw, p.turn / 2 - kPi / 2, kPi);
    // the TCP `dz` over the glass's centre where it is now (a bulb leaning in its cup: over the
    // glass, not its foot); held, `dz` straight up from where the hand is
    auto over_bulb = [bulb, grasp_yaw, glass = p.glass_at](double dz) {
      return [bulb, grasp_yaw, glass, dz](const sim::World& w) {
        if (w.is_attached(w.body_part(bulb))) {
          Pose X_WT = w.tcp_pose();
          X_WT.translation().z() += dz;
          return X_WT;
        }
        return sim::make_pose(w.body_pose(bulb) * Vec3(0, 0, glass) + Vec3(0, 0, dz),
                              sim::Quat(tcp_down(grasp_yaw)));
      };
    };
    // the TCP that puts the held bulb's frame `dz` over the socket's floor, upright, turned
    // clockwise by `turn` from where it is (the squeeze tilts the bulb a little in the hand: the hand
    // goes where that puts the bulb upright). Not held (the placement check at reset): the bulb at its
    // nominal place in the hand
    auto over_socket = [this, bulb, lamp, grip, grasp_yaw](double dz, double turn) {
      return [this, bulb, lamp, grip, grasp_yaw, dz, turn](const sim::World& w) {
        const Vec3 target = w.body_pose(lamp).translation() + Vec3(0, 0, params_.socket_floor_z + dz);
        if (!w.is_attached(w.body_part(bulb))) {
          return sim::make_pose(target + Vec3(0, 0, grip), sim::Quat(tcp_down(grasp_yaw - turn)));
        }
        const Pose X_WB = w.body_pose(bulb);
        return Pose(sim::yaw_pose(target, yaw_of(X_WB) - turn) * X_WB.inverse() * w.tcp_pose());
      };
    };
    return {
        {"above the bulb", Pose::Identity(), true, false, false, over_bulb(p.grasp_dz + p.approach)},
        {"grasp the bulb", Pose::Identity(), false, true, true, over_bulb(p.grasp_dz)},
        {"lift the bulb", Pose::Identity(), false, true, true, over_bulb(p.lift)},
        {"above the lamp", Pose::Identity(), false, false, false, over_socket(p.wall_h + p.above_lamp, 0.0)},
        {"lower the bulb into the socket", Pose::Identity(), false, true, true,
         over_socket(p.insert_gap, 0.0)},
        {"screw the bulb in and release it", Pose::Identity(), true, true, true,
         over_socket(p.insert_gap, p.turn)},
        // straight up from the released bulb, the hand as it is
        {"back off", Pose::Identity(), true, false, true,
         [lamp, z = p.socket_floor_z + p.insert_gap + grip + p.retreat](const sim::World& w) {
           return sim::make_pose(w.body_pose(lamp).translation() + Vec3(0, 0, z),
                                 sim::Quat(tcp_down(yaw_of(w.tcp_pose()))));
         }},
    };
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const LightBulbScene&>(scene);
    const LightBulbParams& p = params_;
    const Pose X_WV = world.body_pose(s.lamp) * sim::make_pose(Vec3(0, 0, p.socket_floor_z + p.volume_dz));
    const bool in = body_in_volume(world, s.bulbs[s.variation % 2], X_WV, p.volume_half);
    const bool free = world.attachments().empty();
    return {in && free, {{"bulb in the lamp", in}, {"nothing grasped", free}}};
  }

 private:
  LightBulbParams params_;
};

}  // namespace

std::unique_ptr<Task> make_light_bulb_in() {
  return std::make_unique<LightBulbIn>();
}

}  // namespace tudp::tasks
