// The world: its containers, construction, parts, bodies and articulations (the robot's members are
// in world_robot.cpp, contacts, grasps, stepping and saved states in world_state.cpp).
#include "sim/world.h"

#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>

#include <algorithm>
#include <cmath>

#include "sim/error.h"
#include "sim/world_impl.h"

namespace tudp::sim {

std::unique_ptr<World::Impl::Robot> build_robot(std::shared_ptr<const RobotModel> model,
                                                const RobotConfig& config, const PhysicsConfig& physics,
                                                ShapeStore& shapes);

namespace {

bool finite3(const btVector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

std::string fault_in(const std::string& what, const btVector3& p, const btVector3& v, const btVector3& w,
                     const PhysicsConfig& c) {
  if (!finite3(p) || !finite3(v) || !finite3(w)) return what + " has a non-finite state";
  if (p.length() > c.fault_distance_m)
    return what + " left the world (" + std::to_string(p.length()) + " m from the origin)";
  if (v.length() > c.fault_speed || w.length() > c.fault_speed) {
    return what + " exploded (speed " + std::to_string(std::max(v.length(), w.length())) + ")";
  }
  return {};
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
// containers

void World::Impl::add_multibody_to_world(MultiBodyData& d) {
  world->addMultiBody(d.mb.get());
  for (size_t i = 0; i < d.colliders.size(); ++i) {
    const bool is_static = i == 0 && d.fixed_base;
    const int group = is_static ? btBroadphaseProxy::StaticFilter : btBroadphaseProxy::DefaultFilter;
    const int mask = is_static ? btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter
                               : btBroadphaseProxy::AllFilter;
    world->addCollisionObject(d.colliders[i].get(), group, mask);
  }
  for (auto& c : d.constraints) world->addMultiBodyConstraint(c.get());
}

// the solver's memory in the constraints themselves (their last applied impulses) starts from zero
void clear_constraint_impulses(MultiBodyData& d) {
  for (auto& c : d.constraints) {
    c->finalizeMultiDof();  // allocates what the impulses are kept in
    for (int row = 0; row < c->getNumRows(); ++row) c->internalSetAppliedImpulse(row, 0.0F);
  }
}

void World::Impl::rebuild_containers() {
  world.reset();
  solver.reset();
  broadphase.reset();
  dispatcher.reset();
  collision_config.reset();
  collision_config = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  solver = std::make_unique<btMultiBodyConstraintSolver>();
  world = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                                     collision_config.get());
  world->setGravity(to_bt(physics.gravity));
  world->getSolverInfo().m_numIterations = physics.solver_iterations;
  // canonical order: robot, bodies, articulations
  if (robot) clear_constraint_impulses(robot->data);
  for (auto& a : articulations) clear_constraint_impulses(a.data);
  if (robot) add_multibody_to_world(robot->data);
  for (auto& b : bodies) world->addRigidBody(b.rb.get());
  for (auto& a : articulations) add_multibody_to_world(a.data);
  for (auto& g : grasps) world->addMultiBodyConstraint(g.constraint.get());
}

void World::Impl::sync_multibody(btMultiBody& mb) {
  mb.forwardKinematics(scratch_q, scratch_m);
  mb.updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
}

PartId World::Impl::add_part(PartInfo info, const btCollisionObject* collider, const Pose& X_CP) {
  const PartId id{static_cast<int>(parts.size())};
  info.id = ObjectId{id.value + 1};
  if (info.kind != PartKind::kRobotLink) collider_part.emplace(collider, id);
  parts.push_back(Part{std::move(info), collider, X_CP});
  return id;
}

void World::Impl::apply_robot_commands() {
  if (!robot) return;
  const double dt = physics.time_step_s;
  for (size_t i = 0; i < robot->arm_motors.size(); ++i) {
    robot->arm_motors[i]->setPositionTarget(btScalar(robot->q_ref[static_cast<Eigen::Index>(i)]),
                                            btScalar(robot->config.arm_gain_per_s * dt));
    robot->arm_motors[i]->setVelocityTarget(btScalar(robot->qd_ref[static_cast<Eigen::Index>(i)]), 1.0F);
  }
  for (auto* m : robot->finger_motors) {
    m->setPositionTarget(btScalar(robot->opening_cmd / 2), btScalar(robot->config.finger_gain_per_s * dt));
    m->setVelocityTarget(0.0F, 1.0F);
  }
}

void World::Impl::apply_articulation_forces() {
  for (auto& a : articulations) {
    if (!a.has_springs) continue;
    btMultiBody& mb = *a.data.mb;
    for (int i = 0; i < mb.getNumLinks(); ++i) {
      const ArticulationLinkSpec& l = a.spec.links[static_cast<size_t>(i)];
      if (l.joint == JointType::kFixed) continue;
      const double tau =
          -l.spring_stiffness * (mb.getJointPos(i) - l.spring_rest_q) - l.damping * mb.getJointVel(i);
      mb.addJointTorque(i, btScalar(tau));
    }
  }
}

StepResult World::Impl::check_state() const {
  auto check_mb = [&](const btMultiBody& mb, const std::string& name) -> std::string {
    for (int i = 0; i < mb.getNumLinks(); ++i) {
      const double q = mb.getJointPos(i), qd = mb.getJointVel(i);
      if (!std::isfinite(q) || !std::isfinite(qd))
        return name + " joint " + std::to_string(i) + " is non-finite";
      if (std::abs(qd) > physics.fault_speed) return name + " joint " + std::to_string(i) + " exploded";
    }
    if (mb.hasFixedBase()) return {};
    return fault_in(name, mb.getBaseWorldTransform().getOrigin(), mb.getBaseVel(), mb.getBaseOmega(),
                    physics);
  };
  std::string fault;
  if (robot) fault = check_mb(*robot->data.mb, "robot");
  for (size_t i = 0; fault.empty() && i < bodies.size(); ++i) {
    const btRigidBody& rb = *bodies[i].rb;
    if (rb.isStaticObject()) continue;
    fault = fault_in("body '" + bodies[i].spec.name + "'", rb.getWorldTransform().getOrigin(),
                     rb.getLinearVelocity(), rb.getAngularVelocity(), physics);
  }
  for (size_t i = 0; fault.empty() && i < articulations.size(); ++i) {
    fault = check_mb(*articulations[i].data.mb, "articulation '" + articulations[i].spec.name + "'");
  }
  return StepResult{fault.empty(), fault};
}

// ---------------------------------------------------------------------------------------------------
// construction

World::World(const PhysicsConfig& physics, const TableConfig& table, std::shared_ptr<const RobotModel> robot,
             const RobotConfig& robot_config)
    : impl_(std::make_unique<Impl>()) {
  if (!(physics.time_step_s > 0 && physics.time_step_s <= 0.05)) {
    throw InputError("physics time step " + std::to_string(physics.time_step_s) + " s is outside (0, 0.05]");
  }
  if (physics.solver_iterations < 1) throw InputError("physics solver iterations must be at least 1");
  impl_->physics = physics;
  impl_->table = table;
  impl_->rebuild_containers();
  if (robot) {
    impl_->robot = build_robot(std::move(robot), robot_config, physics, impl_->shapes);
    auto& r = *impl_->robot;
    impl_->add_multibody_to_world(r.data);
    const auto& links = r.model->links();
    for (size_t l = 0; l < links.size(); ++l) {
      if (links[l].visual.empty()) continue;
      PartInfo info;
      info.name = links[l].name;
      info.kind = PartKind::kRobotLink;
      info.shapes = links[l].visual;
      info.link = static_cast<int>(l);
      const int mb_link = r.links[l].mb_link;
      const btCollisionObject* col = r.data.colliders[static_cast<size_t>(mb_link + 1)].get();
      impl_->add_part(std::move(info), col, r.links[l].X_CL);
    }
  }
  if (table.enabled) {
    BodySpec top;
    top.name = "table";
    top.friction = table.friction;
    const Vec3 c(table.centre_xy.x(), table.centre_xy.y(), table.top_z - table.size.z() / 2);
    top.shapes.push_back(ShapeInstance{Box{table.size / 2}, make_pose(c), table.color});
    // four legs under the slab
    const double leg_h = table.top_z - table.size.z();
    for (int i = 0; i < 4; ++i) {
      const Vec3 p(c.x() + ((i & 1) ? 1 : -1) * (table.size.x() / 2 - 0.06),
                   c.y() + ((i & 2) ? 1 : -1) * (table.size.y() / 2 - 0.06), leg_h / 2);
      top.shapes.push_back(ShapeInstance{Box{Vec3(0.03, 0.03, leg_h / 2)}, make_pose(p), table.color});
    }
    add_body(top);
    if (table.floor) {
      BodySpec floor;
      floor.name = "floor";
      floor.shapes.push_back(
          ShapeInstance{Box{Vec3(4, 4, 0.05)}, make_pose(Vec3(0, 0, -0.05)), Rgba{0.30F, 0.31F, 0.33F, 1}});
      add_body(floor);
    }
  }
  if (impl_->robot) {
    set_robot_configuration(impl_->robot->q_ref, impl_->robot->opening_cmd);
  }
  impl_->initial = save_state();
}

World::~World() {
  if (impl_) impl_->world.reset();
}

BodyId World::add_body(const BodySpec& spec) {
  if (spec.shapes.empty()) throw InputError("body '" + spec.name + "' has no shapes");
  if (!(std::isfinite(spec.mass_kg) && spec.mass_kg >= 0)) {
    throw InputError("body '" + spec.name + "' has mass " + std::to_string(spec.mass_kg) +
                     " (expected >= 0)");
  }
  auto& I = *impl_;
  Impl::Body b;
  b.spec = spec;
  const bool dynamic = spec.mass_kg > 0;
  Pose X_BC = Pose::Identity();
  btVector3 inertia(0, 0, 0);
  if (dynamic) {
    const MassProperties mp = shape_mass_properties(spec.shapes, spec.mass_kg);
    X_BC = mp.X_PC;
    inertia = to_bt(mp.principal_inertia);
  }
  b.X_CB = X_BC.inverse();
  btCollisionShape* shape = I.shapes.make(spec.shapes, b.X_CB, dynamic);
  btRigidBody::btRigidBodyConstructionInfo ci(btScalar(spec.mass_kg), nullptr, shape, inertia);
  ci.m_friction = btScalar(spec.friction);
  ci.m_restitution = btScalar(spec.restitution);
  ci.m_rollingFriction = btScalar(spec.rolling_friction);
  ci.m_startWorldTransform = to_bt(spec.X_W * X_BC);
  b.rb = std::make_unique<btRigidBody>(ci);
  if (dynamic) b.rb->setActivationState(DISABLE_DEACTIVATION);
  const BodyId id{static_cast<int>(I.bodies.size())};
  PartInfo info;
  info.name = spec.name;
  info.kind = dynamic ? PartKind::kBody : PartKind::kStatic;
  info.shapes = spec.shapes;
  info.graspable = spec.graspable && dynamic;
  info.body = id;
  b.part = I.add_part(std::move(info), b.rb.get(), b.X_CB);
  I.world->addRigidBody(b.rb.get());
  I.bodies.push_back(std::move(b));
  I.initial = save_state();
  return id;
}

ArticulationId World::add_articulation(const ArticulationSpec& spec) {
  auto& I = *impl_;
  MbDesc desc;
  desc.fixed_base = spec.fixed_base;
  desc.X_WL = spec.X_W;
  if (!spec.fixed_base && !(spec.base_mass_kg > 0)) {
    throw InputError("articulation '" + spec.name + "' has a free base without mass");
  }
  desc.base_mass = shape_mass_properties(spec.base_shapes, spec.fixed_base ? 1.0 : spec.base_mass_kg);
  desc.base_collision = spec.base_shapes;
  desc.base_friction = spec.base_friction;
  bool has_springs = false;
  for (size_t i = 0; i < spec.links.size(); ++i) {
    const ArticulationLinkSpec& l = spec.links[i];
    const std::string where = "articulation '" + spec.name + "', link '" + l.name + "'";
    if (l.parent >= static_cast<int>(i) || l.parent < -1)
      throw InputError(where + ": parent must be an earlier link or -1");
    if (!(l.mass_kg > 0)) throw InputError(where + ": mass must be > 0");
    if (l.joint != JointType::kFixed && !(l.lower < l.upper))
      throw InputError(where + ": joint limits need lower < upper");
    if (l.joint != JointType::kFixed && !(l.axis.norm() > 1e-9))
      throw InputError(where + ": zero joint axis");
    MbLinkDesc ld;
    ld.name = l.name;
    ld.parent = l.parent;
    ld.type = l.joint;
    ld.X_PJ = l.X_PJ;
    ld.axis = l.joint == JointType::kFixed ? Vec3::UnitZ() : Vec3(l.axis.normalized());
    ld.mass = shape_mass_properties(l.shapes, l.mass_kg);
    ld.collision = l.shapes;
    ld.surface_friction = l.surface_friction;
    ld.lower = l.lower;
    ld.upper = l.upper;
    desc.links.push_back(ld);
    has_springs |= l.damping > 0 || l.spring_stiffness > 0;
  }
  Impl::Articulation a;
  a.spec = spec;
  a.data = build_multibody(desc, I.shapes);
  a.has_springs = has_springs;
  btMultiBody& mb = *a.data.mb;
  for (size_t i = 0; i < spec.links.size(); ++i) {
    const ArticulationLinkSpec& l = spec.links[i];
    btMultiBodyJointMotor* friction = nullptr;
    if (l.joint != JointType::kFixed && l.friction > 0) {
      auto m = std::make_unique<btMultiBodyJointMotor>(&mb, static_cast<int>(i), 0.0F,
                                                       btScalar(l.friction * I.physics.time_step_s));
      friction = m.get();
      a.data.constraints.push_back(std::move(m));
    }
    a.friction_motors.push_back(friction);
    if (l.joint != JointType::kFixed) mb.setJointPos(static_cast<int>(i), btScalar(l.initial_q));
  }
  const ArticulationId id{static_cast<int>(I.articulations.size())};
  for (int link = -1; link < static_cast<int>(spec.links.size()); ++link) {
    PartInfo info;
    info.kind = PartKind::kArticulationLink;
    info.articulation = id;
    info.link = link;
    info.name =
        spec.name + "/" + (link < 0 ? std::string("base") : spec.links[static_cast<size_t>(link)].name);
    info.shapes = link < 0 ? spec.base_shapes : spec.links[static_cast<size_t>(link)].shapes;
    info.graspable = link >= 0 && spec.links[static_cast<size_t>(link)].graspable;
    a.parts.push_back(I.add_part(std::move(info), a.data.colliders[static_cast<size_t>(link + 1)].get(),
                                 a.data.X_CL[static_cast<size_t>(link + 1)]));
  }
  I.add_multibody_to_world(a.data);
  I.sync_multibody(mb);
  I.articulations.push_back(std::move(a));
  I.initial = save_state();
  return id;
}

// ---------------------------------------------------------------------------------------------------
// parts

int World::num_parts() const {
  return static_cast<int>(impl_->parts.size());
}

const PartInfo& World::part(PartId p) const {
  return impl_->parts.at(static_cast<size_t>(p.value)).info;
}

Pose World::part_pose(PartId p) const {
  const Impl::Part& part = impl_->parts.at(static_cast<size_t>(p.value));
  return from_bt(part.collider->getWorldTransform()) * part.X_CP;
}

PartId World::body_part(BodyId b) const {
  return impl_->bodies.at(static_cast<size_t>(b.value)).part;
}

PartId World::articulation_part(ArticulationId a, int link) const {
  return impl_->articulations.at(static_cast<size_t>(a.value)).parts.at(static_cast<size_t>(link + 1));
}

std::optional<PartId> World::find_part(const std::string& name) const {
  for (size_t i = 0; i < impl_->parts.size(); ++i) {
    if (impl_->parts[i].info.name == name) return PartId{static_cast<int>(i)};
  }
  return std::nullopt;
}

void World::set_part_color(PartId p, const Rgba& color) {
  for (auto& s : impl_->parts.at(static_cast<size_t>(p.value)).info.shapes) s.color = color;
  ++impl_->appearance_version;
}

std::uint64_t World::appearance_version() const {
  return impl_->appearance_version;
}

// ---------------------------------------------------------------------------------------------------
// bodies

int World::num_bodies() const {
  return static_cast<int>(impl_->bodies.size());
}

Pose World::body_pose(BodyId b) const {
  const auto& body = impl_->bodies.at(static_cast<size_t>(b.value));
  return from_bt(body.rb->getWorldTransform()) * body.X_CB;
}

Vec3 World::body_linear_velocity(BodyId b) const {
  return from_bt(impl_->bodies.at(static_cast<size_t>(b.value)).rb->getLinearVelocity());
}

void World::set_body_pose(BodyId b, const Pose& X_WB) {
  auto& body = impl_->bodies.at(static_cast<size_t>(b.value));
  const btTransform X = to_bt(X_WB * body.X_CB.inverse());
  body.rb->setWorldTransform(X);
  body.rb->setInterpolationWorldTransform(X);
  body.rb->setLinearVelocity(btVector3(0, 0, 0));
  body.rb->setAngularVelocity(btVector3(0, 0, 0));
  body.rb->setInterpolationLinearVelocity(btVector3(0, 0, 0));
  body.rb->setInterpolationAngularVelocity(btVector3(0, 0, 0));
  body.rb->clearForces();
  body.rb->updateInertiaTensor();
  if (body.rb->getBroadphaseHandle() != nullptr) impl_->world->updateSingleAabb(body.rb.get());
}

const BodySpec& World::body_spec(BodyId b) const {
  return impl_->bodies.at(static_cast<size_t>(b.value)).spec;
}

// ---------------------------------------------------------------------------------------------------
// articulations

int World::num_articulations() const {
  return static_cast<int>(impl_->articulations.size());
}

double World::joint_position(ArticulationId a, int link) const {
  return impl_->articulations.at(static_cast<size_t>(a.value)).data.mb->getJointPos(link);
}

double World::joint_velocity(ArticulationId a, int link) const {
  return impl_->articulations.at(static_cast<size_t>(a.value)).data.mb->getJointVel(link);
}

void World::set_joint_position(ArticulationId a, int link, double q) {
  btMultiBody& mb = *impl_->articulations.at(static_cast<size_t>(a.value)).data.mb;
  mb.setJointPos(link, btScalar(q));
  mb.setJointVel(link, 0.0F);
  impl_->sync_multibody(mb);
}

void World::set_articulation_pose(ArticulationId a, const Pose& X_W) {
  auto& art = impl_->articulations.at(static_cast<size_t>(a.value));
  btMultiBody& mb = *art.data.mb;
  mb.setBaseWorldTransform(to_bt(X_W * art.data.X_CL[0].inverse()));
  mb.setBaseVel(btVector3(0, 0, 0));
  mb.setBaseOmega(btVector3(0, 0, 0));
  impl_->sync_multibody(mb);
  for (auto& c : art.data.colliders) impl_->world->updateSingleAabb(c.get());
}

const ArticulationSpec& World::articulation_spec(ArticulationId a) const {
  return impl_->articulations.at(static_cast<size_t>(a.value)).spec;
}

}  // namespace tudp::sim
