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

// Seconds `mrmp plan` and `mrmp workspace apply` wait, once a daemon is up,
// for one that owns the workspace (reads its partition).
constexpr double kDefaultOwnerTimeout = 3.0;

// Makes sure the live daemon that owns `bundle`'s workspace serves its
// revision, publishing it when that daemon lacks it. Waits `timeout` for any
// daemon (kExitNoDaemon without one), then `owner_timeout` for the owner:
// without one it prints unknown_workspace, puts the message in *unknown (when
// given) and returns kExitBadInput. Returns an exit code (kExitOk on success)
// and prints why not.
int ensure_workspace(client::TeamClient& team, const io::WorkspaceBundle& bundle,
                     std::chrono::milliseconds timeout, std::chrono::milliseconds owner_timeout,
                     std::string* unknown = nullptr);

}  // namespace mrmp::cli
