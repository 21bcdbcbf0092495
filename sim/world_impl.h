// Internal to sim/: the Bullet side of World. Layers outside sim/ never include this.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <memory>
#include <unordered_map>
#include <vector>

#include "sim/bullet_util.h"
#include "sim/world.h"

namespace tudp::sim {

// one link of a multibody as the builder sees it: the link frame L, its joint, mass and shapes.
struct MbLinkDesc {
  std::string name;
  int parent = -1;  // -1 = base
  JointType type = JointType::kRevolute;
  Pose X_PJ = Pose::Identity();  // joint frame in the parent's link frame; L = J at q = 0
  Vec3 axis = Vec3::UnitZ();
  MassProperties mass;                   // in L
  std::vector<ShapeInstance> collision;  // in L
  double surface_friction = 0.8;
  double lower = 0.0, upper = 0.0;  // joint limits
};

struct MbDesc {
  bool fixed_base = true;
  Pose X_WL = Pose::Identity();  // base link frame in the world
  MassProperties base_mass;
  std::vector<ShapeInstance> base_collision;
  double base_friction = 0.8;
  std::vector<MbLinkDesc> links;
};

// a built btMultiBody with its colliders; X_CL[i + 1] is link i's frame in its collider (COM) frame,
// X_CL[0] the base's.
struct MultiBodyData {
  std::unique_ptr<btMultiBody> mb;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;  // [0] base, [i + 1] link i
  std::vector<Pose> X_CL;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;  // limits, motors, gears
  bool fixed_base = true;
};

MultiBodyData build_multibody(const MbDesc& desc, ShapeStore& shapes);

struct World::Impl {
  struct Body {
    BodySpec spec;
    std::unique_ptr<btRigidBody> rb;
    Pose X_CB = Pose::Identity();  // the body frame in the COM frame
    PartId part;
  };
  struct Articulation {
    ArticulationSpec spec;
    MultiBodyData data;
    std::vector<btMultiBodyJointMotor*> friction_motors;  // per link, or null
    std::vector<PartId> parts;                            // [0] base, [i + 1] link i
    bool has_springs = false;
  };
  struct Part {
    PartInfo info;
    const btCollisionObject* collider = nullptr;
    Pose X_CP = Pose::Identity();
  };
  struct Grasp {
    Attachment attachment;
    std::unique_ptr<btMultiBodyConstraint> constraint;
  };
  struct RobotLinkRef {
    int mb_link = -1;              // -1 base
    Pose X_CL = Pose::Identity();  // the model link's frame in the collider frame
  };
  struct Robot {
    std::shared_ptr<const RobotModel> model;
    RobotConfig config;
    std::unique_ptr<Chain> tcp_chain;
    LinkIndex tcp_link;
    LinkIndex hand_link;
    MultiBodyData data;
    std::vector<int> arm_links;       // multibody link per arm joint
    int finger_links[2] = {-1, -1};   // multibody links
    LinkIndex finger_model_links[2];  // the fingers' links of the model (their frames)
    std::vector<btMultiBodyJointMotor*> arm_motors;
    btMultiBodyJointMotor* finger_motors[2] = {nullptr, nullptr};
    std::vector<RobotLinkRef> links;  // per model link
    VecX q_ref, qd_ref;
    double opening_cmd = 0.08;
    double finger_max_q = 0.04;
  };

  PhysicsConfig physics;
  TableConfig table;
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  ShapeStore shapes;

  std::vector<Body> bodies;
  std::vector<Articulation> articulations;
  std::vector<Part> parts;
  std::unique_ptr<Robot> robot;
  std::vector<Grasp> grasps;
  std::unordered_map<const btCollisionObject*, PartId> collider_part;  // non-robot colliders

  WorldState initial;
  std::uint64_t appearance_version = 0;
  double time_s = 0.0;
  std::int64_t steps = 0;
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;

  // (re)creates the Bullet containers and adds every object in canonical order.
  void rebuild_containers();
  void add_multibody_to_world(MultiBodyData& d);
  void sync_multibody(btMultiBody& mb);
  PartId add_part(PartInfo info, const btCollisionObject* collider, const Pose& X_CP);
  void apply_robot_commands();
  void apply_articulation_forces();
  StepResult check_state() const;
  // creates the constraint that holds `part` at X_HP in the hand frame
  Grasp make_grasp(const Attachment& a);
  std::vector<PartId> touching(const std::vector<const btCollisionObject*>& robot_colliders,
                               double tolerance) const;
};

}  // namespace tudp::sim
