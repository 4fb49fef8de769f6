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
// not allowed, the file cannot be parsed, has no triangles, too many
// (limits.max_mesh_triangles, vertices at most three per triangle allowed), or a
// non-finite vertex.
std::shared_ptr<const MeshData> parse_mesh(const std::string& bytes, const std::string& name,
                                           const FileLimits& limits = {});

// Throws std::runtime_error naming the mesh when a vertex, scaled per axis by
// `scale` and then placed at `pose` (as the collision checker does), is not
// finite or lies beyond |coordinate| <= kMaxCoordinate, or when no triangle
// has any area left once scaled (FCL cannot build a bounding volume of it).
void check_placed_mesh(const MeshData& mesh, const Vec3& scale, const Pose& pose,
                       const std::string& name);

// Reads and parses a mesh file (its size within limits.max_file_bytes).
std::shared_ptr<const MeshData> load_mesh(const std::string& path, const FileLimits& limits = {});

}  // namespace mrmp::io
