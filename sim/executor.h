// Executing one keyframe action in the physics world, as PerAct evaluates: check the target, solve
// IK, plan (collision-aware unless the action ignores collisions; a failed collision-aware plan is
// retried once without), time-parametrise, track the path with the joint servos at the simulation
// rate until the arm settles or a timeout, then actuate the gripper if its state changes (close
// attaches graspable parts touching both fingers or, by default, either pad: GraspRule; open
// releases them and lets them fall).
//
// The result says whether the TCP reached the target (position and rotation error) and, on failure,
// why, from a closed list. A physics fault restores the world to its state before the action, so
// the fault never propagates. Deterministic: the same world state and action give the same bytes.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "sim/action.h"
#include "sim/ik.h"
#include "sim/names.h"
#include "sim/planner.h"
#include "sim/world.h"

namespace tudp::sim {

enum class MotionFailure { kNone, kInvalidAction, kUnreachable, kNoPath, kTimeout, kPhysicsFault };
const char* to_string(MotionFailure f);

// Which parts a closing gripper takes hold of (attaches to the hand).
//  kBothFingers: graspable parts touching both fingers (PROTOCOL.md's words). Our fingers are
//    coupled and the arm is stiff, so a part that cannot move (a drawer's handle) held off the middle
//    of the gap by e stops one finger and leaves the other 2e short of it: a learned grasp must centre
//    a fixed handle within about 1 mm to take hold.
//  kOnePad (default): those, and graspable parts on either pad's inner face (World::
//    parts_on_finger_pads): what RLBench holds, whose fingers close one by one until each stops
//    (PyRep's Gripper.actuate), so both meet an off-centre handle, and whose grasp attaches what a
//    sensor between the fingers detects (Gripper.grasp). The part is held where it is, not centred
enum class GraspRule { kBothFingers, kOnePad };
inline constexpr NameTable<GraspRule, 2> kGraspRuleNames = {
    {{GraspRule::kBothFingers, "both_fingers"}, {GraspRule::kOnePad, "one_pad"}}};
inline const char* to_string(GraspRule g) {
  return name_in(kGraspRuleNames, g);
}
// InputError "grasp rule 'x': expected one of both_fingers, one_pad"
inline GraspRule parse_grasp_rule(const std::string& name) {
  return parse_name(kGraspRuleNames, name, "grasp rule");
}

struct MotionConfig {
  Workspace workspace;
  IkOptions ik;  // pick_nearest is forced on: the solution nearest the arm is preferred
  PlannerOptions planner;
  CollisionOptions collision;
  double velocity_scale = 0.8;           // of the URDF velocity limits
  double acceleration_limit = 8.0;       // rad/s^2, every arm joint
  bool retry_without_collisions = true;  // PerAct: a failed collision-aware plan is retried without
  // settling after the path: every joint within this of the target and slower than settle_speed
  double settle_tolerance_rad = 1e-3;
  double settle_speed = 0.02;  // rad/s
  double settle_timeout_s = 1.0;
  double gripper_timeout_s = 1.0;
  double release_time_s = 0.2;           // physics after opening, so released parts drop
  double touch_tolerance_m = 2e-3;       // contact distance counted as touching (grasp, exclusions)
  GraspRule grasp = GraspRule::kOnePad;  // what a close holds (above)
  int control_period_steps = 12;         // hooks run every this many physics steps (20 Hz at 240 Hz)
  // "reached": the TCP within these of the target after settling
  double reach_position_m = 5e-3;
  double reach_rotation_rad = 0.05236;  // 3 degrees
  // A target IK cannot meet to its own tolerances (0.1 mm, 0.06 degrees) is still reachable when the
  // best configuration it found puts the TCP within the reach tolerances above, the error the
  // executor counts as having reached a target (3D Diffuser Actor re-sends a step only when the hand
  // ends more than 5 mm off). Open_drawer's approach poses need the elbow or wrist near a joint
  // limit, and a learned pose 1 degree off failed at 0.1-5 mm (16 of 50 test episodes of one
  // checkpoint). false: only IK's own tolerances
  bool accept_within_reach = true;
};

struct ActionResult {
  MotionFailure failure = MotionFailure::kNone;
  std::string detail;    // the reason, for a failure
  bool reached = false;  // TCP within the reach tolerances of the target
  double position_error_m = 0.0;
  double rotation_error_rad = 0.0;
  bool collision_checked = false;  // the executed path was planned with collision checks
  bool fell_back = false;          // the collision-aware plan failed and the unchecked one ran
  bool straight = false;           // the path was the straight joint-space segment
  bool linear = false;             // the path followed the straight Cartesian line
  bool stopped_early = false;      // a hook asked to stop (task success)
  int path_waypoints = 0;
  std::int64_t physics_steps = 0;
  std::int64_t path_steps = 0;  // physics steps spent following the path
  double ik_ms = 0.0, plan_ms = 0.0, execute_ms = 0.0;
  std::vector<PartId> grasped;  // attached to the hand after the action
  bool ok() const { return failure == MotionFailure::kNone; }
};

struct ExecutionHooks {
  // called every control period while the arm follows its path, and once when the action ends
  // (after settling and the gripper): the frames a demo records. Settling and gripper motion are
  // not sampled, so the arm is slow in a recorded frame only where it stops (PerAct's keyframe rule).
  std::function<void(const World&)> on_control_step;
  // asked every control period of every phase; true stops the action where it is (task success)
  std::function<bool(const World&)> stop;
};

// How to move, beyond what an Action says (scripted demos use this; policies do not).
struct MoveOptions {
  // follow the straight Cartesian line to the target (RLBench's "linear" waypoints: pulling a drawer,
  // pushing a block), falling back to normal planning when IK fails along the line
  bool linear = false;
  double linear_step_m = 0.01;
  double linear_step_rad = 0.05;
};

ActionResult execute_action(World& world, const Action& action, const MotionConfig& config = {},
                            const ExecutionHooks& hooks = {}, const MoveOptions& move = {});

}  // namespace tudp::sim
