#include "mrmp/io/workspace_bundle.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "mrmp/core/hash.h"
#include "mrmp/io/file_access.h"
#include "mrmp/io/scenario_loader.h"
#include "mrmp/io/urdf_loader.h"

namespace mrmp::io {

namespace {

// Where a document names a file: the field path and the line.
struct Ref {
  std::string field;
  int line = 0;
};

// The scalars under `file:` and `urdf:` keys, each with where it is first
// named; URDFs also into *urdfs. Visits at most kMaxYamlNodes nodes
// (*budget), so that aliases nested in a document the loader has not checked
// cannot make it walk billions.
void collect(const YAML::Node& n, const std::string& path, std::map<std::string, Ref>* out,
             std::set<std::string>* urdfs, size_t* budget, int depth = 0) {
  if (depth > 64 || *budget == 0) return;  // the scenario parser reports what it makes of it
  --*budget;
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
      const std::string field = path.empty() ? key : path + "." + key;
      if ((key == "file" || key == "urdf") && kv.second.IsScalar()) {
        const int line = kv.second.Mark().line >= 0 ? kv.second.Mark().line + 1 : 0;
        out->emplace(kv.second.Scalar(), Ref{field, line});
        if (key == "urdf") urdfs->insert(kv.second.Scalar());
      } else {
        collect(kv.second, field, out, urdfs, budget, depth + 1);
      }
    }
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i)
      collect(n[i], path + "[" + std::to_string(i) + "]", out, urdfs, budget, depth + 1);
  }
}

void collect(const YAML::Node& n, std::map<std::string, Ref>* out, std::set<std::string>* urdfs) {
  size_t budget = kMaxYamlNodes;
  collect(n, "", out, urdfs, &budget);
}

// A file of the bundle: a regular file within its size cap, read with a bound.
std::string read_all(const std::string& path, const std::string& source, const Ref& ref,
                     size_t max_bytes) {
  try {
    return read_regular_file(path, max_bytes);
  } catch (const std::runtime_error& e) {
    throw ScenarioError(source, ref.line, ref.field, std::string("cannot read file: ") + e.what());
  }
}

}  // namespace

std::vector<std::string> referenced_files(const std::string& document) {
  std::map<std::string, Ref> refs;
  std::set<std::string> urdfs;
  try {
    collect(YAML::Load(document), &refs, &urdfs);
  } catch (const YAML::Exception&) {
    return {};  // the scenario parser reports syntax errors with their line
  }
  std::vector<std::string> out;
  for (const auto& r : refs) out.push_back(r.first);
  return out;
}

bool safe_relative_path(const std::string& path) {
  const std::filesystem::path p(path);
  if (path.empty() || p.is_absolute()) return false;
  for (const auto& part : p) {
    if (part == "..") return false;
  }
  return true;
}

size_t bundle_bytes(const std::string& document, const std::vector<BundleFile>& files) {
  size_t n = document.size();
  for (const BundleFile& f : files) n += f.path.size() + f.data.size();
  return n;
}

uint64_t bundle_revision(const std::string& document, std::vector<BundleFile> files) {
  std::sort(files.begin(), files.end(),
            [](const BundleFile& a, const BundleFile& b) { return a.path < b.path; });
  uint64_t h = kFnvBasis;
  auto mix = [&h](const std::string& s) {
    const unsigned char separator = 0xff;
    h = fnv1a(fnv1a(h, s.data(), s.size()), &separator, 1);
  };
  mix(document);
  for (const BundleFile& f : files) {
    mix(f.path);
    mix(f.data);
  }
  return h;
}

WorkspaceBundle read_bundle(const std::string& path, bool relative_only) {
  const Scenario sc = load_workspace(path);  // validates the document first
  WorkspaceBundle b;
  b.name = sc.workspace.name;
  const FileLimits limits;
  b.document = read_all(path, path, Ref{"(file)", 0}, limits.max_scenario_bytes);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::map<std::string, Ref> refs;
  std::set<std::string> urdfs;
  collect(YAML::Load(b.document), &refs, &urdfs);
  auto add = [&](const std::string& rel, const Ref& ref, const std::string& what) {
    if (relative_only && !safe_relative_path(rel)) {
      throw ScenarioError(path, ref.line, ref.field,
                          what +
                              "files sent to the daemon must be relative paths inside the "
                              "document's directory, not '" +
                              rel + "'" +
                              (rel.find("..") != std::string::npos ? " (it climbs out with ..)"
                                                                   : " (an absolute path)"));
    }
    const std::string key = std::filesystem::path(rel).lexically_normal().generic_string();
    for (const BundleFile& f : b.files) {
      if (f.path == key) return f.data;
    }
    b.files.push_back(
        BundleFile{key, read_all((dir / key).string(), path, ref, limits.max_file_bytes)});
    return b.files.back().data;
  };
  for (const auto& [rel, ref] : refs) {
    const std::string data = add(rel, ref, "");
    if (!urdfs.count(rel)) continue;
    // The meshes a URDF names travel with it, by their paths relative to the
    // document (a mesh name resolves against the URDF's folder).
    const std::filesystem::path urdf_dir = std::filesystem::path(rel).parent_path();
    for (std::string mesh : urdf_mesh_files(data)) {
      if (mesh.rfind("file://", 0) == 0) mesh = mesh.substr(7);
      if (relative_only &&
          (mesh.find("://") != std::string::npos || std::filesystem::path(mesh).is_absolute())) {
        throw ScenarioError(path, ref.line, ref.field,
                            "URDF mesh '" + mesh +
                                "' must be a path relative to the URDF file to be sent to the "
                                "daemon");
      }
      add((urdf_dir / mesh).lexically_normal().generic_string(), ref, "URDF mesh " + mesh + ": ");
    }
  }
  b.revision = bundle_revision(b.document, b.files);
  return b;
}

}  // namespace mrmp::io
