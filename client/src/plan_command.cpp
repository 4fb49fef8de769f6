#include <spdlog/spdlog.h>
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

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
  // Overrides of the scenario's planner options, through the option table:
  // seed as text (CLI11 would wrap -1 into a uint64), then --set KEY=VALUE.
  std::string seed;
  std::optional<double> time_limit;
  std::string algorithm;
  std::string mode;
  std::vector<std::string> set;
  double server_timeout = 5.0;
  double owner_timeout = kDefaultOwnerTimeout;  // for a daemon that owns the workspace
  bool progress = true;
};

void print_summary(const Scenario& sc, const Plan& plan) {
  std::printf("status: %s   algorithm: %s   objective: %s\n", to_string(plan.status),
              to_string(plan.algorithm), to_string(plan.objective));
  if (plan.error) {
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
      // The incumbent and its gap (anytime mode reports both as they improve).
      if (st.best_cost > 0) {
        const double gap = st.lower_bound > 0 ? st.best_cost / st.lower_bound - 1.0 : -1.0;
        if (gap >= 0) {
          std::fprintf(stderr, "  cost %.2f  gap %.1f %%", st.best_cost, 100.0 * gap);
        } else {
          std::fprintf(stderr, "  cost %.2f", st.best_cost);
        }
      }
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

// The flags' planner options over the scenario's, checked by the option table.
int apply_overrides(const PlanArgs& args, PlannerOptions* planner) {
  OptionValues values;
  if (!args.mode.empty()) values.emplace_back("mode", args.mode);
  if (!args.algorithm.empty()) values.emplace_back("algorithm", args.algorithm);
  if (!args.seed.empty()) values.emplace_back("seed", args.seed);
  if (args.time_limit) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, *args.time_limit);
    values.emplace_back("time_limit", std::string(buf, r.ptr));
  }
  for (const std::string& kv : args.set) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::cerr << "mrmp plan: --set: expected KEY=VALUE (a key below planner, e.g. "
                   "focal.suboptimality=1.2), got '"
                << kv << "'\n";
      return 2;
    }
    std::string key = kv.substr(0, eq);
    if (key.rfind("planner.", 0) == 0) key = key.substr(8);
    values.emplace_back(key, kv.substr(eq + 1));
  }
  if (auto e = apply_planner_options(values, planner)) {
    std::cerr << "mrmp plan: planner." << e->key << ": " << e->problem.message << "\n";
    spdlog::error("planner.{}: {}", e->key, e->problem.message);
    return 2;
  }
  return kExitOk;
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
  if (int rc = apply_overrides(args, &sc.planner); rc != kExitOk) return rc;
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
  cmd->add_option("--owner-timeout", args->owner_timeout,
                  "seconds to wait, once a daemon is up, for one that owns the workspace; "
                  "then unknown_workspace (default 3)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("!--no-progress", args->progress, "no progress bar");
  cmd->add_option("--seed", args->seed, "override planner.seed");
  cmd->add_option("--mode", args->mode, "override planner.mode: exact, focal");
  cmd->add_option("--algorithm", args->algorithm,
                  "override planner.algorithm: cbs-mp, composite-prm, decoupled-prm");
  cmd->add_option("--set", args->set,
                  "override a planner option: KEY=VALUE, a key below planner "
                  "(focal.suboptimality=1.2, roadmap.samples=400); repeatable");
  cmd->add_option("--time-limit", args->time_limit, "override planner.time_limit (seconds)")
      ->check(CLI::PositiveNumber);
  cmd->callback([args, exit_code] { *exit_code = run_plan(*args); });
}

}  // namespace mrmp::cli
