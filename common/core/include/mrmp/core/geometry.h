// Shapes and poses shared by obstacles and robot links. Pure data: no files, no FCL.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "mrmp/core/angle.h"

namespace mrmp {

using Vec3 = Eigen::Vector3d;
using Transform = Eigen::Isometry3d;

// A pose as written in scenario files: translation plus roll, pitch, yaw,
// applied as R = Rz(yaw) * Ry(pitch) * Rx(roll).
struct Pose {
  Vec3 xyz = Vec3::Zero();
  Vec3 rpy = Vec3::Zero();

  Transform transform() const;
  bool operator==(const Pose& o) const { return xyz == o.xyz && rpy == o.rpy; }
};

// Triangle soup for mesh shapes; loaded by mrmp_io, never by the core.
struct MeshData {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
};

enum class ShapeKind { kBox, kSphere, kCylinder, kMesh };

const char* to_string(ShapeKind kind);

struct Shape {
  ShapeKind kind = ShapeKind::kBox;
  Vec3 size = Vec3::Zero();   // box: full side lengths
  double radius = 0.0;        // sphere, cylinder
  double length = 0.0;        // cylinder, along its local z axis
  Vec3 scale = Vec3::Ones();  // mesh
  std::shared_ptr<const MeshData> mesh;
  std::string mesh_file;  // for messages and signatures only
  Pose pose;              // relative to the owning frame

  // Radius of a sphere around the shape's own origin that contains it.
  double bounding_radius() const;
  // Smallest extent of the shape (thinnest side, diameter, ...).
  double min_extent() const;
};

// Primitive shapes at a pose, for scenarios built in code and for tests.
Shape make_box(double sx, double sy, double sz, const Vec3& xyz = Vec3::Zero(),
               const Vec3& rpy = Vec3::Zero());
Shape make_sphere(double r, const Vec3& xyz = Vec3::Zero());
Shape make_cylinder(double r, double length, const Vec3& xyz = Vec3::Zero());

struct Aabb {
  Vec3 min;
  Vec3 max;
  bool contains(const Aabb& inner) const {
    return (inner.min.array() >= min.array()).all() && (inner.max.array() <= max.array()).all();
  }
};

// True if every entry is finite; the gate before anything reaches FCL.
bool all_finite(const Eigen::Ref<const Eigen::VectorXd>& v);
bool all_finite(const Transform& t);

}  // namespace mrmp

namespace mrmp {
// Exact axis-aligned bounds of a shape placed at `world` (FCL's own AABB of a
// rotated shape is a loose sphere bound, too coarse for workspace bounds).
Aabb world_aabb(const Shape& shape, const Transform& world);
}  // namespace mrmp
