// FCL geometry of the core's shapes and transforms.
#pragma once

#include <fcl/fcl.h>

#include <memory>

#include "mrmp/core/geometry.h"

namespace mrmp {

using FclGeometry = std::shared_ptr<fcl::CollisionGeometryd>;

// FCL geometry of a shape (box, sphere, cylinder, or a mesh as an OBBRSS BVH).
FclGeometry make_fcl_geometry(const Shape& shape);

// Eigen isometry to FCL transform, after the finiteness gate.
fcl::Transform3d to_fcl(const Transform& t);

}  // namespace mrmp
