// reach_and_drag
//
// Description: a long stick (graspable) leans on a small rest beside a cube (not graspable), its tip
// on the table, lying across the way from the cube to the target: one of a row of four coloured
// squares. The robot grasps the stick near its raised end (the hand tilted with the stick), lifts
// it, carries it over behind the cube and lowers it there, its tip just over the table, then drags
// the cube onto the target with the low end of the stick.
//
// Randomizations: the task frame F at a uniform position with x in [0.18, 0.32] and y in [-0.15,
// 0.15], yaw uniform in [-pi, pi]; everything sits at fixed places in F (RLBench's reach_and_drag
// moves nothing else): the cube's centre 0.09 m from the target's, its front 1 cm short of the
// square. Variation v colours the target colors[v] and the three distractor squares
// colors[(v + 5) % 20], colors[(v + 6) % 20] and colors[(v + 7) % 20].
//
// Success: any part of the cube inside the target's success volume, a thin box as wide as the square
// from the table up to 1 cm over it (RLBench's proximity sensor on the target: the cube is detected
// as soon as it reaches over the square, not only with its centre there) ("cube on the target").
// Nothing-grasped is not required (RLBench's condition).
#include <cmath>
#include <numbers>

#include "tasks/colors.h"
#include "tasks/scene_util.h"

namespace tudp::tasks {
namespace {

struct ReachAndDragParams {
  // the stick: a flat bar, its frame S at its centre, x_S along it from the tip to the raised end,
  // y_S across (the fingers close on its sides), z_S through its flat faces; flat so that it pushes
  // the cube low (a high push tips it over)
  double stick_length = 0.38, stick_half_width = 0.01, stick_half_height = 0.006;
  double stick_mass = 0.1, stick_friction = 0.8;
  sim::Rgba stick_color = kWood;
  // the rest the raised end leans on (static): its top at rest_height, its edge toward the tip
  // rest_reach from the tip (both horizontal), rest_depth along the stick, rest_width across
  double rest_height = 0.112, rest_reach = 0.32, rest_depth = 0.03, rest_width = 0.06;
  sim::Rgba rest_color = kLightWood;
  // where the tip rests on the table (F) and the stick's heading from the tip to the raised end:
  // beside the cube, already across the drag, so that the hand carries it over without turning
  Vec3 tip_F = Vec3(0.09, -0.275, 0.0);
  double stick_yaw_F = kPi / 2;
  // the cube: its bottom edges are rounded (cylinders of cube_edge_radius): Bullet's box-box contacts
  // catch on the edge of a square even 0.1 mm high, and the pushed cube tips over it
  double cube_half = 0.03, cube_edge_radius = 0.006, cube_mass = 0.1;
  // low: pushed above its friction line, a cube with more friction tips over the square's edge (it
  // slides on a centimetre or two after the stick stops)
  double cube_friction = 0.5;
  sim::Rgba cube_color = kMetal;
  Vec3 cube_F = Vec3(-0.04, -0.24, 0.0);
  // the squares: the target and three distractors, centres in F, sunk into the table to
  // `square_rise` over it (a higher edge trips the sliding cube)
  double square_half = 0.05, square_thickness = 0.002, square_rise = 0.0001;
  Vec3 target_F = Vec3(-0.13, -0.24, 0.0);
  std::array<Vec3, 3> distractors_F = {Vec3(-0.13, -0.12, 0.0), Vec3(-0.13, 0.0, 0.0),
                                       Vec3(-0.13, 0.12, 0.0)};
  std::array<int, 3> distractor_offsets = {5, 6, 7};  // colors[(v + k) % 20]
  double volume_height = 0.01;  // the success volume: the square's footprint, the table to this over it
  // waypoints (m): the grasp `grasp_reach` (horizontal) from the tip, the approach along the hand
  double grasp_reach = 0.28, approach = 0.07, lift = 0.09;
  double tip_over_cube = 0.003;  // the tip beyond the cube's far side, across the drag
  double behind_gap = 0.006;     // between the stick and the cube before the drag
  double tip_clear = 0.004;      // the tip's lowest corner over the table during the drag
  double above = 0.07;           // the tip over the table before it is lowered behind the cube
  SpawnSpec spawn{0.18, 0.32, -0.15, 0.15, -kPi, kPi};
};

struct ReachAndDragScene : TaskScene {
  sim::BodyId stick, rest, cube, target;
  std::array<sim::BodyId, 3> distractors;
};

// the cube in its frame at its centre: a box above the rounded edges, a box inset between them, and
// a cylinder along each bottom edge
std::vector<sim::ShapeInstance> cube_shapes(const ReachAndDragParams& p) {
  const double a = p.cube_half, r = p.cube_edge_radius;
  std::vector<sim::ShapeInstance> out = {
      box(Vec3(a, a, a - r / 2), Vec3(0, 0, r / 2), p.cube_color),
      box(Vec3(a - r, a - r, r / 2), Vec3(0, 0, -a + r / 2), p.cube_color)};
  const sim::Mat3 along_x(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()));
  const sim::Mat3 along_y(Eigen::AngleAxisd(kPi / 2, Vec3::UnitX()));
  for (int side : {-1, 1}) {
    out.push_back(cylinder(
        r, 2 * (a - r), sim::make_pose(Vec3(side * (a - r), 0, -a + r), sim::Quat(along_y)), p.cube_color));
    out.push_back(cylinder(
        r, 2 * (a - r), sim::make_pose(Vec3(0, side * (a - r), -a + r), sim::Quat(along_x)), p.cube_color));
  }
  return out;
}

class ReachAndDrag : public Task {
 public:
  std::string name() const override { return "reach_and_drag"; }
  int variations() const override { return 20; }
  // RLBench's templates, word for word (its fourth has the typo "use the its other end")
  std::vector<std::string> templates() const override {
    return {"use the stick to drag the cube onto the {} target",
            "pick up the stick and use it to push or pull the cube onto the {} target",
            "drag the block towards the {} square on the table top",
            "grasping the stick by one end, pick it up and use the its other end to move the block onto "
            "the {} target"};
  }
  std::vector<std::string> instructions(int v) const override {
    return fill_all(templates(), std::string(colors()[static_cast<size_t>(v)].name));
  }
  bool single_view() const override { return true; }
  double reference_keyframes() const override { return 6.0; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    const ReachAndDragParams& p = params_;
    auto s = std::make_unique<ReachAndDragScene>();
    auto square = [&](const std::string& name, int i) {
      sim::BodySpec b;
      b.name = name;
      b.shapes = {box(Vec3(p.square_half, p.square_half, p.square_thickness / 2),
                      Vec3(0, 0, p.square_rise - p.square_thickness / 2), sim::Rgba{})};
      b.X_W = sim::make_pose(Vec3(0.3 * i, -1.0, 0.2));  // parked under the table until placed
      return world.add_body(b);
    };
    s->target = square("target_square", 0);
    for (int i = 0; i < 3; ++i)
      s->distractors[static_cast<size_t>(i)] = square("distractor_square" + std::to_string(i), i + 1);
    sim::BodySpec rest;
    rest.name = "stick_rest";
    rest.shapes = {box(Vec3(p.rest_depth / 2, p.rest_width / 2, p.rest_height / 2),
                       Vec3(p.rest_depth / 2, 0, p.rest_height / 2), p.rest_color)};
    rest.X_W = sim::make_pose(Vec3(0, 1.0, 0.2));
    s->rest = world.add_body(rest);
    sim::BodySpec stick;
    stick.name = "stick";
    stick.shapes = {
        box(Vec3(p.stick_length / 2, p.stick_half_width, p.stick_half_height), Vec3::Zero(), p.stick_color)};
    stick.mass_kg = p.stick_mass;
    stick.friction = p.stick_friction;
    stick.graspable = true;
    stick.X_W = sim::make_pose(Vec3(0.5, 1.0, 0.2));
    s->stick = world.add_body(stick);
    sim::BodySpec cube;
    cube.name = "cube";
    cube.shapes = cube_shapes(p);
    cube.mass_kg = p.cube_mass;
    cube.friction = p.cube_friction;
    cube.X_W = sim::make_pose(Vec3(0.7, 1.0, 0.2));
    s->cube = world.add_body(cube);
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int v, const Pose& X_WF,
                    Rng& /*rng*/) const override {
    const ReachAndDragParams& p = params_;
    auto& s = static_cast<ReachAndDragScene&>(scene);
    world.set_part_color(world.body_part(s.target), colors()[static_cast<size_t>(v)].rgba);
    world.set_body_pose(s.target, X_WF * sim::make_pose(p.target_F));
    for (size_t i = 0; i < 3; ++i) {
      const auto c = static_cast<size_t>((v + p.distractor_offsets[i]) % 20);
      world.set_part_color(world.body_part(s.distractors[i]), colors()[c].rgba);
      world.set_body_pose(s.distractors[i], X_WF * sim::make_pose(p.distractors_F[i]));
    }
    world.set_body_pose(s.cube, X_WF * sim::make_pose(p.cube_F + Vec3(0, 0, p.cube_half + 1e-4)));
    // the rest, its near edge rest_reach from the tip along the stick's heading
    const Pose X_FH = sim::yaw_pose(p.tip_F, p.stick_yaw_F);  // at the tip, x along the heading
    world.set_body_pose(s.rest, X_WF * X_FH * sim::make_pose(Vec3(p.rest_reach, 0, 0)));
    // the stick's lower face through the tip's corner on the table and the rest's edge
    const Pose X_HS = stick_from_tip(Vec3(0, 0, 5e-4));
    world.set_body_pose(s.stick, X_WF * X_FH * X_HS);
  }

  std::vector<Waypoint> waypoints(const sim::World& /*world*/, const TaskScene& scene) const override {
    const auto& s = static_cast<const ReachAndDragScene&>(scene);
    const ReachAndDragParams& p = params_;
    const sim::BodyId stick = s.stick, cube = s.cube, target = s.target;
    // the stick's heading over the drag, tip to raised end: the drag's direction turned -90 deg
    auto drag_heading = [cube, target](const sim::World& w) {
      Vec3 u = w.body_pose(target).translation() - w.body_pose(cube).translation();
      u.z() = 0;
      u.normalize();
      return Vec3(u.y(), -u.x(), 0);
    };
    // the TCP at the grasp point in S, the fingers across the stick, the hand along -z_S; of the two
    // ways (the hand turned half a turn about its axis) the one that keeps the wrist nearest its
    // middle over the grasp and the drag
    auto X_ST_grasp = [this, drag_heading](const sim::World& w, sim::BodyId st) {
      const Pose X_WS = w.body_pose(st);
      const Vec3 h = drag_heading(w);
      const double yaw_change = sim::wrap_pi(std::atan2(h.y(), h.x()) - yaw_of(X_WS));
      const double flip_yaw = sim::wrap_pi(yaw_of(X_WS) + kPi + yaw_change / 2 - kWristYaw);
      const double keep_yaw = sim::wrap_pi(yaw_of(X_WS) + yaw_change / 2 - kWristYaw);
      const bool flip = std::abs(flip_yaw) < std::abs(keep_yaw);
      Pose X = sim::make_pose(Vec3(grasp_along() - params_.stick_length / 2, 0, 0));
      X.linear() = flip ? sim::Mat3(Eigen::AngleAxisd(kPi, Vec3::UnitY()))
                        : sim::Mat3(Eigen::AngleAxisd(kPi, Vec3::UnitX()));
      return X;
    };
    auto at_stick = [stick, X_ST_grasp](double approach) {
      return [stick, X_ST_grasp, approach](const sim::World& w) {
        return w.body_pose(stick) * X_ST_grasp(w, stick) * sim::make_pose(Vec3(0, 0, -approach));
      };
    };
    auto lifted = [stick, X_ST_grasp, dz = p.lift](const sim::World& w) {
      const Pose X_WT =
          w.is_attached(w.body_part(stick)) ? w.tcp_pose() : w.body_pose(stick) * X_ST_grasp(w, stick);
      return sim::make_pose(Vec3(0, 0, dz)) * X_WT;
    };
    // the TCP that puts the held stick across the drag behind the cube, its tip `tip_z` over the
    // table; with `drag`, moved on along the drag until the cube's centre reaches the target's (not
    // held, the placement check at reset: the grasp at its nominal place)
    auto behind_cube = [this, stick, cube, target, X_ST_grasp, drag_heading](double tip_z, bool drag) {
      return [this, stick, cube, target, X_ST_grasp, drag_heading, tip_z, drag](const sim::World& w) {
        const ReachAndDragParams& q = params_;
        const Vec3 c = w.body_pose(cube).translation();
        Vec3 u = w.body_pose(target).translation() - c;
        u.z() = 0;
        u.normalize();
        const Vec3 h = drag_heading(w);
        const double table_z = c.z() - q.cube_half;
        Vec3 tip =
            c - u * (q.cube_half + q.behind_gap + q.stick_half_width) - h * (q.cube_half + q.tip_over_cube);
        tip.z() = table_z + tip_z;
        if (drag) tip += u * ((w.body_pose(target).translation() - c).dot(u) + q.behind_gap);
        const Pose X_WS = sim::yaw_pose(tip, std::atan2(h.y(), h.x())) * stick_from_tip(Vec3::Zero());
        const Pose X_ST = w.is_attached(w.body_part(stick))
                              ? Pose(w.body_pose(stick).inverse() * w.tcp_pose())
                              : X_ST_grasp(w, stick);
        return X_WS * X_ST;
      };
    };
    return {
        {"above the stick's end", Pose::Identity(), true, false, false, at_stick(p.approach)},
        {"grasp the stick's end", Pose::Identity(), false, true, true, at_stick(0.0)},
        {"lift the stick", Pose::Identity(), false, true, true, lifted},
        {"the stick over the place behind the cube", Pose::Identity(), false, false, false,
         behind_cube(p.above, false)},
        {"lower the stick behind the cube", Pose::Identity(), false, true, true,
         behind_cube(p.tip_clear, false)},
        {"drag the cube onto the target", Pose::Identity(), false, true, true,
         behind_cube(p.tip_clear, true)},
    };
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const ReachAndDragScene&>(scene);
    const ReachAndDragParams& p = params_;
    // the square's frame sits on the table (z_F = 0 at the table top)
    const Pose X_WV = world.body_pose(s.target) * sim::make_pose(Vec3(0, 0, p.volume_height / 2));
    const bool on =
        body_in_volume(world, s.cube, X_WV, Vec3(p.square_half, p.square_half, p.volume_height / 2));
    return {on, {{"cube on the target", on}}};
  }

 private:
  // the hand yaw (tcp_down's convention) with the wrist (joint 7, +-2.9 rad) at the middle of its
  // range: joint 7 at pi/4 gives yaw 0 and turns the other way
  static constexpr double kWristYaw = kPi / 4;
  // the stick's slope: its lower face from the tip's corner over the rest's edge
  double slope() const { return std::atan2(params_.rest_height, params_.rest_reach); }
  // the grasp point along the stick from the tip end (m)
  double grasp_along() const { return params_.grasp_reach / std::cos(slope()); }
  // X_HS: the stick's frame in a frame H at its tip's lower corner (x_H the heading, z up), sloped
  // up along the heading, the corner at `corner_H`
  Pose stick_from_tip(const Vec3& corner_H) const {
    const ReachAndDragParams& p = params_;
    const sim::Mat3 R(Eigen::AngleAxisd(-slope(), Vec3::UnitY()));
    return sim::make_pose(corner_H - R * Vec3(-p.stick_length / 2, 0, -p.stick_half_height), sim::Quat(R));
  }
  ReachAndDragParams params_;
};

}  // namespace

std::unique_ptr<Task> make_reach_and_drag() {
  return std::make_unique<ReachAndDrag>();
}

}  // namespace tudp::tasks
