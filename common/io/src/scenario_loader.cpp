#include "mrmp/io/scenario_loader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "field_text.h"
#include "mrmp/io/mesh_loader.h"
#include "mrmp/io/urdf_loader.h"
#include "yaml_strict.h"

namespace mrmp::io {

namespace {

std::string describe(const std::string& file, int line, const std::string& field,
                     const std::string& problem) {
  std::ostringstream s;
  s << file;
  if (line > 0) s << ":" << line;
  s << ": " << field << ": " << problem;
  return s.str();
}

using field_text::index_path;
using field_text::join_path;
using field_text::shown;
using yaml_strict::line_of;
using yaml_strict::strict_pass;

// Walks the YAML tree with the field path at hand, so that every error names
// the file, the line and the field.
class Reader {
 public:
  Reader(std::string file, const FileAccess& files) : file_(std::move(file)), files_(files) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field,
                         const std::string& problem) const {
    const int line = at.IsDefined() && at.Mark().line >= 0 ? at.Mark().line + 1 : 0;
    throw ScenarioError(file_, line, field, problem);
  }

  YAML::Node require(const YAML::Node& map, const char* key, const std::string& path) const {
    YAML::Node v = map[key];
    if (!v.IsDefined() || v.IsNull()) fail(map, join(path, key), "missing required field");
    return v;
  }

  void only_keys(const YAML::Node& map, const std::set<std::string>& allowed,
                 const std::string& path) const {
    if (!map.IsMap()) fail(map, path, "expected a mapping");
    for (const auto& kv : map) {
      const std::string k = key(kv.first, path);
      if (!allowed.count(k)) fail(kv.first, join(path, k), "unknown field");
    }
  }

  // A mapping's key as text (the strict pass has refused any other kind).
  std::string key(const YAML::Node& k, const std::string& path) const {
    if (!k.IsScalar()) fail(k, path, "a key must be a plain scalar");
    return k.Scalar();
  }

  double number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "expected a number");
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, path, "expected a number, got '" + n.Scalar() + "'");
    }
    if (std::isnan(v)) fail(n, path, "must be finite, got NaN");
    if (std::isinf(v)) fail(n, path, "must be finite, got Inf");
    return v;
  }

  double positive(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    if (v <= 0) fail(n, path, "must be positive, got " + n.Scalar());
    return v;
  }

  // A coordinate, an angle or a length: finite and |v| <= kMaxCoordinate.
  double coordinate(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    if (!(std::abs(v) <= kMaxCoordinate))
      fail(n, path, "got " + n.Scalar() + ", beyond the bound |value| <= 1e6 (m or rad)");
    return v;
  }

  // A length, a radius or a scale factor: positive and at most kMaxCoordinate.
  double length(const YAML::Node& n, const std::string& path) const {
    const double v = positive(n, path);
    if (v > kMaxCoordinate)
      fail(n, path, "got " + n.Scalar() + ", beyond the bound of " + kMaxCoordinateText);
    return v;
  }

  std::string text(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "expected a string");
    return n.Scalar();
  }

  bool boolean(const YAML::Node& n, const std::string& path) const {
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, path, "expected true or false");
    }
  }

  long integer(const YAML::Node& n, const std::string& path, long min) const {
    long v;
    try {
      v = n.as<long>();
    } catch (const YAML::Exception&) {
      fail(n, path, "expected a whole number");
    }
    if (v < min) fail(n, path, "must be at least " + std::to_string(min));
    return v;
  }

  // A whole number for an int option: past INT_MAX it would wrap.
  int count(const YAML::Node& n, const std::string& path, long min) const {
    const long v = integer(n, path, min);
    constexpr long kMax = std::numeric_limits<int>::max();
    if (v > kMax) fail(n, path, "must be at most " + std::to_string(kMax));
    return static_cast<int>(v);
  }

  Eigen::VectorXd vector(const YAML::Node& n, const std::string& path, int expected = -1,
                         const std::string& why = "", bool bounded = false) const {
    if (!n.IsSequence()) fail(n, path, "expected a list of numbers");
    if (expected >= 0 && static_cast<int>(n.size()) != expected) {
      fail(n, path,
           "expected " + std::to_string(expected) + " values" +
               (why.empty() ? "" : " (" + why + ")") + ", got " + std::to_string(n.size()));
    }
    Eigen::VectorXd v(static_cast<Eigen::Index>(n.size()));
    for (size_t i = 0; i < n.size(); ++i) {
      v[static_cast<Eigen::Index>(i)] =
          bounded ? coordinate(n[i], index(path, i)) : number(n[i], index(path, i));
    }
    return v;
  }

  // Three coordinates (or angles), each within kMaxCoordinate.
  Vec3 vec3(const YAML::Node& n, const std::string& path) const {
    return vector(n, path, 3, "", true);
  }

  Pose pose(const YAML::Node& n, const std::string& path) const {
    Pose p;
    if (!n.IsDefined() || n.IsNull()) return p;
    only_keys(n, {"xyz", "rpy"}, path);
    if (n["xyz"]) p.xyz = vec3(n["xyz"], join(path, "xyz"));
    if (n["rpy"]) p.rpy = vec3(n["rpy"], join(path, "rpy"));
    return p;
  }

  Shape shape(const YAML::Node& n, const std::string& path) const {
    if (!n.IsMap()) fail(n, path, "expected a shape mapping");
    const std::string kind = text(require(n, "shape", path), join(path, "shape"));
    Shape s;
    if (kind == "box") {
      only_keys(n, {"shape", "size", "pose"}, path);
      s.kind = ShapeKind::kBox;
      const YAML::Node size = require(n, "size", path);
      s.size = vec3(size, join(path, "size"));
      for (int i = 0; i < 3; ++i)
        length(size[static_cast<size_t>(i)], index(join(path, "size"), static_cast<size_t>(i)));
    } else if (kind == "sphere") {
      only_keys(n, {"shape", "radius", "pose"}, path);
      s.kind = ShapeKind::kSphere;
      s.radius = length(require(n, "radius", path), join(path, "radius"));
    } else if (kind == "cylinder") {
      only_keys(n, {"shape", "radius", "length", "pose"}, path);
      s.kind = ShapeKind::kCylinder;
      s.radius = length(require(n, "radius", path), join(path, "radius"));
      s.length = length(require(n, "length", path), join(path, "length"));
    } else if (kind == "mesh") {
      only_keys(n, {"shape", "file", "scale", "pose"}, path);
      s.kind = ShapeKind::kMesh;
      const YAML::Node file = require(n, "file", path);
      s.mesh_file = resolve(file, join(path, "file"));
      if (n["scale"]) {
        s.scale = vec3(n["scale"], join(path, "scale"));
        for (int i = 0; i < 3; ++i)
          length(n["scale"][static_cast<size_t>(i)],
                 index(join(path, "scale"), static_cast<size_t>(i)));
      }
      s.mesh = mesh(file, s.mesh_file, join(path, "file"));
    } else {
      fail(n["shape"], join(path, "shape"),
           "unknown shape " + shown(kind) + " (expected box, sphere, cylinder or mesh)");
    }
    s.pose = pose(n["pose"], join(path, "pose"));
    if (s.kind == ShapeKind::kMesh) {
      // Finiteness and magnitude after the scale, then after the pose: what
      // reaches FCL and Eigen, not only the numbers in the files.
      try {
        check_placed_mesh(*s.mesh, s.scale, Pose(), s.mesh_file);
      } catch (const std::runtime_error& e) {
        // The scale's fault, or the file's when no scale is given.
        if (n["scale"]) fail(n["scale"], join(path, "scale"), e.what());
        fail(n["file"], join(path, "file"), e.what());
      }
      try {
        check_placed_mesh(*s.mesh, s.scale, s.pose, s.mesh_file);
      } catch (const std::runtime_error& e) {
        fail(n["pose"] ? n["pose"] : n, join(path, "pose"), e.what());
      }
    }
    return s;
  }

  // The mesh file `key`, read and parsed once per document (a document may
  // name one file many times), its triangles counted against the document's
  // budget at every use.
  std::shared_ptr<const MeshData> mesh(const YAML::Node& at, const std::string& key,
                                       const std::string& field) const {
    std::shared_ptr<const MeshData> m;
    auto it = meshes_.find(key);
    if (it != meshes_.end()) {
      m = it->second;
    } else {
      try {
        std::string bytes;
        try {
          bytes = files_.read(key);
        } catch (const std::runtime_error& e) {
          throw std::runtime_error(std::string("mesh ") + e.what());
        }
        m = parse_mesh(bytes, key, files_.limits());
      } catch (const std::exception& e) {
        fail(at, field, e.what());
      }
      meshes_[key] = m;
    }
    use_triangles(at, field, m->triangles.size());
    return m;
  }

  void use_triangles(const YAML::Node& at, const std::string& field, size_t n) const {
    triangles_ += n;
    const size_t cap = files_.limits().max_document_triangles;
    if (triangles_ > cap) {
      fail(at, field,
           "the document's meshes have more than " + std::to_string(cap) +
               " triangles together, each use counted (max_document_triangles)");
    }
  }

  std::vector<Shape> shapes(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence()) fail(n, path, "expected a list of shapes");
    std::vector<Shape> out;
    for (size_t i = 0; i < n.size(); ++i) out.push_back(shape(n[i], index(path, i)));
    return out;
  }

  // The file a document's field names, as a key of files(); fails with the
  // reason when the field may not name it.
  std::string resolve(const YAML::Node& n, const std::string& field) const {
    const std::string name = text(n, field);
    try {
      return files_.resolve("", name);
    } catch (const std::runtime_error& e) {
      fail(n, field, e.what());
    }
  }
  const FileAccess& files() const { return files_; }

  static std::string join(const std::string& path, const std::string& key) {
    return join_path(path, key);
  }
  static std::string index(const std::string& path, size_t i) { return index_path(path, i); }

 private:
  std::string file_;
  const FileAccess& files_;
  mutable std::map<std::string, std::shared_ptr<const MeshData>> meshes_;
  mutable size_t triangles_ = 0;
};

Workspace read_workspace(const Reader& r, const YAML::Node& n) {
  const std::string p = "workspace";
  r.only_keys(n, {"name", "bounds", "obstacles"}, p);
  Workspace ws;
  ws.name = r.text(r.require(n, "name", p), "workspace.name");
  if (ws.name.empty()) r.fail(n["name"], "workspace.name", "must not be empty");
  const YAML::Node b = r.require(n, "bounds", p);
  r.only_keys(b, {"min", "max"}, "workspace.bounds");
  ws.bounds.min = r.vec3(r.require(b, "min", "workspace.bounds"), "workspace.bounds.min");
  ws.bounds.max = r.vec3(r.require(b, "max", "workspace.bounds"), "workspace.bounds.max");
  for (int i = 0; i < 3; ++i) {
    if (!(ws.bounds.min[i] < ws.bounds.max[i]))
      r.fail(b, "workspace.bounds", "min must be below max on every axis");
  }
  if (n["obstacles"] && !n["obstacles"].IsNull())
    ws.obstacles = r.shapes(n["obstacles"], "workspace.obstacles");
  return ws;
}

RobotKind parse_kind(const Reader& r, const YAML::Node& n, const std::string& path) {
  const std::string k = r.text(n, path);
  for (RobotKind kind : {RobotKind::kHolonomic2d, RobotKind::kPlanar, RobotKind::kFreeFlyer,
                         RobotKind::kSerialChain}) {
    if (k == to_string(kind)) return kind;
  }
  r.fail(n, path,
         "unknown kind '" + k + "' (expected holonomic_2d, planar, free_flyer or serial_chain)");
}

// A mobile robot: its shapes, and a velocity bound per degree of freedom.
std::shared_ptr<const RobotModel> read_mobile_model(const Reader& r, const std::string& name,
                                                    RobotKind kind, const YAML::Node& n,
                                                    const std::string& p) {
  r.only_keys(n, {"kind", "geometry", "max_velocity"}, p);
  const int dof = mobile_dof(kind);
  std::vector<Shape> geometry = r.shapes(r.require(n, "geometry", p), p + ".geometry");
  if (geometry.empty()) r.fail(n["geometry"], p + ".geometry", "a robot needs at least one shape");
  const YAML::Node mv = r.require(n, "max_velocity", p);
  Eigen::VectorXd v = r.vector(mv, p + ".max_velocity", dof,
                               std::string("one per degree of freedom of ") + to_string(kind));
  for (int i = 0; i < dof; ++i)
    r.positive(mv[static_cast<size_t>(i)],
               Reader::index(p + ".max_velocity", static_cast<size_t>(i)));
  return std::make_shared<const RobotModel>(name, kind, std::move(geometry), std::vector<Joint>{},
                                            v);
}

// A chain's joints from its URDF, from base_link to tip_link, and the base
// link's shapes; max_velocity, when given, replaces the URDF's limits.
void read_urdf_chain(const Reader& r, const YAML::Node& n, const std::string& p,
                     std::vector<Joint>* joints, std::vector<Shape>* base_shapes) {
  const std::string file = r.resolve(n["urdf"], p + ".urdf");
  const std::string base = r.text(r.require(n, "base_link", p), p + ".base_link");
  const std::string tip = r.text(r.require(n, "tip_link", p), p + ".tip_link");
  try {
    UrdfChain chain = load_urdf_chain(r.files(), file, base, tip);
    *joints = std::move(chain.joints);
    *base_shapes = std::move(chain.base_shapes);
  } catch (const std::runtime_error& e) {
    r.fail(n["urdf"], p + ".urdf", e.what());
  }
  if (n["max_velocity"]) {
    const Eigen::VectorXd v = r.vector(n["max_velocity"], p + ".max_velocity",
                                       static_cast<int>(joints->size()), "one per joint");
    for (size_t j = 0; j < joints->size(); ++j) {
      (*joints)[j].max_velocity =
          r.positive(n["max_velocity"][j], Reader::index(p + ".max_velocity", j));
    }
  }
  for (const Joint& j : *joints) {
    if (j.max_velocity <= 0)
      r.fail(n["urdf"], p + ".urdf",
             "joint '" + j.name + "' has no velocity limit; set max_velocity");
  }
}

// Joint `i` of a chain as the document gives it, at field path `jp`.
Joint read_joint(const Reader& r, const YAML::Node& jn, size_t i, const std::string& jp) {
  r.only_keys(jn, {"name", "origin", "axis", "limits", "max_velocity", "link"}, jp);
  Joint j;
  j.name = jn["name"] ? r.text(jn["name"], jp + ".name") : "joint" + std::to_string(i);
  j.origin = r.pose(jn["origin"], jp + ".origin");
  j.axis = r.vec3(r.require(jn, "axis", jp), jp + ".axis");
  if (j.axis.norm() < 1e-9) r.fail(jn["axis"], jp + ".axis", "axis must not be zero");
  const Eigen::VectorXd lim =
      r.vector(r.require(jn, "limits", jp), jp + ".limits", 2, "lower and upper", true);
  j.lower = lim[0];
  j.upper = lim[1];
  if (!(j.lower < j.upper)) r.fail(jn["limits"], jp + ".limits", "lower limit must be below upper");
  j.max_velocity = r.positive(r.require(jn, "max_velocity", jp), jp + ".max_velocity");
  if (jn["link"]) j.link = r.shapes(jn["link"], jp + ".link");
  return j;
}

// A serial chain: its joints from a URDF or listed in the document, and
// its fixed base shapes.
std::shared_ptr<const RobotModel> read_chain_model(const Reader& r, const std::string& name,
                                                   RobotKind kind, const YAML::Node& n,
                                                   const std::string& p) {
  r.only_keys(n, {"kind", "joints", "urdf", "base_link", "tip_link", "max_velocity", "geometry"},
              p);
  std::vector<Joint> joints;
  std::vector<Shape> base_shapes;
  if (n["urdf"] && n["joints"]) r.fail(n, p, "give either joints or urdf, not both");
  // Optional beyond docs/formats.md: a chain's fixed base shapes (a pedestal),
  // which a URDF gives as its base link's collision shapes.
  if (n["geometry"]) {
    if (n["urdf"])
      r.fail(n["geometry"], p + ".geometry", "a URDF chain takes its base link's shapes");
    base_shapes = r.shapes(n["geometry"], p + ".geometry");
  }
  if (n["urdf"]) {
    read_urdf_chain(r, n, p, &joints, &base_shapes);
  } else {
    const YAML::Node js = r.require(n, "joints", p);
    if (!js.IsSequence() || js.size() == 0)
      r.fail(js, p + ".joints", "expected a non-empty list of joints");
    for (size_t i = 0; i < js.size(); ++i)
      joints.push_back(read_joint(r, js[i], i, Reader::index(p + ".joints", i)));
  }
  Eigen::VectorXd v(static_cast<Eigen::Index>(joints.size()));
  for (size_t j = 0; j < joints.size(); ++j)
    v[static_cast<Eigen::Index>(j)] = joints[j].max_velocity;
  return std::make_shared<const RobotModel>(name, kind, std::move(base_shapes), std::move(joints),
                                            v);
}

std::shared_ptr<const RobotModel> read_model(const Reader& r, const std::string& name,
                                             const YAML::Node& n) {
  const std::string p = "robot_models." + name;
  if (!n.IsMap()) r.fail(n, p, "expected a mapping");
  const RobotKind kind = parse_kind(r, r.require(n, "kind", p), p + ".kind");
  try {
    if (kind != RobotKind::kSerialChain) return read_mobile_model(r, name, kind, n, p);
    return read_chain_model(r, name, kind, n, p);
  } catch (const std::invalid_argument& e) {
    r.fail(n, p, e.what());
  }
}

Agent read_agent(const Reader& r, const YAML::Node& n, size_t i,
                 const std::map<std::string, std::shared_ptr<const RobotModel>>& models) {
  const std::string p = Reader::index("agents", i);
  r.only_keys(n, {"id", "model", "start", "goal", "base"}, p);
  Agent a;
  a.id = r.text(r.require(n, "id", p), p + ".id");
  if (a.id.empty()) r.fail(n["id"], p + ".id", "must not be empty");
  a.model = r.text(r.require(n, "model", p), p + ".model");
  auto it = models.find(a.model);
  if (it == models.end()) r.fail(n["model"], p + ".model", "unknown model '" + a.model + "'");
  const RobotModel& m = *it->second;
  const std::string why = std::string("model '") + m.name() + "' is " + to_string(m.kind()) +
                          " with " + std::to_string(m.dof()) + " degrees of freedom";
  a.start = r.vector(r.require(n, "start", p), p + ".start", m.dof(), why, true);
  a.goal = r.vector(r.require(n, "goal", p), p + ".goal", m.dof(), why, true);
  if (n["base"]) {
    if (m.is_mobile())
      r.fail(n["base"], p + ".base", "only serial_chain agents are mounted on a base");
    a.base = r.pose(n["base"], p + ".base");
  }
  return a;
}

// The `planner` block's values by key below `planner` ("focal.suboptimality"),
// with their nodes for the line of an error. Its sub-blocks are the option
// table's (planner_options.h): focal, roadmap and experimental.
void collect_planner(const Reader& r, const YAML::Node& n, const std::string& prefix,
                     OptionValues* values, std::map<std::string, YAML::Node>* nodes) {
  const std::string path =
      prefix.empty() ? "planner" : "planner." + prefix.substr(0, prefix.size() - 1);
  if (!n.IsMap()) r.fail(n, path, "expected a mapping");
  for (const auto& kv : n) {
    const std::string key = prefix + r.key(kv.first, path);
    const bool block = prefix.empty() && (key == "focal" || key == "anytime" || key == "roadmap" ||
                                          key == "experimental");
    if (block) {
      collect_planner(r, kv.second, key + ".", values, nodes);
      continue;
    }
    if (!find_planner_option(key)) {
      auto moved = moved_planner_option(key);
      r.fail(kv.first, "planner." + key,
             moved ? "unknown field: it moved to planner." + std::string(*moved)
                   : std::string("unknown field"));
    }
    if (!kv.second.IsScalar()) r.fail(kv.second, "planner." + key, "expected a single value");
    values->emplace_back(key, kv.second.Scalar());
    (*nodes)[key] = kv.second;
  }
}

PlannerOptions read_planner(const Reader& r, const YAML::Node& n) {
  PlannerOptions o;
  if (!n.IsDefined() || n.IsNull()) return o;
  OptionValues values;
  std::map<std::string, YAML::Node> nodes;
  collect_planner(r, n, "", &values, &nodes);
  if (auto e = apply_planner_options(values, &o)) {
    auto at = nodes.find(e->key);
    r.fail(at != nodes.end() ? at->second : n, "planner." + e->key, e->problem.message);
  }
  return o;
}

}  // namespace

ScenarioError::ScenarioError(std::string file, int line, std::string field, std::string problem)
    : std::runtime_error(describe(file, line, field, problem)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

Scenario parse_scenario(const std::string& text, const std::string& source,
                        const std::string& base_dir, bool require_agents) {
  return parse_scenario(text, source, FileAccess::unconfined(base_dir.empty() ? "." : base_dir),
                        require_agents);
}

static Scenario parse_document(const std::string& text, const std::string& source,
                               const FileAccess& files, bool require_agents) {
  YAML::Node root;
  try {
    strict_pass(text, source);
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    // DeepRecursion is one: the strict pass refuses deep nesting first, by
    // its own cap, but the syntax error of a line comes from here.
    throw ScenarioError(source, line_of(e.mark), "(document)", "YAML syntax error: " + e.msg);
  }
  Reader r(source, files);
  if (!root.IsMap())
    throw ScenarioError(source, 0, "(document)",
                        "expected a mapping with workspace, robot_models and agents");
  r.only_keys(root, {"workspace", "robot_models", "agents", "planner"}, "");
  Scenario sc;
  sc.source = source;
  sc.workspace = read_workspace(r, r.require(root, "workspace", ""));
  const YAML::Node models = r.require(root, "robot_models", "");
  if (!models.IsMap())
    r.fail(models, "robot_models", "expected a mapping from model name to model");
  for (const auto& kv : models) {
    const std::string name = r.key(kv.first, "robot_models");
    sc.robot_models[name] = read_model(r, name, kv.second);
  }
  const YAML::Node agents = require_agents ? r.require(root, "agents", "") : root["agents"];
  if (agents && (!agents.IsSequence() || (require_agents && agents.size() == 0)))
    r.fail(agents, "agents", "expected a non-empty list of agents");
  std::set<std::string> ids;
  for (size_t i = 0; agents && i < agents.size(); ++i) {
    Agent a = read_agent(r, agents[i], i, sc.robot_models);
    if (!ids.insert(a.id).second)
      r.fail(agents[i]["id"], Reader::index("agents", i) + ".id",
             "duplicate agent id " + shown(a.id));
    sc.agents.push_back(std::move(a));
  }
  sc.planner = read_planner(r, root["planner"]);
  return sc;
}

Scenario parse_scenario(const std::string& text, const std::string& source, const FileAccess& files,
                        bool require_agents) {
  try {
    return parse_document(text, source, files, require_agents);
  } catch (const ScenarioError&) {
    throw;
  } catch (const YAML::Exception& e) {
    // What the reader's own checks do not foresee is still an error in the
    // document, never another exception.
    throw ScenarioError(source, line_of(e.mark), "(document)", e.msg);
  } catch (const std::bad_alloc&) {
    throw ScenarioError(source, 0, "(document)", "out of memory while reading the document");
  } catch (const std::exception& e) {
    throw ScenarioError(source, 0, "(document)", e.what());
  }
}

namespace {

// A document from disk: a regular file of at most `max_bytes`.
std::string read_document(const std::string& path, size_t max_bytes) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw ScenarioError(path, 0, "(file)", "cannot open file: no such file");
  try {
    return read_regular_file(path, max_bytes);
  } catch (const std::runtime_error& e) {
    throw ScenarioError(path, 0, "(file)", e.what());
  }
}

std::string folder_of(const std::string& path) {
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  return dir.empty() ? "." : dir.string();
}

}  // namespace

// Whatever a loader meets on its way to the parser (a folder that cannot be
// made absolute, say) is a ScenarioError about the file too.
template <class F>
Scenario file_errors(const std::string& path, F&& load) {
  try {
    return load();
  } catch (const ScenarioError&) {
    throw;
  } catch (const std::exception& e) {
    throw ScenarioError(path, 0, "(file)", e.what());
  }
}

Scenario load_scenario(const std::string& path, const FileLimits& limits) {
  return file_errors(path, [&] {
    const std::string text = read_document(path, limits.max_scenario_bytes);
    return parse_scenario(text, path, FileAccess::unconfined(folder_of(path), limits));
  });
}

Scenario load_workspace(const std::string& path, const FileLimits& limits) {
  return file_errors(path, [&] {
    const std::string text = read_document(path, limits.max_scenario_bytes);
    return parse_scenario(text, path, FileAccess::unconfined(folder_of(path), limits), false);
  });
}

Scenario load_workspace_confined(const std::string& path,
                                 const std::vector<std::string>& extra_roots,
                                 const FileLimits& limits) {
  return file_errors(path, [&] {
    const std::string text =
        read_document(path, std::min(limits.max_scenario_bytes, kMaxDocumentBytes));
    return parse_scenario(text, path, FileAccess::confined(folder_of(path), extra_roots, limits),
                          false);
  });
}

}  // namespace mrmp::io
