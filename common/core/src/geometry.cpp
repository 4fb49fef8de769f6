#include "mrmp/core/geometry.h"

#include <algorithm>
#include <cmath>

namespace mrmp {

Transform Pose::transform() const {
  Transform t = Transform::Identity();
  t.translation() = xyz;
  t.linear() =
      (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
          .toRotationMatrix();
  return t;
}

const char* to_string(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::kBox:
      return "box";
    case ShapeKind::kSphere:
      return "sphere";
    case ShapeKind::kCylinder:
      return "cylinder";
    case ShapeKind::kMesh:
      return "mesh";
  }
  return "?";
}

Shape make_box(double sx, double sy, double sz, const Vec3& xyz, const Vec3& rpy) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = Vec3(sx, sy, sz);
  s.pose.xyz = xyz;
  s.pose.rpy = rpy;
  return s;
}

Shape make_sphere(double r, const Vec3& xyz) {
  Shape s;
  s.kind = ShapeKind::kSphere;
  s.radius = r;
  s.pose.xyz = xyz;
  return s;
}

Shape make_cylinder(double r, double length, const Vec3& xyz) {
  Shape s;
  s.kind = ShapeKind::kCylinder;
  s.radius = r;
  s.length = length;
  s.pose.xyz = xyz;
  return s;
}

double Shape::bounding_radius() const {
  switch (kind) {
    case ShapeKind::kBox:
      return 0.5 * size.norm();
    case ShapeKind::kSphere:
      return radius;
    case ShapeKind::kCylinder:
      return std::hypot(radius, 0.5 * length);
    case ShapeKind::kMesh: {
      double r = 0.0;
      if (mesh) {
        for (const Vec3& v : mesh->vertices) r = std::max(r, v.cwiseProduct(scale).norm());
      }
      return r;
    }
  }
  return 0.0;
}

double Shape::min_extent() const {
  switch (kind) {
    case ShapeKind::kBox:
      return size.minCoeff();
    case ShapeKind::kSphere:
      return 2.0 * radius;
    case ShapeKind::kCylinder:
      return std::min(2.0 * radius, length);
    case ShapeKind::kMesh: {
      if (!mesh || mesh->vertices.empty()) return 0.0;
      Vec3 lo = mesh->vertices.front().cwiseProduct(scale), hi = lo;
      for (const Vec3& v : mesh->vertices) {
        lo = lo.cwiseMin(v.cwiseProduct(scale));
        hi = hi.cwiseMax(v.cwiseProduct(scale));
      }
      return (hi - lo).minCoeff();
    }
  }
  return 0.0;
}

bool all_finite(const Eigen::Ref<const Eigen::VectorXd>& v) {
  return v.allFinite();
}

bool all_finite(const Transform& t) {
  return t.matrix().allFinite();
}

double wrap_angle(double a) {
  double w = std::fmod(a + M_PI, 2.0 * M_PI);
  if (w < 0) w += 2.0 * M_PI;
  return w - M_PI;
}

}  // namespace mrmp

namespace mrmp {

Aabb world_aabb(const Shape& shape, const Transform& world) {
  const Vec3 c = world.translation();
  const Eigen::Matrix3d& r = world.linear();
  switch (shape.kind) {
    case ShapeKind::kBox: {
      const Vec3 half = r.cwiseAbs() * (0.5 * shape.size);
      return {c - half, c + half};
    }
    case ShapeKind::kSphere: {
      const Vec3 half = Vec3::Constant(shape.radius);
      return {c - half, c + half};
    }
    case ShapeKind::kCylinder: {
      const Vec3 a = r.col(2);
      Vec3 half;
      for (int i = 0; i < 3; ++i) {
        half[i] = shape.radius * std::sqrt(std::max(0.0, 1.0 - a[i] * a[i])) +
                  0.5 * shape.length * std::abs(a[i]);
      }
      return {c - half, c + half};
    }
    case ShapeKind::kMesh: {
      Aabb box{c, c};
      if (!shape.mesh || shape.mesh->vertices.empty()) return box;
      box.min = box.max = world * shape.mesh->vertices.front().cwiseProduct(shape.scale);
      for (const Vec3& v : shape.mesh->vertices) {
        const Vec3 w = world * v.cwiseProduct(shape.scale);
        box.min = box.min.cwiseMin(w);
        box.max = box.max.cwiseMax(w);
      }
      return box;
    }
  }
  return {c, c};
}

}  // namespace mrmp
