#include "mrmp/core/fcl_geometry.h"

#include <stdexcept>

namespace mrmp {

FclGeometry make_fcl_geometry(const Shape& shape) {
  switch (shape.kind) {
    case ShapeKind::kBox:
      return std::make_shared<fcl::Boxd>(shape.size.x(), shape.size.y(), shape.size.z());
    case ShapeKind::kSphere:
      return std::make_shared<fcl::Sphered>(shape.radius);
    case ShapeKind::kCylinder:
      return std::make_shared<fcl::Cylinderd>(shape.radius, shape.length);
    case ShapeKind::kMesh: {
      if (!shape.mesh || shape.mesh->triangles.empty()) {
        throw std::invalid_argument("[mrmp::make_fcl_geometry] mesh '" + shape.mesh_file +
                                    "' has no triangles");
      }
      auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> vertices;
      vertices.reserve(shape.mesh->vertices.size());
      for (const Vec3& v : shape.mesh->vertices) vertices.push_back(v.cwiseProduct(shape.scale));
      std::vector<fcl::Triangle> triangles;
      triangles.reserve(shape.mesh->triangles.size());
      for (const auto& t : shape.mesh->triangles) {
        triangles.emplace_back(static_cast<size_t>(t[0]), static_cast<size_t>(t[1]),
                               static_cast<size_t>(t[2]));
      }
      model->beginModel();
      model->addSubModel(vertices, triangles);
      model->endModel();
      return model;
    }
  }
  throw std::invalid_argument("[mrmp::make_fcl_geometry] unknown shape kind");
}

fcl::Transform3d to_fcl(const Transform& t) {
  if (!all_finite(t)) throw std::invalid_argument("[mrmp::to_fcl] non-finite transform");
  fcl::Transform3d f = fcl::Transform3d::Identity();
  f.linear() = t.linear();
  f.translation() = t.translation();
  return f;
}

}  // namespace mrmp
