#include "sim/tessellate.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/error.h"
#include "sim/overloaded.h"

namespace tudp::sim {
namespace {

using V3 = Eigen::Vector3f;

std::uint32_t add_vertex(DrawMesh& m, const V3& p, const V3& n) {
  m.positions.push_back(p);
  m.normals.push_back(n);
  return static_cast<std::uint32_t>(m.positions.size() - 1);
}

void add_triangle(DrawMesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  m.indices.insert(m.indices.end(), {a, b, c});
}

void box(const Box& b, DrawMesh& m) {
  const V3 h = b.half_extents.cast<float>();
  for (int i = 0; i < 3; ++i) {
    for (float s : {1.0F, -1.0F}) {
      // tangent axes j, k with e_j x e_k = s e_i, so the quad below winds counter-clockwise outside
      int j = (i + 1) % 3, k = (i + 2) % 3;
      if (s < 0) std::swap(j, k);
      V3 n = V3::Zero();
      n[i] = s;
      const V3 c = n * h[i];
      V3 ej = V3::Zero(), ek = V3::Zero();
      ej[j] = h[j];
      ek[k] = h[k];
      const std::uint32_t a0 = add_vertex(m, c - ej - ek, n);
      const std::uint32_t a1 = add_vertex(m, c + ej - ek, n);
      const std::uint32_t a2 = add_vertex(m, c + ej + ek, n);
      const std::uint32_t a3 = add_vertex(m, c - ej + ek, n);
      add_triangle(m, a0, a1, a2);
      add_triangle(m, a0, a2, a3);
    }
  }
}

void sphere(const Sphere& sp, const TessellationOptions& o, DrawMesh& m) {
  const int segs = sphere_segments(sp.radius, o), rings = std::max(2, (segs + 1) / 2);
  const auto r = static_cast<float>(sp.radius);
  const auto first = static_cast<std::uint32_t>(m.positions.size());
  // (rings + 1) x (segs + 1) vertices; theta from the +z pole, phi around z
  for (int i = 0; i <= rings; ++i) {
    const double theta = std::numbers::pi * i / rings;
    for (int j = 0; j <= segs; ++j) {
      const double phi = 2 * std::numbers::pi * j / segs;
      const V3 n(static_cast<float>(std::sin(theta) * std::cos(phi)),
                 static_cast<float>(std::sin(theta) * std::sin(phi)), static_cast<float>(std::cos(theta)));
      add_vertex(m, r * n, n);
    }
  }
  auto at = [&](int i, int j) { return first + static_cast<std::uint32_t>(i * (segs + 1) + j); };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segs; ++j) {
      // e_theta x e_phi = e_r: (a, b, c) and (a, c, d) face outwards; pole triangles are degenerate
      if (i != rings - 1) add_triangle(m, at(i, j), at(i + 1, j), at(i + 1, j + 1));
      if (i != 0) add_triangle(m, at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
}

void cylinder(const Cylinder& c, const TessellationOptions& o, DrawMesh& m) {
  const int segs = cylinder_segments(c.radius, o);
  const auto r = static_cast<float>(c.radius);
  const auto hz = static_cast<float>(c.length / 2);
  std::vector<V3> dir;
  for (int j = 0; j <= segs; ++j) {
    const double phi = 2 * std::numbers::pi * j / segs;
    dir.emplace_back(static_cast<float>(std::cos(phi)), static_cast<float>(std::sin(phi)), 0.0F);
  }
  // the side: smooth radial normals
  const auto side = static_cast<std::uint32_t>(m.positions.size());
  for (int j = 0; j <= segs; ++j) {
    add_vertex(m, r * dir[static_cast<size_t>(j)] - V3(0, 0, hz), dir[static_cast<size_t>(j)]);
    add_vertex(m, r * dir[static_cast<size_t>(j)] + V3(0, 0, hz), dir[static_cast<size_t>(j)]);
  }
  for (int j = 0; j < segs; ++j) {
    const std::uint32_t a = side + 2 * static_cast<std::uint32_t>(j), b = a + 2, cc = a + 3, d = a + 1;
    add_triangle(m, a, b, cc);
    add_triangle(m, a, cc, d);
  }
  // the caps: fans around their centres
  for (float s : {1.0F, -1.0F}) {
    const V3 n(0, 0, s);
    const std::uint32_t centre = add_vertex(m, V3(0, 0, s * hz), n);
    const auto ring = static_cast<std::uint32_t>(m.positions.size());
    for (int j = 0; j <= segs; ++j) add_vertex(m, r * dir[static_cast<size_t>(j)] + V3(0, 0, s * hz), n);
    for (int j = 0; j < segs; ++j) {
      const std::uint32_t a = ring + static_cast<std::uint32_t>(j);
      if (s > 0) {
        add_triangle(m, centre, a, a + 1);
      } else {
        add_triangle(m, centre, a + 1, a);
      }
    }
  }
}

void mesh(const Mesh& me, DrawMesh& m) {
  TUDP_DEMAND(me.mesh != nullptr, "a Mesh shape without a TriMesh");
  const TriMesh& t = *me.mesh;
  for (const auto& tri : t.triangles) {
    const V3& a = t.vertices[tri[0]];
    const V3& b = t.vertices[tri[1]];
    const V3& c = t.vertices[tri[2]];
    V3 n = (b - a).cross(c - a);
    n = n.norm() > 0 ? V3(n.normalized()) : V3(0, 0, 1);
    const std::uint32_t i = add_vertex(m, a, n);
    add_vertex(m, b, n);
    add_vertex(m, c, n);
    add_triangle(m, i, i + 1, i + 2);
  }
}

}  // namespace

int sphere_segments(double radius, const TessellationOptions& o) {
  // a face spanning 2 pi / n in both directions sags by about r sin^2(pi / n) at its centre
  const double ratio = std::clamp(o.max_deviation_m / radius, 1e-9, 1.0);
  const double n = std::ceil(std::numbers::pi / std::asin(std::sqrt(ratio)));
  return static_cast<int>(
      std::clamp(n, static_cast<double>(o.min_segments), static_cast<double>(o.max_segments)));
}

int cylinder_segments(double radius, const TessellationOptions& o) {
  // a chord over 2 pi / n sags by r (1 - cos(pi / n)); the side is exact along the axis
  const double ratio = std::clamp(o.max_deviation_m / radius, 1e-9, 1.0);
  const double n = std::ceil(std::numbers::pi / std::acos(1.0 - ratio));
  return static_cast<int>(
      std::clamp(n, static_cast<double>(o.min_segments), static_cast<double>(o.max_segments)));
}

void tessellate(const Shape& shape, const TessellationOptions& options, DrawMesh& out) {
  TUDP_DEMAND(options.max_deviation_m > 0 && options.min_segments >= 3 &&
                  options.max_segments >= options.min_segments,
              "tessellation needs a positive deviation and at least 3 segments");
  std::visit(Overloaded{
                 [&](const Box& b) { box(b, out); },
                 [&](const Sphere& s) { sphere(s, options, out); },
                 [&](const Cylinder& c) { cylinder(c, options, out); },
                 [&](const Mesh& m) { mesh(m, out); },
             },
             shape);
}

}  // namespace tudp::sim
