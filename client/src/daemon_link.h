// Shared pieces of the CLI commands that talk to mrmpd over DDS.
#pragma once

#include <string>

#include "mrmp/client/clients.h"
#include "mrmp/io/workspace_bundle.h"

namespace mrmp::cli {

// Exit codes of the mrmp CLI (README.md, "Exit codes").
enum ExitCode {
  kExitOk = 0,
  kExitNotSolved = 1,  // planning ended without a plan, or validation failed
  kExitBadInput = 2,   // bad scenario, options or request
  kExitNoDaemon = 3,   // no daemon answered, a wait timed out, or DDS failed
  kExitBusy = 4,       // the daemon's queue was full: retry later
};

// Warns once when CYCLONEDDS_URI is unset (Cyclone would multicast on eth0).
void check_dds_environment();

msg::WorkspaceSpec to_spec(const io::WorkspaceBundle& bundle);

// Makes sure a live daemon serves `bundle`'s revision, publishing it when the
// daemon lacks it. Returns an exit code (kExitOk on success) and prints why not.
int ensure_workspace(client::TeamClient& team, const io::WorkspaceBundle& bundle,
                     std::chrono::milliseconds timeout);

}  // namespace mrmp::cli
