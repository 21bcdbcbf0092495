// Triangle meshes for drawing: every Shape of sim/shape.h turned into vertices with normals, in the
// shape's own frame S (metres). Triangles wind counter-clockwise seen from outside. Curved shapes
// are approximated by polygons whose vertices lie on the true surface, so a tessellated surface is
// inside the true one by at most r (1 - cos(pi / segments)).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim/shape.h"

namespace tudp::sim {

struct TessellationOptions {
  int sphere_segments = 24;    // around the z axis
  int sphere_rings = 12;       // pole to pole
  int cylinder_segments = 24;  // around the z axis
};

struct DrawMesh {
  std::vector<Eigen::Vector3f> positions;  // (n) in S
  std::vector<Eigen::Vector3f> normals;    // (n) unit, in S
  std::vector<std::uint32_t> indices;      // (3 t) triangles into positions
};

// Appends `shape`'s triangles to `out`. Boxes and meshes get flat normals (a mesh's vertices are
// split per triangle), spheres and cylinder sides smooth ones.
void tessellate(const Shape& shape, const TessellationOptions& options, DrawMesh& out);

}  // namespace tudp::sim
