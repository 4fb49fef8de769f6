#include "mrmp/io/workspace_bundle.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "mrmp/core/hash.h"
#include "mrmp/io/scenario_loader.h"

namespace mrmp::io {

namespace {

void collect(const YAML::Node& n, std::set<std::string>* out) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      if ((key == "file" || key == "urdf") && kv.second.IsScalar()) {
        out->insert(kv.second.Scalar());
      } else {
        collect(kv.second, out);
      }
    }
  } else if (n.IsSequence()) {
    for (const auto& v : n) collect(v, out);
  }
}

std::string read_all(const std::string& path, const std::string& source, const std::string& field) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(source, 0, field, "cannot read file " + path);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

}  // namespace

std::vector<std::string> referenced_files(const std::string& document) {
  std::set<std::string> paths;
  try {
    collect(YAML::Load(document), &paths);
  } catch (const YAML::Exception&) {
    return {};  // the scenario parser reports syntax errors with their line
  }
  return {paths.begin(), paths.end()};
}

bool safe_relative_path(const std::string& path) {
  const std::filesystem::path p(path);
  if (path.empty() || p.is_absolute()) return false;
  for (const auto& part : p) {
    if (part == "..") return false;
  }
  return true;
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

WorkspaceBundle read_bundle(const std::string& path) {
  const Scenario sc = load_workspace(path);  // validates the document first
  WorkspaceBundle b;
  b.name = sc.workspace.name;
  b.document = read_all(path, path, "(file)");
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  for (const std::string& rel : referenced_files(b.document)) {
    if (!safe_relative_path(rel)) {
      throw ScenarioError(path, 0, rel,
                          "files sent to the daemon must be relative paths inside the "
                          "document's directory");
    }
    b.files.push_back(BundleFile{rel, read_all((dir / rel).string(), path, rel)});
  }
  b.revision = bundle_revision(b.document, b.files);
  return b;
}

}  // namespace mrmp::io
