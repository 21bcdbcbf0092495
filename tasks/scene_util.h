// Small helpers the task files share: shapes, colours, and TCP orientations.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "sim/angles.h"
#include "sim/shape.h"
#include "sim/world.h"
#include "tasks/task.h"

namespace tudp::tasks {

using sim::kPi;

inline sim::ShapeInstance box(const Vec3& half, const Vec3& centre, const sim::Rgba& color) {
  return sim::ShapeInstance{sim::Box{half}, sim::make_pose(centre), color};
}
inline sim::ShapeInstance cylinder(double radius, double length, const Pose& X_PS, const sim::Rgba& color) {
  return sim::ShapeInstance{sim::Cylinder{radius, length}, X_PS, color};
}

// the TCP pointing straight down (tool z = -z_W) with the fingers closing along the world direction
// of angle `yaw` about z (yaw 0: fingers along y_W, as in PANDA.md's ready pose)
inline sim::Mat3 tcp_down(double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(kPi, Vec3::UnitX())).toRotationMatrix();
}

// the TCP pointing horizontally along `approach` (unit, horizontal), fingers closing vertically
inline sim::Mat3 tcp_horizontal(const Vec3& approach) {
  const Vec3 z = approach.normalized();
  const Vec3 y = -Vec3::UnitZ();
  sim::Mat3 R;
  R.col(0) = y.cross(z);
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

// the yaw of a frame's x axis about world z
inline double yaw_of(const Pose& X) {
  return std::atan2(X.linear()(1, 0), X.linear()(0, 0));
}

// the centre of mass of a body's shapes, each of uniform density and symmetric about its bounds' centre
inline Vec3 centre_of_mass(const sim::BodySpec& b) {
  double volume = 0;
  Vec3 moment = Vec3::Zero();
  for (const sim::ShapeInstance& sh : b.shapes) {
    const auto [lo, hi] = sim::shape_bounds(sh);
    const double v = sim::shape_volume(sh.shape);
    volume += v;
    moment += v * (lo + hi) / 2;
  }
  return moment / volume;
}

// the lowest world z of a part's shapes' bounds (their corners, posed)
inline double lowest_point(const sim::World& w, sim::PartId part) {
  const Pose X_WP = w.part_pose(part);
  double lowest = 1e9;
  for (const sim::ShapeInstance& sh : w.part(part).shapes) {
    const auto [lo, hi] = sim::shape_bounds(sh);
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
      lowest = std::min(lowest, (X_WP * corner).z());
    }
  }
  return lowest;
}

// the distance from point p to the segment a-b
inline double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

// Do two oriented boxes (half extents a at X_WA, b at X_WB) overlap? The separating-axis test
// (Ericson, Real-Time Collision Detection).
inline bool boxes_overlap(const Pose& X_WA, const Vec3& a, const Pose& X_WB, const Vec3& b) {
  const sim::Mat3 R = X_WA.linear().transpose() * X_WB.linear();
  const Vec3 t = X_WA.linear().transpose() * (X_WB.translation() - X_WA.translation());
  const sim::Mat3 AR = R.cwiseAbs().array() + 1e-9;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(t[i]) > a[i] + AR.row(i).dot(b)) return false;
  }
  for (int j = 0; j < 3; ++j) {
    if (std::abs(t.dot(R.col(j))) > a.dot(AR.col(j)) + b[j]) return false;
  }
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = a[i1] * AR(i2, j) + a[i2] * AR(i1, j);
      const double rb = b[j1] * AR(i, j2) + b[j2] * AR(i, j1);
      if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) > ra + rb) return false;
    }
  }
  return true;
}

// Does any shape of the body (its bounding box in the body frame, exact for boxes) overlap the box
// volume of half extents `half` at X_WV? Cheaper than sim::part_overlaps_box's exact shapes, and
// what the tasks' success volumes were tuned against.
inline bool body_in_volume(const sim::World& world, sim::BodyId body, const Pose& X_WV, const Vec3& half) {
  const sim::PartId part = world.body_part(body);
  const Pose X_WP = world.part_pose(part);
  for (const sim::ShapeInstance& s : world.part(part).shapes) {
    const auto [lo, hi] = sim::shape_bounds(s);
    if (boxes_overlap(X_WV, half, X_WP * sim::make_pose((lo + hi) / 2), (hi - lo) / 2)) return true;
  }
  return false;
}

// A convex prism (one convex hull for dynamics): a regular `sides`-gon of circumradius r, from z0 to
// z1, its first vertex at angle a0. Triangles wound counter-clockwise seen from outside. (Bullet's
// cylinders touch a flat table at one or two points and rock; a prism stands on its face.)
inline std::shared_ptr<const sim::TriMesh> prism(double r, double z0, double z1, int sides, double a0,
                                                 const std::string& source) {
  auto m = std::make_shared<sim::TriMesh>();
  m->source = source;
  const auto n = static_cast<std::uint32_t>(sides);
  for (const double z : {z0, z1}) {
    for (std::uint32_t k = 0; k < n; ++k) {
      const double a = a0 + 2 * kPi * k / sides;
      m->vertices.emplace_back(static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)),
                               static_cast<float>(z));
    }
  }
  for (std::uint32_t k = 1; k + 1 < n; ++k) {
    m->triangles.push_back({0, k + 1, k});          // bottom, seen from below
    m->triangles.push_back({n, n + k, n + k + 1});  // top
  }
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t j = (k + 1) % n;
    m->triangles.push_back({k, j, n + j});
    m->triangles.push_back({k, n + j, n + k});
  }
  return m;
}

inline constexpr sim::Rgba kWood{0.55F, 0.38F, 0.22F, 1.0F};
inline constexpr sim::Rgba kLightWood{0.78F, 0.62F, 0.42F, 1.0F};
inline constexpr sim::Rgba kMetal{0.25F, 0.25F, 0.28F, 1.0F};

}  // namespace tudp::tasks
