// `mrmp bench warm`: the same request cold (no stored roadmaps), warm
// (roadmaps saved by the cold run, loaded back as a restarted daemon does,
// through the same RoadmapPersistence code, searched again) and warm with the
// plan memo (also loaded back: the repeat is answered without a search), side
// by side per seed. Prints the times, the ratios, growths and costs; every plan
// is validated.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "bench_commands.h"
#include "daemon_link.h"
#include "mrmp/core/plan_validator.h"
#include "mrmp/core/planner.h"
#include "mrmp/io/scenario_loader.h"
#include "mrmp/store/roadmap_persistence.h"

namespace mrmp::cli {

namespace {

struct WarmArgs {
  std::string scenario = "examples/crossing-16.yaml";
  int seeds = 3;
  std::optional<double> time_limit;
  std::string csv;
};

struct Run {
  double seconds = 0;
  Plan plan;
  bool valid = false;
};

Run plan_on(const Scenario& sc, RoadmapSet* set, bool reuse) {
  PlanContext ctx;
  ctx.roadmaps = set;
  ctx.reuse_plans = reuse;
  const auto t0 = std::chrono::steady_clock::now();
  Run r;
  r.plan = plan_team(sc, ctx);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.valid = r.plan.status == Status::kSolved && !validate_plan(sc, r.plan).violation;
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

int run_bench_warm(const WarmArgs& a) {
  Scenario sc;
  try {
    sc = io::load_scenario(a.scenario);
  } catch (const io::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  if (a.time_limit) sc.planner.time_limit = *a.time_limit;
  std::printf("mrmp bench warm: %s (%zu agents, %s), %d seeds\n", a.scenario.c_str(),
              sc.agents.size(), to_string(sc.planner.algorithm), a.seeds);
  std::printf("%5s | %9s %7s %9s %8s | %9s %7s %9s %8s %7s | %9s %9s %7s %s\n", "seed", "cold [s]",
              "growths", "cost", "vertices", "warm [s]", "growths", "cost", "vertices", "ratio",
              "memo [s]", "cost", "ratio", "valid");
  std::ofstream csv;
  if (!a.csv.empty()) {
    csv.open(a.csv);
    csv << "seed,cold_s,cold_growths,cold_cost,cold_status,warm_s,warm_growths,warm_cost,"
           "warm_status,ratio,memo_s,memo_cost,memo_status,memo_reused,memo_ratio\n";
  }
  std::vector<double> ratios, memo_ratios, cold_t, warm_t, memo_t;
  int invalid = 0;
  for (int seed = 1; seed <= a.seeds; ++seed) {
    sc.planner.seed = static_cast<uint64_t>(seed);
    const auto dir = std::filesystem::temp_directory_path() /
                     ("mrmp-bench-warm-" + std::to_string(getpid()) + "-" + std::to_string(seed));
    std::filesystem::remove_all(dir);
    Run cold, warm, memo;
    long cold_v = 0, warm_v = 0;
    {
      store::RoadmapPersistence store(dir);
      RoadmapSet set(sc.workspace);
      store.attach(&set);
      cold = plan_on(sc, &set, true);
      cold_v = set.total_vertices();
      store.write(store.collect(set));
    }
    {
      // A restart: a new store object and roadmap set over the same files;
      // the request is searched again on the loaded roadmaps.
      store::RoadmapPersistence store(dir);
      RoadmapSet set(sc.workspace);
      store.attach(&set);
      store.preload(sc, &set);
      warm = plan_on(sc, &set, false);
      warm_v = set.total_vertices();
    }
    {
      // Another restart, with the plan memo the cold run saved.
      store::RoadmapPersistence store(dir);
      RoadmapSet set(sc.workspace);
      store.attach(&set);
      store.preload(sc, &set);
      memo = plan_on(sc, &set, true);
    }
    std::filesystem::remove_all(dir);
    const double ratio = warm.seconds > 0 ? cold.seconds / warm.seconds : 0;
    const double memo_ratio = memo.seconds > 0 ? cold.seconds / memo.seconds : 0;
    const bool all = cold.valid && warm.valid && memo.valid;
    if (!all) ++invalid;
    if (all) {
      ratios.push_back(ratio);
      memo_ratios.push_back(memo_ratio);
      cold_t.push_back(cold.seconds);
      warm_t.push_back(warm.seconds);
      memo_t.push_back(memo.seconds);
    }
    std::printf(
        "%5d | %9.3f %7d %9.2f %8ld | %9.3f %7d %9.2f %8ld %6.1fx | %9.3f %9.2f %6.0fx %s%s\n",
        seed, cold.seconds, cold.plan.stats.roadmap_growths, cold.plan.cost, cold_v, warm.seconds,
        warm.plan.stats.roadmap_growths, warm.plan.cost, warm_v, ratio, memo.seconds,
        memo.plan.cost, memo_ratio, all ? "yes" : "NO",
        memo.plan.stats.reused ? "" : " (memo not used)");
    if (csv) {
      csv << seed << "," << cold.seconds << "," << cold.plan.stats.roadmap_growths << ","
          << cold.plan.cost << "," << to_string(cold.plan.status) << "," << warm.seconds << ","
          << warm.plan.stats.roadmap_growths << "," << warm.plan.cost << ","
          << to_string(warm.plan.status) << "," << ratio << "," << memo.seconds << ","
          << memo.plan.cost << "," << to_string(memo.plan.status) << ","
          << (memo.plan.stats.reused ? 1 : 0) << "," << memo_ratio << "\n";
    }
  }
  std::printf(
      "median cold %.3f s; warm (roadmaps loaded, searched again) %.3f s, ratio %.1fx; "
      "warm with the plan memo %.4f s, ratio %.0fx; over %zu seeds solved all three ways; "
      "%d seeds not solved or not valid\n",
      median(cold_t), median(warm_t), median(ratios), median(memo_t), median(memo_ratios),
      ratios.size(), invalid);
  return invalid == 0 ? kExitOk : kExitNotSolved;
}

}  // namespace

void add_bench_warm(CLI::App& bench, int* exit_code) {
  auto a = std::make_shared<WarmArgs>();
  auto* cmd =
      bench.add_subcommand("warm", "The same request on cold and on stored (warm) roadmaps");
  cmd->add_option("--scenario", a->scenario, "scenario file")->capture_default_str();
  cmd->add_option("--seeds", a->seeds, "seeds 1..N")->capture_default_str();
  cmd->add_option("--time-limit", a->time_limit, "override planner.time_limit");
  cmd->add_option("--csv", a->csv, "write the rows as CSV");
  cmd->callback([a, exit_code] { *exit_code = run_bench_warm(*a); });
}

}  // namespace mrmp::cli
