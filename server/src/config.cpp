// The daemon's config file (server/README.md lists every field).
#include "config.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "mrmp/core/identifier.h"
#include "state_dir.h"

namespace mrmp::server {

namespace fs = std::filesystem;

namespace {

template <class T>
T positive(const YAML::Node& v) {
  const T x = v.as<T>();
  if (!(x > 0)) throw std::runtime_error("must be positive");
  return x;
}

std::string default_server_id() {
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  return std::string("mrmpd-") + host + "-" + std::to_string(getpid());
}

// The fields of the service itself; false when `key` is none of them.
bool read_service_field(DaemonConfig& c, const std::string& key, const YAML::Node& v,
                        const fs::path& dir) {
  if (key == "server_id") {
    c.server_id = v.as<std::string>();
  } else if (key == "workspaces") {
    if (!v.IsSequence()) throw std::runtime_error("expected a list of files");
    for (const auto& f : v) {
      fs::path p = f.as<std::string>();
      c.workspace_files.push_back((p.is_absolute() ? p : dir / p).string());
    }
  } else if (key == "state_dir") {
    c.state_dir = v.as<std::string>();
  } else if (key == "workers") {
    c.workers = v.as<int>();
  } else if (key == "queue_capacity") {
    c.queue_capacity = v.as<int>();
  } else if (key == "batch_window") {
    c.batch_window_s = v.as<double>();
  } else if (key == "status_period") {
    c.status_period_s = v.as<double>();
  } else if (key == "liveliness_lease") {
    c.liveliness_lease_s = v.as<double>();
  } else if (key == "reuse_plans") {
    c.reuse_plans = v.as<bool>();
  } else if (key == "owns") {
    std::vector<std::string> names;
    if (v.IsScalar()) {
      names.push_back(v.as<std::string>());
    } else if (v.IsSequence()) {
      for (const auto& n : v) names.push_back(n.as<std::string>());
    } else {
      throw std::runtime_error("expected a list of workspace names, or \"*\"");
    }
    c.owns = checked_owns(names);
  } else {
    return false;
  }
  return true;
}

// The limits on requests and on what workspaces bring; false when `key` is
// none of them.
bool read_limit_field(DaemonConfig& c, const std::string& key, const YAML::Node& v,
                      const fs::path& dir) {
  if (key == "max_agents") {
    c.limits.max_agents = v.as<int>();
  } else if (key == "max_time_limit") {
    c.limits.max_time_limit = v.as<double>();
  } else if (key == "max_tree_memory") {
    c.limits.max_tree_memory_mb = v.as<double>();
    if (!(c.limits.max_tree_memory_mb > 0)) throw std::runtime_error("must be positive");
  } else if (key == "max_workspace_bytes") {
    c.intake.max_workspace_bytes = positive<size_t>(v);
  } else if (key == "max_file_bytes") {
    c.intake.files.max_file_bytes = positive<size_t>(v);
  } else if (key == "max_mesh_triangles") {
    c.intake.files.max_mesh_triangles = positive<size_t>(v);
  } else if (key == "max_document_triangles") {
    c.intake.files.max_document_triangles = positive<size_t>(v);
  } else if (key == "max_urdf_joints") {
    c.intake.files.max_urdf_joints = positive<size_t>(v);
  } else if (key == "max_urdf_links") {
    c.intake.files.max_urdf_links = positive<size_t>(v);
  } else if (key == "allow_paths") {
    if (!v.IsSequence()) throw std::runtime_error("expected a list of folders");
    for (const auto& f : v) {
      fs::path p = f.as<std::string>();
      c.intake.allow_paths.push_back((p.is_absolute() ? p : dir / p).string());
    }
  } else if (key == "max_workspaces") {
    c.max_workspaces = positive<int>(v);
  } else if (key == "max_goals") {
    c.max_goals = positive<int>(v);
  } else if (key == "goal_ttl") {
    c.goal_ttl_s = positive<double>(v);
  } else if (key == "max_roadmap_vertices") {
    c.limits.max_roadmap_vertices = positive<long>(v);
  } else if (key == "max_roadmap_samples") {
    c.limits.max_roadmap_samples = positive<int>(v);
  } else if (key == "max_growth_samples") {
    c.limits.max_growth_samples = positive<int>(v);
  } else if (key == "max_neighbors") {
    c.limits.max_neighbors = positive<int>(v);
  } else if (key == "max_conflict_tree_limit") {
    c.limits.max_conflict_tree_limit = positive<int>(v);
  } else if (key == "max_certify_limit") {
    c.limits.max_certify_limit = positive<int>(v);
  } else if (key == "max_improve_rounds") {
    c.limits.max_improve_rounds = positive<int>(v);
  } else {
    return false;
  }
  return true;
}

}  // namespace

DaemonConfig load_config(const std::string& path) {
  DaemonConfig c;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  if (!root.IsMap()) throw std::runtime_error(path + ": expected a mapping");
  const fs::path dir = fs::path(path).parent_path();
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    const YAML::Node& v = kv.second;
    auto where = [&] {
      return path + ":" + std::to_string(v.Mark().line + 1) + ": field '" + key + "': ";
    };
    try {
      if (!read_service_field(c, key, v, dir) && !read_limit_field(c, key, v, dir)) {
        throw std::runtime_error("unknown field");
      }
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(where() + e.what());
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(where() + e.what());
    }
  }
  return c;
}

std::vector<std::string> checked_owns(const std::vector<std::string>& names) {
  if (names.size() == 1 && names.front() == "*") return {};
  std::vector<std::string> out;
  for (const std::string& n : names) {
    if (auto p = identifier_problem("owned workspace", n)) {
      throw std::runtime_error(*p + (n == "*" ? " (\"*\" stands alone: every workspace)" : ""));
    }
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  }
  if (out.empty())
    throw std::runtime_error("an empty list owns nothing; \"*\" owns every workspace");
  if (out.size() > 64) throw std::runtime_error("at most 64 owned workspaces");
  return out;
}

bool owns(const DaemonConfig& config, const std::string& workspace) {
  return config.owns.empty() ||
         std::find(config.owns.begin(), config.owns.end(), workspace) != config.owns.end();
}

std::vector<std::string> owns_for_status(const DaemonConfig& config) {
  if (config.owns.empty()) return {"*"};
  return config.owns;
}

DaemonConfig with_defaults(DaemonConfig c) {
  if (c.server_id.empty()) c.server_id = default_server_id();
  if (c.state_dir.empty()) c.state_dir = default_state_dir();
  return c;
}

}  // namespace mrmp::server
