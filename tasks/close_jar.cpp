// close_jar
//
// Description: two open jars (hollow: a bottom and a ring of 16 wall staves) and one lid (a disc with
// a square knob on top, graspable) on the table. The robot grasps the lid by its knob, lifts it,
// moves 0.125 m above the jar of the variation's colour, lowers the lid onto the jar's rim while
// turning it a quarter turn clockwise (seen from above), releases it and backs off.
//
// Randomizations: the task frame F (the lid's bottom centre, on the table) at a uniform position
// with x in [0.10, 0.28] and y in [-0.12, 0.16], yaw uniform in [-0.6 pi, 0.6 pi]; the lid at F's
// origin, square with F. Variation v: the target is jar v % 2, coloured colors[v]; the other jar
// gets a colour uniform among the 19 others. Per episode, both jars are re-sampled by rejection
// sampling in the box x in [0.07, 0.25], y in [-0.17, 0.17] of F (beyond the hand over the lid),
// footprint discs of radius 0.035 m inside it and apart (centres in x [0.105, 0.215], y [-0.135,
// 0.135], at least 0.07 m apart), yaw uniform in [-pi, pi].
//
// Success: the lid overlaps the success volume over the target jar (a box of half size 5 x 5 x 4 mm
// centred 0.05 m above the jar's origin, which is at its mid-height: the disc of a lid resting on the
// rim) ("lid on the target jar"). Nothing-grasped is not required (the corrected condition of
// PerAct's RLBench).
#include <cmath>
#include <numbers>

#include "sim/error.h"
#include "tasks/colors.h"
#include "tasks/scene_util.h"
#include "tasks/spawn.h"

namespace tudp::tasks {
namespace {

struct CloseJarParams {
  // the jar (its frame at the centre of its mid-height)
  double jar_radius = 0.03, jar_height = 0.09, jar_wall = 0.004, jar_bottom = 0.006;
  int jar_staves = 16;
  double jar_mass = 0.3, jar_friction = 0.8;
  // the lid (its frame at the bottom centre): a disc and a square knob, which the fingers grip (Bullet's
  // cylinders and many-sided hulls slip out of a two-pad squeeze; box faces hold)
  double lid_radius = 0.034, disc_height = 0.008;
  double knob_half = 0.02, knob_height = 0.024;
  double lid_mass = 0.08, lid_friction = 0.8;
  sim::Rgba lid_color{0.72F, 0.72F, 0.75F, 1.0F};
  // jar spawning: a box in F (centre, half sizes), a footprint disc per jar
  Vec3 jar_box_centre = Vec3(0.16, 0.0, 0.0);
  double jar_box_half_x = 0.09, jar_box_half_y = 0.17;
  double jar_footprint = 0.035;  // the radius of a jar's footprint disc in the sampler
  double min_distance = 0.01;    // between jar centres (RLBench's; the footprints keep them further)
  double yaw_lo = -kPi, yaw_hi = kPi;
  int sample_failures = 100;
  int layout_tries = 50;
  // the success volume, in the jar frame
  Vec3 volume_centre = Vec3(0, 0, 0.05);
  Vec3 volume_half = Vec3(0.005, 0.005, 0.004);
  // waypoints (m, rad)
  double grasp_dz = 0.002;  // TCP above the knob's centre (the pads span +-9 mm: 5 mm over the disc)
  double approach = 0.08;   // above the lid before the grasp
  double lift = 0.10;
  double above_jar = 0.125;  // TCP above the target jar's origin (RLBench's waypoint3)
  double drop_gap = 0.003;   // the lid's bottom over the rim on release
  double turn = kPi / 2;     // clockwise, while lowering
  double retreat = 0.06;
  SpawnSpec spawn{0.10, 0.28, -0.12, 0.16, -0.6 * kPi, 0.6 * kPi};
};

struct CloseJarScene : TaskScene {
  sim::BodyId jars[2];
  sim::BodyId lid;
  int other_color = 0;
};

// a hollow jar: a bottom disc and a ring of wall staves, its frame at the centre of its mid-height
sim::BodySpec jar_spec(const CloseJarParams& p, int i) {
  sim::BodySpec b;
  b.name = "jar" + std::to_string(i);
  const double h = p.jar_height;
  b.shapes.push_back(cylinder(p.jar_radius, p.jar_bottom,
                              sim::make_pose(Vec3(0, 0, -h / 2 + p.jar_bottom / 2)), sim::Rgba{}));
  const double r = p.jar_radius - p.jar_wall / 2;  // the staves' centre line
  const double half_w = r * std::tan(kPi / p.jar_staves);
  const double wall_h = h - p.jar_bottom;
  for (int k = 0; k < p.jar_staves; ++k) {
    const double a = 2 * kPi * k / p.jar_staves;
    const Pose X =
        sim::yaw_pose(Vec3::Zero(), a) * sim::make_pose(Vec3(r, 0, -h / 2 + p.jar_bottom + wall_h / 2));
    b.shapes.push_back(
        sim::ShapeInstance{sim::Box{Vec3(p.jar_wall / 2, half_w, wall_h / 2)}, X, sim::Rgba{}});
  }
  b.mass_kg = p.jar_mass;
  b.friction = p.jar_friction;
  b.X_W = sim::make_pose(Vec3(0.2 * i, 0.5, 0.2));  // parked under the table until an episode places it
  return b;
}

class CloseJar : public Task {
 public:
  std::string name() const override { return "close_jar"; }
  int variations() const override { return 20; }
  std::vector<std::string> templates() const override {
    return {"close the {} jar", "screw on the {} jar lid",
            "grasping the lid, lift it from the table and use it to seal the {} jar",
            "pick up the lid from the table and put it on the {} jar"};
  }
  std::vector<std::string> instructions(int v) const override {
    return fill_all(templates(), std::string(colors()[static_cast<size_t>(v)].name));
  }
  bool single_view() const override { return true; }
  double reference_keyframes() const override { return 6.0; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    const CloseJarParams& p = params_;
    auto s = std::make_unique<CloseJarScene>();
    for (int i = 0; i < 2; ++i) s->jars[i] = world.add_body(jar_spec(p, i));
    sim::BodySpec lid;
    lid.name = "jar_lid";
    lid.shapes = {
        cylinder(p.lid_radius, p.disc_height, sim::make_pose(Vec3(0, 0, p.disc_height / 2)), p.lid_color),
        box(Vec3(p.knob_half, p.knob_half, p.knob_height / 2), Vec3(0, 0, p.disc_height + p.knob_height / 2),
            p.lid_color)};
    lid.mass_kg = p.lid_mass;
    lid.friction = p.lid_friction;
    lid.graspable = true;
    lid.X_W = sim::make_pose(Vec3(0.5, 0.5, 0.2));
    s->lid = world.add_body(lid);
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int v, const Pose& X_WF, Rng& rng) const override {
    const CloseJarParams& p = params_;
    auto& s = static_cast<CloseJarScene&>(scene);
    s.other_color = static_cast<int>(rng.below(19));
    if (s.other_color >= v) ++s.other_color;
    world.set_part_color(world.body_part(s.jars[v % 2]), colors()[static_cast<size_t>(v)].rgba);
    world.set_part_color(world.body_part(s.jars[1 - v % 2]),
                         colors()[static_cast<size_t>(s.other_color)].rgba);
    world.set_body_pose(s.lid, X_WF * sim::make_pose(Vec3(0, 0, 1e-4)));

    std::vector<Placement> placed;
    for (int attempt = 0; attempt < p.layout_tries && placed.size() < 2; ++attempt) {
      BoundarySampler box(p.jar_box_half_x, p.jar_box_half_y, p.min_distance);
      placed.clear();
      for (int i = 0; i < 2; ++i) {
        const auto got = box.sample(rng, p.jar_footprint, p.yaw_lo, p.yaw_hi, p.sample_failures);
        if (!got) break;
        placed.push_back(*got);
      }
    }
    TUDP_DEMAND(placed.size() == 2, "close_jar: no room for the jars");
    for (int i = 0; i < 2; ++i) {
      const Placement& pl = placed[static_cast<size_t>(i)];
      const Vec3 c = p.jar_box_centre + pl.position + Vec3(0, 0, p.jar_height / 2 + 1e-4);
      world.set_body_pose(s.jars[i], X_WF * sim::yaw_pose(c, pl.yaw));
    }
  }

  std::vector<Waypoint> waypoints(const sim::World& /*world*/, const TaskScene& scene) const override {
    const auto& s = static_cast<const CloseJarScene&>(scene);
    const CloseJarParams& p = params_;
    const sim::BodyId lid = s.lid, jar = s.jars[s.variation % 2];
    const double grip = p.disc_height + p.knob_height / 2 + p.grasp_dz;  // TCP over the lid's frame
    // the fingers close across the knob along y of F, so that the hand stays clear of the jars (on +x
    // of F); the yaw lies in (turn/2 - pi/2, turn/2 + pi/2] so that it ends in (-turn/2 - pi/2,
    // -turn/2 + pi/2] after the clockwise turn
    auto grasp_yaw = [lo = p.turn / 2 - kPi / 2, lid](const sim::World& w) {
      return sim::wrap_angle(yaw_of(w.body_pose(lid)), lo, kPi);
    };
    auto over_lid = [lid, grasp_yaw](double dz) {
      return [lid, grasp_yaw, dz](const sim::World& w) {
        return sim::make_pose(w.body_pose(lid).translation() + Vec3(0, 0, dz),
                              sim::Quat(tcp_down(grasp_yaw(w))));
      };
    };
    // the TCP that puts the held lid's frame `dz` above the target jar's origin, level, turned
    // clockwise by `turn` from where it is (the squeeze tilts the lid a few degrees in the hand: the
    // hand goes where that puts the lid level). Not held (the placement check at reset): the lid
    // at its nominal place in the hand.
    auto over_jar = [lid, jar, grip, grasp_yaw](double dz, double turn) {
      return [lid, jar, grip, grasp_yaw, dz, turn](const sim::World& w) {
        const Vec3 target = w.body_pose(jar).translation() + Vec3(0, 0, dz);
        if (!w.is_attached(w.body_part(lid))) {
          return sim::make_pose(target + Vec3(0, 0, grip), sim::Quat(tcp_down(grasp_yaw(w) - turn)));
        }
        const Pose X_WL = w.body_pose(lid);
        return sim::yaw_pose(target, yaw_of(X_WL) - turn) * X_WL.inverse() * w.tcp_pose();
      };
    };
    const double rim = p.jar_height / 2;
    return {
        {"above the lid", Pose::Identity(), true, false, false, over_lid(grip + p.approach)},
        {"grasp the lid", Pose::Identity(), false, true, true, over_lid(grip)},
        {"lift the lid", Pose::Identity(), false, true, true, over_lid(grip + p.lift)},
        {"above the target jar", Pose::Identity(), false, false, false, over_jar(p.above_jar - grip, 0.0)},
        {"lower and turn the lid onto the jar", Pose::Identity(), true, true, true,
         over_jar(rim + p.drop_gap, p.turn)},
        // straight up from the released lid, the hand as it is
        {"back off", Pose::Identity(), true, false, true,
         [jar, z = rim + p.drop_gap + grip + p.retreat](const sim::World& w) {
           return sim::make_pose(w.body_pose(jar).translation() + Vec3(0, 0, z),
                                 sim::Quat(tcp_down(yaw_of(w.tcp_pose()))));
         }},
    };
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const CloseJarScene&>(scene);
    const Pose X_WV = world.body_pose(s.jars[s.variation % 2]) * sim::make_pose(params_.volume_centre);
    const bool on = body_in_volume(world, s.lid, X_WV, params_.volume_half);
    return {on, {{"lid on the target jar", on}}};
  }

 private:
  CloseJarParams params_;
};

}  // namespace

std::unique_ptr<Task> make_close_jar() {
  return std::make_unique<CloseJar>();
}

}  // namespace tudp::tasks
