// A workspace document with the files it names (meshes, URDFs), as it travels
// to the daemon on mrmp/workspace, and its revision: a content hash, so that
// the same files give the same revision on every machine.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace mrmp::io {

struct BundleFile {
  std::string path;  // relative to the document, as the document names it
  std::string data;
};

struct WorkspaceBundle {
  std::string name;      // workspace.name
  std::string document;  // YAML text
  std::vector<BundleFile> files;
  uint64_t revision = 0;
};

// Reads a scenario or workspace file and every file it names, the meshes its
// URDFs name included (by their paths relative to the document). Throws
// ScenarioError (file, field, problem) when it cannot.
// With `relative_only` false, files outside the document's folder are read
// too (the daemon's own workspace files under allow_paths: their revision).
WorkspaceBundle read_bundle(const std::string& path, bool relative_only = true);

// The bytes a bundle carries (document, paths and files).
size_t bundle_bytes(const std::string& document, const std::vector<BundleFile>& files);

// FNV-1a 64 over the document and the files, sorted by path.
uint64_t bundle_revision(const std::string& document, std::vector<BundleFile> files);

// The relative paths a document names under `file:` and `urdf:` keys.
std::vector<std::string> referenced_files(const std::string& document);

// True if `path` is relative and stays inside its directory (no "..", not absolute).
bool safe_relative_path(const std::string& path);

}  // namespace mrmp::io
