// Workspaces as the daemon takes them in: from its own files (confined to
// their folders) and from mrmp/workspace (checked, bounded, parsed from the
// shipped files in memory), and the DDS ones saved in the state dir so that
// a restarted daemon serves them again.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "mrmp/dds/topics.h"
#include "mrmp/core/scenario.h"
#include "mrmp/io/file_access.h"

namespace mrmp::server {

struct IntakeLimits {
  size_t max_workspace_bytes = 32u << 20;  // document and files of one sample
  io::FileLimits files;                    // each file, and mesh triangles
  std::vector<std::string> allow_paths;    // more folders a workspace file may name files under
};

struct IntakeError {
  std::string code;  // invalid_identifier, workspace_too_large, invalid_workspace
  std::string message;
};

// The bytes a raw sample carries, counted before it is copied.
size_t sample_bytes(const mrmp_msg_WorkspaceSpec& m);

// The workspace name and every robot model name of a loaded workspace are
// identifiers (they name files, roadmaps and DDS instances), and its numbers
// are in range after every transform (core/input_checks.h).
std::optional<IntakeError> check_identifiers(const Scenario& sc);

// Checks a workspace received over DDS and parses it with only the files
// shipped with it, in memory: the name is an identifier, the sample within
// the limits, every path relative and inside the bundle, the revision the
// content hash, the document the one it claims to be. Opens no file.
std::variant<Scenario, IntakeError> parse_workspace_sample(const msg::WorkspaceSpec& spec,
                                                           const IntakeLimits& limits);

// A workspace file of the daemon's (its config, --workspace): the files it
// names lie under its folder or the allowed ones. Throws io::ScenarioError.
Scenario load_workspace_file(const std::string& path, const IntakeLimits& limits);

// Saves a workspace received over DDS under <state_dir>/workspaces/<name>/
// (its document, files and revision), replacing the revision saved before;
// a crash leaves the old revision or the new one. Throws std::runtime_error.
void save_workspace(const std::filesystem::path& state_dir, const msg::WorkspaceSpec& spec);

// The workspaces saved by save_workspace, read back into samples (to go
// through parse_workspace_sample again). Unreadable ones are reported in
// *errors and skipped.
std::vector<msg::WorkspaceSpec> saved_workspaces(const std::filesystem::path& state_dir,
                                                 std::vector<std::string>* errors);

}  // namespace mrmp::server
