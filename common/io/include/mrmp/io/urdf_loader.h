// Serial chains from URDF files (liburdfdom), from base_link out to tip_link.
#pragma once

#include <string>
#include <vector>

#include "mrmp/core/robot_model.h"
#include "mrmp/io/file_access.h"

namespace mrmp::io {

struct UrdfChain {
  std::vector<Joint> joints;       // revolute and continuous joints, fixed ones folded into origins
  std::vector<Shape> base_shapes;  // collision shapes of base_link
};

// Throws std::runtime_error with a clear message (missing file, unknown link,
// no path between the links, a prismatic joint, a missing mesh). Before any
// walk along the chain, the URDF's joint graph is checked, naming the joint:
// no self-loop, no link with two parent joints, no cycle, no lower limit
// above its upper one, every number finite and within kMaxCoordinate; and
// the document has at most FileLimits::max_urdf_joints / max_urdf_links
// elements, counted before urdfdom parses it.
UrdfChain load_urdf_chain(const std::string& path, const std::string& base_link,
                          const std::string& tip_link);

// The same, with the URDF `path` (a key of `files`) and the meshes it names
// read through `files` (mesh names resolve against the URDF's folder).
UrdfChain load_urdf_chain(const FileAccess& files, const std::string& path,
                          const std::string& base_link, const std::string& tip_link);

// The mesh file names a URDF document's collision elements use, as written.
std::vector<std::string> urdf_mesh_files(const std::string& xml);

}  // namespace mrmp::io
