// mrmpd [--config FILE] [--workspace FILE]... [--state-dir DIR] [--owns NAME[,NAME...]]
// DDS settings come from CYCLONEDDS_URI (deploy/cyclonedds-*.xml).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <iostream>

#include "daemon.h"
#include "mrmp/io/scenario_loader.h"
#include "state_dir.h"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) {
  g_stop.store(true);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mrmpd: the mrmp multi-robot motion planning daemon (Cyclone DDS)"};
  std::string config_file, log_level = "info";
  std::vector<std::string> workspaces;
  mrmp::server::DaemonConfig flags;
  int workers = -1, queue = -1, max_agents = -1;
  double batch_window = -1, max_tree_memory = -1;
  app.add_option("--config", config_file, "daemon config (YAML)")->check(CLI::ExistingFile);
  app.add_option("--workspace", workspaces,
                 "workspace file (YAML, the scenario schema); repeatable")
      ->check(CLI::ExistingFile);
  app.add_option("--state-dir", flags.state_dir,
                 "state (roadmaps, plan memos, workspaces received over DDS, epoch); default "
                 "$STATE_DIRECTORY, /var/lib/mrmp as root, else $XDG_STATE_HOME/mrmp");
  app.add_option("--server-id", flags.server_id, "id on mrmp/server_status");
  app.add_option("--workers", workers, "planner worker threads (default 2)");
  app.add_option("--queue", queue, "request queue capacity; past it requests get busy (default 8)");
  app.add_option("--max-agents", max_agents, "largest team a request may have (default 128)");
  app.add_option("--max-tree-memory", max_tree_memory,
                 "MiB one request's conflict trees may hold; past it: memory_limit (default 2048)");
  bool no_plan_reuse = false;
  app.add_flag("--no-plan-reuse", no_plan_reuse,
               "search every request again, even a repeat on unchanged roadmaps");
  app.add_option("--batch-window", batch_window, "auto mode batching window in seconds (0.5)");
  std::vector<std::string> owned;
  app.add_option("--owns", owned,
                 "the workspaces this daemon owns (sharding): NAME[,NAME...], or '*' for every "
                 "workspace (the default)")
      ->delimiter(',');
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ [mrmpd] %v");
  try {
    mrmp::server::DaemonConfig config;
    if (!config_file.empty()) config = mrmp::server::load_config(config_file);
    for (const auto& w : workspaces) config.workspace_files.push_back(w);
    if (!flags.state_dir.empty()) config.state_dir = flags.state_dir;
    if (!flags.server_id.empty()) config.server_id = flags.server_id;
    if (workers > 0) config.workers = workers;
    if (queue >= 0) config.queue_capacity = queue;
    if (max_agents > 0) config.limits.max_agents = max_agents;
    if (batch_window >= 0) config.batch_window_s = batch_window;
    if (max_tree_memory > 0) config.limits.max_tree_memory_mb = max_tree_memory;
    if (no_plan_reuse) config.reuse_plans = false;
    if (!owned.empty()) config.owns = mrmp::server::checked_owns(owned);
    const char* uri = std::getenv("CYCLONEDDS_URI");
    if (uri && std::string(uri).find("secure") == std::string::npos &&
        std::string(uri).find("loopback") == std::string::npos) {
      spdlog::warn(
          "CYCLONEDDS_URI has no security profile: any participant on the domain may write "
          "every topic; fleets add deploy/cyclonedds-secure.xml (deploy/security/README.md)");
    }
    if (!uri) {
      spdlog::warn(
          "CYCLONEDDS_URI is not set: Cyclone's default config multicasts on the "
          "first interface; use deploy/cyclonedds-loopback.xml or -lan.xml");
    }
    mrmp::server::Daemon daemon(config);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGINT, on_signal);
    // A snapshot over RLIMIT_FSIZE fails with EFBIG (logged) instead of killing the daemon.
    std::signal(SIGXFSZ, SIG_IGN);
    daemon.run(g_stop);
  } catch (const mrmp::server::StateDirBusy& e) {
    spdlog::error("{}", e.what());
    return 3;
  } catch (const mrmp::io::ScenarioError& e) {
    spdlog::error("bad workspace: {}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
