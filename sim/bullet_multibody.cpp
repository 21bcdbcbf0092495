#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>

#include "sim/error.h"
#include "sim/world_impl.h"

namespace tudp::sim {

MultiBodyData build_multibody(const MbDesc& desc, ShapeStore& shapes) {
  MultiBodyData d;
  d.fixed_base = desc.fixed_base;
  const int n = static_cast<int>(desc.links.size());
  const MassProperties& base = desc.base_mass;
  d.mb = std::make_unique<btMultiBody>(n, btScalar(desc.fixed_base ? 0.0 : base.mass),
                                       to_bt(base.principal_inertia), desc.fixed_base, /*canSleep=*/false);
  d.mb->setBaseWorldTransform(to_bt(desc.X_WL * base.X_PC));
  d.X_CL.push_back(base.X_PC.inverse());

  // each link's Bullet frame is its principal (centre-of-mass) frame C; L = J at q = 0
  for (int i = 0; i < n; ++i) {
    const MbLinkDesc& link = desc.links[static_cast<size_t>(i)];
    TUDP_DEMAND(link.parent < i, "multibody links must come after their parents");
    const Pose& X_LpCp = link.parent < 0 ? base.X_PC : desc.links[static_cast<size_t>(link.parent)].mass.X_PC;
    const Pose X_CpJ = X_LpCp.inverse() * link.X_PJ;
    const Pose& X_LC = link.mass.X_PC;
    const Mat3 R_CCp = (X_CpJ.linear() * X_LC.linear()).transpose();
    const btQuaternion rot_parent_to_this = to_bt_quat(R_CCp);
    const btVector3 parent_com_to_pivot = to_bt(Vec3(X_CpJ.translation()));
    const btVector3 pivot_to_com = to_bt(Vec3(X_LC.linear().transpose() * X_LC.translation()));
    const btVector3 axis_C = to_bt(Vec3(X_LC.linear().transpose() * link.axis));
    const btScalar mass = btScalar(link.mass.mass);
    const btVector3 inertia = to_bt(link.mass.principal_inertia);
    switch (link.type) {
      case JointType::kRevolute:
        d.mb->setupRevolute(i, mass, inertia, link.parent, rot_parent_to_this, axis_C, parent_com_to_pivot,
                            pivot_to_com, true);
        break;
      case JointType::kPrismatic:
        d.mb->setupPrismatic(i, mass, inertia, link.parent, rot_parent_to_this, axis_C, parent_com_to_pivot,
                             pivot_to_com, true);
        break;
      case JointType::kFixed:
        d.mb->setupFixed(i, mass, inertia, link.parent, rot_parent_to_this, parent_com_to_pivot, pivot_to_com,
                         true);
        break;
    }
    d.X_CL.push_back(X_LC.inverse());
  }
  d.mb->finalizeMultiDof();
  d.mb->setHasSelfCollision(false);
  d.mb->setLinearDamping(0.0F);
  d.mb->setAngularDamping(0.0F);
  d.mb->setMaxCoordinateVelocity(btScalar(100));

  // colliders: the base is static when fixed
  auto make_collider = [&](int link, const std::vector<ShapeInstance>& collision, double friction) {
    auto col = std::make_unique<btMultiBodyLinkCollider>(d.mb.get(), link);
    col->setCollisionShape(shapes.make(collision, d.X_CL[static_cast<size_t>(link + 1)], true));
    col->setFriction(btScalar(friction));
    col->setRestitution(0.0F);
    if (link < 0) {
      d.mb->setBaseCollider(col.get());
    } else {
      d.mb->getLink(link).m_collider = col.get();
    }
    d.colliders.push_back(std::move(col));
  };
  make_collider(-1, desc.base_collision, desc.base_friction);
  for (int i = 0; i < n; ++i)
    make_collider(i, desc.links[static_cast<size_t>(i)].collision,
                  desc.links[static_cast<size_t>(i)].surface_friction);

  for (int i = 0; i < n; ++i) {
    const MbLinkDesc& link = desc.links[static_cast<size_t>(i)];
    if (link.type == JointType::kFixed) continue;
    d.constraints.push_back(std::make_unique<btMultiBodyJointLimitConstraint>(
        d.mb.get(), i, btScalar(link.lower), btScalar(link.upper)));
  }
  return d;
}

}  // namespace tudp::sim
