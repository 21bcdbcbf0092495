// Mesh files through assimp (OBJ, STL, PLY, glTF, ...). A file may hold several sub-meshes; each
// becomes one TriMesh, and for dynamics each is one convex part, so a file of convex pieces is a
// convex decomposition of a concave object.
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "sim/shape.h"

namespace tudp::sim {

// Loads every sub-mesh of `path`, vertices multiplied by `scale` (per axis). Triangulates and joins
// identical vertices. Throws InputError naming the file when it is missing, unreadable or has no
// triangles. Results are cached per (path, scale) for the life of the process: meshes are immutable.
std::vector<std::shared_ptr<const TriMesh>> load_mesh_file(const std::filesystem::path& path,
                                                           const Vec3& scale = Vec3::Ones());

}  // namespace tudp::sim
