#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>

#include "commands.h"
#include "mrmp/core/plan_validator.h"
#include "mrmp/io/plan_json.h"
#include "mrmp/io/scenario_loader.h"

namespace mrmp::cli {

namespace {

struct ValidateArgs {
  std::string scenario;
  std::string plan;
  double sample_dt = 0.0;
};

int run_validate(const ValidateArgs& args) {
  Scenario sc;
  Plan plan;
  try {
    sc = io::load_scenario(args.scenario);
    plan = io::load_plan(args.plan);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    spdlog::error("{}", e.what());
    return 2;
  }
  ValidationOptions options;
  options.sample_dt = args.sample_dt;
  const ValidationReport report = validate_plan(sc, plan, options);
  if (report.violation) {
    const Violation& v = *report.violation;
    // Unusable options or input, or more work than the validator's cap: bad
    // input (exit 2), not a verdict on the plan.
    if (v.kind == "invalid_options" || v.kind == "invalid_scenario" ||
        v.kind == "too_many_samples") {
      std::cerr << "mrmp validate: " << v.kind << ": " << v.message << "\n";
      spdlog::error("{}: {}", v.kind, v.message);
      return 2;
    }
    std::printf("VIOLATION %s at t=%.4f agent=%s%s%s: %s\n", v.kind.c_str(), v.t, v.agent.c_str(),
                v.other.empty() ? "" : " other=", v.other.c_str(), v.message.c_str());
    return 1;
  }
  std::printf("OK: %zu agents, %ld samples, %ld robot-pair checks\n", plan.agents.size(),
              report.samples, report.pair_checks);
  return 0;
}

}  // namespace

void add_validate_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "validate", "Check a plan against its scenario, independently of the planner");
  cmd->add_option("scenario", args->scenario, "scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("plan", args->plan, "plan JSON file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--sample-dt", args->sample_dt,
                  "sampling interval in seconds (default: time_step / 10)");
  cmd->callback([args, exit_code] { *exit_code = run_validate(*args); });
}

}  // namespace mrmp::cli
