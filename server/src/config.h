// The daemon's configuration: from its config file (load_config), then its
// flags (main.cpp). server/README.md lists every field.
#pragma once

#include <string>
#include <vector>

#include "mrmp/core/team.h"
#include "workspace_intake.h"

namespace mrmp::server {

struct DaemonConfig {
  std::string server_id;                     // default: mrmpd-<hostname>-<pid>
  std::vector<std::string> workspace_files;  // YAML, the docs/formats.md schema
  // Roadmaps, plan memos, the workspaces received over DDS, the epoch; held
  // by one daemon at a time. Empty: default_state_dir() (state_dir.h).
  std::string state_dir;
  int workers = 2;
  int queue_capacity = 8;
  double batch_window_s = 0.5;   // auto mode: goals within this window are planned together
  double status_period_s = 1.0;  // server_status heartbeat
  double liveliness_lease_s = 2.0;
  double progress_period_s = 0.25;  // request_status while planning
  double status_retention_s = 300;  // final request statuses stay readable this long
  RequestLimits limits;
  IntakeLimits intake;       // workspace samples and the files workspaces name
  int max_workspaces = 32;   // past it a new workspace gets resource_limit
  int max_goals = 4096;      // robot goals held; past it a new robot's goal is dropped
  double goal_ttl_s = 3600;  // a robot goal not renewed for this long is forgotten
  // Answer a repeated request on unchanged roadmaps from the workspace's plan
  // memo (common/core/include/mrmp/core/plan_memo.h), kept in state_dir too.
  bool reuse_plans = true;
  // The workspaces this daemon owns: it reads their partitions only and
  // answers for them alone (sharding, idl/README.md "Partitions"). Empty:
  // every workspace, in the wildcard partition mrmp.ws.*.
  std::vector<std::string> owns;
};

// Checks and normalizes an owns list (config key `owns`, flag --owns): each
// name an identifier, at most 64, duplicates dropped; "*" alone means every
// workspace (the empty list). Throws std::runtime_error naming the problem.
std::vector<std::string> checked_owns(const std::vector<std::string>& names);

// Whether the daemon of `config` owns `workspace`.
bool owns(const DaemonConfig& config, const std::string& workspace);

// What mrmp/server_status shows as the daemon's `owns`: its list, or ["*"].
std::vector<std::string> owns_for_status(const DaemonConfig& config);

// Reads a daemon config file (YAML). Throws std::runtime_error naming the
// file, the field and the problem.
DaemonConfig load_config(const std::string& path);

// The config with an empty server_id and state_dir filled in with their
// defaults (mrmpd-<hostname>-<pid>, default_state_dir()).
DaemonConfig with_defaults(DaemonConfig c);

}  // namespace mrmp::server
