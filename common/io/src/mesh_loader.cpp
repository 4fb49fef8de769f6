#include "mrmp/io/mesh_loader.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>
#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace mrmp::io {

namespace {

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, MeshData* out,
             size_t max_triangles, const std::string& name, int depth = 0) {
  if (depth > 256) throw std::runtime_error("mesh " + name + ": nodes nested too deep");
  const aiMatrix4x4 t = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    if (node->mMeshes[m] >= scene->mNumMeshes)
      throw std::runtime_error("mesh " + name + ": bad mesh index");
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    if (out->triangles.size() + mesh->mNumFaces > max_triangles) {
      throw std::runtime_error("mesh " + name + " has more than " + std::to_string(max_triangles) +
                               " triangles (max_mesh_triangles)");
    }
    // Vertices without faces (a point cloud) cost memory too.
    if (out->vertices.size() + mesh->mNumVertices > 3 * max_triangles) {
      throw std::runtime_error("mesh " + name + " has more than " +
                               std::to_string(3 * max_triangles) +
                               " vertices (three per triangle of max_mesh_triangles)");
    }
    const int offset = static_cast<int>(out->vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = t * mesh->mVertices[v];
      out->vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      if (face.mIndices[0] >= mesh->mNumVertices || face.mIndices[1] >= mesh->mNumVertices ||
          face.mIndices[2] >= mesh->mNumVertices)
        throw std::runtime_error("mesh " + name + ": a face indexes a missing vertex");
      out->triangles.push_back({offset + static_cast<int>(face.mIndices[0]),
                                offset + static_cast<int>(face.mIndices[1]),
                                offset + static_cast<int>(face.mIndices[2])});
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    collect(scene, node->mChildren[c], t, out, max_triangles, name, depth + 1);
}

std::string point(const Vec3& p) {
  std::ostringstream s;
  s << std::setprecision(10) << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

// The file system assimp sees: empty. A mesh is parsed from the bytes in
// memory (ReadFileFromMemory serves those itself), and any other file the
// format would name (an OBJ's mtllib, a DAE's images) cannot be opened: with
// assimp's default file system, an OBJ whose mtllib named /etc/shadow had it
// read and parsed as a material library.
class NoFiles : public Assimp::IOSystem {
 public:
  bool Exists(const char*) const override { return false; }
  char getOsSeparator() const override { return '/'; }
  Assimp::IOStream* Open(const char*, const char*) override { return nullptr; }
  void Close(Assimp::IOStream* stream) override { delete stream; }
};

}  // namespace

void check_placed_mesh(const MeshData& mesh, const Vec3& scale, const Pose& pose,
                       const std::string& name) {
  const bool placed = !(pose == Pose());
  const char* how = placed ? "scaled and placed at its pose" : "scaled";
  const Transform t = pose.transform();
  if (!all_finite(t)) throw std::runtime_error("mesh " + name + ": the pose is not finite");
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3 p = t * mesh.vertices[i].cwiseProduct(scale);
    if (!p.allFinite()) {
      throw std::runtime_error("mesh " + name + ": vertex " + std::to_string(i) + ", " + how +
                               ", is " + point(p) + ", not finite");
    }
    if (p.cwiseAbs().maxCoeff() > kMaxCoordinate) {
      throw std::runtime_error("mesh " + name + ": vertex " + std::to_string(i) + ", " + how +
                               ", is at " + point(p) +
                               ", beyond the bound |coordinate| <= " + kMaxCoordinateText);
    }
  }
  if (placed) return;  // a pose moves the triangles rigidly: their areas are those of the scale
  for (const auto& tri : mesh.triangles) {
    const Vec3 a = mesh.vertices[static_cast<size_t>(tri[0])].cwiseProduct(scale);
    const Vec3 b = mesh.vertices[static_cast<size_t>(tri[1])].cwiseProduct(scale);
    const Vec3 c = mesh.vertices[static_cast<size_t>(tri[2])].cwiseProduct(scale);
    if ((b - a).cross(c - a).norm() > 0) return;
  }
  throw std::runtime_error("mesh " + name + ": every one of its " +
                           std::to_string(mesh.triangles.size()) +
                           " triangles has zero area once scaled (a degenerate mesh)");
}

std::shared_ptr<const MeshData> parse_mesh(const std::string& bytes, const std::string& name,
                                           const FileLimits& limits) {
  if (!mesh_format_allowed(name)) {
    throw std::runtime_error("mesh " + name + ": only " + kMeshFormats + " meshes are read");
  }
  if (bytes.size() > limits.max_file_bytes) {
    throw std::runtime_error("mesh " + name + " is " + std::to_string(bytes.size()) +
                             " bytes, over the limit of " + std::to_string(limits.max_file_bytes));
  }
  const std::string ext = std::filesystem::path(name).extension().string().substr(1);
  Assimp::Importer importer;
  importer.SetIOHandler(new NoFiles);  // the importer owns and deletes it
  // From memory, with the extension as the format hint: assimp opens no file
  // (an OBJ's material library, say, is not read).
  const aiScene* scene =
      importer.ReadFileFromMemory(bytes.data(), bytes.size(),
                                  aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                      aiProcess_SortByPType | aiProcess_ValidateDataStructure,
                                  ext.c_str());
  if (!scene || !scene->mRootNode) {
    throw std::runtime_error("cannot read mesh " + name + ": " + importer.GetErrorString());
  }
  auto mesh = std::make_shared<MeshData>();
  collect(scene, scene->mRootNode, aiMatrix4x4(), mesh.get(), limits.max_mesh_triangles, name);
  if (mesh->triangles.empty()) throw std::runtime_error("mesh " + name + " has no triangles");
  for (const Vec3& v : mesh->vertices) {
    if (!v.allFinite()) throw std::runtime_error("mesh " + name + " has a non-finite vertex");
  }
  return mesh;
}

std::shared_ptr<const MeshData> load_mesh(const std::string& path, const FileLimits& limits) {
  const FileAccess files = FileAccess::unconfined(".", limits);
  std::string bytes;
  try {
    bytes = files.read(path);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("mesh ") + e.what());
  }
  return parse_mesh(bytes, path, limits);
}

}  // namespace mrmp::io
