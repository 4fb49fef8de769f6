#include "workspace_intake.h"

#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "mrmp/core/identifier.h"
#include "mrmp/core/input_checks.h"
#include "mrmp/io/scenario_loader.h"
#include "mrmp/io/workspace_bundle.h"
#include "state_dir.h"

namespace mrmp::server {

namespace fs = std::filesystem;

namespace {

std::string hex(uint64_t v) {
  std::ostringstream s;
  s << std::hex << v;
  return s.str();
}

std::string read_all(const fs::path& p, size_t limit) {
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  if (ec) throw std::runtime_error("cannot read " + p.string() + ": " + ec.message());
  if (size > limit) throw std::runtime_error(p.string() + " is larger than the limit");
  std::ifstream in(p, std::ios::binary);
  std::ostringstream buf;
  buf << in.rdbuf();
  if (!in && !in.eof()) throw std::runtime_error("cannot read " + p.string());
  return buf.str();
}

constexpr const char* kDocument = "workspace.yaml";
constexpr const char* kRevision = "revision";
constexpr const char* kFiles = "files";

}  // namespace

size_t sample_bytes(const mrmp_msg_WorkspaceSpec& m) {
  size_t n = strnlen(m.document, sizeof(m.document));
  for (uint32_t i = 0; i < m.files._length; ++i) {
    const mrmp_msg_WorkspaceFile& f = m.files._buffer[i];
    n += strnlen(f.path, sizeof(f.path)) + f.data._length;
  }
  return n;
}

std::optional<IntakeError> check_identifiers(const Scenario& sc) {
  if (auto p = identifier_problem("workspace name", sc.workspace.name))
    return IntakeError{"invalid_identifier", *p};
  for (const auto& [name, model] : sc.robot_models) {
    if (auto p = identifier_problem("robot model", name))
      return IntakeError{"invalid_identifier", *p};
  }
  // Numbers in range after every transform, before the workspace's collision
  // world or a roadmap is built from it (NaN transforms crash FCL).
  if (auto e = check_workspace(sc.workspace)) return IntakeError{e->code, e->message};
  for (const auto& [name, model] : sc.robot_models) {
    if (!model) return IntakeError{"invalid_workspace", "robot model '" + name + "' is empty"};
    if (auto e = check_model(*model, name)) return IntakeError{e->code, e->message};
  }
  return std::nullopt;
}

std::variant<Scenario, IntakeError> parse_workspace_sample(const msg::WorkspaceSpec& spec,
                                                           const IntakeLimits& limits) {
  if (auto p = identifier_problem("workspace", spec.workspace))
    return IntakeError{"invalid_identifier", *p};
  std::vector<io::BundleFile> files;
  std::map<std::string, std::string> shipped;
  for (const msg::WorkspaceFile& f : spec.files) {
    if (!io::safe_relative_path(f.path)) {
      return IntakeError{"invalid_workspace",
                         "file path '" + f.path + "' is not a relative path inside the workspace"};
    }
    files.push_back(io::BundleFile{f.path, f.data});
  }
  const size_t bytes = io::bundle_bytes(spec.document, files);
  if (bytes > limits.max_workspace_bytes) {
    return IntakeError{"workspace_too_large", "the workspace sample carries " +
                                                  std::to_string(bytes) +
                                                  " bytes, over the daemon's limit of " +
                                                  std::to_string(limits.max_workspace_bytes)};
  }
  if (io::bundle_revision(spec.document, files) != spec.revision) {
    return IntakeError{"invalid_workspace",
                       "revision does not match the content hash of the document"};
  }
  for (io::BundleFile& f : files) shipped[f.path] = std::move(f.data);
  try {
    Scenario sc =
        io::parse_scenario(spec.document, "mrmp/workspace:" + spec.workspace,
                           io::FileAccess::bundle(std::move(shipped), limits.files), false);
    if (sc.workspace.name != spec.workspace) {
      return IntakeError{"invalid_workspace", "the document names workspace '" +
                                                  sc.workspace.name.substr(0, 64) +
                                                  "', the sample '" + spec.workspace + "'"};
    }
    if (auto e = check_identifiers(sc)) return *e;
    return sc;
  } catch (const io::ScenarioError& e) {
    return IntakeError{"invalid_workspace", e.what()};
  }
}

Scenario load_workspace_file(const std::string& path, const IntakeLimits& limits) {
  Scenario sc = io::load_workspace_confined(path, limits.allow_paths, limits.files);
  if (auto e = check_identifiers(sc)) throw io::ScenarioError(path, 0, "workspace", e->message);
  return sc;
}

void save_workspace(const fs::path& state_dir, const msg::WorkspaceSpec& spec) {
  const fs::path root = state_dir / "workspaces";
  const fs::path target = root / spec.workspace;
  const fs::path temp = root / ("." + spec.workspace + ".new");
  const fs::path old = root / ("." + spec.workspace + ".old");
  fs::create_directories(root);
  fs::remove_all(temp);
  fs::create_directories(temp / kFiles);
  for (const msg::WorkspaceFile& f : spec.files) {
    const fs::path p = temp / kFiles / fs::path(f.path).lexically_normal();
    fs::create_directories(p.parent_path());
    write_file_durably(p.string(), f.data);
  }
  write_file_durably((temp / kDocument).string(), spec.document);
  // The revision file last: a folder without one is incomplete.
  write_file_durably((temp / kRevision).string(), hex(spec.revision) + "\n");
  fs::remove_all(old);
  if (fs::exists(target)) fs::rename(target, old);
  fs::rename(temp, target);
  fs::remove_all(old);
}

std::vector<msg::WorkspaceSpec> saved_workspaces(const fs::path& state_dir,
                                                 std::vector<std::string>* errors) {
  std::vector<msg::WorkspaceSpec> out;
  const fs::path root = state_dir / "workspaces";
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return out;
  std::map<std::string, fs::path> dirs;  // name -> folder
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory()) continue;
    if (name.size() > 5 && name.front() == '.' && name.substr(name.size() - 4) == ".old") {
      // A crash between the two renames of save_workspace: the old revision.
      const std::string ws = name.substr(1, name.size() - 5);
      if (!fs::exists(root / ws)) dirs.emplace(ws, entry.path());
      continue;
    }
    if (!is_identifier(name)) continue;  // temporary folders and older layouts
    dirs[name] = entry.path();
  }
  for (const auto& [name, dir] : dirs) {
    try {
      msg::WorkspaceSpec spec;
      spec.workspace = name;
      const std::string rev = read_all(dir / kRevision, 64);
      spec.revision = std::stoull(rev, nullptr, 16);
      spec.document = read_all(dir / kDocument, io::kMaxDocumentBytes);
      const fs::path files = dir / kFiles;
      if (fs::is_directory(files)) {
        for (const auto& f : fs::recursive_directory_iterator(files)) {
          if (f.is_symlink() || !f.is_regular_file()) continue;
          spec.files.push_back(msg::WorkspaceFile{fs::relative(f.path(), files).generic_string(),
                                                  read_all(f.path(), 64u << 20)});
        }
      }
      out.push_back(std::move(spec));
    } catch (const std::exception& e) {
      if (errors) errors->push_back("saved workspace '" + name + "': " + e.what());
    }
  }
  return out;
}

}  // namespace mrmp::server
