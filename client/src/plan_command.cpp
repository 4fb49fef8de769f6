#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <optional>

#include "commands.h"
#include "mrmp/core/planner.h"
#include "mrmp/io/plan_json.h"
#include "mrmp/io/scenario_loader.h"

namespace mrmp::cli {

namespace {

struct PlanArgs {
  std::string scenario;
  std::string out;
  bool local = false;
  std::optional<uint64_t> seed;
  std::optional<double> time_limit;
  std::string algorithm;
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
      "conflict-tree nodes: %ld\n",
      plan.cost, plan.lower_bound, plan.stats.planning_time_s, plan.stats.roadmap_growths,
      plan.stats.conflict_tree_nodes);
}

int run_plan(const PlanArgs& args) {
  if (!args.local) {
    std::cerr << "mrmp plan: only in-process planning (--local) is available in this build; the "
                 "mrmpd transport is not built yet\n";
    return 2;
  }
  Scenario sc;
  try {
    sc = io::load_scenario(args.scenario);
  } catch (const io::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    spdlog::error("{}", e.what());
    return 2;
  }
  if (args.seed) sc.planner.seed = *args.seed;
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
  const Plan plan = plan_team(sc);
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
  spdlog::error("planning {}: {}", to_string(plan.status), plan.error ? plan.error->message : "");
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
  cmd->add_option("--seed", args->seed, "override planner.seed");
  cmd->add_option("--algorithm", args->algorithm,
                  "override planner.algorithm: cbs-mp, composite-prm, decoupled-prm");
  cmd->add_option("--time-limit", args->time_limit, "override planner.time_limit (seconds)")
      ->check(CLI::PositiveNumber);
  cmd->callback([args, exit_code] { *exit_code = run_plan(*args); });
}

}  // namespace mrmp::cli
