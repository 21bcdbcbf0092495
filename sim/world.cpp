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
  const btVector3 v(btScalar(in[k]), btScalar(in[k + 1]), btScalar(in[k + 2]));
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

// ---------------------------------------------------------------------------------------------------
// robot

bool World::has_robot() const {
  return impl_->robot != nullptr;
}

const RobotModel& World::robot_model() const {
  TUDP_DEMAND(has_robot(), "the world has no robot");
  return *impl_->robot->model;
}

const RobotConfig& World::robot_config() const {
  TUDP_DEMAND(has_robot(), "the world has no robot");
  return impl_->robot->config;
}

const Chain& World::tcp_chain() const {
  TUDP_DEMAND(has_robot(), "the world has no robot");
  return *impl_->robot->tcp_chain;
}

RobotState World::robot_state() const {
  TUDP_DEMAND(has_robot(), "the world has no robot");
  const auto& r = *impl_->robot;
  const btMultiBody& mb = *r.data.mb;
  RobotState s;
  const auto n = static_cast<Eigen::Index>(r.arm_links.size());
  s.q.resize(n);
  s.qd.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    s.q[i] = mb.getJointPos(r.arm_links[static_cast<size_t>(i)]);
    s.qd[i] = mb.getJointVel(r.arm_links[static_cast<size_t>(i)]);
  }
  for (int f = 0; f < 2; ++f) {
    s.finger_q[f] = mb.getJointPos(r.finger_links[f]);
    s.finger_qd[f] = mb.getJointVel(r.finger_links[f]);
  }
  return s;
}

Pose World::robot_link_pose(LinkIndex link) const {
  TUDP_DEMAND(has_robot(), "the world has no robot");
  const auto& r = *impl_->robot;
  const auto& ref = r.links.at(static_cast<size_t>(link.value));
  return from_bt(r.data.colliders[static_cast<size_t>(ref.mb_link + 1)]->getWorldTransform()) * ref.X_CL;
}

Pose World::tcp_pose() const {
  return robot_link_pose(impl_->robot->tcp_link);
}

double World::gripper_opening() const {
  const RobotState s = robot_state();
  return s.finger_q[0] + s.finger_q[1];
}

void World::set_robot_configuration(const VecX& q, double opening) {
  TUDP_DEMAND(has_robot(), "the world has no robot");
  auto& r = *impl_->robot;
  TUDP_DEMAND(q.size() == static_cast<Eigen::Index>(r.arm_links.size()),
              "set_robot_configuration: wrong q size");
  btMultiBody& mb = *r.data.mb;
  for (size_t i = 0; i < r.arm_links.size(); ++i) {
    mb.setJointPos(r.arm_links[i], btScalar(q[static_cast<Eigen::Index>(i)]));
    mb.setJointVel(r.arm_links[i], 0.0F);
  }
  const double finger = std::clamp(opening / 2, 0.0, r.finger_max_q);
  for (int f = 0; f < 2; ++f) {
    mb.setJointPos(r.finger_links[f], btScalar(finger));
    mb.setJointVel(r.finger_links[f], 0.0F);
  }
  impl_->sync_multibody(mb);
  r.q_ref = q;
  r.qd_ref = VecX::Zero(q.size());
  r.opening_cmd = 2 * finger;
  impl_->apply_robot_commands();
}

void World::command_arm(const VecX& q_ref, const VecX& qd_ref) {
  TUDP_DEMAND(has_robot(), "the world has no robot");
  auto& r = *impl_->robot;
  TUDP_DEMAND(q_ref.size() == r.q_ref.size(), "command_arm: wrong q_ref size");
  TUDP_DEMAND(qd_ref.size() == 0 || qd_ref.size() == r.q_ref.size(), "command_arm: wrong qd_ref size");
  r.q_ref = q_ref;
  r.qd_ref = qd_ref.size() == 0 ? VecX(VecX::Zero(q_ref.size())) : qd_ref;
  impl_->apply_robot_commands();
}

void World::command_gripper(double opening) {
  TUDP_DEMAND(has_robot(), "the world has no robot");
  auto& r = *impl_->robot;
  r.opening_cmd = std::clamp(opening, 0.0, 2 * r.finger_max_q);
  impl_->apply_robot_commands();
}

double World::commanded_opening() const {
  TUDP_DEMAND(has_robot(), "the world has no robot");
  return impl_->robot->opening_cmd;
}

void World::apply_force(PartId p, const Vec3& f_W) {
  const PartInfo& info = part(p);
  auto& I = *impl_;
  switch (info.kind) {
    case PartKind::kBody:
      I.bodies.at(static_cast<size_t>(info.body.value)).rb->applyCentralForce(to_bt(f_W));
      break;
    case PartKind::kArticulationLink: {
      btMultiBody& mb = *I.articulations.at(static_cast<size_t>(info.articulation.value)).data.mb;
      if (info.link < 0) {
        mb.addBaseForce(to_bt(f_W));
      } else {
        mb.addLinkForce(info.link, to_bt(f_W));
      }
      break;
    }
    case PartKind::kRobotLink: {
      const int mb_link = I.robot->links.at(static_cast<size_t>(info.link)).mb_link;
      if (mb_link >= 0) I.robot->data.mb->addLinkForce(mb_link, to_bt(f_W));
      break;
    }
    case PartKind::kStatic:
      break;
  }
}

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
