// The physics world: one Bullet btMultiBodyDynamicsWorld with the robot (a fixed-base btMultiBody
// built from a RobotModel), a table, static and dynamic bodies and articulated objects. This is the
// per-worker state half of the model/state split: models (RobotModel, specs) are const and shared;
// a World is owned by one thread. Bullet stays behind this header (pimpl).
//
// Frames: W is the world (z up, metres); the table top is at z = 0.752 by default. The robot base B
// is placed at RobotConfig::X_WB. Body poses are of the body frame given in its spec (not its centre
// of mass). Quaternions are never exchanged here: poses are Eigen isometries.
//
// Call order: construct, add bodies and articulations (each add re-captures the reset state), then
// any number of {reset(), set poses, step()...}. reset() restores the state after the last add and
// rebuilds Bullet's contact caches, so a reset world continues bit-identically to a fresh one.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/kinematics.h"
#include "sim/pose.h"
#include "sim/robot_model.h"
#include "sim/shape.h"

namespace tudp::sim {

// the id a part carries in segmentation masks; 0 is the background.
struct ObjectId {
  std::int32_t value = 0;
  friend bool operator==(ObjectId, ObjectId) = default;
};
inline constexpr ObjectId kBackgroundId{0};

struct BodyId {
  int value = -1;
  friend bool operator==(BodyId, BodyId) = default;
};
struct ArticulationId {
  int value = -1;
  friend bool operator==(ArticulationId, ArticulationId) = default;
};
// a rigid part of the world: a robot link, a body, or a link of an articulation.
struct PartId {
  int value = -1;
  friend bool operator==(PartId, PartId) = default;
};

struct PhysicsConfig {
  double time_step_s = 1.0 / 240.0;
  int solver_iterations = 10;
  Vec3 gravity = Vec3(0, 0, -9.81);
  // a state is a physics fault when a speed exceeds this (m/s or rad/s) or a value is not finite
  double fault_speed = 100.0;
  // a position farther than this from the world origin is a fault (m)
  double fault_distance_m = 20.0;
};

struct TableConfig {
  bool enabled = true;
  double top_z = 0.752;                // m
  Vec3 size = Vec3(1.30, 1.60, 0.05);  // m, the top slab
  Vec3 centre_xy = Vec3(0.20, 0.0, 0.0);
  double friction = 0.8;
  Rgba color{0.62F, 0.48F, 0.34F, 1.0F};
  bool floor = true;  // a floor at z = 0 under the table
};

struct RobotConfig {
  Pose X_WB = make_pose(Vec3(-0.30, 0.0, 0.752));
  std::string tcp_link = "panda_hand_tcp";
  std::string hand_link = "panda_hand";  // grasped objects are fixed to this link
  // the configuration the robot starts in and returns to on reset (arm, rad)
  VecX start_q;                 // empty = PANDA.md's ready pose
  double start_opening = 0.08;  // m between the finger pads
  // the position servo: commanded joint velocity = v_ref + gain (q_ref - q), clamped to the URDF
  // velocity limit, with at most the URDF effort per joint.
  double arm_gain_per_s = 60.0;
  double finger_gain_per_s = 40.0;
  // Bullet's iterative solver cannot squeeze an object between links much lighter than it: a finger
  // lighter than this is simulated with this mass (inertia scaled alike). PANDA.md's 0.015 kg fingers
  // let a 0.1 kg box creep out of the grasp; at 0.1 kg it holds within 1-5 mm over 3 s.
  double min_finger_mass_kg = 0.1;
  // the grasp force of each finger (N), bounded by the URDF effort of the finger joints. The real
  // hand squeezes with ~70 N in all; in Bullet, squeezes above ~15 N per finger eject light objects,
  // and 10 N (friction capacity ~16 N with pad friction 0.8) holds every object the tasks grasp.
  double grasp_force_n = 10.0;
  // soft contacts on the finger pads (N/m, N s/m)
  double finger_contact_stiffness = 3e4;
  double finger_contact_damping = 300.0;
  double finger_friction = 1.0;
  double link_friction = 0.5;
};

// a free or static rigid body.
struct BodySpec {
  std::string name;
  std::vector<ShapeInstance> shapes;  // in the body frame
  double mass_kg = 0.0;               // 0: static
  Pose X_W = Pose::Identity();        // initial pose of the body frame
  bool graspable = false;
  double friction = 0.8;
  double restitution = 0.0;
  double rolling_friction = 0.0;
};

// one link of an articulated object, attached to its parent (-1: the base) by one joint.
struct ArticulationLinkSpec {
  std::string name;
  int parent = -1;
  JointType joint = JointType::kPrismatic;
  Pose X_PJ = Pose::Identity();     // the joint frame in the parent link frame; at q = 0 the link frame
  Vec3 axis = Vec3::UnitX();        // in the joint frame
  double lower = 0.0, upper = 0.0;  // joint limits (m or rad)
  double damping = 0.0;             // N s/m or N m s/rad
  double friction = 0.0;            // N or N m of joint friction
  double initial_q = 0.0;
  double mass_kg = 0.1;
  std::vector<ShapeInstance> shapes;  // in the link frame
  bool graspable = false;
  double surface_friction = 0.8;
  // a spring pulling the joint back to `spring_rest_q` (N/m or N m/rad); 0 = none (buttons use it)
  double spring_stiffness = 0.0;
  double spring_rest_q = 0.0;
};

struct ArticulationSpec {
  std::string name;
  bool fixed_base = true;
  Pose X_W = Pose::Identity();  // the base frame
  double base_mass_kg = 1.0;    // ignored for a fixed base
  std::vector<ShapeInstance> base_shapes;
  double base_friction = 0.8;
  std::vector<ArticulationLinkSpec> links;
};

enum class PartKind { kRobotLink, kBody, kArticulationLink, kStatic };

struct PartInfo {
  std::string name;
  ObjectId id;
  PartKind kind = PartKind::kBody;
  std::vector<ShapeInstance> shapes;  // visual geometry in the part frame
  bool graspable = false;
  BodyId body;                  // for kBody / kStatic
  ArticulationId articulation;  // for kArticulationLink (-1 link index = base)
  int link = -1;                // robot model link index, or articulation link index
};

// The robot's joint state. Arm joints in chain order; fingers as the opening of each finger (m).
struct RobotState {
  VecX q;                        // (7) rad
  VecX qd;                       // (7) rad/s
  double finger_q[2] = {0, 0};   // m, each finger's travel from closed
  double finger_qd[2] = {0, 0};  // m/s
};

// A part fixed to the robot's hand, as RLBench grasps: X_HP is the part frame in the hand frame.
struct Attachment {
  PartId part;
  Pose X_HP = Pose::Identity();
  friend bool operator==(const Attachment& a, const Attachment& b) {
    return a.part == b.part && a.X_HP.matrix() == b.X_HP.matrix();
  }
};

// The full dynamic state of a world, opaque but comparable byte for byte.
struct WorldState {
  std::vector<double> values;
  double time_s = 0.0;
  std::vector<Attachment> attachments;
  std::vector<float> colors;  // every shape's rgba, part by part (tasks recolour parts as they go)
  friend bool operator==(const WorldState&, const WorldState&) = default;
};

struct StepResult {
  bool ok = true;
  std::string fault;  // what was non-finite or exploding, when !ok
};

class World {
 public:
  // A world with a table (per TableConfig) and, if `robot` is given, the robot at config.X_WB.
  World(const PhysicsConfig& physics, const TableConfig& table, std::shared_ptr<const RobotModel> robot,
        const RobotConfig& robot_config = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // ---- building ----
  BodyId add_body(const BodySpec& spec);
  ArticulationId add_articulation(const ArticulationSpec& spec);

  // ---- parts (for rendering, masks and success checks) ----
  int num_parts() const;
  const PartInfo& part(PartId p) const;
  // X_WP: the part frame in the world.
  Pose part_pose(PartId p) const;
  // every part of a body (one) or articulation (base + links).
  PartId body_part(BodyId b) const;
  PartId articulation_part(ArticulationId a, int link) const;  // link -1 = base
  std::optional<PartId> find_part(const std::string& name) const;
  // recolours every shape of a part (task variations colour their objects); renderers reload the
  // world's appearance when appearance_version() changes.
  void set_part_color(PartId p, const Rgba& color);
  std::uint64_t appearance_version() const;

  // ---- bodies ----
  int num_bodies() const;
  Pose body_pose(BodyId b) const;
  Vec3 body_linear_velocity(BodyId b) const;
  // teleports a body (velocities zeroed); for placing objects at episode start.
  void set_body_pose(BodyId b, const Pose& X_WB);
  const BodySpec& body_spec(BodyId b) const;

  // ---- articulations ----
  int num_articulations() const;
  double joint_position(ArticulationId a, int link) const;
  double joint_velocity(ArticulationId a, int link) const;
  void set_joint_position(ArticulationId a, int link, double q);
  void set_articulation_pose(ArticulationId a, const Pose& X_W);
  const ArticulationSpec& articulation_spec(ArticulationId a) const;

  // ---- robot ----
  bool has_robot() const;
  const RobotModel& robot_model() const;
  const RobotConfig& robot_config() const;
  const Chain& tcp_chain() const;  // the base-to-TCP chain of the robot model
  RobotState robot_state() const;
  // X_WT of the TCP from Bullet's link transforms.
  Pose tcp_pose() const;
  // X_W of any robot model link from Bullet's link transforms.
  Pose robot_link_pose(LinkIndex link) const;
  // the opening between the finger pads (m): the sum of both fingers' travel.
  double gripper_opening() const;
  // teleports the robot (velocities zeroed) and makes it the servo reference.
  void set_robot_configuration(const VecX& q, double opening);
  // the arm's servo reference for the next steps (feed-forward velocity optional).
  void command_arm(const VecX& q_ref, const VecX& qd_ref = VecX());
  // the gripper's target opening (m, clamped to [0, 0.08]); fingers close with a bounded force.
  void command_gripper(double opening);
  double commanded_opening() const;

  // a force (N, world frame) through the part's centre of mass during the next step only.
  void apply_force(PartId p, const Vec3& f_W);

  // ---- contacts and grasping ----
  // non-robot parts in contact with any robot link (distance <= tolerance), by ascending id.
  std::vector<PartId> parts_touching_robot(double tolerance_m = 1e-3) const;
  // non-robot parts in contact with finger 0 (left) or 1 (right).
  std::vector<PartId> parts_touching_finger(int finger, double tolerance_m = 1e-3) const;
  // non-robot parts with a contact point (distance <= tolerance) on a finger pad's inner face, the
  // face that closes on what the hand holds: at the finger frame's y = 0 (PANDA.md: the gap between
  // the pads is the opening), the contact normal within 45 degrees of the closing axis
  std::vector<PartId> parts_on_finger_pads(double tolerance_m = 1e-3) const;
  // fixes a dynamic body or an articulation link to the hand where it is now (a rigid constraint).
  void attach_to_hand(PartId part);
  void detach(PartId part);
  void detach_all();
  std::vector<Attachment> attachments() const;
  bool is_attached(PartId part) const;

  // ---- stepping ----
  // n physics steps of time_step_s. Stops at the first step whose state is a physics fault and
  // reports it; a faulted world must be reset or restored before it is stepped again.
  StepResult step(int n = 1);
  double time_s() const;
  std::int64_t step_count() const;
  const PhysicsConfig& physics_config() const;

  // ---- state ----
  WorldState save_state() const;
  // restores a state saved from this world (same structure) and rebuilds the contact caches.
  void restore_state(const WorldState& state);
  // restores the state captured after the last add_body / add_articulation.
  void reset();

  // the Bullet world, for the layers of sim/ that need it directly (collision, rendering benches).
  struct Impl;
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// PANDA.md's ready pose [0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4].
VecX panda_ready_pose();

}  // namespace tudp::sim
