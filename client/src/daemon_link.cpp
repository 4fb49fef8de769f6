#include "daemon_link.h"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <iostream>

namespace mrmp::cli {

void check_dds_environment() {
  static bool warned = false;
  if (!warned && !std::getenv("CYCLONEDDS_URI")) {
    warned = true;
    std::cerr << "mrmp: warning: CYCLONEDDS_URI is not set; Cyclone's default config multicasts "
                 "on the first interface. Use deploy/cyclonedds-loopback.xml or -lan.xml.\n";
  }
}

msg::WorkspaceSpec to_spec(const io::WorkspaceBundle& bundle) {
  msg::WorkspaceSpec spec;
  spec.workspace = bundle.name;
  spec.revision = bundle.revision;
  spec.document = bundle.document;
  for (const io::BundleFile& f : bundle.files) spec.files.push_back({f.path, f.data});
  return spec;
}

int ensure_workspace(client::TeamClient& team, const io::WorkspaceBundle& bundle,
                     std::chrono::milliseconds timeout, std::chrono::milliseconds owner_timeout,
                     std::string* unknown) {
  if (!team.wait_for_server(timeout)) {
    std::cerr << "mrmp: no mrmpd answered on mrmp/server_status within " << timeout.count()
              << " ms (is the daemon running, with the same CYCLONEDDS_URI and domain?)\n";
    return kExitNoDaemon;
  }
  if (auto p = dds::partition_problem(bundle.name)) {
    std::cerr << "mrmp: invalid_identifier: workspace '" << bundle.name << "': " << *p << "\n";
    return kExitBadInput;
  }
  // Only the owner reads the workspace's partition (sharding, idl/README.md).
  auto server = team.wait_for_owner(bundle.name, owner_timeout);
  if (!server) {
    const std::string why = "no daemon owns workspace '" + bundle.name + "': none read partition " +
                            dds::workspace_partition(bundle.name) + " within " +
                            std::to_string(owner_timeout.count()) +
                            " ms (`mrmp status` shows which daemon owns what)";
    std::cerr << "mrmp: unknown_workspace: " << why << "\n";
    if (unknown) *unknown = why;
    return kExitBadInput;
  }
  for (const msg::WorkspaceInfo& w : server->workspaces) {
    if (w.name == bundle.name && w.revision == bundle.revision) return kExitOk;
  }
  spdlog::info("publishing workspace '{}' (revision {:x}) to {}", bundle.name, bundle.revision,
               server->server_id);
  if (auto err = team.apply_workspace(to_spec(bundle), timeout)) {
    std::cerr << "mrmp: workspace '" << bundle.name << "' was not accepted: " << *err << "\n";
    return err->rfind("invalid_workspace", 0) == 0 ? kExitBadInput : kExitNoDaemon;
  }
  return kExitOk;
}

}  // namespace mrmp::cli
