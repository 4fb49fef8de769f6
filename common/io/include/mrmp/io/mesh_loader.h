// Triangle meshes from files (STL, OBJ, DAE, ... anything assimp reads).
#pragma once

#include <memory>
#include <string>

#include "mrmp/core/geometry.h"

namespace mrmp::io {

// Throws std::runtime_error naming the file when it is missing or has no triangles.
std::shared_ptr<const MeshData> load_mesh(const std::string& path);

}  // namespace mrmp::io
