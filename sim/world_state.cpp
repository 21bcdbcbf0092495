// The world's contacts, grasps, stepping and saved states (World's other members: world.cpp).
#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>

#include <algorithm>
#include <cmath>

#include "sim/error.h"
#include "sim/world.h"
#include "sim/world_impl.h"

namespace tudp::sim {
namespace {

void push(std::vector<double>& out, const btVector3& v) {
  out.push_back(v.x());
  out.push_back(v.y());
  out.push_back(v.z());
}
void push(std::vector<double>& out, const btTransform& X) {
  push(out, X.getOrigin());
  for (int r = 0; r < 3; ++r) push(out, X.getBasis()[r]);
}
btVector3 pop3(const std::vector<double>& in, size_t& k) {
  const btVector3 v(static_cast<btScalar>(in[k]), static_cast<btScalar>(in[k + 1]),
                    static_cast<btScalar>(in[k + 2]));
  k += 3;
  return v;
}
btTransform pop_transform(const std::vector<double>& in, size_t& k) {
  const btVector3 o = pop3(in, k);
  const btVector3 r0 = pop3(in, k), r1 = pop3(in, k), r2 = pop3(in, k);
  return btTransform(btMatrix3x3(r0.x(), r0.y(), r0.z(), r1.x(), r1.y(), r1.z(), r2.x(), r2.y(), r2.z()), o);
}

void save_multibody(std::vector<double>& out, const btMultiBody& mb) {
  push(out, mb.getBaseWorldTransform());
  push(out, mb.getBaseVel());
  push(out, mb.getBaseOmega());
  for (int i = 0; i < mb.getNumLinks(); ++i) {
    out.push_back(mb.getJointPos(i));
    out.push_back(mb.getJointVel(i));
  }
}

void restore_multibody(const std::vector<double>& in, size_t& k, btMultiBody& mb) {
  mb.setBaseWorldTransform(pop_transform(in, k));
  mb.setBaseVel(pop3(in, k));
  mb.setBaseOmega(pop3(in, k));
  for (int i = 0; i < mb.getNumLinks(); ++i) {
    mb.setJointPos(i, btScalar(in[k++]));
    mb.setJointVel(i, btScalar(in[k++]));
  }
  mb.clearForcesAndTorques();
  mb.clearConstraintForces();
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
// contacts and grasping

std::vector<PartId> World::Impl::touching(const std::vector<const btCollisionObject*>& robot_colliders,
                                          double tolerance) const {
  auto is_robot = [&](const btCollisionObject* o) {
    return std::find(robot_colliders.begin(), robot_colliders.end(), o) != robot_colliders.end();
  };
  std::vector<PartId> out;
  for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    const btCollisionObject* other = is_robot(a) ? b : (is_robot(b) ? a : nullptr);
    if (other == nullptr) continue;
    bool close = false;
    for (int c = 0; c < manifold->getNumContacts() && !close; ++c) {
      close = manifold->getContactPoint(c).getDistance() <= tolerance;
    }
    if (!close) continue;
    if (auto it = collider_part.find(other); it != collider_part.end()) out.push_back(it->second);
  }
  std::sort(out.begin(), out.end(), [](PartId x, PartId y) { return x.value < y.value; });
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<PartId> World::parts_touching_robot(double tolerance_m) const {
  TUDP_DEMAND(has_robot(), "the world has no robot");
  std::vector<const btCollisionObject*> cols;
  for (const auto& c : impl_->robot->data.colliders) cols.push_back(c.get());
  return impl_->touching(cols, tolerance_m);
}

std::vector<PartId> World::parts_touching_finger(int finger, double tolerance_m) const {
  TUDP_DEMAND(has_robot() && (finger == 0 || finger == 1), "parts_touching_finger: finger 0 or 1");
  const auto& r = *impl_->robot;
  return impl_->touching({r.data.colliders[static_cast<size_t>(r.finger_links[finger] + 1)].get()},
                         tolerance_m);
}

std::vector<PartId> World::parts_on_finger_pads(double tolerance_m) const {
  TUDP_DEMAND(has_robot(), "the world has no robot");
  const auto& I = *impl_;
  const auto& r = *I.robot;
  std::vector<PartId> out;
  for (int f = 0; f < 2; ++f) {
    const btCollisionObject* finger = r.data.colliders[static_cast<size_t>(r.finger_links[f] + 1)].get();
    const Pose X_FW = robot_link_pose(r.finger_model_links[f]).inverse();
    for (int m = 0; m < I.dispatcher->getNumManifolds(); ++m) {
      const btPersistentManifold* manifold = I.dispatcher->getManifoldByIndexInternal(m);
      const bool finger_is_a = manifold->getBody0() == finger;
      if (!finger_is_a && manifold->getBody1() != finger) continue;
      const auto part = I.collider_part.find(finger_is_a ? manifold->getBody1() : manifold->getBody0());
      if (part == I.collider_part.end()) continue;
      for (int c = 0; c < manifold->getNumContacts(); ++c) {
        const btManifoldPoint& pt = manifold->getContactPoint(c);
        if (pt.getDistance() > tolerance_m) continue;
        const Vec3 p_F = X_FW * from_bt(finger_is_a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
        const Vec3 n_F = X_FW.linear() * from_bt(pt.m_normalWorldOnB);
        if (std::abs(p_F.y()) <= tolerance_m && std::abs(n_F.y()) >= std::sqrt(0.5)) {
          out.push_back(part->second);
          break;
        }
      }
    }
  }
  std::sort(out.begin(), out.end(), [](PartId x, PartId y) { return x.value < y.value; });
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

World::Impl::Grasp World::Impl::make_grasp(const Attachment& a) {
  TUDP_DEMAND(robot != nullptr, "grasping needs a robot");
  const Part& part = parts.at(static_cast<size_t>(a.part.value));
  const RobotLinkRef& hand = robot->links.at(static_cast<size_t>(robot->hand_link.value));
  // the constraint holds the part's collider frame B at X_AB in the hand collider frame A
  const Pose X_AB = hand.X_CL * a.X_HP * part.X_CP.inverse();
  const btVector3 pivot_a = to_bt(Vec3(X_AB.translation()));
  const btMatrix3x3 frame_a = to_bt(Mat3(X_AB.linear()));
  const btVector3 pivot_b(0, 0, 0);
  const btMatrix3x3 frame_b = btMatrix3x3::getIdentity();
  btMultiBody* mb = robot->data.mb.get();
  std::unique_ptr<btMultiBodyConstraint> c;
  if (part.info.kind == PartKind::kBody) {
    auto* rb = bodies.at(static_cast<size_t>(part.info.body.value)).rb.get();
    c = std::make_unique<btMultiBodyFixedConstraint>(mb, hand.mb_link, rb, pivot_a, pivot_b, frame_a,
                                                     frame_b);
  } else {
    TUDP_DEMAND(part.info.kind == PartKind::kArticulationLink && part.info.link >= 0,
                "only dynamic bodies and articulation links can be attached");
    btMultiBody* other = articulations.at(static_cast<size_t>(part.info.articulation.value)).data.mb.get();
    c = std::make_unique<btMultiBodyFixedConstraint>(mb, hand.mb_link, other, part.info.link, pivot_a,
                                                     pivot_b, frame_a, frame_b);
  }
  c->setMaxAppliedImpulse(btScalar(500.0 * physics.time_step_s));
  return Grasp{a, std::move(c)};
}

void World::attach_to_hand(PartId p) {
  auto& I = *impl_;
  const PartInfo& info = part(p);
  if (info.kind != PartKind::kBody && !(info.kind == PartKind::kArticulationLink && info.link >= 0)) {
    throw InputError("part '" + info.name +
                     "' cannot be attached (only dynamic bodies and articulation links)");
  }
  if (is_attached(p)) return;
  const Pose X_WH = robot_link_pose(I.robot->hand_link);
  I.grasps.push_back(I.make_grasp(Attachment{p, X_WH.inverse() * part_pose(p)}));
  I.world->addMultiBodyConstraint(I.grasps.back().constraint.get());
}

void World::detach(PartId p) {
  auto& I = *impl_;
  for (auto it = I.grasps.begin(); it != I.grasps.end(); ++it) {
    if (it->attachment.part == p) {
      I.world->removeMultiBodyConstraint(it->constraint.get());
      I.grasps.erase(it);
      return;
    }
  }
}

void World::detach_all() {
  auto& I = *impl_;
  for (auto& g : I.grasps) I.world->removeMultiBodyConstraint(g.constraint.get());
  I.grasps.clear();
}

std::vector<Attachment> World::attachments() const {
  std::vector<Attachment> out;
  for (const auto& g : impl_->grasps) out.push_back(g.attachment);
  return out;
}

bool World::is_attached(PartId p) const {
  for (const auto& g : impl_->grasps) {
    if (g.attachment.part == p) return true;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------------
// stepping and state

StepResult World::step(int n) {
  auto& I = *impl_;
  const btScalar dt = btScalar(I.physics.time_step_s);
  for (int k = 0; k < n; ++k) {
    I.apply_articulation_forces();
    I.world->stepSimulation(dt, 0, dt);
    I.time_s += I.physics.time_step_s;
    ++I.steps;
    StepResult r = I.check_state();
    if (!r.ok) return r;
  }
  return {};
}

double World::time_s() const {
  return impl_->time_s;
}
std::int64_t World::step_count() const {
  return impl_->steps;
}
const PhysicsConfig& World::physics_config() const {
  return impl_->physics;
}

WorldState World::save_state() const {
  const auto& I = *impl_;
  WorldState s;
  s.time_s = I.time_s;
  auto& v = s.values;
  v.push_back(static_cast<double>(I.steps));
  if (I.robot) {
    save_multibody(v, *I.robot->data.mb);
    v.insert(v.end(), I.robot->q_ref.data(), I.robot->q_ref.data() + I.robot->q_ref.size());
    v.insert(v.end(), I.robot->qd_ref.data(), I.robot->qd_ref.data() + I.robot->qd_ref.size());
    v.push_back(I.robot->opening_cmd);
  }
  for (const auto& b : I.bodies) {
    // static bodies too: tasks place them per episode (targets, fixtures)
    push(v, b.rb->getWorldTransform());
    if (b.rb->isStaticObject()) continue;
    push(v, b.rb->getLinearVelocity());
    push(v, b.rb->getAngularVelocity());
  }
  for (const auto& a : I.articulations) save_multibody(v, *a.data.mb);
  for (const auto& g : I.grasps) s.attachments.push_back(g.attachment);
  for (const auto& part : I.parts) {
    for (const auto& shape : part.info.shapes)
      s.colors.insert(s.colors.end(), {shape.color.r, shape.color.g, shape.color.b, shape.color.a});
  }
  return s;
}

void World::restore_state(const WorldState& state) {
  auto& I = *impl_;
  const WorldState shape = save_state();
  if (shape.values.size() != state.values.size()) {
    throw InputError("world state of " + std::to_string(state.values.size()) +
                     " values does not fit this world (" + std::to_string(shape.values.size()) +
                     " expected)");
  }
  if (shape.colors.size() != state.colors.size()) {
    throw InputError("world state with " + std::to_string(state.colors.size() / 4) +
                     " shape colours does not fit this world (" + std::to_string(shape.colors.size() / 4) +
                     " expected)");
  }
  if (shape.colors != state.colors) {
    size_t c = 0;
    for (auto& part : I.parts) {
      for (auto& sh : part.info.shapes) {
        sh.color = Rgba{state.colors[c], state.colors[c + 1], state.colors[c + 2], state.colors[c + 3]};
        c += 4;
      }
    }
    ++I.appearance_version;
  }
  I.grasps.clear();
  for (const Attachment& a : state.attachments) I.grasps.push_back(I.make_grasp(a));
  const auto& v = state.values;
  size_t k = 0;
  I.steps = static_cast<std::int64_t>(v[k++]);
  I.time_s = state.time_s;
  if (I.robot) {
    restore_multibody(v, k, *I.robot->data.mb);
    for (Eigen::Index i = 0; i < I.robot->q_ref.size(); ++i) I.robot->q_ref[i] = v[k++];
    for (Eigen::Index i = 0; i < I.robot->qd_ref.size(); ++i) I.robot->qd_ref[i] = v[k++];
    I.robot->opening_cmd = v[k++];
    I.sync_multibody(*I.robot->data.mb);
    I.apply_robot_commands();
  }
  for (auto& b : I.bodies) {
    const btTransform X = pop_transform(v, k);
    b.rb->setWorldTransform(X);
    b.rb->setInterpolationWorldTransform(X);
    if (b.rb->isStaticObject()) continue;
    b.rb->setLinearVelocity(pop3(v, k));
    b.rb->setAngularVelocity(pop3(v, k));
    b.rb->setInterpolationLinearVelocity(b.rb->getLinearVelocity());
    b.rb->setInterpolationAngularVelocity(b.rb->getAngularVelocity());
    b.rb->clearForces();
    b.rb->updateInertiaTensor();  // the world-frame inertia follows the pose (else it is the last pose's)
  }
  for (auto& a : I.articulations) {
    restore_multibody(v, k, *a.data.mb);
    I.sync_multibody(*a.data.mb);
  }
  // the containers are rebuilt with every object already where the state puts it: the broadphase
  // tree (and so the order of contact pairs) depends on where objects are when they are inserted
  I.rebuild_containers();
  I.world->updateAabbs();
}

void World::reset() {
  restore_state(impl_->initial);
}

}  // namespace tudp::sim
