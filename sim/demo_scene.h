// A fixed, task-sized arrangement of coloured objects on the table in front of the robot, for the
// `render` command and the rendering benchmark (tasks place their own objects). No randomness.
#pragma once

#include <vector>

#include "sim/world.h"

namespace tudp::sim {

// Adds `count` (0 to 12) dynamic, graspable objects (boxes, cylinders and spheres of 4-8 cm, each in
// its own colour) resting on the table top between x = 0.05 and 0.55 m, y = -0.30 and 0.30 m.
// Throws InputError for a count outside [0, 12] or a world without a table.
std::vector<BodyId> add_demo_objects(World& world, const TableConfig& table, int count);

}  // namespace tudp::sim
