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
  // the polyhedron is inside the sphere and outside the one shrunk by the deviation bound
  EXPECT_LT(signed_volume(m), 4.0 / 3.0 * M_PI * std::pow(0.05, 3));
  EXPECT_GT(signed_volume(m), 4.0 / 3.0 * M_PI * std::pow(0.05 - o.max_deviation_m, 3));
  const int n = sphere_segments(0.05, o), rings = (n + 1) / 2;
  EXPECT_EQ(m.indices.size() / 3, static_cast<size_t>(2 * n * (rings - 1)));
}

// no point of a face (its centroid and edge midpoints, where the sag is largest) is farther from the
// true surface than the tolerance; bigger shapes get more segments
TEST(TessellateTest, FacesStayWithinTheDeviationBound) {
  for (double tol : {0.5e-3, 1.5e-3}) {
    TessellationOptions o;
    o.max_deviation_m = tol;
    for (double r : {0.02, 0.06, 0.15}) {
      DrawMesh sphere_mesh, cyl_mesh;
      tessellate(Sphere{r}, o, sphere_mesh);
      tessellate(Cylinder{r, 0.1}, o, cyl_mesh);
      double worst_sphere = 0, worst_cyl = 0;
      for (size_t i = 0; i < sphere_mesh.indices.size(); i += 3) {
        const Eigen::Vector3f a = sphere_mesh.positions[sphere_mesh.indices[i]];
        const Eigen::Vector3f b = sphere_mesh.positions[sphere_mesh.indices[i + 1]];
        const Eigen::Vector3f c = sphere_mesh.positions[sphere_mesh.indices[i + 2]];
        for (const Eigen::Vector3f& p : {Eigen::Vector3f((a + b + c) / 3), Eigen::Vector3f((a + b) / 2)}) {
          worst_sphere = std::max(worst_sphere, r - p.cast<double>().norm());
        }
      }
      for (size_t i = 0; i < cyl_mesh.indices.size(); i += 3) {
        const Eigen::Vector3f a = cyl_mesh.positions[cyl_mesh.indices[i]];
        const Eigen::Vector3f b = cyl_mesh.positions[cyl_mesh.indices[i + 1]];
        const Eigen::Vector3f mid = (a + b) / 2;
        if (std::abs(std::hypot(a.x(), a.y()) - r) < 1e-6 && std::abs(std::hypot(b.x(), b.y()) - r) < 1e-6) {
          worst_cyl =
              std::max(worst_cyl, r - std::hypot(static_cast<double>(mid.x()), static_cast<double>(mid.y())));
        }
      }
      EXPECT_LE(worst_sphere, tol * 1.001) << "r " << r << " tol " << tol;
      EXPECT_LE(worst_cyl, tol * 1.001) << "r " << r << " tol " << tol;
      EXPECT_GT(worst_sphere, 0.2 * tol) << "r " << r << ": needlessly fine";
    }
    EXPECT_LT(sphere_segments(0.02, o), sphere_segments(0.15, o));
  }
  EXPECT_EQ(sphere_segments(1e-4, TessellationOptions{}), TessellationOptions{}.min_segments);
  EXPECT_EQ(cylinder_segments(100.0, TessellationOptions{}), TessellationOptions{}.max_segments);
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
  // inside the cylinder, outside the one shrunk by the deviation bound
  const double tol = TessellationOptions{}.max_deviation_m;
  EXPECT_LT(signed_volume(m), M_PI * 0.03 * 0.03 * 0.12);
  EXPECT_GT(signed_volume(m), M_PI * (0.03 - tol) * (0.03 - tol) * 0.12);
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
