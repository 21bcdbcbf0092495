#include "sim/collision.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>

#include "sim/error.h"
#include "sim/overloaded.h"

namespace tudp::sim {
namespace {

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

Geometry make_geometry(const Shape& shape, double pad) {
  return std::visit(
      Overloaded{
          [&](const Box& b) -> Geometry {
            const Vec3 s = 2.0 * b.half_extents + Vec3::Constant(2 * pad);
            return std::make_shared<fcl::Boxd>(s.x(), s.y(), s.z());
          },
          [&](const Sphere& s) -> Geometry { return std::make_shared<fcl::Sphered>(s.radius + pad); },
          [&](const Cylinder& c) -> Geometry {
            return std::make_shared<fcl::Cylinderd>(c.radius + pad, c.length + 2 * pad);
          },
          [&](const Mesh& m) -> Geometry {
            auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
            std::vector<fcl::Vector3d> v;
            v.reserve(m.mesh->vertices.size());
            for (const auto& p : m.mesh->vertices) v.emplace_back(p.cast<double>());
            std::vector<fcl::Triangle> t;
            t.reserve(m.mesh->triangles.size());
            for (const auto& tri : m.mesh->triangles) t.emplace_back(tri[0], tri[1], tri[2]);
            bvh->beginModel();
            bvh->addSubModel(v, t);
            bvh->endModel();
            return bvh;
          },
      },
      shape);
}

fcl::Transform3d to_fcl(const Pose& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

// one robot shape: its link, its pose in the link frame, its FCL object
struct RobotShape {
  int link = -1;
  Pose X_LS = Pose::Identity();
  std::unique_ptr<fcl::CollisionObjectd> object;
};

// one attached shape, posed relative to the hand
struct AttachedShape {
  std::string name;
  Pose X_HS = Pose::Identity();
  std::unique_ptr<fcl::CollisionObjectd> object;
};

struct FirstHit {
  bool hit = false;
  const fcl::CollisionObjectd* a = nullptr;
  const fcl::CollisionObjectd* b = nullptr;
};

bool first_hit_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
  auto* h = static_cast<FirstHit*>(data);
  if (h->hit) return true;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(o1, o2, request, result);
  if (result.isCollision()) {
    h->hit = true;
    h->a = o1;
    h->b = o2;
  }
  return h->hit;
}

}  // namespace

std::vector<Pose> link_poses(const RobotModel& model, const VecX& joint_values) {
  const auto& links = model.links();
  std::vector<Pose> X(links.size(), Pose::Identity());
  for (size_t l = 1; l < links.size(); ++l) {
    const Joint& j = model.joint(*links[l].parent_joint);
    double q = 0.0;
    if (j.type != JointType::kFixed) {
      const int ji = j.mimic ? j.mimic->joint.value : links[l].parent_joint->value;
      q = joint_values[ji];
      if (j.mimic) q = j.mimic->multiplier * q + j.mimic->offset;
    }
    Pose M = Pose::Identity();
    if (j.type == JointType::kRevolute) M.linear() = Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
    if (j.type == JointType::kPrismatic) M.translation() = j.axis * q;
    X[l] = X[static_cast<size_t>(j.parent.value)] * j.X_PJ * M;
  }
  return X;
}

struct CollisionChecker::Impl {
  const RobotModel* model = nullptr;
  Pose X_WB = Pose::Identity();
  LinkIndex hand;
  std::vector<int> chain_joint;   // joint index per chain coordinate
  std::vector<int> finger_joint;  // prismatic joints off the chain
  std::vector<RobotShape> robot;
  std::vector<AttachedShape> attached;
  std::vector<std::pair<int, int>> self_pairs;  // indices into `robot`
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> scene_objects;
  std::vector<std::string> scene_names;
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> scene;
  bool self_collision = true;
  mutable long checks = 0;

  VecX joint_values(const VecX& q, double opening) const {
    VecX v = VecX::Zero(static_cast<Eigen::Index>(model->joints().size()));
    for (size_t i = 0; i < chain_joint.size(); ++i) v[chain_joint[i]] = q[static_cast<Eigen::Index>(i)];
    for (int f : finger_joint) v[f] = opening / 2;
    return v;
  }

  // poses every robot and attached object for (q, opening); returns the link poses in W
  void pose_robot(const VecX& q, double opening) const {
    const std::vector<Pose> X_BL = link_poses(*model, joint_values(q, opening));
    for (const RobotShape& s : robot) {
      s.object->setTransform(to_fcl(X_WB * X_BL[static_cast<size_t>(s.link)] * s.X_LS));
      s.object->computeAABB();
    }
    const Pose X_WH = X_WB * X_BL[static_cast<size_t>(hand.value)];
    for (const AttachedShape& s : attached) {
      s.object->setTransform(to_fcl(X_WH * s.X_HS));
      s.object->computeAABB();
    }
  }

  std::optional<std::string> check(const VecX& q, double opening) const {
    ++checks;
    pose_robot(q, opening);
    FirstHit hit;
    for (const RobotShape& s : robot) {
      scene->collide(s.object.get(), &hit, first_hit_callback);
      if (hit.hit) return describe(hit);
    }
    for (const AttachedShape& s : attached) {
      scene->collide(s.object.get(), &hit, first_hit_callback);
      if (hit.hit) return describe(hit);
    }
    if (self_collision) {
      for (const auto& [i, k] : self_pairs) {
        fcl::CollisionRequestd request;
        fcl::CollisionResultd result;
        if (fcl::collide(robot[static_cast<size_t>(i)].object.get(),
                         robot[static_cast<size_t>(k)].object.get(), request, result) > 0) {
          return "robot link '" + model->link(LinkIndex{robot[static_cast<size_t>(i)].link}).name +
                 "' / robot link '" + model->link(LinkIndex{robot[static_cast<size_t>(k)].link}).name + "'";
        }
      }
    }
    return std::nullopt;
  }

  std::string name_of(const fcl::CollisionObjectd* o) const {
    for (const RobotShape& s : robot) {
      if (s.object.get() == o) return "robot link '" + model->link(LinkIndex{s.link}).name + "'";
    }
    for (const AttachedShape& s : attached) {
      if (s.object.get() == o) return "held part '" + s.name + "'";
    }
    for (size_t i = 0; i < scene_objects.size(); ++i) {
      if (scene_objects[i].get() == o) return "part '" + scene_names[i] + "'";
    }
    return "?";
  }
  std::string describe(const FirstHit& h) const { return name_of(h.a) + " / " + name_of(h.b); }

  // the constructor's stages: the robot's shapes, the held parts', the scene's, the self pairs
  void add_robot_shapes(double padding_m);
  void add_attached(const World& world);
  void add_scene(const World& world, const std::vector<PartId>& ignored);
  void choose_self_pairs(const Chain& chain);
};

// the robot's shapes: every link but the root (the fixed base never moves and rests on the table)
void CollisionChecker::Impl::add_robot_shapes(double padding_m) {
  Impl& I = *this;
  const auto& links = I.model->links();
  for (size_t l = 1; l < links.size(); ++l) {
    for (const auto& s : links[l].collision) {
      RobotShape r;
      r.link = static_cast<int>(l);
      r.X_LS = s.X_PS;
      r.object = std::make_unique<fcl::CollisionObjectd>(make_geometry(s.shape, padding_m));
      I.robot.push_back(std::move(r));
    }
  }
}

// held parts: they move with the hand
void CollisionChecker::Impl::add_attached(const World& world) {
  Impl& I = *this;
  const auto attachments = world.attachments();
  for (const Attachment& a : attachments) {
    for (const auto& s : world.part(a.part).shapes) {
      AttachedShape h;
      h.name = world.part(a.part).name;
      h.X_HS = a.X_HP * s.X_PS;
      h.object = std::make_unique<fcl::CollisionObjectd>(make_geometry(s.shape, 0.0));
      I.attached.push_back(std::move(h));
    }
  }
}

// the scene: every other part where it is now
void CollisionChecker::Impl::add_scene(const World& world, const std::vector<PartId>& ignored) {
  Impl& I = *this;
  I.scene = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
  std::vector<fcl::CollisionObjectd*> objects;
  for (int p = 0; p < world.num_parts(); ++p) {
    const PartId id{p};
    const PartInfo& info = world.part(id);
    if (info.kind == PartKind::kRobotLink) continue;
    if (std::find(ignored.begin(), ignored.end(), id) != ignored.end() || world.is_attached(id)) continue;
    const Pose X_WP = world.part_pose(id);
    for (const auto& s : info.shapes) {
      auto o = std::make_unique<fcl::CollisionObjectd>(make_geometry(s.shape, 0.0), to_fcl(X_WP * s.X_PS));
      o->computeAABB();
      objects.push_back(o.get());
      I.scene_objects.push_back(std::move(o));
      I.scene_names.push_back(info.name);
    }
  }
  I.scene->registerObjects(objects);
  I.scene->setup();
}

// Self-collision pairs: not adjacent (one joint apart), not both fingers, not touching when ready
void CollisionChecker::Impl::choose_self_pairs(const Chain& chain) {
  Impl& I = *this;
  const auto& links = I.model->links();
  auto adjacent = [&](int a, int b) {
    const auto& la = links[static_cast<size_t>(a)];
    const auto& lb = links[static_cast<size_t>(b)];
    return (la.parent_joint && I.model->joint(*la.parent_joint).parent.value == b) ||
           (lb.parent_joint && I.model->joint(*lb.parent_joint).parent.value == a);
  };
  auto is_finger = [&](int l) {
    const auto& pj = links[static_cast<size_t>(l)].parent_joint;
    return pj && I.model->joint(*pj).type == JointType::kPrismatic;
  };
  // links rigidly joined (through fixed joints) move as one and count as adjacent to each other's neighbours
  auto rigid_root = [&](int l) {
    while (links[static_cast<size_t>(l)].parent_joint &&
           I.model->joint(*links[static_cast<size_t>(l)].parent_joint).type == JointType::kFixed) {
      l = I.model->joint(*links[static_cast<size_t>(l)].parent_joint).parent.value;
    }
    return l;
  };
  std::vector<std::pair<int, int>> candidates;
  for (size_t i = 0; i < I.robot.size(); ++i) {
    for (size_t k = i + 1; k < I.robot.size(); ++k) {
      const int a = I.robot[i].link, b = I.robot[k].link;
      const int ra = rigid_root(a), rb = rigid_root(b);
      if (ra == rb || adjacent(ra, rb) || adjacent(a, b) || adjacent(ra, b) || adjacent(a, rb)) continue;
      if (is_finger(a) && is_finger(b)) continue;
      candidates.emplace_back(static_cast<int>(i), static_cast<int>(k));
    }
  }
  I.self_pairs = candidates;
  const bool keep_self = I.self_collision;
  I.self_collision = false;
  I.pose_robot(panda_ready_pose().size() == chain.dof() ? panda_ready_pose()
                                                        : VecX((chain.lower() + chain.upper()) / 2),
               0.08);
  I.self_collision = keep_self;
  std::vector<std::pair<int, int>> kept;
  for (const auto& [i, k] : candidates) {
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    if (fcl::collide(I.robot[static_cast<size_t>(i)].object.get(),
                     I.robot[static_cast<size_t>(k)].object.get(), request, result) == 0) {
      kept.emplace_back(i, k);
    }
  }
  I.self_pairs = kept;
}

CollisionChecker::CollisionChecker(const World& world, const std::vector<PartId>& ignored,
                                   const CollisionOptions& options)
    : impl_(std::make_unique<Impl>()) {
  TUDP_DEMAND(world.has_robot(), "collision checking needs a robot");
  Impl& I = *impl_;
  I.model = &world.robot_model();
  I.X_WB = world.robot_config().X_WB;
  I.hand = I.model->find_link(world.robot_config().hand_link);
  I.self_collision = options.self_collision;
  const Chain& chain = world.tcp_chain();
  for (const ChainJoint& cj : chain.joints()) I.chain_joint.push_back(cj.joint.value);
  for (size_t j = 0; j < I.model->joints().size(); ++j) {
    const Joint& joint = I.model->joints()[j];
    const bool on_chain =
        std::find(I.chain_joint.begin(), I.chain_joint.end(), static_cast<int>(j)) != I.chain_joint.end();
    if (joint.type == JointType::kPrismatic && !on_chain && !joint.mimic)
      I.finger_joint.push_back(static_cast<int>(j));
  }

  I.add_robot_shapes(options.padding_m);
  I.add_attached(world);
  I.add_scene(world, ignored);
  I.choose_self_pairs(chain);
}

CollisionChecker::~CollisionChecker() = default;

bool CollisionChecker::in_collision(const VecX& q, double opening) const {
  return impl_->check(q, opening).has_value();
}

std::optional<std::string> CollisionChecker::first_collision(const VecX& q, double opening) const {
  return impl_->check(q, opening);
}

bool CollisionChecker::segment_free(const VecX& a, const VecX& b, double opening,
                                    double resolution_rad) const {
  const double span = (b - a).cwiseAbs().maxCoeff();
  const int n = std::max(1, static_cast<int>(std::ceil(span / resolution_rad)));
  for (int i = 0; i <= n; ++i) {
    if (impl_->check(a + (b - a) * (static_cast<double>(i) / n), opening)) return false;
  }
  return true;
}

long CollisionChecker::checks() const {
  return impl_->checks;
}

bool part_overlaps_box(const World& world, PartId part, const Pose& X_WV, const Vec3& half_extents) {
  const Vec3 size = 2.0 * half_extents;
  fcl::CollisionObjectd volume(std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()), to_fcl(X_WV));
  const Pose X_WP = world.part_pose(part);
  for (const auto& s : world.part(part).shapes) {
    fcl::CollisionObjectd o(make_geometry(s.shape, 0.0), to_fcl(X_WP * s.X_PS));
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    if (fcl::collide(&o, &volume, request, result) > 0) return true;
  }
  return false;
}

}  // namespace tudp::sim
