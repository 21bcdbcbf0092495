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

sim::ShapeInstance prism_piece(const Poly& poly, double z0, double z1, const sim::Rgba& color,
                               const std::string& source) {
  return sim::ShapeInstance{sim::Mesh{prism_mesh(poly, z0, z1, source), sim::MeshCollision::kConvexHull},
                            sim::Pose::Identity(), color};
}

// the signed distance from a point to a rectangle of half size h centred at the origin
double rect_distance(const Vec2& q, const Vec2& h) {
  const Vec2 d = q.cwiseAbs() - h;
  if (d.x() <= 0 && d.y() <= 0) return std::max(d.x(), d.y());
  return d.cwiseMax(0.0).norm();
}

double outline_to_rect_distance(const Vec2& c, double angle, const Vec2& h, const Vec2& rect_c,
                                double rect_yaw, const Vec2& rect_half) {
  const Vec2 u(std::cos(angle), std::sin(angle)), v(-u.y(), u.x());
  const Eigen::Rotation2Dd to_rect(-rect_yaw);
  double d = 1e9;
  for (int i = -4; i <= 4; ++i) {
    for (int j : {-1, 1}) {
      for (int swap : {0, 1}) {
        const double along = swap ? j * h.x() : i / 4.0 * h.x();
        const double across = swap ? i / 4.0 * h.y() : j * h.y();
        const Vec2 q = c + along * u + across * v;
        d = std::min(d, rect_distance(to_rect * (q - rect_c), rect_half));
      }
    }
  }
  return d;
}

Poly clip_to(const Poly& poly, const Poly& convex) {
  Poly out = poly;
  for (size_t i = 0; i < convex.size(); ++i) {
    const Vec2 a = convex[i], e = convex[(i + 1) % convex.size()] - a;
    const Vec2 m(e.y(), -e.x());  // the edge's outward normal
    out = clip(out, m, m.dot(a));
  }
  return out;
}

std::vector<Poly> cell_outside_hole(const Poly& cell, const Poly& hole, const Vec2& c, double min_area) {
  std::vector<Poly> pieces;
  for (size_t i = 0; i < hole.size(); ++i) {
    const Vec2 a = hole[i] - c, b = hole[(i + 1) % hole.size()] - c, e = b - a;
    Poly w = clip(cell, Vec2(a.y(), -a.x()), Vec2(a.y(), -a.x()).dot(c));  // right of the ray c->a
    w = clip(w, Vec2(-b.y(), b.x()), Vec2(-b.y(), b.x()).dot(c));          // left of the ray c->b
    const Vec2 m(e.y(), -e.x());                                           // the edge's outward normal
    w = clip(w, -m, -m.dot(a + c));
    if (w.size() >= 3 && std::abs(signed_area(w)) > min_area) pieces.push_back(std::move(w));
  }
  return pieces;
}

Poly star(int n, double outer, double inner, double a0) {
  Poly p;
  for (int k = 0; k < n; ++k) {
    const double a = a0 + 2 * kPi * k / n, b = a + kPi / n;
    p.push_back(outer * Vec2(std::cos(a), std::sin(a)));
    p.push_back(inner * Vec2(std::cos(b), std::sin(b)));
  }
  return p;
}

Poly Crescent::outline() const {
  Poly p = outer;
  for (size_t k = inner.size() - 2; k >= 1; --k) p.push_back(inner[k]);
  return p;
}

Crescent crescent(double r, double bite_x, double bite_r, int segments) {
  // the horns: where the two circles meet
  const double hx = (r * r - bite_r * bite_r + bite_x * bite_x) / (2 * bite_x);
  const double hy = std::sqrt(r * r - hx * hx);
  const double a_out = std::atan2(hy, hx), a_in = std::atan2(hy, hx - bite_x);
  Crescent c;
  for (int k = 0; k <= segments; ++k) {
    const double a = a_out + (2 * kPi - 2 * a_out) * k / segments;
    c.outer.push_back(r * Vec2(std::cos(a), std::sin(a)));
    const double b = a_in + (2 * kPi - 2 * a_in) * k / segments;
    c.inner.push_back(Vec2(bite_x, 0) + bite_r * Vec2(std::cos(b), std::sin(b)));
  }
  return c;
}

Vec2 extent_midpoint(const Poly& o, double angle, const Vec2& through, double band) {
  const Vec2 u(std::cos(angle), std::sin(angle)), v(-u.y(), u.x());
  const double v0 = v.dot(through);
  double lo = 1e9, hi = -1e9;
  for (size_t i = 0; i < o.size(); ++i) {
    const Vec2 a = o[i], b = o[(i + 1) % o.size()];
    // the part of the edge with |v . q - v0| <= band
    double t0 = 0, t1 = 1;
    const double va = v.dot(a) - v0, vb = v.dot(b) - v0;
    if (std::abs(vb - va) < 1e-12) {
      if (std::abs(va) > band) continue;
    } else {
      double ta = (-band - va) / (vb - va), tb = (band - va) / (vb - va);
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) continue;
    }
    for (double t : {t0, t1}) {
      const double x = u.dot(a + t * (b - a));
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  return through - u * u.dot(through) + u * ((lo + hi) / 2);
}

}  // namespace tudp::tasks::geom2
