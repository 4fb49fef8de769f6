// Reads scenario files (docs/formats.md "Scenario") into mrmp::Scenario.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "mrmp/core/scenario.h"
#include "mrmp/io/file_access.h"

namespace mrmp::io {

// A malformed scenario: names the file, the field (a path such as
// "agents[1].start") and the problem, with a line number where known.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, std::string field, std::string problem);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based, 0 when unknown
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string problem_;
};

// Loads and checks a scenario file; relative mesh and URDF paths resolve
// against the file's directory. The file must be a regular file of at most
// limits.max_scenario_bytes. Throws ScenarioError, and nothing else: no
// yaml-cpp exception escapes.
Scenario load_scenario(const std::string& path, const FileLimits& limits = {});

// Same, from text. `source` names it in messages; `base_dir` resolves files.
// With require_agents false, `agents` may be absent or empty (a workspace
// document: the daemon takes agents from requests).
Scenario parse_scenario(const std::string& text, const std::string& source,
                        const std::string& base_dir, bool require_agents = true);

// Same, with the files the document names read through `files` (see
// file_access.h: unconfined, confined to folders, or a bundle in memory).
Scenario parse_scenario(const std::string& text, const std::string& source, const FileAccess& files,
                        bool require_agents = true);

// A workspace document: a scenario whose agents are optional.
Scenario load_workspace(const std::string& path, const FileLimits& limits = {});

// The largest workspace or scenario document (the wire's bound).
constexpr size_t kMaxDocumentBytes = 1u << 20;

// A workspace file of the daemon's: the files it names must lie under its own
// folder or one of `extra_roots` (symbolic links resolved); the document
// itself at most kMaxDocumentBytes.
Scenario load_workspace_confined(const std::string& path,
                                 const std::vector<std::string>& extra_roots = {},
                                 const FileLimits& limits = {});

}  // namespace mrmp::io
