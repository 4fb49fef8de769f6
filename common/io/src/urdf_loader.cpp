#include "mrmp/io/urdf_loader.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "field_text.h"
#include "mrmp/io/mesh_loader.h"

namespace mrmp::io {

namespace {

using field_text::shown;
constexpr auto number = field_text::shown_number;

bool finite(const urdf::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const urdf::Pose& p) {
  return finite(p.position) && std::isfinite(p.rotation.x) && std::isfinite(p.rotation.y) &&
         std::isfinite(p.rotation.z) && std::isfinite(p.rotation.w);
}
bool bounded(const urdf::Vector3& v) {
  return std::abs(v.x) <= kMaxCoordinate && std::abs(v.y) <= kMaxCoordinate &&
         std::abs(v.z) <= kMaxCoordinate;
}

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

// The <NAME ...> elements of a document's text: counted before the parser
// builds them, an upper bound (a <joint> inside a <transmission> or a comment
// counts too).
size_t count_elements(const std::string& xml, const std::string& name) {
  const std::string open = "<" + name;
  size_t n = 0;
  for (size_t at = xml.find(open); at != std::string::npos; at = xml.find(open, at + 1)) {
    const size_t next = at + open.size();
    if (next >= xml.size()) break;
    const char c = xml[next];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '>' || c == '/') ++n;
  }
  return n;
}

// urdfdom reports why a document does not parse through console_bridge, on
// stderr; this keeps the errors for the message instead. console_bridge's
// handler is process-wide, so parses take turns.
class CaptureErrors : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (!text_.empty()) text_ += "; ";
    text_ += text;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

std::mutex& parse_mutex() {
  static std::mutex m;
  return m;
}

// urdf::parseURDF, quietly: null and urdfdom's reason when it fails.
urdf::ModelInterfaceSharedPtr parse_quietly(const std::string& xml, std::string* why) {
  std::lock_guard<std::mutex> lock(parse_mutex());
  CaptureErrors capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    model.reset();
    if (why) *why = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (why && why->empty()) *why = capture.text();
  return model;
}

// One joint of a URDF as its text names it: the links it joins.
struct JointEdge {
  std::string name, parent, child;
};

// The joints' topology, checked on the text before urdfdom builds its links:
// no joint whose parent is its own child, no link with two parent joints, no
// cycle. (urdfdom's links own their children: on a cyclic document it builds
// a ring of links that owns itself, and leaks it when it then finds no root.)
// Returns each child link's joint.
std::map<std::string, const JointEdge*> check_topology(const std::vector<JointEdge>& joints,
                                                       const std::string& path) {
  const std::string at = "URDF " + path + ": ";
  std::map<std::string, const JointEdge*> parent_joint;  // child link -> its joint
  for (const JointEdge& j : joints) {
    if (j.parent == j.child) {
      throw std::runtime_error(at + "joint " + shown(j.name) + " has link " + shown(j.child) +
                               " as both its parent and its child (a self-loop)");
    }
    auto [it, fresh] = parent_joint.emplace(j.child, &j);
    if (!fresh) {
      throw std::runtime_error(at + "link " + shown(j.child) + " is the child of two joints, " +
                               shown(it->second->name) + " and " + shown(j.name) +
                               " (the joints of a URDF form a tree)");
    }
  }
  // Cycles: walk up from every link; a link met twice on one walk closes a
  // cycle. Each link is walked from at most once (done), so this is linear.
  std::set<std::string> done;
  for (const auto& start : parent_joint) {
    std::vector<std::string> walk;
    std::set<std::string> on_walk;
    std::string link = start.first;
    while (!done.count(link)) {
      if (!on_walk.insert(link).second) {
        // The cycle: from the first visit of `link` on this walk to here.
        auto first = std::find(walk.begin(), walk.end(), link);
        std::vector<std::string> cycle;
        for (auto w = first; w != walk.end(); ++w) cycle.push_back(parent_joint.at(*w)->name);
        // From the smallest name on, so that the message does not depend on
        // where the walk began.
        std::rotate(cycle.begin(), std::min_element(cycle.begin(), cycle.end()), cycle.end());
        std::string names;
        for (const std::string& c : cycle) names += (names.empty() ? "" : ", ") + shown(c);
        throw std::runtime_error(at + "the joints " + names +
                                 " form a cycle (the joints of a URDF form a tree)");
      }
      walk.push_back(link);
      auto up = parent_joint.find(link);
      if (up == parent_joint.end()) break;
      link = up->second->parent;
    }
    done.insert(walk.begin(), walk.end());
  }
  return parent_joint;
}

// The joints of a URDF's text (tinyxml, the XML parser urdfdom itself uses);
// empty when the text is not XML with a <robot>, which urdfdom then reports.
std::vector<JointEdge> joint_edges(const std::string& xml) {
  std::vector<JointEdge> out;
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) return out;
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return out;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const TiXmlElement* parent = j->FirstChildElement("parent");
    const TiXmlElement* child = j->FirstChildElement("child");
    const char* name = j->Attribute("name");
    const char* p = parent ? parent->Attribute("link") : nullptr;
    const char* c = child ? child->Attribute("link") : nullptr;
    if (name && p && c) out.push_back(JointEdge{name, p, c});  // else urdfdom says what is missing
  }
  return out;
}

// The joint graph of a parsed model, checked before any walk along it: no
// joint whose parent is its own child, no link with two parent joints, no
// cycle, every number finite, and no limits with lower above upper.
struct JointGraph {
  std::map<std::string, urdf::JointSharedPtr> parent_joint;  // child link -> its joint
};

JointGraph check_graph(const urdf::ModelInterface& model, const std::string& path) {
  const std::string at = "URDF " + path + ": ";
  std::vector<JointEdge> edges;
  for (const auto& [name, j] : model.joints_) {
    if (j) edges.push_back(JointEdge{name, j->parent_link_name, j->child_link_name});
  }
  check_topology(edges, path);
  JointGraph g;
  for (const auto& [name, j] : model.joints_) {
    if (!j) continue;
    g.parent_joint.emplace(j->child_link_name, j);
    if (!finite(j->parent_to_joint_origin_transform))
      throw std::runtime_error(at + "joint " + shown(name) + " has a non-finite origin");
    if (!bounded(j->parent_to_joint_origin_transform.position)) {
      throw std::runtime_error(
          at + "joint " + shown(name) +
          " has an origin beyond the bound |coordinate| <= " + kMaxCoordinateText);
    }
    if (!finite(j->axis))
      throw std::runtime_error(at + "joint " + shown(name) + " has a non-finite axis");
    if (j->limits) {
      const urdf::JointLimits& l = *j->limits;
      if (!std::isfinite(l.lower) || !std::isfinite(l.upper) || !std::isfinite(l.velocity))
        throw std::runtime_error(at + "joint " + shown(name) + " has a non-finite limit");
      if ((j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::PRISMATIC) &&
          l.lower > l.upper) {
        throw std::runtime_error(at + "joint " + shown(name) + " has its lower limit " +
                                 number(l.lower) + " above its upper limit " + number(l.upper));
      }
    }
  }
  return g;
}

urdf::ModelInterfaceSharedPtr parse_model(const std::string& xml, const std::string& path,
                                          const FileLimits& limits) {
  const size_t joints = count_elements(xml, "joint");
  if (joints > limits.max_urdf_joints) {
    throw std::runtime_error("URDF " + path + " has " + std::to_string(joints) +
                             " joint elements, over the cap of " +
                             std::to_string(limits.max_urdf_joints) + " (max_urdf_joints)");
  }
  const size_t links = count_elements(xml, "link");
  if (links > limits.max_urdf_links) {
    throw std::runtime_error("URDF " + path + " has " + std::to_string(links) +
                             " link elements, over the cap of " +
                             std::to_string(limits.max_urdf_links) + " (max_urdf_links)");
  }
  // Cycles and self-loops are refused before urdfdom builds its links (see
  // check_topology); a document every link of which has a parent has one.
  check_topology(joint_edges(xml), path);
  std::string why;
  urdf::ModelInterfaceSharedPtr model = parse_quietly(xml, &why);
  if (!model)
    throw std::runtime_error("cannot parse URDF " + path + (why.empty() ? "" : ": " + why));
  // urdfdom drops what it cannot parse (a collision element with a radius of
  // "nan", say), says so, and returns the rest: refused, with its words.
  if (!why.empty()) throw std::runtime_error("URDF " + path + ": " + why);
  return model;
}

void check_length(double v, const std::string& what, const std::string& link) {
  if (!std::isfinite(v) || v <= 0 || v > kMaxCoordinate) {
    throw std::runtime_error("link " + shown(link) + ": " + what + " " + number(v) +
                             " must be positive, finite and at most " + kMaxCoordinateText);
  }
}

std::vector<Shape> link_shapes(const urdf::Link& link, const Transform& frame,
                               const FileAccess& files, const std::string& urdf_key) {
  std::vector<Shape> shapes;
  for (const urdf::CollisionSharedPtr& c : link.collision_array) {
    if (!c || !c->geometry) continue;
    if (!finite(c->origin) || !bounded(c->origin.position)) {
      throw std::runtime_error("link " + shown(link.name) +
                               ": a collision origin that is not finite or beyond |coordinate| "
                               "<= " +
                               kMaxCoordinateText);
    }
    Shape s;
    const urdf::Geometry& g = *c->geometry;
    switch (g.type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(g);
        s.kind = ShapeKind::kBox;
        s.size = Vec3(b.dim.x, b.dim.y, b.dim.z);
        for (int i = 0; i < 3; ++i) check_length(s.size[i], "box size", link.name);
        break;
      }
      case urdf::Geometry::SPHERE:
        s.kind = ShapeKind::kSphere;
        s.radius = static_cast<const urdf::Sphere&>(g).radius;
        check_length(s.radius, "sphere radius", link.name);
        break;
      case urdf::Geometry::CYLINDER: {
        const auto& cy = static_cast<const urdf::Cylinder&>(g);
        s.kind = ShapeKind::kCylinder;
        s.radius = cy.radius;
        s.length = cy.length;
        check_length(s.radius, "cylinder radius", link.name);
        check_length(s.length, "cylinder length", link.name);
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(g);
        std::string key;
        try {
          key = files.resolve(urdf_key, m.filename);
        } catch (const std::runtime_error& e) {
          throw std::runtime_error("link " + shown(link.name) + ": mesh " + e.what());
        }
        s.kind = ShapeKind::kMesh;
        s.mesh_file = key;
        s.scale = Vec3(m.scale.x, m.scale.y, m.scale.z);
        for (int i = 0; i < 3; ++i) check_length(s.scale[i], "mesh scale", link.name);
        std::string bytes;
        try {
          bytes = files.read(key);
        } catch (const std::runtime_error& e) {
          throw std::runtime_error("link " + shown(link.name) + ": mesh " + e.what());
        }
        s.mesh = parse_mesh(bytes, key, files.limits());
        break;
      }
    }
    s.pose = to_pose(frame * to_transform(c->origin));
    if (!all_finite(s.pose.xyz) || !all_finite(s.pose.rpy))
      throw std::runtime_error("link " + shown(link.name) + ": a collision pose is not finite");
    if (s.kind == ShapeKind::kMesh) {
      try {
        check_placed_mesh(*s.mesh, s.scale, Pose(), s.mesh_file);
        check_placed_mesh(*s.mesh, s.scale, s.pose, s.mesh_file);
      } catch (const std::runtime_error& e) {
        throw std::runtime_error("link " + shown(link.name) + ": " + e.what());
      }
    }
    shapes.push_back(std::move(s));
  }
  return shapes;
}

// The URDF's text, read through `files`; its errors name the URDF.
std::string read_urdf(const FileAccess& files, const std::string& path) {
  try {
    return files.read(path);
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    throw std::runtime_error(what.rfind("file not found", 0) == 0 ? "URDF " + what
                                                                  : "URDF " + path + ": " + what);
  }
}

// The links from below the base to the tip, each with its parent joint: tip
// back to the base by the checked graph (acyclic, so this ends, and within
// the number of links), then reversed.
std::vector<urdf::LinkConstSharedPtr> chain_links(const urdf::ModelInterface& model,
                                                  const JointGraph& graph, const std::string& path,
                                                  const std::string& base_link,
                                                  const std::string& tip_link) {
  std::vector<urdf::LinkConstSharedPtr> chain;
  std::string link = tip_link;
  while (link != base_link) {
    auto up = graph.parent_joint.find(link);
    if (up == graph.parent_joint.end()) {
      throw std::runtime_error("URDF " + path + ": tip link " + shown(tip_link) +
                               " is not below base link " + shown(base_link) +
                               " (it does not "
                               "descend from it: walking up from the tip reaches the root " +
                               shown(link) + ")");
    }
    urdf::LinkConstSharedPtr l = model.getLink(link);
    if (!l || !l->parent_joint)
      throw std::runtime_error("URDF " + path + ": link " + shown(link) + " has no parent joint");
    chain.push_back(l);
    link = up->second->parent_link_name;
  }
  std::reverse(chain.begin(), chain.end());
  return chain;
}

// The moving joint `j` into link `l`, at `origin` from the last moving
// frame: its axis, its limits (a revolute one's) and its link's shapes.
Joint moving_joint(const urdf::Joint& j, const Transform& origin, const urdf::Link& l,
                   const FileAccess& files, const std::string& path) {
  Joint joint;
  joint.name = j.name;
  joint.origin = to_pose(origin);
  joint.axis = Vec3(j.axis.x, j.axis.y, j.axis.z);
  if (!(joint.axis.norm() >= 1e-9))
    throw std::runtime_error("URDF " + path + ": joint " + shown(j.name) + " has a zero axis");
  if (j.type == urdf::Joint::REVOLUTE && j.limits) {
    joint.lower = j.limits->lower;
    joint.upper = j.limits->upper;
    if (!(joint.lower < joint.upper)) {
      throw std::runtime_error("URDF " + path + ": joint " + shown(j.name) +
                               ": lower limit must be below upper, got lower " +
                               number(joint.lower) + " and upper " + number(joint.upper));
    }
  }
  joint.max_velocity = j.limits && j.limits->velocity > 0 ? j.limits->velocity : 0.0;
  joint.link = link_shapes(l, Transform::Identity(), files, path);
  return joint;
}

}  // namespace

UrdfChain load_urdf_chain(const std::string& path, const std::string& base_link,
                          const std::string& tip_link) {
  const FileAccess files = FileAccess::unconfined(".");
  return load_urdf_chain(files, files.resolve("", path), base_link, tip_link);
}

std::vector<std::string> urdf_mesh_files(const std::string& xml) {
  std::vector<std::string> out;
  const FileLimits limits;
  if (count_elements(xml, "joint") > limits.max_urdf_joints ||
      count_elements(xml, "link") > limits.max_urdf_links)
    return out;  // the loader says why
  try {
    check_topology(joint_edges(xml), "");
  } catch (const std::runtime_error&) {
    return out;  // the loader says why
  }
  urdf::ModelInterfaceSharedPtr model = parse_quietly(xml, nullptr);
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
  const std::string xml = read_urdf(files, path);
  urdf::ModelInterfaceSharedPtr model = parse_model(xml, path, files.limits());
  const JointGraph graph = check_graph(*model, path);
  urdf::LinkConstSharedPtr base = model->getLink(base_link);
  urdf::LinkConstSharedPtr tip = model->getLink(tip_link);
  if (!base) throw std::runtime_error("URDF " + path + ": no link named " + shown(base_link));
  if (!tip) throw std::runtime_error("URDF " + path + ": no link named " + shown(tip_link));
  const std::vector<urdf::LinkConstSharedPtr> chain =
      chain_links(*model, graph, path, base_link, tip_link);

  UrdfChain out;
  out.base_shapes = link_shapes(*base, Transform::Identity(), files, path);
  Transform pending = Transform::Identity();  // from the last moving frame to the current link
  for (const urdf::LinkConstSharedPtr& l : chain) {
    const urdf::Joint& j = *l->parent_joint;
    pending = pending * to_transform(j.parent_to_joint_origin_transform);
    if (!all_finite(pending) || !(pending.translation().cwiseAbs().maxCoeff() <= kMaxCoordinate)) {
      throw std::runtime_error(
          "URDF " + path + ": joint " + shown(j.name) +
          ": the fixed joints up to it place it beyond |coordinate| <= " + kMaxCoordinateText);
    }
    if (j.type == urdf::Joint::FIXED) {
      auto shapes = link_shapes(*l, pending, files, path);
      auto& target = out.joints.empty() ? out.base_shapes : out.joints.back().link;
      target.insert(target.end(), shapes.begin(), shapes.end());
      continue;
    }
    if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS) {
      throw std::runtime_error(
          "URDF " + path + ": joint " + shown(j.name) +
          " is not revolute (only revolute and continuous joints are supported)");
    }
    if (out.joints.size() >= kMaxChainJoints) {
      throw std::runtime_error("URDF " + path + ": the chain from " + shown(base_link) + " to " +
                               shown(tip_link) + " has more than " +
                               std::to_string(kMaxChainJoints) + " moving joints (the cap)");
    }
    out.joints.push_back(moving_joint(j, pending, *l, files, path));
    pending = Transform::Identity();
  }
  if (out.joints.empty())
    throw std::runtime_error("URDF " + path + ": no revolute joint between the links");
  return out;
}

}  // namespace mrmp::io
