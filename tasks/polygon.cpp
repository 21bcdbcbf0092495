#include "tasks/polygon.h"

#include <algorithm>
#include <cmath>

#include "sim/angles.h"

namespace tudp::tasks::geom2 {

using sim::kPi;

double cross2(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double signed_area(const Poly& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) a += cross2(p[i], p[(i + 1) % p.size()]);
  return a / 2;
}

// the part of a convex polygon where n . q <= c (Sutherland-Hodgman, one plane)
Poly clip(const Poly& poly, const Vec2& n, double c) {
  Poly out;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    const double da = n.dot(a) - c, db = n.dot(b) - c;
    if (da <= 0) out.push_back(a);
    if ((da < 0 && db > 0) || (da > 0 && db < 0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

// the convex hull, counter-clockwise (Andrew's monotone chain)
Poly hull(Poly pts) {
  std::sort(pts.begin(), pts.end(),
            [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (pts.size() < 3) return pts;
  Poly h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross2(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(h[k - 1] - h[k - 2], pts[i - 1] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// n vertices at radius r, the first at angle a0, centred at c
Poly regular(int n, double r, double a0, const Vec2& c) {
  Poly p;
  for (int k = 0; k < n; ++k) {
    const double a = a0 + 2 * kPi * k / n;
    p.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
  }
  return p;
}

// a polygon standing for a circle, outside it (its edges tangent to it)
Poly circle_outside(double r, int n, const Vec2& c) {
  return regular(n, r / std::cos(kPi / n), kPi / n, c);
}

// a polygon pushed out by d (each edge moved out along its normal, mitred corners)
Poly offset(const Poly& p, double d) {
  const size_t n = p.size();
  Poly out;
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = p[(i + n - 1) % n];
    const Vec2& b = p[i];
    const Vec2& c = p[(i + 1) % n];
    const Vec2 e1 = (b - a).normalized(), e2 = (c - b).normalized();
    const Vec2 n1(e1.y(), -e1.x()), n2(e2.y(), -e2.x());  // outward for counter-clockwise
    // b + t: n1 . t = d and n2 . t = d
    const double det = n1.x() * n2.y() - n1.y() * n2.x();
    const Vec2 t(d * (n2.y() - n1.y()) / det, d * (n1.x() - n2.x()) / det);
    out.push_back(b + t);
  }
  return out;
}

Poly transformed(const Poly& p, double yaw, const Vec2& c) {
  const Eigen::Rotation2Dd R(yaw);
  Poly out;
  for (const Vec2& v : p) out.push_back(c + R * v);
  return out;
}

// A convex polygon extruded from z0 to z1: one convex piece, faces counter-clockwise seen from outside
std::shared_ptr<const sim::TriMesh> prism_mesh(Poly poly, double z0, double z1, const std::string& source) {
  if (signed_area(poly) < 0) std::reverse(poly.begin(), poly.end());
  auto m = std::make_shared<sim::TriMesh>();
  const auto n = static_cast<std::uint32_t>(poly.size());
  for (const Vec2& v : poly)
    m->vertices.emplace_back(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(z0));
  for (const Vec2& v : poly)
    m->vertices.emplace_back(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(z1));
  for (std::uint32_t k = 1; k + 1 < n; ++k) {
    m->triangles.push_back({0, k + 1, k});          // bottom, facing down
    m->triangles.push_back({n, n + k, n + k + 1});  // top, facing up
  }
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t j = (k + 1) % n;
    m->triangles.push_back({k, j, n + j});
    m->triangles.push_back({k, n + j, n + k});
  }
  m->source = source;
  return m;
}

// the signed distance from a point to a rectangle of half size h centred at the origin
double rect_distance(const Vec2& q, const Vec2& h) {
  const Vec2 d = q.cwiseAbs() - h;
  if (d.x() <= 0 && d.y() <= 0) return std::max(d.x(), d.y());
  return d.cwiseMax(0.0).norm();
}

}  // namespace tudp::tasks::geom2
