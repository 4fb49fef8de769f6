#include "mrmp/io/urdf_loader.h"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "mrmp/io/mesh_loader.h"

namespace mrmp::io {

namespace {

Transform to_transform(const urdf::Pose& p) {
  Transform t = Transform::Identity();
  t.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  t.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  return t;
}

Pose to_pose(const Transform& t) {
  Pose p;
  p.xyz = t.translation();
  const Eigen::Vector3d ypr = t.linear().eulerAngles(2, 1, 0);
  p.rpy = Vec3(ypr[2], ypr[1], ypr[0]);
  return p;
}

std::vector<Shape> link_shapes(const urdf::Link& link, const Transform& frame,
                               const FileAccess& files, const std::string& urdf_key) {
  std::vector<Shape> shapes;
  for (const urdf::CollisionSharedPtr& c : link.collision_array) {
    if (!c || !c->geometry) continue;
    Shape s;
    const urdf::Geometry& g = *c->geometry;
    switch (g.type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(g);
        s.kind = ShapeKind::kBox;
        s.size = Vec3(b.dim.x, b.dim.y, b.dim.z);
        break;
      }
      case urdf::Geometry::SPHERE:
        s.kind = ShapeKind::kSphere;
        s.radius = static_cast<const urdf::Sphere&>(g).radius;
        break;
      case urdf::Geometry::CYLINDER: {
        const auto& cy = static_cast<const urdf::Cylinder&>(g);
        s.kind = ShapeKind::kCylinder;
        s.radius = cy.radius;
        s.length = cy.length;
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(g);
        std::string key;
        try {
          key = files.resolve(urdf_key, m.filename);
        } catch (const std::runtime_error& e) {
          throw std::runtime_error("link '" + link.name + "': mesh " + e.what());
        }
        s.kind = ShapeKind::kMesh;
        s.mesh_file = key;
        s.scale = Vec3(m.scale.x, m.scale.y, m.scale.z);
        std::string bytes;
        try {
          bytes = files.read(key);
        } catch (const std::runtime_error& e) {
          throw std::runtime_error("link '" + link.name + "': mesh " + e.what());
        }
        s.mesh = parse_mesh(bytes, key, files.limits());
        break;
      }
    }
    s.pose = to_pose(frame * to_transform(c->origin));
    shapes.push_back(std::move(s));
  }
  return shapes;
}

}  // namespace

UrdfChain load_urdf_chain(const std::string& path, const std::string& base_link,
                          const std::string& tip_link) {
  const FileAccess files = FileAccess::unconfined(".");
  return load_urdf_chain(files, files.resolve("", path), base_link, tip_link);
}

std::vector<std::string> urdf_mesh_files(const std::string& xml) {
  std::vector<std::string> out;
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) return out;
  std::vector<urdf::LinkSharedPtr> links;
  model->getLinks(links);
  for (const urdf::LinkSharedPtr& link : links) {
    for (const urdf::CollisionSharedPtr& c : link->collision_array) {
      if (c && c->geometry && c->geometry->type == urdf::Geometry::MESH) {
        out.push_back(static_cast<const urdf::Mesh&>(*c->geometry).filename);
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

UrdfChain load_urdf_chain(const FileAccess& files, const std::string& path,
                          const std::string& base_link, const std::string& tip_link) {
  std::string xml;
  try {
    xml = files.read(path);
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    throw std::runtime_error(what.rfind("file not found", 0) == 0 ? "URDF " + what
                                                                  : "URDF " + path + ": " + what);
  }
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) throw std::runtime_error("cannot parse URDF " + path);
  urdf::LinkConstSharedPtr base = model->getLink(base_link);
  urdf::LinkConstSharedPtr tip = model->getLink(tip_link);
  if (!base) throw std::runtime_error("URDF " + path + ": no link named '" + base_link + "'");
  if (!tip) throw std::runtime_error("URDF " + path + ": no link named '" + tip_link + "'");

  std::vector<urdf::LinkConstSharedPtr> chain;  // tip back to the base
  for (urdf::LinkConstSharedPtr l = tip; l && l->name != base_link; l = l->getParent())
    chain.push_back(l);
  if (chain.empty() && base_link != tip_link)
    throw std::runtime_error("URDF " + path + ": empty chain");
  if (!chain.empty() &&
      (!chain.back()->getParent() || chain.back()->getParent()->name != base_link)) {
    throw std::runtime_error("URDF " + path + ": '" + tip_link + "' does not descend from '" +
                             base_link + "'");
  }
  std::reverse(chain.begin(), chain.end());

  UrdfChain out;
  out.base_shapes = link_shapes(*base, Transform::Identity(), files, path);
  Transform pending = Transform::Identity();  // from the last moving frame to the current link
  for (const urdf::LinkConstSharedPtr& link : chain) {
    const urdf::Joint& j = *link->parent_joint;
    pending = pending * to_transform(j.parent_to_joint_origin_transform);
    if (j.type == urdf::Joint::FIXED) {
      auto shapes = link_shapes(*link, pending, files, path);
      auto& target = out.joints.empty() ? out.base_shapes : out.joints.back().link;
      target.insert(target.end(), shapes.begin(), shapes.end());
      continue;
    }
    if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS) {
      throw std::runtime_error(
          "URDF " + path + ": joint '" + j.name +
          "' is not revolute (only revolute and continuous joints are supported)");
    }
    Joint joint;
    joint.name = j.name;
    joint.origin = to_pose(pending);
    joint.axis = Vec3(j.axis.x, j.axis.y, j.axis.z);
    if (j.type == urdf::Joint::REVOLUTE && j.limits) {
      joint.lower = j.limits->lower;
      joint.upper = j.limits->upper;
    }
    joint.max_velocity = j.limits && j.limits->velocity > 0 ? j.limits->velocity : 0.0;
    joint.link = link_shapes(*link, Transform::Identity(), files, path);
    out.joints.push_back(std::move(joint));
    pending = Transform::Identity();
  }
  if (out.joints.empty())
    throw std::runtime_error("URDF " + path + ": no revolute joint between the links");
  return out;
}

}  // namespace mrmp::io
