#include "mrmp/io/scenario_writer.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace mrmp::io {

namespace {

// The shortest decimal that reads back as the same double (0.15, not
// 0.14999999999999999).
std::string num(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

template <class V>
void numbers(YAML::Emitter& out, const V& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < v.size(); ++i) out << num(v[i]);
  out << YAML::EndSeq;
}

void pose(YAML::Emitter& out, const Pose& p) {
  out << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "xyz" << YAML::Value;
  numbers(out, p.xyz);
  out << YAML::Key << "rpy" << YAML::Value;
  numbers(out, p.rpy);
  out << YAML::EndMap;
}

void shape(YAML::Emitter& out, const Shape& s) {
  out << YAML::Flow << YAML::BeginMap;
  switch (s.kind) {
    case ShapeKind::kBox:
      out << YAML::Key << "shape" << YAML::Value << "box" << YAML::Key << "size" << YAML::Value;
      numbers(out, s.size);
      break;
    case ShapeKind::kSphere:
      out << YAML::Key << "shape" << YAML::Value << "sphere" << YAML::Key << "radius" << YAML::Value
          << num(s.radius);
      break;
    case ShapeKind::kCylinder:
      out << YAML::Key << "shape" << YAML::Value << "cylinder" << YAML::Key << "radius"
          << YAML::Value << num(s.radius) << YAML::Key << "length" << YAML::Value << num(s.length);
      break;
    case ShapeKind::kMesh:
      out << YAML::Key << "shape" << YAML::Value << "mesh" << YAML::Key << "file" << YAML::Value
          << std::filesystem::absolute(s.mesh_file).lexically_normal().string() << YAML::Key
          << "scale" << YAML::Value;
      numbers(out, s.scale);
      break;
  }
  out << YAML::Key << "pose" << YAML::Value;
  pose(out, s.pose);
  out << YAML::EndMap;
}

void shapes(YAML::Emitter& out, const std::vector<Shape>& list) {
  out << YAML::BeginSeq;
  for (const Shape& s : list) shape(out, s);
  out << YAML::EndSeq;
}

void model(YAML::Emitter& out, const RobotModel& m) {
  // Shapes by frame: -1 is the robot frame (mobile kinds) or the fixed base
  // (serial chains), j >= 0 joint j's link.
  std::vector<std::vector<Shape>> by_frame(m.joints().size() + 1);
  for (const AttachedShape& s : m.shapes())
    by_frame[static_cast<size_t>(s.frame + 1)].push_back(s.shape);
  out << YAML::BeginMap;
  out << YAML::Key << "kind" << YAML::Value << to_string(m.kind());
  if (m.is_mobile() || !by_frame[0].empty()) {
    out << YAML::Key << "geometry" << YAML::Value;
    shapes(out, by_frame[0]);
  }
  if (m.is_mobile()) {
    out << YAML::Key << "max_velocity" << YAML::Value;
    numbers(out, m.max_velocity());
  } else {
    out << YAML::Key << "joints" << YAML::Value << YAML::BeginSeq;
    for (size_t i = 0; i < m.joints().size(); ++i) {
      const Joint& j = m.joints()[i];
      out << YAML::BeginMap;
      out << YAML::Key << "name" << YAML::Value << j.name;
      out << YAML::Key << "origin" << YAML::Value;
      pose(out, j.origin);
      out << YAML::Key << "axis" << YAML::Value;
      numbers(out, j.axis);
      out << YAML::Key << "limits" << YAML::Value << YAML::Flow << YAML::BeginSeq << num(j.lower)
          << num(j.upper) << YAML::EndSeq;
      out << YAML::Key << "max_velocity" << YAML::Value << num(j.max_velocity);
      if (!by_frame[i + 1].empty()) {
        out << YAML::Key << "link" << YAML::Value;
        shapes(out, by_frame[i + 1]);
      }
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  out << YAML::EndMap;
}

// The options that apply to the planner's mode (planner_option_values), in
// the option table's blocks: planner, then planner.focal, planner.roadmap and
// planner.experimental. Scalars are written as the table gives them, and
// booleans and numbers load back as such.
void planner(YAML::Emitter& out, const PlannerOptions& o) {
  const OptionValues values = planner_option_values(o);
  auto emit = [&](const std::string& text) {
    if (text == "true" || text == "false") {
      out << (text == "true");
    } else {
      out << text;
    }
  };
  out << YAML::BeginMap;
  for (const auto& [key, text] : values) {
    if (key.find('.') != std::string::npos) continue;
    out << YAML::Key << key << YAML::Value;
    emit(text);
  }
  for (const char* block : {"focal", "anytime", "roadmap", "experimental"}) {
    const std::string prefix = std::string(block) + ".";
    bool open = false;
    for (const auto& [key, text] : values) {
      if (key.rfind(prefix, 0) != 0) continue;
      if (!open) out << YAML::Key << block << YAML::Value << YAML::BeginMap;
      open = true;
      out << YAML::Key << key.substr(prefix.size()) << YAML::Value;
      emit(text);
    }
    if (open) out << YAML::EndMap;
  }
  out << YAML::EndMap;
}

}  // namespace

std::string scenario_to_yaml(const Scenario& sc) {
  YAML::Emitter out;
  out.SetBoolFormat(YAML::TrueFalseBool);
  out << YAML::BeginMap;
  out << YAML::Key << "workspace" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << sc.workspace.name;
  out << YAML::Key << "bounds" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "min" << YAML::Value;
  numbers(out, sc.workspace.bounds.min);
  out << YAML::Key << "max" << YAML::Value;
  numbers(out, sc.workspace.bounds.max);
  out << YAML::EndMap;
  out << YAML::Key << "obstacles" << YAML::Value;
  shapes(out, sc.workspace.obstacles);
  out << YAML::EndMap;
  out << YAML::Key << "robot_models" << YAML::Value << YAML::BeginMap;
  for (const auto& [name, m] : sc.robot_models) {
    out << YAML::Key << name << YAML::Value;
    model(out, *m);
  }
  out << YAML::EndMap;
  out << YAML::Key << "agents" << YAML::Value << YAML::BeginSeq;
  for (const Agent& a : sc.agents) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << a.id;
    out << YAML::Key << "model" << YAML::Value << a.model;
    const auto it = sc.robot_models.find(a.model);
    if (it != sc.robot_models.end() && !it->second->is_mobile()) {
      out << YAML::Key << "base" << YAML::Value;
      pose(out, a.base);
    }
    out << YAML::Key << "start" << YAML::Value;
    numbers(out, a.start);
    out << YAML::Key << "goal" << YAML::Value;
    numbers(out, a.goal);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "planner" << YAML::Value;
  planner(out, sc.planner);
  out << YAML::EndMap;
  if (!out.good()) {
    throw std::runtime_error("[mrmp::io::scenario_to_yaml] " + out.GetLastError());
  }
  return std::string(out.c_str()) + "\n";
}

void save_scenario(const Scenario& scenario, const std::string& path) {
  const std::string text = scenario_to_yaml(scenario);
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw std::runtime_error("[mrmp::io::save_scenario] cannot write " + path);
}

}  // namespace mrmp::io
