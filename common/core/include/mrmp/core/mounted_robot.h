// A robot model at a mounting, with its FCL geometries and the bounding
// volumes that reject shape pairs before FCL's narrow phase.
#pragma once

#include <memory>
#include <vector>

#include "mrmp/core/fcl_geometry.h"
#include "mrmp/core/geometry.h"
#include "mrmp/core/robot_model.h"

namespace mrmp {

// A robot model at a mounting, with its FCL geometries.
class MountedRobot {
 public:
  MountedRobot(std::shared_ptr<const RobotModel> model, const Pose& base);

  const RobotModel& model() const { return *model_; }
  const std::shared_ptr<const RobotModel>& model_ptr() const { return model_; }
  const Pose& base_pose() const { return base_pose_; }
  const Transform& base() const { return base_; }
  const std::vector<FclGeometry>& geometries() const { return geometries_; }
  void transforms(const Config& q, std::vector<Transform>* out) const {
    model_->shape_transforms(q, base_, out);
  }

  // A capsule that encloses a shape, in the shape's frame: the points within
  // `radius` of the segment from -half to +half along axis `axis` (half = 0:
  // a sphere about the origin). For rejecting shape pairs before FCL's narrow
  // phase, which stays the only test that reports a collision.
  struct Capsule {
    int axis = 0;
    double half = 0.0;
    double radius = 0.0;
  };
  const std::vector<Capsule>& capsules() const { return capsules_; }
  // Shape::bounding_radius of every shape, computed once.
  const std::vector<double>& radii() const { return radii_; }
  // Half extents of a box about each shape's origin, in its frame, that
  // encloses it: a box's own, a cylinder's (r, r, length / 2), else the
  // cube around the bounding sphere.
  const std::vector<Vec3>& box_halves() const { return box_halves_; }

 private:
  std::shared_ptr<const RobotModel> model_;
  Pose base_pose_;
  Transform base_;
  std::vector<FclGeometry> geometries_;
  std::vector<Capsule> capsules_;
  std::vector<double> radii_;
  std::vector<Vec3> box_halves_;
};

// Exact world bounds of the whole robot at q (the union of its shapes' world
// AABBs); `tf` is scratch space for the shape transforms.
Aabb robot_aabb(const MountedRobot& robot, const Config& q, std::vector<Transform>* tf);

}  // namespace mrmp
