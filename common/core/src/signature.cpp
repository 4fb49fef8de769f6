#include "mrmp/core/signature.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace mrmp {

void SignatureHasher::bytes(const void* data, size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) {
    state_ ^= p[i];
    state_ *= 1099511628211ULL;
  }
}

void SignatureHasher::u32(uint32_t v) {
  unsigned char b[4];
  for (int i = 0; i < 4; ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
  bytes(b, sizeof b);
}

void SignatureHasher::u64(uint64_t v) {
  unsigned char b[8];
  for (int i = 0; i < 8; ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
  bytes(b, sizeof b);
}

void SignatureHasher::f64(double v) {
  if (v == 0.0) v = 0.0;  // -0.0 and 0.0 describe the same geometry
  if (std::isnan(v)) v = std::numeric_limits<double>::quiet_NaN();
  uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  u64(bits);
}

void SignatureHasher::str(const std::string& s) {
  u64(s.size());
  bytes(s.data(), s.size());
}

void SignatureHasher::vec3(const Vec3& v) {
  for (int i = 0; i < 3; ++i) f64(v[i]);
}

void SignatureHasher::pose(const Pose& p) {
  vec3(p.xyz);
  vec3(p.rpy);
}

void SignatureHasher::shape(const Shape& s) {
  u8(static_cast<uint8_t>(s.kind));
  vec3(s.size);
  f64(s.radius);
  f64(s.length);
  vec3(s.scale);
  pose(s.pose);
  if (s.kind != ShapeKind::kMesh) return;
  // The loaded triangles are what collides; the file name only stands in for
  // them when the mesh was not loaded.
  if (s.mesh) {
    u8(1);
    u64(s.mesh->vertices.size());
    for (const Vec3& v : s.mesh->vertices) vec3(v);
    u64(s.mesh->triangles.size());
    for (const auto& t : s.mesh->triangles)
      for (int i : t) u32(static_cast<uint32_t>(i));
  } else {
    u8(0);
    str(s.mesh_file);
  }
}

uint64_t model_signature(const RobotModel& model, const Pose& mounting, double time_step) {
  SignatureHasher h;
  h.str("mrmp.model/1");
  h.u8(static_cast<uint8_t>(model.kind()));
  h.u64(static_cast<uint64_t>(model.dof()));
  for (int i = 0; i < model.dof(); ++i) h.f64(model.max_velocity()[i]);
  h.u64(model.joints().size());
  for (const Joint& j : model.joints()) {
    h.pose(j.origin);
    h.vec3(j.axis);
    h.f64(j.lower);
    h.f64(j.upper);
    h.f64(j.max_velocity);
  }
  // shapes() holds every collision shape (links included) with its frame.
  h.u64(model.shapes().size());
  for (const AttachedShape& a : model.shapes()) {
    h.u64(static_cast<uint64_t>(static_cast<int64_t>(a.frame)));
    h.shape(a.shape);
  }
  h.pose(mounting);
  h.f64(time_step);
  return h.value();
}

uint64_t obstacles_signature(const Workspace& workspace) {
  SignatureHasher h;
  h.str("mrmp.obstacles/1");
  h.vec3(workspace.bounds.min);
  h.vec3(workspace.bounds.max);
  h.u64(workspace.obstacles.size());
  for (const Shape& s : workspace.obstacles) h.shape(s);
  return h.value();
}

}  // namespace mrmp
