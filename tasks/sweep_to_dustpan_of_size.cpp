// sweep_to_dustpan_of_size
//
// Description: a push broom (graspable) stands on its head behind a small heap of five pieces of
// dirt; two dustpans, a tall one (high walls, an upright handle) and a short one (low walls, a stub
// of a handle behind), sit side by side beyond the heap, their mouths facing it. The robot grasps the
// top of the broom's handle from above, lifts the head just clear of the table, turns it square to
// the chosen dustpan behind the heap, sweeps the dirt to the dustpan's mouth and on into it.
//
// Randomizations: the task frame F at a uniform position with x in [0.22, 0.28] and y in [-0.08,
// 0.08], yaw uniform in [-pi, pi]; the broom, the dirt and the dustpans sit at fixed places in F (as
// in RLBench's model; the PerAct data moves nothing else). Variation v: 0 the tall dustpan (on +x_F),
// 1 the short one (on -x_F).
//
// Keyposes: the hand's x reaches about 2 cm past PerAct's keypose bounds (0.45 m against 0.43): the
// scene spans 0.2 m and its yaw is free.
//
// Success: each of the 5 dirt pieces has some part inside the chosen dustpan's success volume (over
// its floor behind the lip, between its walls, up to their top; RLBench's proximity sensor detects
// any part of a piece) ("dirt i in the {tall|short} dustpan").
#include <cmath>
#include <numbers>

#include "tasks/scene_util.h"

namespace tudp::tasks {
namespace {

// a dustpan in its frame P: the origin at the middle of its mouth on the table, x_P into the pan
struct DustpanParams {
  double inner_width, depth;  // between the side walls; from the mouth to the back wall (m)
  double wall_height, wall_thickness = 0.006;
  double floor_thickness = 0.002, lip_length = 0.02;  // the lip ramps from the table up to the floor
  bool upright_handle;  // tall: a handle rising behind; short: a stub sticking out behind
  double handle_length;
  double handle_half = 0.008;
  double handle_tilt = 0.35;  // the upright handle leans back from vertical (rad)
};

struct SweepParams {
  // the broom in its frame B: the origin at the middle of the head's bottom, x_B along the head
  double head_half_length = 0.065, head_half_depth = 0.02;
  double bristle_height = 0.012, block_height = 0.016, block_half_depth = 0.016;
  double handle_half = 0.009, handle_length = 0.33;
  double broom_mass = 0.25, broom_friction = 0.5;
  sim::Rgba bristle_color{0.16F, 0.12F, 0.10F, 1.0F};
  Vec3 broom_F = Vec3(0.0, -0.154, 0.0);  // the head's centre; the head along x_F
  // the dirt: small flat pieces, light, with friction enough that they stop where they are pushed
  double dirt_half = 0.0065, dirt_half_height = 0.005, dirt_mass = 0.01, dirt_friction = 0.6;
  sim::Rgba dirt_color{0.22F, 0.22F, 0.24F, 1.0F};
  // a small heap (within 2.5 cm of its centre) that the head pushes as one
  Vec3 dirt_centre_F = Vec3(0.0, -0.09, 0);
  std::array<Vec3, 5> dirt_F = {Vec3(-0.018, -0.098, 0), Vec3(0.0, -0.106, 0), Vec3(0.017, -0.096, 0),
                                Vec3(-0.008, -0.078, 0), Vec3(0.012, -0.076, 0)};
  std::array<double, 5> dirt_yaw = {0.3, -0.2, 0.4, 0.1, -0.3};
  // the dustpans: [0] tall, [1] short; the middle of each mouth in F, each facing the heap's centre
  // (the head sweeps along the pan's axis through the heap)
  std::array<DustpanParams, 2> pans = {DustpanParams{0.16, 0.13, 0.055, 0.006, 0.002, 0.02, true, 0.24},
                                       DustpanParams{0.15, 0.11, 0.03, 0.006, 0.002, 0.02, false, 0.08}};
  std::array<Vec3, 2> mouth_F = {Vec3(0.095, 0.075, 0), Vec3(-0.095, 0.075, 0)};
  sim::Rgba pan_color{0.25F, 0.42F, 0.62F, 1.0F};
  // waypoints (m): the TCP below the handle's top at the grasp, the approach over it
  double grasp_below = 0.012, approach = 0.04;
  double sweep_clear = 0.004;  // the bristles over the table while sweeping
  double behind_dirt = 0.015;  // the head's front behind the hindmost piece of dirt, along the sweep
  double mouth_back = 0.0;     // the head's front this far before the mouth at the second point
  double pile_room = 0.035;    // the head's front this far from the back wall at the end
  SpawnSpec spawn{0.22, 0.28, -0.08, 0.08, -kPi, kPi};
};

const char* kSizes[] = {"tall", "short"};

struct SweepScene : TaskScene {
  sim::BodyId broom;
  std::array<sim::BodyId, 5> dirt;
  std::array<sim::BodyId, 2> pans;
};

// the angle a + k * period nearest to `near`
double nearest(double a, double period, double near) {
  return a + period * std::round((near - a) / period);
}

// a dustpan's shapes in its frame P (see DustpanParams)
std::vector<sim::ShapeInstance> dustpan_shapes(const DustpanParams& d, const sim::Rgba& c) {
  std::vector<sim::ShapeInstance> out;
  const double wy = d.inner_width / 2 + d.wall_thickness;  // half the outer width
  // the lip: a plate whose top face rises from the table at the mouth to the floor's top
  const double slope = std::atan2(d.floor_thickness, d.lip_length);
  const double lip_half_t = 0.002;
  const sim::Mat3 R(Eigen::AngleAxisd(-slope, Vec3::UnitY()));
  const Vec3 top_mid(d.lip_length / 2, 0, d.floor_thickness / 2);
  out.push_back({sim::Box{Vec3(d.lip_length / 2 / std::cos(slope), wy, lip_half_t)},
                 sim::make_pose(top_mid - R * Vec3(0, 0, lip_half_t), sim::Quat(R)), c});
  const double floor_len = d.depth - d.lip_length;
  out.push_back(box(Vec3(floor_len / 2, wy, d.floor_thickness / 2),
                    Vec3(d.lip_length + floor_len / 2, 0, d.floor_thickness / 2), c));
  for (int side : {-1, 1}) {
    out.push_back(box(
        Vec3((d.depth + d.wall_thickness) / 2, d.wall_thickness / 2, d.wall_height / 2),
        Vec3((d.depth + d.wall_thickness) / 2, side * (wy - d.wall_thickness / 2), d.wall_height / 2), c));
  }
  out.push_back(box(Vec3(d.wall_thickness / 2, wy, d.wall_height / 2),
                    Vec3(d.depth + d.wall_thickness / 2, 0, d.wall_height / 2), c));
  const double back = d.depth + d.wall_thickness;
  if (d.upright_handle) {
    // from the back wall's top, leaning back
    const sim::Mat3 Rh(Eigen::AngleAxisd(d.handle_tilt, Vec3::UnitY()));
    const Vec3 base(back - d.handle_half, 0, d.wall_height - d.handle_half);
    out.push_back({sim::Box{Vec3(d.handle_half, d.handle_half, d.handle_length / 2)},
                   sim::make_pose(base + Rh * Vec3(0, 0, d.handle_length / 2), sim::Quat(Rh)), c});
  } else {
    out.push_back(box(Vec3(d.handle_length / 2, d.handle_half, d.handle_half),
                      Vec3(back + d.handle_length / 2, 0, d.wall_height - d.handle_half), c));
  }
  return out;
}

class SweepToDustpanOfSize : public Task {
 public:
  std::string name() const override { return "sweep_to_dustpan_of_size"; }
  int variations() const override { return 2; }
  std::vector<std::string> templates() const override {
    return {"sweep dirt to the {} dustpan", "sweep the dirt up into the {} dustpan",
            "use the broom to brush the dirt into the {} dustpan", "clean up the dirt with the {} pan"};
  }
  std::vector<std::string> instructions(int v) const override { return fill_all(templates(), kSizes[v]); }
  bool single_view() const override { return true; }
  double reference_keyframes() const override { return 4.6; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    const SweepParams& p = params_;
    auto s = std::make_unique<SweepScene>();
    for (size_t i = 0; i < 2; ++i) {
      sim::BodySpec pan;
      pan.name = std::string(kSizes[i]) + "_dustpan";
      pan.shapes = dustpan_shapes(p.pans[i], p.pan_color);
      pan.friction = 0.5;
      pan.X_W = sim::make_pose(Vec3(0.4 * static_cast<double>(i), -1.0, 0.2));  // parked under the table
      s->pans[i] = world.add_body(pan);
    }
    for (size_t i = 0; i < 5; ++i) {
      sim::BodySpec d;
      d.name = "dirt" + std::to_string(i);
      d.shapes = {box(Vec3(p.dirt_half, p.dirt_half, p.dirt_half_height), Vec3::Zero(), p.dirt_color)};
      d.mass_kg = p.dirt_mass;
      d.friction = p.dirt_friction;
      d.X_W = sim::make_pose(Vec3(0.05 * static_cast<double>(i), 1.0, 0.2));
      s->dirt[i] = world.add_body(d);
    }
    sim::BodySpec b;
    b.name = "broom";
    const double handle_z = p.bristle_height + p.block_height;
    b.shapes = {box(Vec3(p.head_half_length, p.head_half_depth, p.bristle_height / 2),
                    Vec3(0, 0, p.bristle_height / 2), p.bristle_color),
                box(Vec3(p.head_half_length, p.block_half_depth, p.block_height / 2),
                    Vec3(0, 0, p.bristle_height + p.block_height / 2), kLightWood),
                box(Vec3(p.handle_half, p.handle_half, p.handle_length / 2),
                    Vec3(0, 0, handle_z + p.handle_length / 2), kWood)};
    b.mass_kg = p.broom_mass;
    b.friction = p.broom_friction;
    b.graspable = true;
    b.X_W = sim::make_pose(Vec3(0.5, 1.0, 0.2));
    s->broom = world.add_body(b);
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int /*variation*/, const Pose& X_WF,
                    Rng& /*rng*/) const override {
    const SweepParams& p = params_;
    auto& s = static_cast<SweepScene&>(scene);
    for (size_t i = 0; i < 2; ++i) {
      const Vec3 u = p.mouth_F[i] - p.dirt_centre_F;
      world.set_body_pose(s.pans[i], X_WF * sim::yaw_pose(p.mouth_F[i], std::atan2(u.y(), u.x())));
    }
    for (size_t i = 0; i < 5; ++i) {
      world.set_body_pose(s.dirt[i], X_WF * sim::yaw_pose(p.dirt_F[i] + Vec3(0, 0, p.dirt_half_height + 1e-4),
                                                          p.dirt_yaw[i]));
    }
    world.set_body_pose(s.broom, X_WF * sim::make_pose(p.broom_F + Vec3(0, 0, 1e-4)));
  }

  std::vector<Waypoint> waypoints(const sim::World& /*world*/, const TaskScene& scene) const override {
    const auto& s = static_cast<const SweepScene&>(scene);
    const SweepParams& p = params_;
    const sim::BodyId broom = s.broom, pan = s.pans[static_cast<size_t>(s.variation)];
    const DustpanParams& d = p.pans[static_cast<size_t>(s.variation)];
    const double top = p.bristle_height + p.block_height + p.handle_length;
    // the hand's yaw for the grasp: the fingers square with the handle, the way nearest yaw 0
    auto grasp_yaw = [broom](const sim::World& w) {
      return nearest(yaw_of(w.body_pose(broom)), kPi / 2, 0.0);
    };
    auto over_handle = [broom, grasp_yaw, top](double dz) {
      return [broom, grasp_yaw, top, dz](const sim::World& w) {
        return sim::make_pose(w.body_pose(broom) * Vec3(0, 0, top + dz), sim::Quat(tcp_down(grasp_yaw(w))));
      };
    };
    // the TCP that puts the held broom's head with its front `front` along the pan's axis from the
    // mouth, square to the axis and `sweep_clear` over the table; `front` nullopt: `behind_dirt`
    // behind the hindmost piece of dirt (the axis runs through the heap). Not held (the placement
    // check at reset): the broom at its nominal place in the hand.
    auto head_at = [this, broom, pan, dirt = s.dirt, grasp_yaw, top](std::optional<double> front) {
      return [this, broom, pan, dirt, grasp_yaw, top, front](const sim::World& w) {
        const SweepParams& q = params_;
        const Pose X_WP = w.body_pose(pan);
        const Vec3 u = X_WP.linear().col(0);  // into the pan, horizontal
        const Vec3 m = X_WP.translation();
        double f = 0.0;
        if (front) {
          f = *front;
        } else {
          for (sim::BodyId b : dirt) f = std::min(f, (w.body_pose(b).translation() - m).dot(u));
          f -= q.dirt_half * std::sqrt(2.0) + q.behind_dirt;
        }
        const Pose X_WB = w.body_pose(broom);
        const double yaw = nearest(std::atan2(u.y(), u.x()) + kPi / 2, kPi, yaw_of(X_WB));
        const Vec3 c = m + u * (f - q.head_half_depth) + Vec3(0, 0, q.sweep_clear);
        const Pose X_WBd = sim::yaw_pose(c, yaw);
        Pose X_BT;
        if (w.is_attached(w.body_part(broom))) {
          X_BT = X_WB.inverse() * w.tcp_pose();
        } else {
          X_BT = X_WB.inverse() *
                 sim::make_pose(X_WB * Vec3(0, 0, top - q.grasp_below), sim::Quat(tcp_down(grasp_yaw(w))));
        }
        return X_WBd * X_BT;
      };
    };
    return {
        {"above the broom's handle", Pose::Identity(), true, false, false,
         over_handle(p.approach - p.grasp_below)},
        {"grasp the broom's handle", Pose::Identity(), false, true, true, over_handle(-p.grasp_below)},
        {"the broom square to the dustpan behind the dirt", Pose::Identity(), false, true, true,
         head_at(std::nullopt)},
        {"sweep the dirt to the dustpan", Pose::Identity(), false, true, true, head_at(-p.mouth_back)},
        {"sweep the dirt into the dustpan", Pose::Identity(), false, true, true,
         head_at(d.depth - p.pile_room)},
    };
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const SweepScene&>(scene);
    const auto v = static_cast<size_t>(s.variation);
    const DustpanParams& d = params_.pans[v];
    Success out{true, {}};
    // the volume in the pan's frame (x from its mouth, z from the table)
    const Pose X_WV =
        world.body_pose(s.pans[v]) * sim::make_pose(Vec3((d.lip_length + d.depth) / 2, 0, d.wall_height / 2));
    const Vec3 half((d.depth - d.lip_length) / 2, d.inner_width / 2, d.wall_height / 2);
    for (size_t i = 0; i < 5; ++i) {
      const bool in = body_in_volume(world, s.dirt[i], X_WV, half);
      out.conditions.push_back({"dirt " + std::to_string(i) + " in the " + kSizes[v] + " dustpan", in});
      out.success = out.success && in;
    }
    return out;
  }

 private:
  SweepParams params_;
};

}  // namespace

std::unique_ptr<Task> make_sweep_to_dustpan_of_size() {
  return std::make_unique<SweepToDustpanOfSize>();
}

}  // namespace tudp::tasks
