// Robot models: a configuration space (bounds, distance, interpolation, motion time)
// plus forward kinematics of the collision shapes. A model never knows about planning.
#pragma once

#include <Eigen/Core>
#include <initializer_list>
#include <string>
#include <vector>

#include "mrmp/core/geometry.h"

namespace mrmp {

using Config = Eigen::VectorXd;

// A configuration from its values, for scenarios built in code and for tests.
Config make_config(std::initializer_list<double> values);

enum class RobotKind { kHolonomic2d, kPlanar, kFreeFlyer, kSerialChain };

const char* to_string(RobotKind kind);
// Degrees of freedom of a mobile kind; serial chains have one per joint.
int mobile_dof(RobotKind kind);

struct Joint {
  std::string name;
  Pose origin;  // from the previous joint frame (or the base) to this joint, before its rotation
  Vec3 axis = Vec3::UnitZ();
  double lower = -M_PI;
  double upper = M_PI;
  double max_velocity = 1.0;
  std::vector<Shape> link;  // shapes in the joint frame after its rotation
};

// A shape together with the frame it moves with: -1 is the robot frame
// (mobile kinds) or the fixed base (serial chains); j >= 0 is joint j.
struct AttachedShape {
  int frame = -1;
  Shape shape;
};

class RobotModel {
 public:
  // Mobile kinds: `geometry` in the robot frame at q. Serial chains: `joints`,
  // and optional `base_geometry` fixed at the mounting (a URDF base link).
  RobotModel(std::string name, RobotKind kind, std::vector<Shape> geometry,
             std::vector<Joint> joints, Eigen::VectorXd max_velocity);

  const std::string& name() const { return name_; }
  RobotKind kind() const { return kind_; }
  bool is_mobile() const { return kind_ != RobotKind::kSerialChain; }
  int dof() const { return static_cast<int>(max_velocity_.size()); }
  const Eigen::VectorXd& max_velocity() const { return max_velocity_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const std::vector<AttachedShape>& shapes() const { return shapes_; }
  // Dimension i is an angle that wraps (yaw of planar and free-flyer robots).
  bool is_wrapped(int i) const { return wrapped_[static_cast<size_t>(i)]; }

  // C-space bounds. Mobile kinds take position bounds from the workspace and
  // yaw from [-pi, pi]; serial chains use their joint limits.
  void cspace_bounds(const Aabb& workspace, Config* lower, Config* upper) const;

  // b - a, with wrapped dimensions taking the shortest turn.
  Config difference(const Config& a, const Config& b) const;
  // Straight-line interpolation, s in [0, 1]; wrapped dimensions take the shortest turn.
  Config interpolate(const Config& a, const Config& b, double s) const;
  // max_i |dq_i| / v_i: the time the straight segment takes at full speed.
  double motion_time(const Config& a, const Config& b) const;
  // Upper bound on how far any point of the robot moves along the straight segment a -> b.
  double max_displacement(const Config& a, const Config& b) const;
  // Brings wrapped dimensions to [-pi, pi).
  Config normalize(const Config& q) const;

  // World transform of every entry of shapes() at configuration q, the robot
  // mounted at `base`. `out` is resized.
  void shape_transforms(const Config& q, const Transform& base, std::vector<Transform>* out) const;

  // Smallest extent over all shapes of the robot.
  double min_extent() const;

 private:
  std::string name_;
  RobotKind kind_;
  std::vector<Joint> joints_;
  Eigen::VectorXd max_velocity_;
  std::vector<AttachedShape> shapes_;
  std::vector<bool> wrapped_;
  double mobile_reach_ = 0.0;        // furthest shape point from the robot frame's z axis
  std::vector<double> joint_reach_;  // furthest point moved by joint j from its axis origin
  // The fixed parts of shape_transforms, computed once: joints_[j].origin and
  // shapes_[i].shape.pose as transforms, and the joints' unit axes. Each
  // Pose::transform costs three sine-cosine pairs, which forward kinematics
  // would otherwise pay for every joint and shape at every call, and
  // shape_transforms is on the arms' low-level hot path.
  std::vector<Vec3> unit_axis_;
  std::vector<Transform> shape_tf_;
  // The serial chain's products use these, the same transforms as a 3x3
  // rotation and a translation (see shape_transforms).
  struct Rigid {
    Eigen::Matrix3d r;
    Vec3 p;
  };
  std::vector<Rigid> origin_rt_;
  std::vector<Rigid> shape_rt_;
};

}  // namespace mrmp
