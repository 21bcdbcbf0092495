// Collision checking of robot configurations with FCL, for planning. A CollisionChecker is a snapshot
// of one World: the scene's parts at their poses when it was made (minus the ignored ones), the robot's
// URDF collision geometry posed by forward kinematics of a candidate configuration, and the parts
// attached to the hand, which move with it. Self-collision covers every pair of robot links except
// adjacent ones, the two fingers, and pairs already touching in the ready pose.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/kinematics.h"
#include "sim/world.h"

namespace tudp::sim {

struct CollisionOptions {
  bool self_collision = true;
  // extra clearance (m) required between the robot and the scene; 0 = touching is free
  double padding_m = 0.0;
};

class CollisionChecker {
 public:
  // `ignored`: scene parts left out (objects the hand touches or holds, per PROTOCOL.md).
  CollisionChecker(const World& world, const std::vector<PartId>& ignored,
                   const CollisionOptions& options = {});
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  // Is the arm at q (chain order, rad) with the given finger opening (m) in collision?
  bool in_collision(const VecX& q, double opening) const;
  // The first colliding pair as "robot link 'a' / part 'b'", or nothing.
  std::optional<std::string> first_collision(const VecX& q, double opening) const;
  // Is the straight joint-space segment a -> b free, checked every `resolution_rad`?
  bool segment_free(const VecX& a, const VecX& b, double opening, double resolution_rad) const;
  // configurations checked so far (for benchmarks)
  long checks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Does any shape of `part`, where it is now, overlap the box at X_WV with these half extents?
// (RLBench's proximity-sensor success volumes.)
bool part_overlaps_box(const World& world, PartId part, const Pose& X_WV, const Vec3& half_extents);

// every link pose of the model in the root frame for joint values indexed by JointIndex (fixed
// joints ignored); mimic joints follow their leader.
std::vector<Pose> link_poses(const RobotModel& model, const VecX& joint_values);

}  // namespace tudp::sim
