#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>

#include "commands.h"
#include "daemon_link.h"
#include "mrmp/core/planner.h"
#include "mrmp/io/plan_json.h"
#include "mrmp/io/scenario_loader.h"

namespace mrmp::cli {

namespace {

struct PlanArgs {
  std::string scenario;
  std::string out;
  bool local = false;
  std::string seed;  // checked in run_plan: CLI11 would wrap -1 into a uint64
  std::optional<double> time_limit;
  std::string algorithm;
  double server_timeout = 5.0;
  bool progress = true;
};

void print_summary(const Scenario& sc, const Plan& plan) {
  std::printf("status: %s   algorithm: %s   objective: %s\n", to_string(plan.status),
              to_string(plan.algorithm), to_string(plan.objective));
  if (plan.error) {
  double owner_timeout = kDefaultOwnerTimeout;  // for a daemon that owns the workspace
    std::printf("error: %s: %s%s%s\n", plan.error->code.c_str(), plan.error->message.c_str(),
                plan.error->agent.empty() ? "" : "  agent: ", plan.error->agent.c_str());
  }
  std::printf("%-16s %-14s %-14s %10s %12s\n", "agent", "model", "kind", "vertices", "arrival [s]");
  for (const Agent& a : sc.agents) {
    const auto v = plan.stats.roadmap_vertices.find(a.id);
    double arrival = -1;
    for (const AgentPath& p : plan.agents) {
      if (p.id == a.id) arrival = p.arrival_time();
    }
    std::printf("%-16s %-14s %-14s %10ld ", a.id.c_str(), a.model.c_str(),
                to_string(sc.robot_models.at(a.model)->kind()),
                v == plan.stats.roadmap_vertices.end() ? 0L : v->second);
    if (arrival >= 0) {
      std::printf("%12.2f\n", arrival);
    } else {
      std::printf("%12s\n", "-");
    }
  }
  std::printf(
      "cost: %.3f   lower bound: %.3f   planning time: %.3f s   roadmap growths: %d   "
      "conflict-tree nodes: %ld%s\n",
      plan.cost, plan.lower_bound, plan.stats.planning_time_s, plan.stats.roadmap_growths,
      plan.stats.conflict_tree_nodes,
      plan.stats.reused ? "   (the daemon's plan memo: a repeat on unchanged roadmaps)" : "");
}

// Through the daemon: publish the workspace if needed, send the team with
// inline starts and goals, follow the status, collect the robots' plans.
int run_remote(const PlanArgs& args, const Scenario& sc, Plan* out) {
  check_dds_environment();
  const auto server_timeout =
      std::chrono::milliseconds(static_cast<long>(args.server_timeout * 1000));
  io::WorkspaceBundle bundle;
  try {
    bundle = io::read_bundle(args.scenario);
  } catch (const io::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  try {
    client::TeamClient team;
    std::string unknown;
    const int rc = ensure_workspace(
        team, bundle, server_timeout,
        std::chrono::milliseconds(static_cast<long>(args.owner_timeout * 1000)), &unknown);
    if (!unknown.empty()) {
      // No daemon reads the workspace's partition: the typed error, as a plan.
      *out = failed_plan(Status::kInvalidRequest, PlanError{"unknown_workspace", unknown, ""});
      out->algorithm = sc.planner.algorithm;
      out->objective = sc.planner.objective;
      out->time_step = sc.planner.time_step;
      return kExitOk;
    }
    if (rc != kExitOk) return rc;
    const std::string id = team.submit(msg::team_request_for(sc), server_timeout);
    spdlog::info("request {} sent", id);
    const bool bar = args.progress && isatty(STDERR_FILENO);
    auto on_status = [&](const msg::RequestStatus& st) {
      if (!bar) return;
      const double frac = std::min(1.0, st.elapsed_s / std::max(1e-9, sc.planner.time_limit));
      const int width = 30;
      const int filled = static_cast<int>(frac * width);
      std::fprintf(stderr, "\r[%.*s%*s] %-8s %6.1f s  CT nodes %-7ld roadmap %-7ld growths %-3d",
                   filled, "##############################", width - filled, "",
                   msg::to_string(st.state), st.elapsed_s, st.conflict_tree_nodes,
                   st.roadmap_vertices, st.roadmap_growths);
      if (st.final()) std::fprintf(stderr, "\n");
    };
    const auto wait_for =
        std::chrono::milliseconds(static_cast<long>((sc.planner.time_limit + 30.0) * 1000));
    auto status = team.wait(id, wait_for, on_status);
    if (!status) {
      std::cerr << "mrmp plan: no final status for request " << id << " within "
                << wait_for.count() / 1000 << " s\n";
      return kExitNoDaemon;
    }
    if (status->status == mrmp_msg_STATUS_BUSY) {
      std::cerr << "mrmp plan: the daemon is busy: " << status->message << "\n";
      return kExitBusy;
    }
    if (status->state == mrmp_msg_STATE_SOLVED) {
      auto plans = team.plans(*status, std::chrono::milliseconds(10000));
      if (plans.size() != status->robots.size()) {
        std::cerr << "mrmp plan: request " << id << " solved, but not every robot's plan arrived\n";
        return kExitNoDaemon;
      }
      *out = msg::assemble_plan(plans);
      out->stats.planning_time_s = status->elapsed_s;
      return kExitOk;
    }
    *out = failed_plan(msg::to_status(status->status).value_or(Status::kInternalError),
                       PlanError{status->error_code, status->message, status->agent});
    out->algorithm = sc.planner.algorithm;
    out->objective = sc.planner.objective;
    out->time_step = sc.planner.time_step;
    out->stats.planning_time_s = status->elapsed_s;
    return kExitOk;
  } catch (const std::exception& e) {
    std::cerr << "mrmp plan: " << e.what() << "\n";
    return kExitNoDaemon;
  }
}

int run_plan(const PlanArgs& args) {
  // The deadline covers loading too (issue 32): the planner gets what is left.
  const auto started = std::chrono::steady_clock::now();
  Scenario sc;
  try {
    sc = io::load_scenario(args.scenario);
  } catch (const io::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    spdlog::error("{}", e.what());
    return 2;
  }
  if (!args.seed.empty()) {
    // The same range as planner.seed in a scenario: a whole number in [0, 2^63 - 1].
    const std::string& v = args.seed;
    bool ok = v.size() <= 19 && v.find_first_not_of("0123456789") == std::string::npos;
    uint64_t seed = 0;
    if (ok) {
      seed = std::stoull(v);
      ok = seed <= static_cast<uint64_t>(std::numeric_limits<int64_t>::max());
    }
    if (!ok) {
      std::cerr << "mrmp plan: --seed: expected a whole number in [0, 9223372036854775807], got '"
                << v << "'\n";
      return 2;
    }
    sc.planner.seed = seed;
  }
  if (args.time_limit) sc.planner.time_limit = *args.time_limit;
  if (!args.algorithm.empty()) {
    bool known = false;
    for (Algorithm a : {Algorithm::kCbsMp, Algorithm::kCompositePrm, Algorithm::kDecoupledPrm}) {
      if (args.algorithm == to_string(a)) {
        sc.planner.algorithm = a;
        known = true;
      }
    }
    if (!known) {
      std::cerr << "mrmp plan: unknown algorithm '" << args.algorithm
                << "' (cbs-mp, composite-prm, decoupled-prm)\n";
      return 2;
    }
  }
  spdlog::info("planning {} agents with {} (seed {})", sc.agents.size(),
               to_string(sc.planner.algorithm), sc.planner.seed);
  Plan plan;
  if (args.local) {
    const double loading =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (loading >= sc.planner.time_limit) {
      plan = failed_plan(
          Status::kTimeout,
          PlanError{"timeout",
                    "loading the scenario took " + std::to_string(loading) +
                        " s of its time_limit of " + std::to_string(sc.planner.time_limit) + " s",
                    ""});
      plan.algorithm = sc.planner.algorithm;
      plan.objective = sc.planner.objective;
      plan.time_step = sc.planner.time_step;
    } else {
      sc.planner.time_limit -= loading;
      plan = plan_team(sc);
    }
  } else if (int rc = run_remote(args, sc, &plan); rc != kExitOk) {
    return rc;
  }
  print_summary(sc, plan);
  if (!args.out.empty()) {
    try {
      io::save_plan(plan, args.out);
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      return 2;
    }
  }
  if (plan.status == Status::kSolved) return 0;
  // The typed code and the agent at fault, as the daemon logs them.
  std::string what;
  if (plan.error) {
    what = " [" + plan.error->code + "]";
    if (!plan.error->agent.empty()) what += " (agent " + plan.error->agent + ")";
  }
  spdlog::error("planning {}{}: {}", to_string(plan.status), what,
                plan.error ? plan.error->message : "");
  return plan.status == Status::kInvalidRequest ? 2 : 1;
}

}  // namespace

void add_plan_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand("plan", "Plan a team from a scenario file");
  cmd->add_option("scenario", args->scenario, "scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out,-o", args->out, "write the plan JSON here");
  cmd->add_flag("--local", args->local, "plan in this process, without a daemon");
  cmd->add_option("--server-timeout", args->server_timeout,
                  "seconds to wait for a daemon (default 5)");
  cmd->add_flag("!--no-progress", args->progress, "no progress bar");
  cmd->add_option("--seed", args->seed, "override planner.seed");
  cmd->add_option("--algorithm", args->algorithm,
                  "override planner.algorithm: cbs-mp, composite-prm, decoupled-prm");
  cmd->add_option("--time-limit", args->time_limit, "override planner.time_limit (seconds)")
      ->check(CLI::PositiveNumber);
  cmd->callback([args, exit_code] { *exit_code = run_plan(*args); });
}
  cmd->add_option("--owner-timeout", args->owner_timeout,
                  "seconds to wait, once a daemon is up, for one that owns the workspace; "
                  "then unknown_workspace (default 3)")
      ->check(CLI::NonNegativeNumber);

}  // namespace mrmp::cli
