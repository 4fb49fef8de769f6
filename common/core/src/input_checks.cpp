#include "mrmp/core/input_checks.h"

#include <cmath>
#include <sstream>

namespace mrmp {

namespace {

std::string num(double x) {
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}

const std::string& coordinate_cap() {
  static const std::string s = num(kMaxCoordinate) + " m";
  return s;
}

const std::string& angle_cap() {
  static const std::string s = num(kMaxAngle) + " rad";
  return s;
}

// Why a pose is unusable, or nothing.
std::optional<std::string> pose_problem(const Pose& p, const std::string& field) {
  if (!in_range(p.xyz))
    return field + ".xyz must be finite and within " + coordinate_cap() + " of the origin";
  for (int i = 0; i < 3; ++i) {
    if (!angle_in_range(p.rpy[i]))
      return field + ".rpy[" + std::to_string(i) + "] = " + num(p.rpy[i]) +
             ": an angle must be finite and within " + angle_cap();
  }
  return std::nullopt;
}

bool positive_length(double x) {
  return std::isfinite(x) && x > 0 && x <= kMaxCoordinate;
}

PlanError error(std::string code, std::string message) {
  return PlanError{std::move(code), std::move(message), ""};
}

}  // namespace

bool in_range(const Eigen::Ref<const Eigen::VectorXd>& v, double cap) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]) || std::abs(v[i]) > cap) return false;
  }
  return true;
}

bool in_range(const Transform& t) {
  return t.linear().allFinite() && in_range(t.translation());
}

std::optional<std::string> shape_problem(const Shape& s, const std::string& field) {
  if (auto p = pose_problem(s.pose, field + ".pose")) return p;
  const std::string kind = to_string(s.kind);
  switch (s.kind) {
    case ShapeKind::kBox:
      for (int i = 0; i < 3; ++i) {
        if (!positive_length(s.size[i]))
          return field + ".size[" + std::to_string(i) + "] = " + num(s.size[i]) +
                 ": a box side must be positive, finite and at most " + coordinate_cap();
      }
      return std::nullopt;
    case ShapeKind::kSphere:
      if (!positive_length(s.radius))
        return field + ".radius = " + num(s.radius) +
               ": a sphere's radius must be positive, finite and at most " + coordinate_cap();
      return std::nullopt;
    case ShapeKind::kCylinder:
      if (!positive_length(s.radius))
        return field + ".radius = " + num(s.radius) +
               ": a cylinder's radius must be positive, finite and at most " + coordinate_cap();
      if (!positive_length(s.length))
        return field + ".length = " + num(s.length) +
               ": a cylinder's length must be positive, finite and at most " + coordinate_cap();
      return std::nullopt;
    case ShapeKind::kMesh: {
      const std::string name = field + " (mesh '" + s.mesh_file + "')";
      for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(s.scale[i]) || !(s.scale[i] > 0))
          return name + ": scale[" + std::to_string(i) + "] = " + num(s.scale[i]) +
                 " must be positive and finite";
      }
      if (!s.mesh || s.mesh->triangles.empty()) return name + " has no triangles";
      const auto nv = static_cast<long>(s.mesh->vertices.size());
      for (size_t t = 0; t < s.mesh->triangles.size(); ++t) {
        for (int k : s.mesh->triangles[t]) {
          if (k < 0 || k >= nv)
            return name + ": triangle " + std::to_string(t) + " names vertex " + std::to_string(k) +
                   " of " + std::to_string(nv);
        }
      }
      // After the scale, not before: a finite vertex times a finite scale
      // may overflow, or land astronomically far.
      for (size_t v = 0; v < s.mesh->vertices.size(); ++v) {
        const Vec3 p = s.mesh->vertices[v].cwiseProduct(s.scale);
        if (!in_range(p))
          return name + ": vertex " + std::to_string(v) + " scaled must be finite and within " +
                 coordinate_cap() + " of the origin";
      }
      return std::nullopt;
    }
  }
  return field + ": unknown shape kind";
}

std::optional<PlanError> check_workspace(const Workspace& ws) {
  const Aabb& b = ws.bounds;
  if (!in_range(b.min) || !in_range(b.max))
    return error("invalid_workspace",
                 "workspace.bounds must be finite and within " + coordinate_cap());
  if (!(b.min.array() < b.max.array()).all())
    return error("invalid_workspace", "workspace.bounds need min < max on every axis");
  for (size_t i = 0; i < ws.obstacles.size(); ++i) {
    const Shape& s = ws.obstacles[i];
    const std::string field = "workspace.obstacles[" + std::to_string(i) + "]";
    if (auto p = shape_problem(s, field)) return error("invalid_workspace", *p);
    const Transform tf = s.pose.transform();
    const Aabb box = world_aabb(s, tf);
    if (!in_range(tf) || !in_range(box.min, 2 * kMaxCoordinate) ||
        !in_range(box.max, 2 * kMaxCoordinate))
      return error("invalid_workspace", field + " placed is not finite or out of range");
  }
  return std::nullopt;
}

std::optional<PlanError> check_model(const RobotModel& m, const std::string& key) {
  const std::string base = "robot_models." + key;
  const std::vector<AttachedShape>& shapes = m.shapes();
  // shapes() lists the geometry first, then each joint's link in order.
  size_t geometry = 0;
  while (geometry < shapes.size() && shapes[geometry].frame < 0) ++geometry;
  for (size_t i = 0; i < geometry; ++i) {
    if (auto p = shape_problem(shapes[i].shape, base + ".geometry[" + std::to_string(i) + "]"))
      return error("invalid_model", *p);
  }
  const std::vector<Joint>& joints = m.joints();
  for (size_t j = 0; j < joints.size(); ++j) {
    const Joint& jt = joints[j];
    const std::string field =
        base + ".joints[" + std::to_string(j) + "]" + (jt.name.empty() ? "" : " (" + jt.name + ")");
    if (auto p = pose_problem(jt.origin, field + ".origin")) return error("invalid_model", *p);
    if (!jt.axis.allFinite() || !(jt.axis.norm() > 1e-12) || !in_range(jt.axis))
      return error("invalid_model", field + ".axis must be finite and not zero");
    if (!angle_in_range(jt.lower) || !angle_in_range(jt.upper))
      return error("invalid_model", field + ".limits [" + num(jt.lower) + ", " + num(jt.upper) +
                                        "] must be finite and within " + angle_cap());
    if (!(jt.lower <= jt.upper))
      return error("invalid_model", field + ".limits [" + num(jt.lower) + ", " + num(jt.upper) +
                                        "]: lower is above upper");
    for (size_t k = 0; k < jt.link.size(); ++k) {
      if (auto p = shape_problem(jt.link[k], field + ".link[" + std::to_string(k) + "]"))
        return error("invalid_model", *p);
    }
  }
  for (size_t i = 0; i < shapes.size(); ++i) {
    const double r = shapes[i].shape.bounding_radius();
    if (!std::isfinite(r) || r > kMaxCoordinate)
      return error("invalid_model",
                   base + ": shape " + std::to_string(i) + " reaches beyond " + coordinate_cap());
  }
  return std::nullopt;
}

std::string config_field(size_t agent, const char* which, Eigen::Index i) {
  return "agents[" + std::to_string(agent) + "]." + which + "[" + std::to_string(i) + "]";
}

std::optional<PlanError> check_config(const RobotModel& m, const Config& q, size_t agent,
                                      const char* which, const std::string& agent_id) {
  const std::string code = std::string("invalid_") + which;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const bool angle = m.is_wrapped(static_cast<int>(i)) || !m.is_mobile();
    const double cap = angle ? kMaxAngle : kMaxCoordinate;
    if (!std::isfinite(q[i]) || std::abs(q[i]) > cap) {
      return PlanError{code,
                       config_field(agent, which, i) + " = " + num(q[i]) + ": " +
                           (angle ? "an angle must be finite and within " + angle_cap()
                                  : "a position must be finite and within " + coordinate_cap()),
                       agent_id};
    }
  }
  return std::nullopt;
}

}  // namespace mrmp
