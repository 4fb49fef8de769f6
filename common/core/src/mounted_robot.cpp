#include "mrmp/core/mounted_robot.h"

#include <cmath>
#include <limits>

namespace mrmp {

MountedRobot::MountedRobot(std::shared_ptr<const RobotModel> model, const Pose& base)
    : model_(std::move(model)), base_pose_(base), base_(base.transform()) {
  for (const AttachedShape& a : model_->shapes()) {
    const Shape& shape = a.shape;
    geometries_.push_back(make_fcl_geometry(shape));
    radii_.push_back(shape.bounding_radius());
    Capsule c;
    switch (shape.kind) {
      case ShapeKind::kBox: {
        // The longest side is the segment; the radius reaches the corners of
        // the cross-section.
        shape.size.maxCoeff(&c.axis);
        c.half = 0.5 * shape.size[c.axis];
        c.radius = 0.5 * std::hypot(shape.size[(c.axis + 1) % 3], shape.size[(c.axis + 2) % 3]);
        break;
      }
      case ShapeKind::kCylinder:  // FCL's cylinders lie along z
        c.axis = 2;
        c.half = 0.5 * shape.length;
        c.radius = shape.radius;
        break;
      case ShapeKind::kSphere:
      case ShapeKind::kMesh:
        c.radius = radii_.back();
        break;
    }
    if (c.radius >= radii_.back())
      c = Capsule{0, 0.0, radii_.back()};  // never looser than the sphere
    capsules_.push_back(c);
    switch (shape.kind) {
      case ShapeKind::kBox:
        box_halves_.push_back(0.5 * shape.size);
        break;
      case ShapeKind::kCylinder:
        box_halves_.push_back(Vec3(shape.radius, shape.radius, 0.5 * shape.length));
        break;
      case ShapeKind::kSphere:
      case ShapeKind::kMesh:
        box_halves_.push_back(Vec3::Constant(radii_.back()));
        break;
    }
  }
}

Aabb robot_aabb(const MountedRobot& robot, const Config& q, std::vector<Transform>* tf) {
  robot.transforms(q, tf);
  Aabb box{Vec3::Constant(std::numeric_limits<double>::infinity()),
           Vec3::Constant(-std::numeric_limits<double>::infinity())};
  for (size_t s = 0; s < tf->size(); ++s) {
    const Aabb b = world_aabb(robot.model().shapes()[s].shape, (*tf)[s]);
    box.min = box.min.cwiseMin(b.min);
    box.max = box.max.cwiseMax(b.max);
  }
  return box;
}

}  // namespace mrmp
