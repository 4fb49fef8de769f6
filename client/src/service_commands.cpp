// mrmp status | watch | cancel | workspace apply | health: the daemon over DDS.
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <thread>

#include "commands.h"
#include "daemon_link.h"
#include "mrmp/io/scenario_loader.h"

namespace mrmp::cli {

namespace {

using std::chrono::milliseconds;

milliseconds ms(double seconds) {
  return milliseconds(static_cast<long>(seconds * 1000));
}

// Durations on the command line: "2", "2s" or "500ms".
const CLI::Validator& seconds_with_unit() {
  static const CLI::AsNumberWithUnit v(std::map<std::string, double>{{"s", 1.0}, {"ms", 0.001}},
                                       CLI::AsNumberWithUnit::CASE_SENSITIVE);
  return v;
}

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) {
  g_interrupted.store(true);
}

int run_status(double timeout) {
  check_dds_environment();
  client::TeamClient team;
  auto servers = team.servers(ms(timeout));
  if (servers.empty()) {
    std::cerr << "mrmp status: no live mrmpd within " << timeout << " s\n";
    return kExitNoDaemon;
  }
  // The other daemons of a sharded fleet are discovered within moments of the first.
  std::this_thread::sleep_for(milliseconds(500));
  if (auto all = team.servers(milliseconds(0)); all.size() > servers.size()) servers = all;
  for (const msg::ServerStatus& s : servers) {
    std::printf(
        "server %s  version %s  up %.0f s  workers %d (%d busy)  queue %d/%d  served %llu\n",
        s.server_id.c_str(), s.version.c_str(), s.uptime_s, s.workers, s.busy_workers,
        s.queue_depth, s.queue_capacity, static_cast<unsigned long long>(s.requests_served));
    // Which workspaces it answers for: their partitions are the ones it reads.
    std::string owns;
    for (const std::string& w : s.owns) owns += (owns.empty() ? "" : ", ") + w;
    std::printf("  owns %s\n", owns == "*"    ? "every workspace (*)"
                               : owns.empty() ? "(not reported: an mrmpd before sharding)"
                                              : owns.c_str());
    for (const msg::WorkspaceInfo& w : s.workspaces) {
      std::printf("  workspace %-24s revision %016llx  models:", w.name.c_str(),
                  static_cast<unsigned long long>(w.revision));
      for (const std::string& m : w.models) std::printf(" %s", m.c_str());
      std::printf("\n");
      if (w.roadmaps.empty()) std::printf("    (no roadmaps yet)\n");
      for (const msg::RoadmapInfo& r : w.roadmaps) {
        std::printf("    roadmap %-40s %8ld vertices %9ld edges %5d components\n", r.key.c_str(),
                    r.vertices, r.edges, r.components);
      }
    }
  }
  return kExitOk;
}

int run_health(double timeout, const std::string& server_id) {
  check_dds_environment();
  client::TeamClient team;
  auto server = server_id.empty() ? team.wait_for_server(ms(timeout))
                                  : team.wait_for_server(server_id, ms(timeout));
  if (!server) {
    std::cerr << "unhealthy: no live mrmpd"
              << (server_id.empty() ? std::string() : " with server id " + server_id) << " within "
              << timeout << " s\n";
    return kExitNoDaemon;
  }
  std::printf("healthy: %s up %.0f s, %zu workspaces\n", server->server_id.c_str(),
              server->uptime_s, server->workspaces.size());
  return kExitOk;
}

int run_watch(const std::string& robot, const std::string& workspace, double duration) {
  check_dds_environment();
  dds::Participant p;
  dds::Topic<mrmp_msg_RobotPlan> topic(p, dds::plan_qos());
  // The workspace's partition, or every workspace's.
  if (auto problem = workspace.empty() ? std::nullopt : dds::partition_problem(workspace)) {
    std::cerr << "mrmp watch: invalid_identifier: workspace '" << workspace << "': " << *problem
              << "\n";
    return kExitBadInput;
  }
  dds::Subscriber in(p, {workspace.empty() ? std::string(dds::kEveryWorkspacePartition)
                                           : dds::workspace_partition(workspace)});
  dds::Reader<mrmp_msg_RobotPlan> reader(in, topic, dds::plan_qos());
  dds::WaitSet ws(p);
  dds::ReadCondition cond(reader);
  ws.attach(cond, 1);
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  const auto end = std::chrono::steady_clock::now() + ms(duration > 0 ? duration : 1e9);
  while (!g_interrupted.load() && std::chrono::steady_clock::now() < end) {
    ws.wait(milliseconds(100));
    reader.take([&](const mrmp_msg_RobotPlan& m, const dds_sample_info_t&) {
      if (!robot.empty() && robot != m.robot) return;
      if (!workspace.empty() && workspace != m.workspace) return;
      const double arrival =
          m.waypoints._length ? m.waypoints._buffer[m.waypoints._length - 1].t : 0;
      std::printf(
          "%s/%s  request %s  revision %llu  %s  %u waypoints  arrival %.2f s  team cost %.3f\n",
          m.workspace, m.robot, m.request_id, static_cast<unsigned long long>(m.plan_revision),
          msg::to_string(m.status), m.waypoints._length, arrival, m.team_cost);
      std::fflush(stdout);
    });
  }
  return kExitOk;
}

int run_cancel(const std::string& id, double timeout) {
  check_dds_environment();
  client::TeamClient team;
  team.cancel(id);
  auto status = team.wait(id, ms(timeout));
  if (!status) {
    std::cerr << "mrmp cancel: sent; no final status for " << id << " within " << timeout << " s\n";
    return kExitNoDaemon;
  }
  std::printf("%s: %s (%s)\n", id.c_str(), msg::to_string(status->state),
              msg::to_string(status->status));
  return status->state == mrmp_msg_STATE_CANCELLED ? kExitOk : kExitNotSolved;
}

int run_apply(const std::string& file, double timeout, double owner_timeout) {
  check_dds_environment();
  io::WorkspaceBundle bundle;
  try {
    bundle = io::read_bundle(file);
  } catch (const io::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  client::TeamClient team;
  if (int rc = ensure_workspace(team, bundle, ms(timeout), ms(owner_timeout)); rc != kExitOk)
    return rc;
  std::printf("workspace %s revision %016llx served\n", bundle.name.c_str(),
              static_cast<unsigned long long>(bundle.revision));
  return kExitOk;
}

}  // namespace

void add_service_commands(CLI::App& app, int* exit_code) {
  auto timeout = std::make_shared<double>(2.0);
  auto* status = app.add_subcommand("status", "Show live daemons, workspaces and roadmap sizes");
  status->add_option("--timeout", *timeout, "time to wait for a daemon (2, 2s, 500ms)")
      ->transform(seconds_with_unit())
      ->capture_default_str();
  status->callback([=] { *exit_code = run_status(*timeout); });

  auto* health = app.add_subcommand("health", "Exit 0 only if a live daemon answers");
  health->add_option("--timeout", *timeout, "time to wait (2, 2s, 500ms)")
      ->transform(seconds_with_unit())
      ->capture_default_str();
  auto health_id = std::make_shared<std::string>();
  health->add_option("--server-id", *health_id,
                     "only this daemon (its --server-id), not any daemon on the domain; "
                     "what a container's HEALTHCHECK asks");
  health->callback([=] { *exit_code = run_health(*timeout, *health_id); });

  auto robot = std::make_shared<std::string>();
  auto workspace = std::make_shared<std::string>();
  auto duration = std::make_shared<double>(0.0);
  auto* watch = app.add_subcommand("watch", "Stream plans as the daemon publishes them");
  watch->add_option("--robot", *robot, "only this robot");
  watch->add_option("--workspace", *workspace, "only this workspace");
  watch->add_option("--duration", *duration, "stop after this many seconds (default: Ctrl-C)");
  watch->callback([=] { *exit_code = run_watch(*robot, *workspace, *duration); });

  auto id = std::make_shared<std::string>();
  auto cancel_timeout = std::make_shared<double>(5.0);
  auto* cancel = app.add_subcommand("cancel", "Cancel a queued or running request");
  cancel->add_option("id", *id, "request id")->required();
  cancel->add_option("--timeout", *cancel_timeout, "time to wait for the final status")
      ->transform(seconds_with_unit())
      ->capture_default_str();
  cancel->callback([=] { *exit_code = run_cancel(*id, *cancel_timeout); });

  auto file = std::make_shared<std::string>();
  auto apply_timeout = std::make_shared<double>(10.0);
  auto* ws = app.add_subcommand("workspace", "Manage the daemon's workspaces");
  ws->require_subcommand(1);
  auto* apply = ws->add_subcommand("apply", "Publish a workspace file (and the files it names)");
  apply->add_option("file", *file, "workspace or scenario YAML")
      ->required()
      ->check(CLI::ExistingFile);
  apply->add_option("--timeout", *apply_timeout, "time to wait (10, 10s)")
      ->transform(seconds_with_unit())
      ->capture_default_str();
  auto owner_timeout = std::make_shared<double>(kDefaultOwnerTimeout);
  apply
      ->add_option("--owner-timeout", *owner_timeout,
                   "time to wait, once a daemon is up, for one that owns the workspace; then "
                   "unknown_workspace (3, 3s)")
      ->transform(seconds_with_unit())
      ->capture_default_str();
  apply->callback([=] { *exit_code = run_apply(*file, *apply_timeout, *owner_timeout); });
}

}  // namespace mrmp::cli
