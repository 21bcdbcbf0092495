// Building the robot's btMultiBody from a RobotModel: links joined by fixed joints are merged into
// one rigid group (Bullet needs mass on every link, and fewer links step faster); every movable joint
// starts a new group. Arm joints get velocity-limited, torque-bounded position servos; the two fingers
// get force-bounded servos and a gear constraint that mirrors them (Bullet ignores URDF <mimic>).
// Then World's robot members: its state, link poses, configuration, commands and forces.
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>

#include <algorithm>
#include <numbers>

#include "sim/angles.h"
#include "sim/error.h"
#include "sim/world_impl.h"

namespace tudp::sim {
namespace {

struct Group {
  int parent = -1;               // parent group (-1 = base)
  LinkIndex root;                // the model link whose frame is the group frame G
  JointIndex joint;              // the movable joint that starts the group (invalid for the base)
  Pose X_PJ = Pose::Identity();  // that joint's frame in the parent group's frame
  double mass = 0.0;
  Vec3 mass_moment = Vec3::Zero();                                // sum of m * com, in G
  std::vector<std::pair<double, std::pair<Vec3, Mat3>>> members;  // (mass, (com, inertia)) in G
  std::vector<ShapeInstance> collision;
};

MassProperties group_mass(const Group& g) {
  if (g.mass <= 0) return principal_mass_properties(0.0, Vec3::Zero(), Mat3::Identity() * 1e-6);
  const Vec3 com = g.mass_moment / g.mass;
  Mat3 I = Mat3::Zero();
  for (const auto& [m, ci] : g.members) {
    const Vec3 d = ci.first - com;
    I += ci.second + m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  return principal_mass_properties(g.mass, com, I);
}

// The model's links in rigid groups: links are in depth-first order, so parents come first
struct Grouping {
  std::vector<Group> groups;   // groups[0] is the base; multibody link = group index - 1
  std::vector<int> group_of;   // per model link
  std::vector<Pose> X_G_link;  // per model link: its frame in its group's frame
};
Grouping group_links(const RobotModel& model) {
  const auto& links = model.links();
  Grouping r;
  std::vector<Group>& groups = r.groups;
  std::vector<int>& group_of = r.group_of;
  std::vector<Pose>& X_G_link = r.X_G_link;
  group_of.assign(links.size(), -1);
  X_G_link.assign(links.size(), Pose::Identity());
  Group base;
  base.root = model.root();
  groups.push_back(base);  // groups[0] is the base; multibody link = group index - 1
  group_of[0] = 0;
  for (size_t l = 1; l < links.size(); ++l) {
    const Joint& j = model.joint(*links[l].parent_joint);
    const int pg = group_of[static_cast<size_t>(j.parent.value)];
    const Pose X_Gp_J = X_G_link[static_cast<size_t>(j.parent.value)] * j.X_PJ;
    if (j.type == JointType::kFixed) {
      group_of[l] = pg;
      X_G_link[l] = X_Gp_J;
    } else {
      Group g;
      g.parent = pg;
      g.root = LinkIndex{static_cast<int>(l)};
      g.joint = *links[l].parent_joint;
      g.X_PJ = X_Gp_J;
      groups.push_back(g);
      group_of[l] = static_cast<int>(groups.size()) - 1;
    }
  }
  for (size_t l = 0; l < links.size(); ++l) {
    Group& g = groups[static_cast<size_t>(group_of[l])];
    const Pose& X = X_G_link[l];
    const Inertial& in = links[l].inertial;
    if (in.mass > 0) {
      g.mass += in.mass;
      g.mass_moment += in.mass * (X * in.com);
      g.members.push_back({in.mass, {X * in.com, X.linear() * in.inertia * X.linear().transpose()}});
    }
    for (const auto& s : links[l].collision)
      g.collision.push_back(ShapeInstance{s.shape, X * s.X_PS, s.color});
  }

  return r;
}

// the multibody of the groups: the base fixed at X_WB, one link per movable joint
MbDesc multibody_desc(const RobotModel& model, const std::vector<Group>& groups, const RobotConfig& config) {
  const auto& links = model.links();
  MbDesc desc;
  desc.fixed_base = true;
  desc.X_WL = config.X_WB;
  desc.base_mass = group_mass(groups[0]);
  desc.base_collision = groups[0].collision;
  desc.base_friction = config.link_friction;
  for (size_t gi = 1; gi < groups.size(); ++gi) {
    const Group& g = groups[gi];
    const Joint& j = model.joint(g.joint);
    if (g.mass <= 0) {
      throw InputError("URDF '" + model.source() + "': link '" +
                       links[static_cast<size_t>(g.root.value)].name + "' is moved by joint '" + j.name +
                       "' but has no mass (Bullet needs mass on moving links)");
    }
    MbLinkDesc ld;
    ld.name = links[static_cast<size_t>(g.root.value)].name;
    ld.parent = g.parent - 1;
    ld.type = j.type;
    ld.X_PJ = g.X_PJ;
    ld.axis = j.axis;
    ld.mass = group_mass(g);
    if (j.type == JointType::kPrismatic && ld.mass.mass < config.min_finger_mass_kg) {
      const double scale = config.min_finger_mass_kg / ld.mass.mass;
      ld.mass.mass *= scale;
      ld.mass.principal_inertia *= scale;
    }
    ld.collision = g.collision;
    ld.lower = j.limits.lower;
    ld.upper = j.limits.upper;
    const bool finger = j.type == JointType::kPrismatic;
    ld.surface_friction = finger ? config.finger_friction : config.link_friction;
    desc.links.push_back(ld);
  }
  return desc;
}

// arm servos on the TCP chain's joints
void add_arm_motors(World::Impl::Robot& robot, const std::vector<int>& group_of, double dt) {
  const RobotModel& model = *robot.model;
  btMultiBody* mb = robot.data.mb.get();
  for (const ChainJoint& cj : robot.tcp_chain->joints()) {
    const Joint& j = model.joint(cj.joint);
    const int mb_link = group_of[static_cast<size_t>(j.child.value)] - 1;
    robot.arm_links.push_back(mb_link);
    auto motor = std::make_unique<btMultiBodyJointMotor>(mb, mb_link, 0.0F, btScalar(j.limits.effort * dt));
    motor->setRhsClamp(btScalar(j.limits.velocity));
    robot.arm_motors.push_back(motor.get());
    robot.data.constraints.push_back(std::move(motor));
  }
}

// The gripper: the prismatic joints off the TCP chain, the mimic one second: force-bounded servos,
// soft pad contacts, and a gear constraint that mirrors them
void add_gripper(World::Impl::Robot& robot, const std::vector<int>& group_of, const RobotConfig& config,
                 double dt) {
  const RobotModel& model = *robot.model;
  const auto& joints = model.joints();
  btMultiBody* mb = robot.data.mb.get();
  std::vector<JointIndex> fingers;
  for (size_t ji = 0; ji < joints.size(); ++ji) {
    const Joint& j = joints[ji];
    if (j.type != JointType::kPrismatic) continue;
    bool on_chain = false;
    for (const ChainJoint& cj : robot.tcp_chain->joints()) on_chain |= cj.joint.value == static_cast<int>(ji);
    if (!on_chain) fingers.push_back(JointIndex{static_cast<int>(ji)});
  }
  if (fingers.size() != 2) {
    throw InputError("URDF '" + model.source() + "': expected 2 prismatic finger joints off the arm, found " +
                     std::to_string(fingers.size()));
  }
  if (model.joint(fingers[0]).mimic) std::swap(fingers[0], fingers[1]);
  robot.finger_max_q = model.joint(fingers[0]).limits.upper;
  for (int f = 0; f < 2; ++f) {
    const Joint& j = model.joint(fingers[static_cast<size_t>(f)]);
    const int mb_link = group_of[static_cast<size_t>(j.child.value)] - 1;
    robot.finger_links[f] = mb_link;
    robot.finger_model_links[f] = j.child;
    // soft pad contacts: a rigid squeeze between light links makes the solver creep or eject
    robot.data.colliders[static_cast<size_t>(mb_link + 1)]->setContactStiffnessAndDamping(
        btScalar(config.finger_contact_stiffness), btScalar(config.finger_contact_damping));
    const double force = std::min(config.grasp_force_n, j.limits.effort);
    auto motor = std::make_unique<btMultiBodyJointMotor>(mb, mb_link, 0.0F, btScalar(force * dt));
    motor->setRhsClamp(btScalar(j.limits.velocity));
    robot.finger_motors[f] = motor.get();
    robot.data.constraints.push_back(std::move(motor));
  }
  const Joint& f2 = model.joint(fingers[1]);
  const double multiplier = f2.mimic ? f2.mimic->multiplier : 1.0;
  auto gear = std::make_unique<btMultiBodyGearConstraint>(
      mb, robot.finger_links[0], mb, robot.finger_links[1], btVector3(0, 0, 0), btVector3(0, 0, 0),
      btMatrix3x3::getIdentity(), btMatrix3x3::getIdentity());
  gear->setGearRatio(btScalar(-multiplier));
  gear->setErp(1.0F);  // full position correction: anything less lets the fingers drift apart
  gear->setMaxAppliedImpulse(btScalar(200.0 * dt));
  robot.data.constraints.push_back(std::move(gear));
}

}  // namespace

VecX panda_ready_pose() {
  VecX q(7);
  q << 0, -kPi / 4, 0, -3 * kPi / 4, 0, kPi / 2, kPi / 4;
  return q;
}

std::unique_ptr<World::Impl::Robot> build_robot(std::shared_ptr<const RobotModel> model,
                                                const RobotConfig& config, const PhysicsConfig& physics,
                                                ShapeStore& shapes) {
  auto robot = std::make_unique<World::Impl::Robot>();
  robot->model = model;
  robot->config = config;
  robot->tcp_link = model->find_link(config.tcp_link);
  robot->hand_link = model->find_link(config.hand_link);
  robot->tcp_chain = std::make_unique<Chain>(*model, robot->tcp_link);
  const auto& links = model->links();

  const Grouping grouped = group_links(*model);
  const std::vector<int>& group_of = grouped.group_of;
  const std::vector<Pose>& X_G_link = grouped.X_G_link;
  robot->data = build_multibody(multibody_desc(*model, grouped.groups, config), shapes);

  // where each model link sits in its group's collider
  robot->links.resize(links.size());
  for (size_t l = 0; l < links.size(); ++l) {
    const int mb_link = group_of[l] - 1;
    robot->links[l].mb_link = mb_link;
    robot->links[l].X_CL = robot->data.X_CL[static_cast<size_t>(mb_link + 1)] * X_G_link[l];
  }

  add_arm_motors(*robot, group_of, physics.time_step_s);
  add_gripper(*robot, group_of, config, physics.time_step_s);

  robot->q_ref = config.start_q.size() == robot->tcp_chain->dof() ? config.start_q : panda_ready_pose();
  if (robot->q_ref.size() != robot->tcp_chain->dof()) {
    throw InputError("robot '" + model->name() + "': the start configuration needs " +
                     std::to_string(robot->tcp_chain->dof()) + " joint values");
  }
  robot->qd_ref = VecX::Zero(robot->q_ref.size());
  robot->opening_cmd = config.start_opening;
  return robot;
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

}  // namespace tudp::sim
