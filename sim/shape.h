// Geometry shared by physics, collision checking and rendering. Every shape is expressed in its own
// frame S, placed in the frame of the rigid part P that owns it by X_PS. Lengths in metres.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "sim/pose.h"

namespace tudp::sim {

// an axis-aligned box centred at the origin of S.
struct Box {
  Vec3 half_extents = Vec3::Constant(0.05);
};
struct Sphere {
  double radius = 0.05;
};
// a cylinder along z of S, centred at the origin; `length` is its full height.
struct Cylinder {
  double radius = 0.05;
  double length = 0.1;
};
// a triangle mesh in metres (already scaled); faces wind counter-clockwise seen from outside.
struct TriMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::string source;  // the file (and sub-mesh) it came from, for messages
};
// how physics treats a mesh: its convex hull (dynamic bodies) or the exact triangles (static only).
enum class MeshCollision { kConvexHull, kTriangles };
struct Mesh {
  std::shared_ptr<const TriMesh> mesh;
  MeshCollision collision = MeshCollision::kConvexHull;
};

using Shape = std::variant<Box, Sphere, Cylinder, Mesh>;

// linear RGBA in [0, 1].
struct Rgba {
  float r = 0.7F, g = 0.7F, b = 0.7F, a = 1.0F;
};

// a shape placed in its part's frame, with the colour the renderer gives it.
struct ShapeInstance {
  Shape shape;
  Pose X_PS = Pose::Identity();
  Rgba color;
};

// the volume of a shape (m^3); a mesh's is its enclosed volume (divergence theorem).
double shape_volume(const Shape& shape);

// the axis-aligned bounds of a shape instance in the part frame (lo, hi).
std::pair<Vec3, Vec3> shape_bounds(const ShapeInstance& s);

}  // namespace tudp::sim
