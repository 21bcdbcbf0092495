// place_shape_in_shape_sorter
//
// Description: a shape sorter (a static box: floor, four walls and a top plate with five holes, one
// per shape: cube, cylinder, triangular prism, star and moon) and the five shapes lying on the table.
// The holes are the shapes' outlines pushed out by a few millimetres, and physically holes: the top
// plate is built of convex pieces, one wedge per hole edge (between the rays from the hole's centre
// through the edge's two ends, outside the edge, inside the hole's cell), and the moon's bite
// is one more convex piece (a lens). The robot grasps the variation's shape from above (the fingers
// across it, the way of its grasp directions that keeps the hand clearest of the box and the other
// shapes), lifts it, carries it level over its hole, turned to the hole by the smallest turn the
// shape's symmetry allows that keeps the wrist comfortable (cube 90 deg, triangle 120 deg, star
// 72 deg, cylinder any, moon 360 deg), lowers it 8 mm into its hole and releases it: it drops
// through the hole onto the box's floor. The other four shapes are distractors.
//
// Randomizations: the task frame F (the sorter's centre, on the table) at a uniform position with x in
// [0.20, 0.28] and y in [-0.08, 0.08], yaw uniform in [-pi, pi]. Per episode all five shapes are
// re-sampled by rejection sampling over two strips beside the sorter's long sides (a strip picked
// uniformly per shape, the other tried if it is full), yaw uniform in [-pi, pi], centres at least
// 0.05 m apart and footprints (grown by a finger's width) clear of each other; the whole draw is
// repeated, from the same generator, if a shape finds no room. Variation v picks the shape.
//
// Success: the target shape overlaps the success volume inside the box, just above its floor
// ("shape in the shape sorter").
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>

#include "sim/error.h"
#include "tasks/polygon.h"
#include "tasks/scene_util.h"
#include "tasks/spawn.h"

namespace tudp::tasks {
namespace {

using geom2::circle_outside;
using geom2::hull;
using geom2::offset;
using geom2::Poly;
using geom2::prism_piece;
using geom2::rect_distance;
using geom2::regular;
using geom2::transformed;
using geom2::Vec2;

enum ShapeKind { kCube, kCylinder, kPrism, kStar, kMoon, kShapes };
const char* kShapeNames[kShapes] = {"cube", "cylinder", "triangular prism", "star", "moon"};

struct ShapeSorterParams {
  // the shapes (each frame at the centre of its outline, at mid-height), all `height` tall
  double height = 0.034;
  double cube_side = 0.034;
  double cylinder_r = 0.018;
  double prism_side = 0.042;                      // an equilateral triangle
  double star_outer = 0.025, star_inner = 0.013;  // a fat 5-pointed star
  // the moon: the disc of radius moon_r minus the bite, a disc of radius bite_r centred at bite_x
  // (a chunky crescent, 3 cm thick along its axis, its horns at x = 19.5 mm: a thinner one turned
  // on its release, its horns catching the fingers)
  double moon_r = 0.024, bite_x = 0.020, bite_r = 0.014;
  int circle_sides = 32;  // of the polygons that stand for circles
  double shape_mass = 0.05, shape_friction = 0.8;
  std::array<sim::Rgba, kShapes> shape_colors{{{0.85F, 0.10F, 0.10F, 1.0F},
                                               {0.10F, 0.35F, 0.85F, 1.0F},
                                               {0.10F, 0.65F, 0.20F, 1.0F},
                                               {0.95F, 0.80F, 0.10F, 1.0F},
                                               {0.60F, 0.20F, 0.70F, 1.0F}}};
  // the sorter (frame F at its centre on the table): 3 square cells of `cell` in the row at
  // +y (cube, cylinder, prism), 2 wider ones in the row at -y (star, moon)
  double cell = 0.07;
  // the holes' rows stay `cell` / 2 off the middle; the box is deeper than the two rows so that no
  // hole reaches past a wall's inner face (in a 14 cm deep box the moon's hole ran 4 mm past the -y
  // wall's face, where a tilting moon could rest on the wall's top)
  double box_half_x = 0.105, box_half_y = 0.078, box_height = 0.10;
  double plate_thickness = 0.01, wall = 0.008, floor_thickness = 0.005;
  double box_friction = 0.5;
  sim::Rgba plate_color{0.78F, 0.62F, 0.42F, 1.0F};
  sim::Rgba wall_color{0.55F, 0.38F, 0.22F, 1.0F};
  // the holes: the outlines pushed out by `clearance`. A shape released level within ~2 mm of its
  // hole's centre and ~5 deg of its yaw drops through; the cube turned by 15 deg, or any shape 4 mm
  // off, lands on the plate
  double clearance = 0.0035;
  double wide_clearance = 0.005;  // for the star and the moon, which turn a little on their release
  // Bullet grows every convex mesh piece by its 1 mm collision margin (sim/bullet_util.cpp): the
  // holes are cut wider by that for the plate's pieces, and again for a shape built of mesh pieces
  double hull_margin = 0.001;
  // each hole's yaw in F (the prism's tip and the moon's opening point along these)
  std::array<double, kShapes> hole_yaw{{0.0, 0.0, kPi / 2, kPi / 2, 0.0}};
  // the success volume: inside the walls (less 1 mm), from 1 mm to 3 cm above the floor
  double volume_gap = 0.001, volume_height = 0.03;
  // spawning: two strips beside the long sides of the sorter, |x_F| <= strip_half_x,
  // strip_lo <= |y_F| <= strip_hi (the hand's 9 cm half length stays clear of the box at a grasp)
  double strip_half_x = 0.15, strip_lo = 0.128, strip_hi = 0.258;
  double min_distance = 0.05;
  double finger_margin = 0.012;  // footprint discs grown by a finger's width
  double yaw_lo = -kPi, yaw_hi = kPi;
  int sample_failures = 100, layout_tries = 50;
  // the hand as footprints in the TCP's frame (along the closing direction, across it), for the
  // choice of the grasp direction: the fingers open to 8 cm (a pad 15 mm thick), the hand body
  double finger_in = 0.040, finger_out = 0.056, finger_half_w = 0.010;
  double hand_half_len = 0.09, hand_half_w = 0.045;
  double pad_half_w = 0.00875;  // the pads' half width across the closing direction
  double wanted_clearance = 0.008;
  // waypoints (m). The pads span +-9 mm around the TCP, the tips 9.6 mm below it
  double grasp_below_top = 0.012;  // the TCP under the shape's top at the grasp
  double approach = 0.08;          // above the grasp before it
  double lift = 0.15;              // above the grasp after it
  double above_hole = 0.05;        // the shape's bottom over the plate's top before lowering
  // the shape's bottom over the plate's top at the release: 8 mm into its 10 mm deep hole (the
  // fingertips 4 mm above the plate), so that it cannot tip onto the plate as the fingers open
  double drop_gap = -0.008;
  SpawnSpec spawn{0.20, 0.28, -0.08, 0.08, -kPi, kPi};
};

struct ShapeSorterScene : TaskScene {
  std::array<sim::BodyId, kShapes> shapes;
  sim::BodyId sorter;
};

// A grasp of a shape: the TCP over `centre` (in the shape frame), the fingers closing along the
// direction of angle `angle` (in the shape frame)
struct GraspOption {
  Vec2 centre;
  double angle = 0;
};

class PlaceShapeInShapeSorter : public Task {
 public:
  PlaceShapeInShapeSorter() {
    const ShapeSorterParams& p = params_;
    // the outlines
    const double hs = p.cube_side / 2;
    outline_[kCube] = {{-hs, -hs}, {hs, -hs}, {hs, hs}, {-hs, hs}};
    outline_[kCylinder] = circle_outside(p.cylinder_r, p.circle_sides);
    outline_[kPrism] = regular(3, p.prism_side / std::sqrt(3.0), kPi / 2);
    outline_[kStar] = geom2::star(5, p.star_outer, p.star_inner, kPi / 2);
    moon_ = geom2::crescent(p.moon_r, p.bite_x, p.bite_r, moon_segments_);
    outline_[kMoon] = moon_.outline();
    for (int s = 0; s < kShapes; ++s) {
      double r = 0;
      for (const Vec2& v : outline_[s]) r = std::max(r, v.norm());
      radius_[s] = r;
    }
    // the grasp directions (in the shape frame) and their centres
    auto add = [this](int s, double angle, const Vec2& through) {
      grasps_[s].push_back({geom2::extent_midpoint(outline_[s], angle, through, params_.pad_half_w), angle});
    };
    add(kCube, 0, Vec2::Zero());
    add(kCube, kPi / 2, Vec2::Zero());
    for (int k = 0; k < 12; ++k) add(kCylinder, kPi * k / 12, Vec2::Zero());
    for (int k = 0; k < 3; ++k) add(kPrism, kPi / 2 + 2 * kPi * k / 3, Vec2::Zero());  // vertex to edge
    for (int k = 0; k < 5; ++k) add(kStar, kPi / 2 + 2 * kPi * k / 5, Vec2::Zero());   // tip to notch
    // the moon: across its width through its circle's centre, square to the outer arc, up to 23 deg
    // either way of square to its axis (the pads stay clear of its horns). Held through its back, or
    // along its axis, the arc's slant pushed the moon as the fingers opened: it turned into the hole
    for (int k = -2; k <= 2; ++k) add(kMoon, kPi / 2 + 0.2 * k, Vec2::Zero());
    symmetry_ = {kPi / 2, kPi / 6, 2 * kPi / 3, 2 * kPi / 5, 2 * kPi};
  }

  std::string name() const override { return "place_shape_in_shape_sorter"; }
  int variations() const override { return kShapes; }
  std::vector<std::string> templates() const override {
    return {"put the {} in the shape sorter", "pick up the {} and put it in the sorter",
            "place the {} into its slot in the shape sorter", "slot the {} into the shape sorter"};
  }
  std::vector<std::string> instructions(int v) const override {
    return fill_all(templates(), kShapeNames[v]);
  }
  bool single_view() const override { return false; }
  double reference_keyframes() const override { return 5.0; }
  SpawnSpec spawn() const override { return params_.spawn; }

  std::unique_ptr<TaskScene> build(sim::World& world) const override {
    auto s = std::make_unique<ShapeSorterScene>();
    for (int k = 0; k < kShapes; ++k) s->shapes[static_cast<size_t>(k)] = world.add_body(shape_body(k));
    sim::BodySpec sorter = sorter_body();
    sorter.X_W = sim::make_pose(Vec3(0, -0.5, -1.0));
    s->sorter = world.add_body(sorter);
    return s;
  }

  void init_episode(sim::World& world, TaskScene& scene, int /*v*/, const Pose& X_WF,
                    Rng& rng) const override {
    const ShapeSorterParams& p = params_;
    auto& s = static_cast<ShapeSorterScene&>(scene);
    world.set_body_pose(s.sorter, X_WF);
    // the two strips: their frames at their centres in F
    const double hx = p.strip_half_x, hy = (p.strip_hi - p.strip_lo) / 2, cy = (p.strip_hi + p.strip_lo) / 2;
    const std::array<Pose, 2> X_FS = {sim::yaw_pose(Vec3(0, cy, 0), 0.0),
                                      sim::yaw_pose(Vec3(0, -cy, 0), 0.0)};
    std::vector<Placement> placed;
    for (int attempt = 0; attempt < p.layout_tries; ++attempt) {
      std::vector<BoundarySampler> strips(2, BoundarySampler(hx, hy, p.min_distance));
      placed.clear();
      for (int k = 0; k < kShapes; ++k) {
        const double r = radius_[k] + p.finger_margin;
        const int first = static_cast<int>(rng.below(2));
        std::optional<Placement> got;
        for (int j = 0; j < 2 && !got; ++j) {
          const auto i = static_cast<size_t>((first + j) % 2);
          got = strips[i].sample(rng, r, p.yaw_lo, p.yaw_hi, p.sample_failures);
          if (got) got->position = X_FS[i] * got->position;
        }
        if (!got) break;
        placed.push_back(*got);
        for (size_t i = 0; i < 2; ++i) strips[i].occupy(X_FS[i].inverse() * got->position, r);
      }
      if (static_cast<int>(placed.size()) == kShapes) break;
    }
    TUDP_DEMAND(static_cast<int>(placed.size()) == kShapes,
                "place_shape_in_shape_sorter: no room for the shapes");
    for (size_t k = 0; k < placed.size(); ++k) {
      const Vec3 c = placed[k].position + Vec3(0, 0, p.height / 2 + 1e-4);
      world.set_body_pose(s.shapes[k], X_WF * sim::yaw_pose(c, placed[k].yaw));
    }
  }

  std::vector<Waypoint> waypoints(const sim::World& /*world*/, const TaskScene& scene) const override {
    const auto& s = static_cast<const ShapeSorterScene&>(scene);
    const ShapeSorterParams& p = params_;
    const int k = s.variation;
    const std::string n = kShapeNames[k];
    auto grasp = [this, &s](double dz) {
      return [this, scene = &s, dz](const sim::World& w) { return grasp_pose(w, *scene, dz); };
    };
    // the TCP `dz` straight above where it is now (not held, the placement check at reset: above
    // the grasp)
    auto lift = [this, &s, k](double dz) {
      return [this, scene = &s, k, dz](const sim::World& w) {
        if (!w.is_attached(w.body_part(scene->shapes[static_cast<size_t>(k)])))
          return grasp_pose(w, *scene, dz);
        Pose X_WT = w.tcp_pose();
        X_WT.translation().z() += dz;
        return X_WT;
      };
    };
    // the TCP that puts the held shape level over its hole, turned to it, its bottom `gap` over the
    // plate's top (the hand goes where that puts the shape, as it is held)
    auto over_hole = [this, &s](double gap) {
      return [this, scene = &s, gap](const sim::World& w) { return hole_pose(w, *scene, gap); };
    };
    return {
        {"above the " + n, Pose::Identity(), true, false, false, grasp(p.approach)},
        {"grasp the " + n, Pose::Identity(), false, true, true, grasp(0.0)},
        {"lift the " + n, Pose::Identity(), false, true, true, lift(p.lift)},
        {"above the " + n + " hole", Pose::Identity(), false, false, false, over_hole(p.above_hole)},
        {"lower the " + n + " into its hole", Pose::Identity(), true, true, true, over_hole(p.drop_gap)},
    };
  }

  Success evaluate(const sim::World& world, const TaskScene& scene) const override {
    const auto& s = static_cast<const ShapeSorterScene&>(scene);
    const ShapeSorterParams& p = params_;
    const Vec3 half(p.box_half_x - p.wall - p.volume_gap, p.box_half_y - p.wall - p.volume_gap,
                    p.volume_height / 2);
    const Pose X_WV = world.body_pose(s.sorter) *
                      sim::make_pose(Vec3(0, 0, p.floor_thickness + p.volume_gap + p.volume_height / 2));
    const bool in = body_in_volume(world, s.shapes[static_cast<size_t>(s.variation)], X_WV, half);
    return {in, {{"shape in the shape sorter", in}}};
  }

 private:
  // shape k: a box, a cylinder, or convex pieces of its outline (the star's five kites, the moon's
  // slices between its arcs)
  sim::BodySpec shape_body(int k) const {
    const ShapeSorterParams& p = params_;
    const double h2 = p.height / 2;
    sim::BodySpec b;
    b.name = std::string("shape_") + (k == kPrism ? "triangular_prism" : kShapeNames[k]);
    const sim::Rgba c = p.shape_colors[static_cast<size_t>(k)];
    const std::string src = "place_shape_in_shape_sorter: " + b.name;
    switch (k) {
      case kCube:
        b.shapes = {box(Vec3(p.cube_side / 2, p.cube_side / 2, h2), Vec3::Zero(), c)};
        break;
      case kCylinder:
        b.shapes = {cylinder(p.cylinder_r, p.height, Pose::Identity(), c)};
        break;
      case kPrism:
        b.shapes = {prism_piece(outline_[kPrism], -h2, h2, c, src)};
        break;
      case kStar:  // five kites: the centre, a notch, a tip, the next notch
        for (int t = 0; t < 5; ++t) {
          const Poly& o = outline_[kStar];
          b.shapes.push_back(prism_piece(hull({Vec2::Zero(), o[(2 * t + 9) % 10], o[2 * t], o[2 * t + 1]}),
                                         -h2, h2, c, src));
        }
        break;
      case kMoon:  // slices between the outer arc and the bite's arc
        for (int t = 0; t < moon_segments_; ++t) {
          const auto i = static_cast<size_t>(t);
          b.shapes.push_back(
              prism_piece(hull({moon_.outer[i], moon_.outer[i + 1], moon_.inner[i + 1], moon_.inner[i]}), -h2,
                          h2, c, src));
        }
        break;
      default:
        break;
    }
    b.mass_kg = p.shape_mass;
    b.friction = p.shape_friction;
    b.graspable = true;
    b.X_W = sim::make_pose(Vec3(0.1 * k, 0.5, 0.2));  // parked under the table until an episode places it
    return b;
  }

  // the sorter: floor, walls, and the plate as each cell minus its hole in convex pieces
  sim::BodySpec sorter_body() const {
    const ShapeSorterParams& p = params_;
    sim::BodySpec sorter;
    sorter.name = "shape_sorter";
    sorter.friction = p.box_friction;
    const double wall_h = p.box_height - p.plate_thickness - p.floor_thickness;
    const double wz = p.floor_thickness + wall_h / 2;
    sorter.shapes = {
        box(Vec3(p.box_half_x, p.box_half_y, p.floor_thickness / 2), Vec3(0, 0, p.floor_thickness / 2),
            p.wall_color),
        box(Vec3(p.box_half_x, p.wall / 2, wall_h / 2), Vec3(0, p.box_half_y - p.wall / 2, wz), p.wall_color),
        box(Vec3(p.box_half_x, p.wall / 2, wall_h / 2), Vec3(0, -p.box_half_y + p.wall / 2, wz),
            p.wall_color),
        box(Vec3(p.wall / 2, p.box_half_y - p.wall, wall_h / 2), Vec3(p.box_half_x - p.wall / 2, 0, wz),
            p.wall_color),
        box(Vec3(p.wall / 2, p.box_half_y - p.wall, wall_h / 2), Vec3(-p.box_half_x + p.wall / 2, 0, wz),
            p.wall_color)};
    // the plate: each cell minus its hole, as convex pieces
    const double z0 = p.box_height - p.plate_thickness, z1 = p.box_height;
    const std::string src = "place_shape_in_shape_sorter: plate";
    for (int k = 0; k < kShapes; ++k) {
      const Vec2 c = hole_centre(k), h = cell_half(k), cc = cell_centre(k);
      const Poly cell = {cc + Vec2(-h.x(), -h.y()), cc + Vec2(h.x(), -h.y()), cc + Vec2(h.x(), h.y()),
                         cc + Vec2(-h.x(), h.y())};
      const double yaw = p.hole_yaw[static_cast<size_t>(k)];
      const bool mesh_shape = k == kPrism || k == kStar || k == kMoon;
      const double clear = (k == kStar || k == kMoon) ? p.wide_clearance : p.clearance;
      const double gap = clear + p.hull_margin + (mesh_shape ? p.hull_margin : 0.0);
      Poly hole;
      if (k == kCylinder) {
        hole = circle_outside(p.cylinder_r + gap, p.circle_sides);
      } else if (k == kMoon) {
        hole = circle_outside(p.moon_r + gap, p.circle_sides);
      } else {
        hole = offset(outline_[k], gap);
      }
      hole = transformed(hole, yaw, c);
      for (const Poly& w : geom2::cell_outside_hole(cell, hole, c, 1e-7))
        sorter.shapes.push_back(prism_piece(w, z0, z1, p.plate_color, src));
      if (k == kMoon) {
        // the bite: a disc inside the moon's circle, shrunk by the clearance, clipped to the hole
        const Poly lens =
            transformed(regular(p.circle_sides, p.bite_r - gap, 0.0, Vec2(p.bite_x, 0)), yaw, c);
        sorter.shapes.push_back(prism_piece(geom2::clip_to(lens, hole), z0, z1, p.plate_color, src));
      }
    }
    return sorter;
  }

  // the hole's centre in F: the row at +y holds the cube, cylinder and prism, the row at -y the star
  // and the moon
  Vec2 hole_centre(int k) const {
    const double c = params_.cell;
    if (k < 3) return {(k - 1) * c, c / 2};
    const double w = 2 * params_.box_half_x / 2;
    return {(k == kStar ? -1 : 1) * w / 2, -c / 2};
  }
  // the plate's cells tile the box: each row spans half the box's depth, its hole `cell` / 2 off the
  // middle (so inside its cell, clear of the wall)
  Vec2 cell_half(int k) const {
    const double c = params_.cell, hy = params_.box_half_y / 2;
    if (k < 3) return {c / 2, hy};
    return {params_.box_half_x / 2, hy};
  }
  Vec2 cell_centre(int k) const {
    const Vec2 hc = hole_centre(k);
    return {hc.x(), (k < 3 ? 1 : -1) * params_.box_half_y / 2};
  }

  // the hand yaw that closes the fingers along the world direction of angle a: fingers close along
  // (-sin yaw, cos yaw)
  static double hand_yaw_for(double a) { return a - kPi / 2; }

  // the comfortable hand yaw at a point: the direction from the robot's base
  static double neutral_yaw(const sim::World& w, const Vec3& p) {
    const Vec3 d = p - w.robot_config().X_WB.translation();
    return std::atan2(d.y(), d.x());
  }

  // the turn (of the shape, about z) that brings a shape of yaw `shape_yaw` held by a hand of yaw
  // `hand` square with its hole, the way of its symmetry that leaves the hand nearest its neutral yaw
  double turn_to_hole(const sim::World& w, const ShapeSorterScene& s, double shape_yaw, double hand) const {
    const int k = s.variation;
    const double sym = symmetry_[static_cast<size_t>(k)];
    const double hole = yaw_of(s.X_WF) + params_.hole_yaw[static_cast<size_t>(k)];
    const Vec2 hc = hole_centre(k);
    const double neutral = neutral_yaw(w, w.body_pose(s.sorter) * Vec3(hc.x(), hc.y(), 0));
    const double base = sim::wrap_pi(hole - shape_yaw);
    double best = base, best_cost = 1e9;
    const int copies = static_cast<int>(std::lround(2 * kPi / sym));
    for (int j = 0; j < copies; ++j) {
      const double turn = sim::wrap_pi(base + j * sym);
      const double cost = std::abs(sim::wrap_pi(hand + turn - neutral));
      if (cost < best_cost - 1e-9) {
        best_cost = cost;
        best = turn;
      }
    }
    return best;
  }

  // the TCP grasping the target shape where it is now, `dz` above the grasp: of its grasp directions
  // (and the two ways of the hand for each), the one whose hand stays clearest of the sorter and whose
  // fingers stay clearest of the other shapes (at least wanted_clearance), then the one that keeps the
  // wrist nearest its neutral yaw, here and over the hole
  Pose grasp_pose(const sim::World& w, const ShapeSorterScene& s, double dz) const {
    const ShapeSorterParams& p = params_;
    const int k = s.variation;
    const Pose X_WS = w.body_pose(s.shapes[static_cast<size_t>(k)]);
    const double shape_yaw = yaw_of(X_WS);
    const Pose X_WF = w.body_pose(s.sorter);
    const double box_yaw = yaw_of(X_WF);
    const Vec2 box_c = X_WF.translation().head<2>();
    double best_score = -1e9, best_yaw = 0;
    Vec3 best_p = Vec3::Zero();
    for (const GraspOption& g : grasps_[static_cast<size_t>(k)]) {
      const Vec3 c = X_WS * Vec3(g.centre.x(), g.centre.y(), 0);
      const double a = shape_yaw + g.angle;  // the closing direction in the world
      const Vec2 u(std::cos(a), std::sin(a)), v(-u.y(), u.x());
      // clearance: the hand from the box, the fingers from the other shapes
      double clear = geom2::outline_to_rect_distance(c.head<2>(), a, Vec2(p.hand_half_len, p.hand_half_w),
                                                     box_c, box_yaw, Vec2(p.box_half_x, p.box_half_y));
      for (int o = 0; o < kShapes; ++o) {
        if (o == k) continue;
        const Vec2 q = w.body_pose(s.shapes[static_cast<size_t>(o)]).translation().head<2>() - c.head<2>();
        const Vec2 l(std::abs(u.dot(q)) - (p.finger_in + p.finger_out) / 2, v.dot(q));
        const double d = rect_distance(l, Vec2((p.finger_out - p.finger_in) / 2, p.finger_half_w));
        clear = std::min(clear, d - radius_[o]);
      }
      for (double flip : {0.0, kPi}) {
        const double hand = sim::wrap_pi(hand_yaw_for(a) + flip);
        const double turn = turn_to_hole(w, s, shape_yaw, hand);
        const Vec2 hc = hole_centre(k);
        const double wrist =
            std::max(std::abs(sim::wrap_pi(hand - neutral_yaw(w, c))),
                     std::abs(sim::wrap_pi(hand + turn - neutral_yaw(w, X_WF * Vec3(hc.x(), hc.y(), 0)))));
        const double score = std::min(clear, p.wanted_clearance) * 1000 - wrist;
        if (score > best_score + 1e-9) {
          best_score = score;
          best_yaw = hand;
          best_p = c;
        }
      }
    }
    const double top = X_WS.translation().z() + p.height / 2;
    return sim::make_pose(Vec3(best_p.x(), best_p.y(), top - p.grasp_below_top + dz),
                          sim::Quat(tcp_down(best_yaw)));
  }

  // the TCP that puts the target shape level over its hole, turned to it, its bottom `gap` over the
  // plate's top; the shape as it is held (not held, the placement check at reset: as the grasp would
  // hold it)
  Pose hole_pose(const sim::World& w, const ShapeSorterScene& s, double gap) const {
    const ShapeSorterParams& p = params_;
    const int k = s.variation;
    const sim::BodyId shape = s.shapes[static_cast<size_t>(k)];
    const Pose X_WS = w.body_pose(shape);
    const bool held = w.is_attached(w.body_part(shape));
    const Pose X_WT = held ? w.tcp_pose() : grasp_pose(w, s, 0.0);
    // the shape level at its yaw, under the hand
    const Pose X_WSl = sim::yaw_pose(X_WS.translation(), yaw_of(X_WS));
    const Pose X_ST = held ? Pose(X_WS.inverse() * X_WT) : Pose(X_WSl.inverse() * X_WT);
    const double turn = turn_to_hole(w, s, yaw_of(X_WS), yaw_of(X_WT));
    const Pose X_WF = w.body_pose(s.sorter);
    const Vec2 hc = hole_centre(k);
    const Vec3 centre = X_WF * Vec3(hc.x(), hc.y(), p.box_height + gap + p.height / 2);
    return Pose(sim::yaw_pose(centre, yaw_of(X_WS) + turn) * X_ST);
  }

  ShapeSorterParams params_;
  static constexpr int moon_segments_ = 12;
  std::array<Poly, kShapes> outline_;
  geom2::Crescent moon_;  // the moon's two arcs
  std::array<double, kShapes> radius_{};
  std::array<std::vector<GraspOption>, kShapes> grasps_;
  std::array<double, kShapes> symmetry_{};
};

}  // namespace

std::unique_ptr<Task> make_place_shape_in_shape_sorter() {
  return std::make_unique<PlaceShapeInShapeSorter>();
}

}  // namespace tudp::tasks
