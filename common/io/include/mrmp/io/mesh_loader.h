// Triangle meshes (STL, OBJ, DAE, PLY: the formats robot descriptions use),
// parsed by assimp from bytes in memory.
#pragma once

#include <memory>
#include <string>

#include "mrmp/core/geometry.h"
#include "mrmp/io/file_access.h"

namespace mrmp::io {

// Parses `bytes`, the contents of the mesh file `name` (its extension picks
// the format). Throws std::runtime_error naming the file when the format is
// not allowed, the file cannot be parsed, has no triangles, too many, or a
// non-finite vertex.
std::shared_ptr<const MeshData> parse_mesh(const std::string& bytes, const std::string& name,
                                           const FileLimits& limits = {});

// Reads and parses a mesh file (its size within limits.max_file_bytes).
std::shared_ptr<const MeshData> load_mesh(const std::string& path, const FileLimits& limits = {});

}  // namespace mrmp::io
