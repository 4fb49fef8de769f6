#include "mrmp/store/export.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace mrmp::store {

namespace {

std::string hex16(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// Shortest text that reads back as the same double.
std::string number(double v) {
  char buf[32];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters other than tab and newline are not allowed in XML 1.0.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r')
          out += '?';
        else
          out += c;
    }
  }
  return out;
}

const char* validity(ElementState s) {
  return s == ElementState::kValid ? "valid" : "unknown";
}

}  // namespace

nlohmann::json to_json(const RoadmapSnapshot& s) {
  using nlohmann::json;
  json j;
  j["format"] = "mrmp.roadmap/1";
  const Pose& m = s.owner.mounting;
  j["owner"] = {
      {"workspace", s.owner.workspace},
      {"model", s.owner.model},
      {"agent_id", s.owner.agent_id},
      {"mounting",
       {{"xyz", {m.xyz.x(), m.xyz.y(), m.xyz.z()}}, {"rpy", {m.rpy.x(), m.rpy.y(), m.rpy.z()}}}}};
  // Hex strings: JSON readers commonly hold numbers as doubles.
  j["signature"] = {{"model", hex16(s.signatures.model)},
                    {"obstacles", hex16(s.signatures.obstacles)}};
  j["sampler"] = {{"seed", s.options.seed},
                  {"samples_drawn", s.samples_drawn},
                  {"neighbors", s.options.neighbors},
                  {"time_step", s.options.time_step}};
  j["dof"] = s.dof;
  j["created_unix_ms"] = s.created_unix_ms;
  j["updated_unix_ms"] = s.updated_unix_ms;
  j["stats"] = {{"vertices", s.vertices.size()},
                {"edges", s.edges.size()},
                {"components", count_components(s)}};
  json vertices = json::array();
  for (size_t i = 0; i < s.vertices.size(); ++i) {
    const SnapshotVertex& v = s.vertices[i];
    json q = json::array();
    for (Eigen::Index d = 0; d < v.q.size(); ++d) q.push_back(v.q[d]);
    vertices.push_back(
        {{"id", i}, {"q", std::move(q)}, {"valid", v.state == ElementState::kValid}});
  }
  j["vertices"] = std::move(vertices);
  json edges = json::array();
  for (const SnapshotEdge& e : s.edges)
    edges.push_back({{"from", e.from},
                     {"to", e.to},
                     {"steps", e.steps},
                     {"time", e.time},
                     {"valid", e.state == ElementState::kValid}});
  j["edges"] = std::move(edges);
  return j;
}

std::string to_graphml(const RoadmapSnapshot& s) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<graphml xmlns=\"http://graphml.graphdrawing.org/xmlns\" "
       "xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:schemaLocation=\"http://graphml.graphdrawing.org/xmlns "
       "http://graphml.graphdrawing.org/xmlns/1.0/graphml.xsd\">\n";
  const std::pair<const char*, const char*> graph_keys[] = {{"workspace", "string"},
                                                            {"model", "string"},
                                                            {"agent_id", "string"},
                                                            {"mounting", "string"},
                                                            {"seed", "long"},
                                                            {"samples_drawn", "long"},
                                                            {"neighbors", "int"},
                                                            {"time_step", "double"},
                                                            {"model_signature", "string"},
                                                            {"obstacles_signature", "string"}};
  for (const auto& [name, type] : graph_keys)
    o << "  <key id=\"g_" << name << "\" for=\"graph\" attr.name=\"" << name << "\" attr.type=\""
      << type << "\"/>\n";
  for (int d = 0; d < s.dof; ++d)
    o << "  <key id=\"q" << d << "\" for=\"node\" attr.name=\"q" << d
      << "\" attr.type=\"double\"/>\n";
  o << "  <key id=\"v_validity\" for=\"node\" attr.name=\"validity\" attr.type=\"string\"/>\n"
    << "  <key id=\"e_steps\" for=\"edge\" attr.name=\"steps\" attr.type=\"int\"/>\n"
    << "  <key id=\"e_time\" for=\"edge\" attr.name=\"time\" attr.type=\"double\"/>\n"
    << "  <key id=\"e_validity\" for=\"edge\" attr.name=\"validity\" attr.type=\"string\"/>\n";
  o << "  <graph id=\"roadmap\" edgedefault=\"undirected\">\n";
  const Pose& m = s.owner.mounting;
  const std::string mounting = number(m.xyz.x()) + " " + number(m.xyz.y()) + " " +
                               number(m.xyz.z()) + " " + number(m.rpy.x()) + " " +
                               number(m.rpy.y()) + " " + number(m.rpy.z());
  o << "    <data key=\"g_workspace\">" << xml_escape(s.owner.workspace) << "</data>\n"
    << "    <data key=\"g_model\">" << xml_escape(s.owner.model) << "</data>\n"
    << "    <data key=\"g_agent_id\">" << xml_escape(s.owner.agent_id) << "</data>\n"
    << "    <data key=\"g_mounting\">" << mounting << "</data>\n"
    << "    <data key=\"g_seed\">" << s.options.seed << "</data>\n"
    << "    <data key=\"g_samples_drawn\">" << s.samples_drawn << "</data>\n"
    << "    <data key=\"g_neighbors\">" << s.options.neighbors << "</data>\n"
    << "    <data key=\"g_time_step\">" << number(s.options.time_step) << "</data>\n"
    << "    <data key=\"g_model_signature\">" << hex16(s.signatures.model) << "</data>\n"
    << "    <data key=\"g_obstacles_signature\">" << hex16(s.signatures.obstacles) << "</data>\n";
  for (size_t i = 0; i < s.vertices.size(); ++i) {
    const SnapshotVertex& v = s.vertices[i];
    o << "    <node id=\"n" << i << "\">";
    for (Eigen::Index d = 0; d < v.q.size(); ++d)
      o << "<data key=\"q" << d << "\">" << number(v.q[d]) << "</data>";
    o << "<data key=\"v_validity\">" << validity(v.state) << "</data></node>\n";
  }
  for (size_t i = 0; i < s.edges.size(); ++i) {
    const SnapshotEdge& e = s.edges[i];
    o << "    <edge id=\"e" << i << "\" source=\"n" << e.from << "\" target=\"n" << e.to << "\">"
      << "<data key=\"e_steps\">" << e.steps << "</data>"
      << "<data key=\"e_time\">" << number(e.time) << "</data>"
      << "<data key=\"e_validity\">" << validity(e.state) << "</data></edge>\n";
  }
  o << "  </graph>\n</graphml>\n";
  return o.str();
}

}  // namespace mrmp::store
