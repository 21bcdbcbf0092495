#include "sim/mesh_io.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <map>
#include <mutex>
#include <tuple>

#include "sim/error.h"

namespace tudp::sim {
namespace {

using CacheKey = std::tuple<std::string, double, double, double>;

std::vector<std::shared_ptr<const TriMesh>> read_file(const std::filesystem::path& path, const Vec3& scale) {
  if (!std::filesystem::exists(path)) {
    throw InputError("mesh file '" + path.string() + "' does not exist");
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throw InputError("mesh file '" + path.string() + "' could not be read: " + importer.GetErrorString());
  }
  std::vector<std::shared_ptr<const TriMesh>> out;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    auto mesh = std::make_shared<TriMesh>();
    mesh->source = path.string() + "#" + std::to_string(m);
    mesh->vertices.reserve(am->mNumVertices);
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      mesh->vertices.emplace_back(static_cast<float>(p.x * scale.x()), static_cast<float>(p.y * scale.y()),
                                  static_cast<float>(p.z * scale.z()));
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      mesh->triangles.push_back({face.mIndices[0], face.mIndices[1], face.mIndices[2]});
    }
    if (!mesh->triangles.empty()) out.push_back(std::move(mesh));
  }
  if (out.empty()) throw InputError("mesh file '" + path.string() + "' holds no triangles");
  return out;
}

}  // namespace

std::vector<std::shared_ptr<const TriMesh>> load_mesh_file(const std::filesystem::path& path,
                                                           const Vec3& scale) {
  static std::mutex mutex;
  static std::map<CacheKey, std::vector<std::shared_ptr<const TriMesh>>> cache;
  const CacheKey key{std::filesystem::absolute(path).lexically_normal().string(), scale.x(), scale.y(),
                     scale.z()};
  {
    const std::lock_guard lock(mutex);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
  }
  auto meshes = read_file(path, scale);
  const std::lock_guard lock(mutex);
  return cache.emplace(key, std::move(meshes)).first->second;
}

}  // namespace tudp::sim
