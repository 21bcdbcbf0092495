// Triangle meshes for drawing: every Shape of sim/shape.h turned into vertices with normals, in the
// shape's own frame S (metres). Triangles wind counter-clockwise seen from outside. Curved shapes
// are approximated by polygons whose vertices lie on the true surface; the number of segments of
// each is the smallest that keeps every point of the polygon within `max_deviation_m` of the true
// surface (so a big sphere gets more than a small one), clamped to [min_segments, max_segments].
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim/shape.h"

namespace tudp::sim {

struct TessellationOptions {
  // 1.5 mm: under a fifth of a pixel for the front camera at 128 px
  double max_deviation_m = 1.5e-3;
  int min_segments = 8;  // around the axis (a sphere has half as many rings)
  int max_segments = 64;
};

// the segments around a sphere (rings: half of them, at least 2) and around a cylinder of radius r
int sphere_segments(double radius, const TessellationOptions& options);
int cylinder_segments(double radius, const TessellationOptions& options);

struct DrawMesh {
  std::vector<Eigen::Vector3f> positions;  // (n) in S
  std::vector<Eigen::Vector3f> normals;    // (n) unit, in S
  std::vector<std::uint32_t> indices;      // (3 t) triangles into positions
};

// Appends `shape`'s triangles to `out`. Boxes and meshes get flat normals (a mesh's vertices are
// split per triangle), spheres and cylinder sides smooth ones.
void tessellate(const Shape& shape, const TessellationOptions& options, DrawMesh& out);

}  // namespace tudp::sim
