#include "sim/shape.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "sim/overloaded.h"

namespace tudp::sim {

double shape_volume(const Shape& shape) {
  return std::visit(Overloaded{
                        [](const Box& b) { return 8.0 * b.half_extents.prod(); },
                        [](const Sphere& s) { return 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius, 3); },
                        [](const Cylinder& c) { return std::numbers::pi * c.radius * c.radius * c.length; },
                        [](const Mesh& m) {
                          double v = 0.0;
                          for (const auto& t : m.mesh->triangles) {
                            const Eigen::Vector3d a = m.mesh->vertices[t[0]].cast<double>();
                            const Eigen::Vector3d b = m.mesh->vertices[t[1]].cast<double>();
                            const Eigen::Vector3d c = m.mesh->vertices[t[2]].cast<double>();
                            v += a.dot(b.cross(c)) / 6.0;
                          }
                          return std::abs(v);
                        },
                    },
                    shape);
}

std::pair<Vec3, Vec3> shape_bounds(const ShapeInstance& s) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  auto add = [&](const Vec3& p_S) {
    const Vec3 p = s.X_PS * p_S;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  std::visit(
      Overloaded{
          [&](const Box& b) {
            for (int i = 0; i < 8; ++i) {
              add(Vec3((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1).cwiseProduct(b.half_extents));
            }
          },
          [&](const Sphere& sp) {
            const Vec3 c = s.X_PS.translation();
            lo = lo.cwiseMin(c - Vec3::Constant(sp.radius));
            hi = hi.cwiseMax(c + Vec3::Constant(sp.radius));
          },
          [&](const Cylinder& c) {
            // bound the cylinder by its enclosing box (exact enough for bounds)
            const Vec3 h(c.radius, c.radius, c.length / 2);
            for (int i = 0; i < 8; ++i)
              add(Vec3((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1).cwiseProduct(h));
          },
          [&](const Mesh& m) {
            for (const auto& v : m.mesh->vertices) add(v.cast<double>());
          },
      },
      s.shape);
  return {lo, hi};
}

}  // namespace tudp::sim
