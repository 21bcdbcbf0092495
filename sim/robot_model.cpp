#include "sim/robot_model.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "sim/error.h"
#include "sim/mesh_io.h"

namespace tudp::sim {
namespace {

// collects urdfdom's error messages (it reports through console_bridge, not exceptions)
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

Pose to_pose(const urdf::Pose& p) {
  Pose X = Pose::Identity();
  X.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  X.linear() = Quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return X;
}

std::filesystem::path resolve_mesh_path(const std::string& filename, const std::string& source,
                                        const std::filesystem::path& base_dir) {
  std::string f = filename;
  if (f.rfind("package://", 0) == 0) {
    throw InputError(source + ": mesh '" + filename +
                     "' uses package://, which needs a ROS workspace; give a path relative to the URDF");
  }
  if (f.rfind("file://", 0) == 0) f = f.substr(7);
  std::filesystem::path p(f);
  return p.is_absolute() ? p : base_dir / p;
}

std::vector<ShapeInstance> to_shapes(const urdf::GeometrySharedPtr& g, const Pose& X_LS, const Rgba& color,
                                     const std::string& source, const std::filesystem::path& base_dir,
                                     const std::string& where) {
  if (!g) throw InputError(source + ": " + where + " has no geometry");
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto& b = dynamic_cast<const urdf::Box&>(*g);
      return {ShapeInstance{Box{Vec3(b.dim.x, b.dim.y, b.dim.z) / 2.0}, X_LS, color}};
    }
    case urdf::Geometry::SPHERE:
      return {ShapeInstance{Sphere{dynamic_cast<const urdf::Sphere&>(*g).radius}, X_LS, color}};
    case urdf::Geometry::CYLINDER: {
      const auto& c = dynamic_cast<const urdf::Cylinder&>(*g);
      return {ShapeInstance{Cylinder{c.radius, c.length}, X_LS, color}};
    }
    case urdf::Geometry::MESH: {
      const auto& m = dynamic_cast<const urdf::Mesh&>(*g);
      const auto path = resolve_mesh_path(m.filename, source, base_dir);
      std::vector<ShapeInstance> out;
      try {
        for (auto& part : load_mesh_file(path, Vec3(m.scale.x, m.scale.y, m.scale.z))) {
          out.push_back(ShapeInstance{Mesh{part, MeshCollision::kConvexHull}, X_LS, color});
        }
      } catch (const InputError& e) {
        throw InputError(source + ": " + where + ": " + e.what());
      }
      return out;
    }
  }
  throw InputError(source + ": " + where + " has an unknown geometry type");
}

Mat3 inertia_matrix(const urdf::Inertial& in) {
  Mat3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  return I;
}

bool finite(double x) {
  return std::isfinite(x);
}

// urdfdom's parse of a URDF text, its console messages captured into the error
urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, const std::string& source) {
  // console_bridge's handler is process-wide: serialise parses that capture it
  static std::mutex mutex;
  const std::lock_guard lock(mutex);
  CaptureHandler capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  if (!urdf_model) {
    throw InputError("URDF '" + source + "' is malformed: " +
                     (capture.messages.empty() ? std::string("urdfdom rejected it") : capture.messages));
  }
  return urdf_model;
}

// a link's name, inertial (checked) and shapes
Link link_from_urdf(const urdf::Link& ul, const std::string& source, const std::filesystem::path& base_dir) {
  Link link;
  link.name = ul.name;
  if (ul.inertial) {
    const auto& in = *ul.inertial;
    const Pose X_LI = to_pose(in.origin);
    if (!finite(in.mass) || in.mass < 0) {
      throw InputError("URDF '" + source + "': link '" + ul.name + "' has a negative or non-finite mass");
    }
    link.inertial.mass = in.mass;
    link.inertial.com = X_LI.translation();
    link.inertial.inertia = X_LI.linear() * inertia_matrix(in) * X_LI.linear().transpose();
  }
  for (const auto& c : ul.collision_array) {
    auto shapes = to_shapes(c->geometry, to_pose(c->origin), Rgba{}, source, base_dir,
                            "collision of link '" + ul.name + "'");
    link.collision.insert(link.collision.end(), shapes.begin(), shapes.end());
  }
  for (const auto& v : ul.visual_array) {
    Rgba color;  // urdfdom resolves named materials into v->material
    if (v->material) {
      color = Rgba{v->material->color.r, v->material->color.g, v->material->color.b, v->material->color.a};
    }
    auto shapes = to_shapes(v->geometry, to_pose(v->origin), color, source, base_dir,
                            "visual of link '" + ul.name + "'");
    link.visual.insert(link.visual.end(), shapes.begin(), shapes.end());
  }
  return link;
}

// a joint's type, frame, axis and limits (checked), its parent link `parent`
Joint joint_from_urdf(const urdf::Joint& uj, LinkIndex parent, const std::string& source) {
  Joint j;
  j.name = uj.name;
  j.parent = parent;
  j.X_PJ = to_pose(uj.parent_to_joint_origin_transform);
  const std::string where = "URDF '" + source + "': joint '" + uj.name + "'";
  switch (uj.type) {
    case urdf::Joint::FIXED:
      j.type = JointType::kFixed;
      break;
    case urdf::Joint::REVOLUTE:
      j.type = JointType::kRevolute;
      break;
    case urdf::Joint::PRISMATIC:
      j.type = JointType::kPrismatic;
      break;
    default:
      throw InputError(where + " has an unsupported type (expected revolute, prismatic or fixed)");
  }
  if (j.type != JointType::kFixed) {
    const Vec3 axis(uj.axis.x, uj.axis.y, uj.axis.z);
    if (!(axis.norm() > 1e-9)) throw InputError(where + " has a zero axis");
    j.axis = axis.normalized();
    if (!uj.limits)
      throw InputError(where + " has no <limit> (lower, upper, velocity and effort are needed)");
    const auto& lim = *uj.limits;
    j.limits = JointLimits{lim.lower, lim.upper, lim.velocity, lim.effort};
    if (!(finite(lim.lower) && finite(lim.upper) && lim.lower < lim.upper)) {
      throw InputError(where + " has limits lower=" + std::to_string(lim.lower) +
                       " upper=" + std::to_string(lim.upper) + " (expected finite lower < upper)");
    }
    if (!(lim.velocity > 0 && lim.effort > 0)) {
      throw InputError(where + " has velocity=" + std::to_string(lim.velocity) +
                       " effort=" + std::to_string(lim.effort) + " in <limit> (expected both > 0)");
    }
    if (uj.dynamics) {
      j.damping = uj.dynamics->damping;
      j.friction = uj.dynamics->friction;
    }
  }
  return j;
}

}  // namespace

RobotModel RobotModel::from_urdf_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("URDF file '" + path.string() + "' does not exist or cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return from_urdf_string(text.str(), path.string(), path.parent_path());
}

RobotModel RobotModel::from_urdf_string(const std::string& xml, const std::string& source,
                                        const std::filesystem::path& base_dir) {
  const urdf::ModelInterfaceSharedPtr urdf_model = parse_urdf(xml, source);

  RobotModel model;
  model.name_ = urdf_model->getName();
  model.source_ = source;
  // depth-first from the root; children in urdfdom's (name-sorted, hence deterministic) order
  std::map<std::string, LinkIndex> link_index;
  auto add_link = [&](const urdf::LinkConstSharedPtr& ul, std::optional<JointIndex> parent_joint,
                      auto&& self) -> void {
    const LinkIndex li{static_cast<int>(model.links_.size())};
    link_index[ul->name] = li;
    Link link = link_from_urdf(*ul, source, base_dir);
    link.parent_joint = parent_joint;
    model.links_.push_back(std::move(link));

    for (const auto& uj : ul->child_joints) {
      const JointIndex ji{static_cast<int>(model.joints_.size())};
      const Joint j = joint_from_urdf(*uj, li, source);
      model.joints_.push_back(j);
      model.links_[static_cast<size_t>(li.value)].child_joints.push_back(ji);
      const auto child = urdf_model->getLink(uj->child_link_name);
      self(child, ji, self);
      model.joints_[static_cast<size_t>(ji.value)].child = link_index.at(uj->child_link_name);
    }
  };
  add_link(urdf_model->getRoot(), std::nullopt, add_link);

  // mimic references resolve once every joint has its index
  for (const auto& [name, uj] : urdf_model->joints_) {
    if (!uj->mimic) continue;
    Joint& j = model.joints_[static_cast<size_t>(model.find_joint(name).value)];
    Mimic m;
    m.joint = model.find_joint(uj->mimic->joint_name);
    m.multiplier = uj->mimic->multiplier;
    m.offset = uj->mimic->offset;
    j.mimic = m;
  }
  return model;
}

LinkIndex RobotModel::find_link(const std::string& name) const {
  for (size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return LinkIndex{static_cast<int>(i)};
  }
  throw InputError("robot '" + name_ + "' (" + source_ + ") has no link named '" + name + "'");
}

JointIndex RobotModel::find_joint(const std::string& name) const {
  for (size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return JointIndex{static_cast<int>(i)};
  }
  throw InputError("robot '" + name_ + "' (" + source_ + ") has no joint named '" + name + "'");
}

std::vector<JointIndex> RobotModel::path_to(LinkIndex link) const {
  std::vector<JointIndex> path;
  for (auto j = this->link(link).parent_joint; j; j = this->link(joint(*j).parent).parent_joint)
    path.push_back(*j);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace tudp::sim
