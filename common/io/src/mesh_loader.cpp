#include "mrmp/io/mesh_loader.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <filesystem>
#include <stdexcept>

namespace mrmp::io {

namespace {

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, MeshData* out) {
  const aiMatrix4x4 t = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    const int offset = static_cast<int>(out->vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = t * mesh->mVertices[v];
      out->vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      out->triangles.push_back({offset + static_cast<int>(face.mIndices[0]),
                                offset + static_cast<int>(face.mIndices[1]),
                                offset + static_cast<int>(face.mIndices[2])});
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(scene, node->mChildren[c], t, out);
}

}  // namespace

std::shared_ptr<const MeshData> load_mesh(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error("mesh file not found: " + path);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode) {
    throw std::runtime_error("cannot read mesh " + path + ": " + importer.GetErrorString());
  }
  auto mesh = std::make_shared<MeshData>();
  collect(scene, scene->mRootNode, aiMatrix4x4(), mesh.get());
  if (mesh->triangles.empty()) throw std::runtime_error("mesh " + path + " has no triangles");
  for (const Vec3& v : mesh->vertices) {
    if (!v.allFinite()) throw std::runtime_error("mesh " + path + " has a non-finite vertex");
  }
  return mesh;
}

}  // namespace mrmp::io
