#include "sim/tessellate.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tudp::sim {
namespace {

// the enclosed volume (divergence theorem): positive only when every triangle faces outwards
double signed_volume(const DrawMesh& m) {
  double v = 0;
  for (size_t i = 0; i < m.indices.size(); i += 3) {
    const Eigen::Vector3d a = m.positions[m.indices[i]].cast<double>();
    const Eigen::Vector3d b = m.positions[m.indices[i + 1]].cast<double>();
    const Eigen::Vector3d c = m.positions[m.indices[i + 2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

// every triangle's winding normal agrees with its vertex normals and points away from the centre
void expect_outward(const DrawMesh& m) {
  for (size_t i = 0; i < m.indices.size(); i += 3) {
    const Eigen::Vector3f& a = m.positions[m.indices[i]];
    const Eigen::Vector3f& b = m.positions[m.indices[i + 1]];
    const Eigen::Vector3f& c = m.positions[m.indices[i + 2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    ASSERT_GT(n.norm(), 0.0F) << "degenerate triangle " << i / 3;
    EXPECT_GT(n.dot(m.normals[m.indices[i]]), 0.0F) << "triangle " << i / 3;
    EXPECT_GT(n.dot((a + b + c) / 3.0F), 0.0F) << "triangle " << i / 3;
  }
}

TEST(TessellateTest, BoxIsTwelveOutwardTrianglesOfTheRightVolume) {
  DrawMesh m;
  tessellate(Box{Vec3(0.1, 0.2, 0.3)}, {}, m);
  EXPECT_EQ(m.indices.size(), 36U);
  expect_outward(m);
  EXPECT_NEAR(signed_volume(m), 0.2 * 0.4 * 0.6, 1e-7);
  for (const auto& p : m.positions) {
    EXPECT_NEAR(std::abs(p.x()), 0.1F, 1e-6F);
    EXPECT_NEAR(std::abs(p.y()), 0.2F, 1e-6F);
    EXPECT_NEAR(std::abs(p.z()), 0.3F, 1e-6F);
  }
}

TEST(TessellateTest, SphereVerticesLieOnTheSurface) {
  DrawMesh m;
  const TessellationOptions o;
  tessellate(Sphere{0.05}, o, m);
  expect_outward(m);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_NEAR(m.positions[i].norm(), 0.05F, 1e-6F);
    EXPECT_LT((m.normals[i] - m.positions[i] / 0.05F).norm(), 1e-5F);
  }
  // the polyhedron is inside the sphere, within the tessellation's bound
  const double v = 4.0 / 3.0 * M_PI * std::pow(0.05, 3);
  EXPECT_LT(signed_volume(m), v);
  EXPECT_GT(signed_volume(m), 0.95 * v);
  EXPECT_EQ(m.indices.size() / 3, static_cast<size_t>(2 * o.sphere_segments * (o.sphere_rings - 1)));
}

TEST(TessellateTest, CylinderIsClosedAndOutward) {
  DrawMesh m;
  tessellate(Cylinder{0.03, 0.12}, {}, m);
  expect_outward(m);
  for (const auto& p : m.positions) {
    const float r = std::hypot(p.x(), p.y());
    const bool on_side = std::abs(r - 0.03F) < 1e-6F && std::abs(p.z()) <= 0.06F + 1e-6F;
    const bool on_cap = r <= 0.03F + 1e-6F && std::abs(std::abs(p.z()) - 0.06F) < 1e-6F;
    EXPECT_TRUE(on_side || on_cap) << p.transpose();
  }
  const double v = M_PI * 0.03 * 0.03 * 0.12;
  EXPECT_LT(signed_volume(m), v);
  EXPECT_GT(signed_volume(m), 0.98 * v);
}

TEST(TessellateTest, MeshKeepsItsTrianglesWithFlatNormals) {
  auto tri = std::make_shared<TriMesh>();
  tri->vertices = {{0, 0, 0}, {0.1F, 0, 0}, {0, 0.1F, 0}, {0, 0, 0.1F}};
  tri->triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  DrawMesh m;
  tessellate(Mesh{tri, MeshCollision::kConvexHull}, {}, m);
  EXPECT_EQ(m.positions.size(), 12U);
  EXPECT_EQ(m.indices.size(), 12U);
  EXPECT_NEAR(signed_volume(m), 0.1 * 0.1 * 0.1 / 6, 1e-9);
  // the first face (z = 0) faces -z
  EXPECT_LT((m.normals[0] - Eigen::Vector3f(0, 0, -1)).norm(), 1e-6F);
}

}  // namespace
}  // namespace tudp::sim
