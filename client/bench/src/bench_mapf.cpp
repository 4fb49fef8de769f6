// `mrmp bench mapf`: MovingAI MAPF instances (4-connected grid, waits, vertex
// and swap conflicts, sum of arrivals) with the CBS core of CBS-MP.
//
// Per instance (map, scen, K = the scen's first K rows) it prints a table row
// and, with --csv, a CSV row. A solution counts as solved only after the
// independent check (check_mapf_solution) accepts it and its cost matches.
// With --sweep, a map's sweep over increasing K stops after the first K at
// which fewer than half of its scens were solved, and the largest K with at
// least half solved is printed per map; at that last K, the scens left once
// fewer than half can be solved are not run. runtime_s is wall-clock time (the
// time limit is on it too); cpu_s is the process CPU time.
#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench_commands.h"
#include "mrmp/bench/grid_mapf.h"
#include "mrmp/bench/movingai.h"

namespace mrmp::cli {

namespace {

struct Options {
  std::vector<std::string> maps;
  std::vector<std::string> scens;
  std::vector<int> agents;
  double time_limit = 60;
  std::string csv;
  std::string paths;
  bool sweep = false;
  bool plain = false;
  bool no_dg = false;
  bool no_wdg = false;
  bool no_target = false;
  bool no_rectangle = false;
  double suboptimality = 1.0;
};

const char* outcome_name(CbsOutcome o) {
  switch (o) {
    case CbsOutcome::kSolved:
      return "solved";
    case CbsOutcome::kNoSolution:
      return "no_solution";
    case CbsOutcome::kNodeLimit:
      return "node_limit";
    case CbsOutcome::kStopped:
      return "timeout";
    case CbsOutcome::kMemoryLimit:
      return "memory_limit";
  }
  return "?";
}

std::string base_name(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

struct LoadedMap {
  std::string path;
  GridMap grid;
};

int run(const Options& opt) {
  if (opt.agents.empty() || opt.maps.empty() || opt.scens.empty()) {
    std::cerr << "mrmp bench mapf: --map, --scen and --agents are required\n";
    return 2;
  }
  for (int k : opt.agents) {
    if (k < 1) {
      std::cerr << "mrmp bench mapf: --agents must be positive, got " << k << "\n";
      return 2;
    }
  }
  if (!(opt.time_limit > 0)) {
    std::cerr << "mrmp bench mapf: --time-limit must be positive\n";
    return 2;
  }
  std::vector<LoadedMap> maps;
  // Per map: its scens, with rows.
  std::vector<std::vector<std::pair<std::string, std::vector<io::ScenRow>>>> scens_of;
  try {
    for (const std::string& m : opt.maps) maps.push_back({m, io::load_movingai_map(m)});
    scens_of.resize(maps.size());
    for (const std::string& s : opt.scens) {
      std::vector<io::ScenRow> rows = io::load_movingai_scen(s);
      if (rows.empty()) throw io::MovingAiError(s, 0, "no rows");
      // The map whose file name the scen names; with a single map, that map.
      size_t which = maps.size();
      for (size_t i = 0; i < maps.size(); ++i) {
        if (base_name(maps[i].path) == rows.front().map) which = i;
      }
      if (which == maps.size() && maps.size() == 1) which = 0;
      if (which == maps.size()) {
        throw io::MovingAiError(s, rows.front().line,
                                "names map '" + rows.front().map + "', not given with --map");
      }
      scens_of[which].emplace_back(s, std::move(rows));
    }
  } catch (const io::MovingAiError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  std::vector<int> ks = opt.agents;
  std::sort(ks.begin(), ks.end());
  ks.erase(std::unique(ks.begin(), ks.end()), ks.end());

  std::ofstream csv;
  if (!opt.csv.empty()) {
    csv.open(opt.csv);
    if (!csv) {
      std::cerr << "mrmp bench mapf: cannot write " << opt.csv << "\n";
      return 2;
    }
    csv << "map,scen,agents,solved,outcome,soc,lower_bound,runtime_s,cpu_s,ct_expanded,ct_"
           "generated,"
           "ll_expansions,ll_calls,ll_s,conflicts_s,mdds,cardinal_splits,semi_cardinal_splits,"
           "non_cardinal_splits,target_splits,rectangle_splits,pair_searches\n";
  }
  std::ofstream paths_out;
  if (!opt.paths.empty()) {
    paths_out.open(opt.paths);
    if (!paths_out) {
      std::cerr << "mrmp bench mapf: cannot write " << opt.paths << "\n";
      return 2;
    }
  }
  std::cout << std::left << std::setw(20) << "map" << std::setw(30) << "scen" << std::right
            << std::setw(5) << "K" << std::setw(8) << "solved" << std::setw(8) << "SOC"
            << std::setw(10) << "time_s" << std::setw(11) << "CT_exp" << std::setw(11) << "CT_gen"
            << std::setw(13) << "LL_exp"
            << "\n";
  GridMapfOptions gopt;
  gopt.time_limit_s = opt.time_limit;
  gopt.prioritize = !opt.plain;
  gopt.heuristic = !opt.plain;
  gopt.dependency = !opt.no_dg && !opt.plain;
  gopt.weighted = !opt.no_wdg;
  gopt.target = !opt.no_target && !opt.plain;
  gopt.rectangle = !opt.no_rectangle && !opt.plain;
  gopt.suboptimality = opt.suboptimality;
  bool invalid = false;
  std::vector<std::pair<std::string, int>> summary;  // map, largest K with >= half solved
  for (size_t mi = 0; mi < maps.size(); ++mi) {
    if (scens_of[mi].empty()) continue;
    const std::string map_name = base_name(maps[mi].path);
    int best_k = 0;
    for (int k : ks) {
      int solved = 0, ran = 0;
      const int total = static_cast<int>(scens_of[mi].size());
      for (const auto& [scen_path, rows] : scens_of[mi]) {
        // With --sweep, a K already below half solved needs no more runs.
        if (opt.sweep && 2 * (solved + total - ran) < total) break;
        MapfProblem problem;
        try {
          problem = io::mapf_problem(maps[mi].grid, rows, static_cast<size_t>(k), scen_path);
        } catch (const io::MovingAiError& e) {
          std::cerr << e.what() << "\n";
          return 2;
        }
        ++ran;
        const std::clock_t c0 = std::clock();
        const MapfResult r = solve_grid_mapf(problem, gopt);
        const double cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        bool ok = r.outcome == CbsOutcome::kSolved;
        std::string outcome = outcome_name(r.outcome);
        if (ok) {
          const auto violation = check_mapf_solution(problem, r.paths);
          if (violation || mapf_sum_of_costs(r.paths) != r.sum_of_costs) {
            std::cerr << "INVALID solution on " << scen_path << " K=" << k << ": "
                      << (violation ? *violation : std::string("cost mismatch")) << "\n";
            ok = false;
            invalid = true;
            outcome = "invalid";
          }
        }
        solved += ok ? 1 : 0;
        const long ll = r.stats.low_level_expansions;
        std::cout << std::left << std::setw(20) << map_name << std::setw(30) << base_name(scen_path)
                  << std::right << std::setw(5) << k << std::setw(8) << (ok ? "yes" : "no")
                  << std::setw(8) << (ok ? std::to_string(r.sum_of_costs) : std::string("-"))
                  << std::setw(10) << std::fixed << std::setprecision(3) << r.runtime_s
                  << std::setw(11) << r.expanded << std::setw(11) << r.generated << std::setw(13)
                  << ll << std::endl;
        if (csv) {
          csv << map_name << "," << base_name(scen_path) << "," << k << "," << (ok ? 1 : 0) << ","
              << outcome << "," << (ok ? std::to_string(r.sum_of_costs) : std::string()) << ","
              << r.lower_bound << "," << std::fixed << std::setprecision(4) << r.runtime_s << ","
              << cpu_s << "," << r.expanded << "," << r.generated << "," << ll << ","
              << r.stats.low_level_calls << "," << r.stats.low_level_s << "," << r.stats.conflicts_s
              << "," << r.stats.mdds_built << "," << r.stats.cardinal_splits << ","
              << r.stats.semi_cardinal_splits << "," << r.stats.non_cardinal_splits << ","
              << r.stats.target_splits << "," << r.stats.rectangle_splits << ","
              << r.stats.pair_searches << std::endl;
        }
        if (paths_out && ok) {
          const GridMap& g = maps[mi].grid;
          paths_out << "# " << map_name << " " << base_name(scen_path) << " K=" << k
                    << " SOC=" << r.sum_of_costs << "\n";
          for (size_t a = 0; a < r.paths.size(); ++a) {
            paths_out << "agent " << a << ":";
            for (int c : r.paths[a]) paths_out << " (" << c % g.width << "," << c / g.width << ")";
            paths_out << "\n";
          }
        }
      }
      if (2 * solved >= total) best_k = std::max(best_k, k);
      if (opt.sweep && 2 * solved < total) break;
    }
    summary.emplace_back(map_name, best_k);
  }
  std::cout << "\nlargest K with >= 50% solved within " << opt.time_limit << " s:\n";
  for (const auto& [m, k] : summary) std::cout << "  " << m << ": " << k << "\n";
  return invalid ? 1 : 0;
}

}  // namespace

void add_bench_mapf(CLI::App& bench, int* exit_code) {
  auto opt = std::make_shared<Options>();
  auto* cmd = bench.add_subcommand(
      "mapf", "MovingAI MAPF (4-connected grid) with the CBS core; prints a table, can write CSV");
  cmd->add_option("--map", opt->maps, "MovingAI .map file(s); a scen goes with the map it names")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--scen", opt->scens, "MovingAI .scen file(s)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--agents", opt->agents, "agent counts K (repeat or comma-separate)")
      ->required()
      ->delimiter(',');
  cmd->add_option("--time-limit", opt->time_limit, "seconds per instance")->capture_default_str();
  cmd->add_option("--csv", opt->csv, "write one CSV row per instance");
  cmd->add_option("--paths", opt->paths, "write the solved paths");
  cmd->add_flag("--sweep", opt->sweep,
                "per map, stop after the first K with fewer than half of the scens solved");
  cmd->add_flag("--plain", opt->plain,
                "plain CBS: split on the earliest conflict, no MDDs or heuristic");
  cmd->add_flag("--no-dg", opt->no_dg,
                "without the DG heuristic (pairs whose MDDs admit no conflict-free joint "
                "path); cardinal pairs only");
  cmd->add_flag("--no-wdg", opt->no_wdg,
                "DG instead of WDG: dependent pairs weigh 1, not their two-agent cost");
  cmd->add_flag("--no-target", opt->no_target, "without target reasoning");
  cmd->add_flag("--no-rectangle", opt->no_rectangle, "without rectangle reasoning");
  cmd->add_option("--suboptimality", opt->suboptimality,
                  "focal bound w >= 1 of the high level (1: optimal)")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  cmd->callback([opt, exit_code] { *exit_code = run(*opt); });
}

}  // namespace mrmp::cli
