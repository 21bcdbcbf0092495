// Internal to sim/: conversions between Eigen and Bullet, collision shapes for ShapeInstances, and
// mass properties. Not included outside sim/ (Bullet stays behind world.h).
#pragma once

#include <btBulletDynamicsCommon.h>

#include <memory>
#include <vector>

#include "sim/pose.h"
#include "sim/shape.h"

namespace tudp::sim {

inline btVector3 to_bt(const Vec3& v) {
  return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}
inline Vec3 from_bt(const btVector3& v) {
  return Vec3(v.x(), v.y(), v.z());
}
btTransform to_bt(const Pose& X);
Pose from_bt(const btTransform& X);
btMatrix3x3 to_bt(const Mat3& R);
btQuaternion to_bt_quat(const Mat3& R);

// mass properties of a part: the principal frame C (origin at the centre of mass, axes along the
// principal axes, right-handed) in the part frame P, and the principal moments.
struct MassProperties {
  double mass = 0.0;
  Pose X_PC = Pose::Identity();
  Vec3 principal_inertia = Vec3::Zero();
};
// from an explicit inertia (about the com, axes of P).
MassProperties principal_mass_properties(double mass, const Vec3& com, const Mat3& inertia);
// from shapes of uniform density and a total mass (inertia of each shape from Bullet's formulas).
MassProperties shape_mass_properties(const std::vector<ShapeInstance>& shapes, double mass);

// Owns the Bullet collision shapes of one world; built once, kept across resets.
class ShapeStore {
 public:
  // One collision shape for `shapes` (given in a part frame P) expressed in the collider frame C,
  // with X_CP the part frame in C. Returns an empty compound when there are no shapes.
  btCollisionShape* make(const std::vector<ShapeInstance>& shapes, const Pose& X_CP, bool dynamic);

 private:
  btCollisionShape* make_one(const Shape& shape, bool dynamic);
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btTriangleMesh>> meshes_;
};

}  // namespace tudp::sim
