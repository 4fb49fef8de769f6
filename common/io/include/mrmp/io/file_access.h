// Where the files a workspace document names (meshes, URDFs and the meshes a
// URDF names) may come from, and how large they may be.
//
//   unconfined: any path, relative to the document's folder or absolute (a
//               user's own files, e.g. `mrmp plan --local`);
//   confined:   only files under the document's folder and the operator's
//               extra roots, symbolic links resolved (the daemon's workspace
//               files from disk);
//   bundle:     only the files shipped with the document, in memory; nothing
//               is opened on disk (a workspace received over DDS).
//
// Every file is read whole into memory, after its size is checked, and parsed
// from there, so no parser (assimp, urdfdom) opens a path of its own.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace mrmp::io {

struct FileLimits {
  size_t max_file_bytes = 16u << 20;    // a mesh or a URDF
  size_t max_mesh_triangles = 2000000;  // after triangulation
};

// The mesh formats a robot description uses; any other extension is refused.
bool mesh_format_allowed(const std::string& path);
constexpr const char* kMeshFormats = "STL, OBJ, DAE or PLY";

class FileAccess {
 public:
  static FileAccess unconfined(const std::string& base_dir, FileLimits limits = {});
  static FileAccess confined(const std::string& root, std::vector<std::string> extra_roots = {},
                             FileLimits limits = {});
  static FileAccess bundle(std::map<std::string, std::string> files, FileLimits limits = {});

  // The file that `name`, written in the file `from` (a key this returned, or
  // "" for the document itself), refers to, as a key for read(). Throws
  // std::runtime_error saying why it may not be used (absolute, climbs out,
  // outside the allowed folders, not shipped, a URI).
  std::string resolve(const std::string& from, const std::string& name) const;
  // The bytes of a resolved file; throws std::runtime_error if it is missing
  // or larger than the limit.
  std::string read(const std::string& key) const;
  const FileLimits& limits() const { return limits_; }

 private:
  enum class Mode { kUnconfined, kConfined, kBundle };
  Mode mode_ = Mode::kUnconfined;
  std::string base_;                                                 // absolute (disk modes)
  std::vector<std::string> roots_;                                   // canonical (confined)
  std::shared_ptr<const std::map<std::string, std::string>> files_;  // bundle
  FileLimits limits_;
};

}  // namespace mrmp::io
