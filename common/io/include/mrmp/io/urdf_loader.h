// Serial chains from URDF files (liburdfdom), from base_link out to tip_link.
#pragma once

#include <string>
#include <vector>

#include "mrmp/core/robot_model.h"

namespace mrmp::io {

struct UrdfChain {
  std::vector<Joint> joints;       // revolute and continuous joints, fixed ones folded into origins
  std::vector<Shape> base_shapes;  // collision shapes of base_link
};

// Throws std::runtime_error with a clear message (missing file, unknown link,
// no path between the links, a prismatic joint, a missing mesh).
UrdfChain load_urdf_chain(const std::string& path, const std::string& base_link,
                          const std::string& tip_link);

}  // namespace mrmp::io
