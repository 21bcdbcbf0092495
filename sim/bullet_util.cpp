#include "sim/bullet_util.h"

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "sim/error.h"
#include "sim/overloaded.h"

namespace tudp::sim {

btMatrix3x3 to_bt(const Mat3& R) {
  return btMatrix3x3(btScalar(R(0, 0)), btScalar(R(0, 1)), btScalar(R(0, 2)), btScalar(R(1, 0)),
                     btScalar(R(1, 1)), btScalar(R(1, 2)), btScalar(R(2, 0)), btScalar(R(2, 1)),
                     btScalar(R(2, 2)));
}

btQuaternion to_bt_quat(const Mat3& R) {
  const Quat q(R);
  return btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w()));
}

btTransform to_bt(const Pose& X) {
  return btTransform(to_bt(Mat3(X.linear())), to_bt(Vec3(X.translation())));
}

Pose from_bt(const btTransform& X) {
  Pose P = Pose::Identity();
  const btMatrix3x3& R = X.getBasis();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) P.linear()(r, c) = R[r][c];
  }
  P.translation() = from_bt(X.getOrigin());
  return P;
}

MassProperties principal_mass_properties(double mass, const Vec3& com, const Mat3& inertia) {
  MassProperties m;
  m.mass = mass;
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(0.5 * (inertia + inertia.transpose()));
  Mat3 R = eig.eigenvectors();
  if (R.determinant() < 0) R.col(2) = -R.col(2);
  m.X_PC.linear() = R;
  m.X_PC.translation() = com;
  m.principal_inertia = eig.eigenvalues().cwiseMax(1e-9);
  return m;
}

MassProperties shape_mass_properties(const std::vector<ShapeInstance>& shapes, double mass) {
  if (shapes.empty() || mass <= 0)
    return principal_mass_properties(mass, Vec3::Zero(), Mat3::Identity() * 1e-6);
  std::vector<double> volumes;
  double total = 0.0;
  for (const auto& s : shapes) {
    volumes.push_back(std::max(shape_volume(s.shape), 1e-12));
    total += volumes.back();
  }
  Vec3 com = Vec3::Zero();
  for (size_t i = 0; i < shapes.size(); ++i) com += volumes[i] / total * shapes[i].X_PS.translation();
  Mat3 I = Mat3::Zero();
  ShapeStore scratch;
  for (size_t i = 0; i < shapes.size(); ++i) {
    const double m_i = mass * volumes[i] / total;
    btVector3 local(0, 0, 0);
    scratch.make({ShapeInstance{shapes[i].shape, Pose::Identity(), {}}}, Pose::Identity(), true)
        ->calculateLocalInertia(btScalar(m_i), local);
    const Mat3 R = shapes[i].X_PS.linear();
    const Vec3 d = shapes[i].X_PS.translation() - com;
    I += R * from_bt(local).asDiagonal() * R.transpose() +
         m_i * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  return principal_mass_properties(mass, com, I);
}

btCollisionShape* ShapeStore::make_one(const Shape& shape, bool dynamic) {
  std::unique_ptr<btCollisionShape> s = std::visit(
      Overloaded{
          // Bullet's default 4 cm margin sits inside boxes and cylinders and rounds small ones off:
          // keep it a fifth of the smallest half size, at most 4 mm
          [](const Box& b) -> std::unique_ptr<btCollisionShape> {
            auto box = std::make_unique<btBoxShape>(to_bt(b.half_extents));
            box->setMargin(btScalar(std::min(0.004, 0.2 * b.half_extents.minCoeff())));
            return box;
          },
          [](const Sphere& sp) -> std::unique_ptr<btCollisionShape> {
            return std::make_unique<btSphereShape>(btScalar(sp.radius));
          },
          [](const Cylinder& c) -> std::unique_ptr<btCollisionShape> {
            auto cyl = std::make_unique<btCylinderShapeZ>(
                btVector3(btScalar(c.radius), btScalar(c.radius), btScalar(c.length / 2)));
            cyl->setMargin(btScalar(std::min(0.004, 0.2 * std::min(c.radius, c.length / 2))));
            return cyl;
          },
          [&](const Mesh& m) -> std::unique_ptr<btCollisionShape> {
            if (m.collision == MeshCollision::kTriangles && !dynamic) {
              auto tm = std::make_unique<btTriangleMesh>();
              for (const auto& t : m.mesh->triangles) {
                const auto& a = m.mesh->vertices[t[0]];
                const auto& b = m.mesh->vertices[t[1]];
                const auto& c = m.mesh->vertices[t[2]];
                tm->addTriangle(btVector3(a.x(), a.y(), a.z()), btVector3(b.x(), b.y(), b.z()),
                                btVector3(c.x(), c.y(), c.z()));
              }
              auto bvh = std::make_unique<btBvhTriangleMeshShape>(tm.get(), true);
              meshes_.push_back(std::move(tm));
              return bvh;
            }
            auto hull = std::make_unique<btConvexHullShape>();
            for (const auto& v : m.mesh->vertices) hull->addPoint(btVector3(v.x(), v.y(), v.z()), false);
            hull->recalcLocalAabb();
            hull->setMargin(0.001F);
            return hull;
          },
      },
      shape);
  shapes_.push_back(std::move(s));
  return shapes_.back().get();
}

btCollisionShape* ShapeStore::make(const std::vector<ShapeInstance>& shapes, const Pose& X_CP, bool dynamic) {
  if (shapes.size() == 1 && (X_CP * shapes[0].X_PS).isApprox(Pose::Identity(), 1e-12)) {
    return make_one(shapes[0].shape, dynamic);
  }
  auto compound = std::make_unique<btCompoundShape>(true, static_cast<int>(shapes.size()));
  for (const auto& s : shapes) compound->addChildShape(to_bt(X_CP * s.X_PS), make_one(s.shape, dynamic));
  shapes_.push_back(std::move(compound));
  return shapes_.back().get();
}

}  // namespace tudp::sim
