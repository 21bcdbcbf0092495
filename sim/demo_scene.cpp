#include "sim/demo_scene.h"

#include <array>
#include <string>

#include "sim/error.h"

namespace tudp::sim {
namespace {

struct DemoObject {
  const char* name;
  int kind;     // 0 box, 1 cylinder, 2 sphere
  double size;  // half extent or radius (m)
  double x, y, yaw;
  Rgba color;
};

// twelve places on the table, spread so that no two objects touch
constexpr std::array<DemoObject, 12> kObjects = {{
    {"red_box", 0, 0.030, 0.30, 0.12, 0.3, {0.85F, 0.12F, 0.10F, 1}},
    {"green_cylinder", 1, 0.030, 0.20, -0.15, 0.0, {0.15F, 0.70F, 0.20F, 1}},
    {"blue_sphere", 2, 0.035, 0.42, -0.05, 0.0, {0.15F, 0.30F, 0.90F, 1}},
    {"yellow_box", 0, 0.025, 0.12, 0.25, 0.8, {0.95F, 0.85F, 0.10F, 1}},
    {"cyan_cylinder", 1, 0.025, 0.52, 0.20, 0.0, {0.10F, 0.80F, 0.85F, 1}},
    {"magenta_box", 0, 0.020, 0.08, -0.02, 0.2, {0.85F, 0.20F, 0.75F, 1}},
    {"orange_sphere", 2, 0.030, 0.28, -0.28, 0.0, {0.95F, 0.50F, 0.10F, 1}},
    {"purple_cylinder", 1, 0.035, 0.50, -0.22, 0.0, {0.50F, 0.25F, 0.80F, 1}},
    {"white_box", 0, 0.040, 0.38, 0.27, 1.1, {0.92F, 0.92F, 0.90F, 1}},
    {"teal_sphere", 2, 0.025, 0.16, 0.08, 0.0, {0.10F, 0.55F, 0.50F, 1}},
    {"brown_box", 0, 0.030, 0.05, -0.25, 0.5, {0.55F, 0.35F, 0.20F, 1}},
    {"pink_cylinder", 1, 0.020, 0.55, 0.02, 0.0, {0.95F, 0.55F, 0.65F, 1}},
}};

}  // namespace

std::vector<BodyId> add_demo_objects(World& world, const TableConfig& table, int count) {
  if (count < 0 || count > static_cast<int>(kObjects.size())) {
    throw InputError("demo object count " + std::to_string(count) + " is outside [0, 12]");
  }
  if (count > 0 && !table.enabled) throw InputError("demo objects need a table to stand on");
  std::vector<BodyId> ids;
  for (int i = 0; i < count; ++i) {
    const DemoObject& o = kObjects[static_cast<size_t>(i)];
    BodySpec b;
    b.name = o.name;
    b.mass_kg = 0.1;
    b.graspable = true;
    double half_height = o.size;
    if (o.kind == 0) {
      b.shapes.push_back(ShapeInstance{Box{Vec3::Constant(o.size)}, Pose::Identity(), o.color});
    } else if (o.kind == 1) {
      half_height = 0.05;
      b.shapes.push_back(ShapeInstance{Cylinder{o.size, 2 * half_height}, Pose::Identity(), o.color});
    } else {
      b.shapes.push_back(ShapeInstance{Sphere{o.size}, Pose::Identity(), o.color});
    }
    // resting on the top, body frame at the shape's centre
    b.X_W = yaw_pose(Vec3(o.x, o.y, table.top_z + half_height), o.yaw);
    ids.push_back(world.add_body(b));
  }
  return ids;
}

}  // namespace tudp::sim
