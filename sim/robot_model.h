// The const description of a robot, parsed from URDF with urdfdom: links (inertia, collision and
// visual geometry) and joints (origin, axis, limits, mimic). Built once per run and shared read-only
// by every world, kinematic chain and collision model (the model half of the model/state split).
//
// Frames: each link has its URDF frame L. A joint's origin X_PJ places the joint frame J in the
// parent link frame P; the child link frame C equals J moved by the joint coordinate q about/along
// the joint axis (a unit vector in J). Units: m, rad, kg, kg m^2, N, N m.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sim/pose.h"
#include "sim/shape.h"

namespace tudp::sim {

// strong indices into RobotModel::links() and RobotModel::joints().
struct LinkIndex {
  int value = -1;
  friend bool operator==(LinkIndex, LinkIndex) = default;
};
struct JointIndex {
  int value = -1;
  friend bool operator==(JointIndex, JointIndex) = default;
};

// mass properties in the link frame: the centre of mass and the inertia tensor about it (axes of L).
struct Inertial {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();
};

enum class JointType { kFixed, kRevolute, kPrismatic };

struct JointLimits {
  double lower = 0.0;     // rad or m
  double upper = 0.0;     // rad or m
  double velocity = 0.0;  // rad/s or m/s
  double effort = 0.0;    // N m or N
};

// q_this = multiplier * q_other + offset (URDF <mimic>; Bullet ignores it, so the world couples them).
struct Mimic {
  JointIndex joint;
  double multiplier = 1.0;
  double offset = 0.0;
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  LinkIndex parent;
  LinkIndex child;
  Pose X_PJ = Pose::Identity();
  Vec3 axis = Vec3::UnitZ();
  JointLimits limits;  // meaningful for revolute and prismatic joints only
  double damping = 0.0;
  double friction = 0.0;
  std::optional<Mimic> mimic;
};

struct Link {
  std::string name;
  std::optional<JointIndex> parent_joint;  // empty for the root
  std::vector<JointIndex> child_joints;
  Inertial inertial;  // mass 0 when the URDF gives none (a frame such as a TCP)
  std::vector<ShapeInstance> collision;
  std::vector<ShapeInstance> visual;
};

class RobotModel {
 public:
  // Parses a URDF file; mesh paths resolve relative to the file's folder (file:// and plain paths;
  // package:// is refused). Throws InputError naming the file and the problem for a missing or
  // malformed file, a movable joint without usable limits, an unsupported joint type or a missing
  // mesh.
  static RobotModel from_urdf_file(const std::filesystem::path& path);
  // The same from text; `source` names it in messages and `base_dir` resolves relative mesh paths.
  static RobotModel from_urdf_string(const std::string& xml, const std::string& source,
                                     const std::filesystem::path& base_dir);

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  // links in depth-first order from the root (index 0); joints in the same order.
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const Link& link(LinkIndex i) const { return links_.at(static_cast<size_t>(i.value)); }
  const Joint& joint(JointIndex i) const { return joints_.at(static_cast<size_t>(i.value)); }
  LinkIndex root() const { return LinkIndex{0}; }

  // Throws InputError naming the model and the unknown name.
  LinkIndex find_link(const std::string& name) const;
  JointIndex find_joint(const std::string& name) const;

  // the joints from the root to `link`, root first (fixed ones included).
  std::vector<JointIndex> path_to(LinkIndex link) const;

 private:
  std::string name_;
  std::string source_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
};

}  // namespace tudp::sim
