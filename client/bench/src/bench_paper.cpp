// `mrmp bench paper --scenario 1|2|3|4`: the experiments of the CBS-MP paper.
//
// Scenarios I-III: each team size, algorithm and seed is one plan_team()
// request, exactly as `mrmp plan --local` makes it. Scenario IV: CBS-MP and
// DecoupledPRM query the same roadmaps (one Team per seed, grown to each size
// in turn, never grown by a query). Every solved plan goes through the
// independent validator at a tenth of the time step; a plan that fails it
// counts as unsolved. Writes runs.csv, summary.csv, results.md, one OMPL
// benchmark log per size (ompl/*.log, for ompl_benchmark_statistics.py and
// Planner Arena) and, with --plots, PNGs drawn by tests/bench/plot_paper.py.
#include <ompl/base/PlannerStatus.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench_commands.h"
#include "mrmp/bench/paper_scenarios.h"
#include "mrmp/core/cbs_mp.h"
#include "mrmp/core/decoupled_prm.h"
#include "mrmp/core/plan_validator.h"
#include "mrmp/core/planner.h"
#include "mrmp/core/team.h"
#include "mrmp/io/plan_json.h"
#include "mrmp/io/scenario_writer.h"

namespace mrmp::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU seconds of this process: on a shared machine the fair measure next to
// wall time (the planners' deadlines are wall time).
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct PaperArgs {
  int scenario = 0;
  std::vector<int> sizes;
  int seeds = 5;
  int first_seed = 1;
  double time_limit = 120.0;
  std::vector<std::string> algorithms{"cbs-mp", "decoupled-prm", "composite-prm"};
  std::string out = "bench-paper";
  bool plots = false;
  std::string plot_script;
  std::string layout = "density";
  int team = 8;                  // Scenario IV: the Scenario I team
  int fixed_ct_limit = 1 << 20;  // Scenario IV: conflict-tree limit of the fixed-roadmap query
  // CBS-MP's planner.mode; empty: focal with --suboptimality above 1, else exact.
  std::string mode;
  double suboptimality = 1.0;            // the paper's CBS: plain best-first
  double low_level_suboptimality = 1.0;  // CBS-MP's low level: exact A* (ECBS above 1)
  int improve_rounds = PlannerOptions{}.improve_rounds;  // CBS-MP focal mode's improvement phase
  int split_interval = PlannerOptions{}.split_interval;  // CBS-MP focal mode's split
  bool lazy_edges = false;                               // Lazy PRM roadmaps (scenarios I-III)
  int threads = 1;                                       // CBS-MP: planner.threads
  int portfolio = 1;                                     // CBS-MP: planner.portfolio
  bool allow_wait = false;  // the paper's rule is no waits (planner.allow_wait)
  bool save_plans = false;  // every solved run's scenario and plan under out/plans
  bool no_skip = false;
};

// One planning request and what became of it.
struct Run {
  int size = 0;  // team size (I-III) or roadmap samples (IV)
  int robots = 0;
  std::string algorithm;
  uint64_t seed = 0;
  std::string status;     // mrmp status, or "skipped"
  std::string error;      // error code when not solved
  bool solved = false;    // status solved
  int validated = -1;     // -1 not checked (not solved), 0 rejected, 1 passed
  std::string violation;  // the validator's message when rejected
  double time_s = 0;      // the planner's own planning_time_s (IV: the query)
  double wall_s = 0;      // measured around the call
  double cpu_s = 0;       // CPU time of the call
  double cost = 0, lower_bound = 0;
  long ct_nodes = 0;
  int growths = 0;
  double vertices_mean = 0;  // per agent roadmap
  long vertices_total = 0;   // over distinct roadmaps
  long samples = 0;          // Scenario IV: samples drawn per roadmap
  double low_level_s = 0, conflict_s = 0, growth_s = 0, improve_s = 0;
  double validate_s = 0;
  int portfolio_member = -1;  // CBS-MP with --portfolio > 1: whose plan it is
  double first_plan_s = -1;   // CBS-MP anytime mode: seconds to the first plan
  bool late = false;          // solved, but after the time limit: counted as a timeout
  bool success() const { return solved && validated == 1 && !late; }
};

std::string paper_name(const std::string& algorithm) {
  if (algorithm == "cbs-mp") return "CBS-MP";
  if (algorithm == "decoupled-prm") return "DecoupledPRM";
  if (algorithm == "composite-prm") return "CompositePRM";
  return algorithm;
}

std::string roman(int scenario) {
  static const char* names[] = {"", "I", "II", "III", "IV"};
  return scenario >= 1 && scenario <= 4 ? names[scenario] : "?";
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string fmt(double x, int precision = 3) {
  if (std::isnan(x)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, x);
  return buf;
}

std::string csv_num(double x) {
  if (std::isnan(x)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

std::string hostname() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "UNKNOWN";
  return buf;
}

std::string cpu_info() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model;
  int cores = 0;
  while (std::getline(in, line)) {
    if (line.rfind("processor", 0) == 0) ++cores;
    if (model.empty() && line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 1);
      model.erase(0, model.find_first_not_of(' '));
    }
  }
  return (model.empty() ? std::string("unknown CPU") : model) + ", " + std::to_string(cores) +
         " logical CPUs";
}

// The OMPL status for an mrmp outcome (ompl::base::PlannerStatus::StatusType).
int ompl_status(const Run& r) {
  using S = ompl::base::PlannerStatus;
  if (r.success()) return S::EXACT_SOLUTION;
  if (r.late) return S::TIMEOUT;
  if (r.status == "solved") return S::APPROXIMATE_SOLUTION;  // a plan the validator rejected
  if (r.status == "timeout") return S::TIMEOUT;
  if (r.status == "invalid_request") return S::INVALID_START;
  if (r.status == "internal_error") return S::CRASH;
  return S::ABORT;  // infeasible, cancelled
}

void fill_stats(Run& r, const Plan& plan, const Scenario& sc) {
  r.status = to_string(plan.status);
  r.solved = plan.status == Status::kSolved;
  if (plan.error) r.error = plan.error->code;
  r.time_s = plan.stats.planning_time_s;
  r.cost = r.solved ? plan.cost : std::nan("");
  r.lower_bound = r.solved ? plan.lower_bound : std::nan("");
  r.ct_nodes = plan.stats.conflict_tree_nodes;
  r.growths = plan.stats.roadmap_growths;
  r.low_level_s = plan.stats.low_level_s;
  r.conflict_s = plan.stats.conflict_detection_s;
  r.growth_s = plan.stats.roadmap_growth_s;
  r.improve_s = plan.stats.improve_s;
  r.portfolio_member = plan.stats.portfolio_member;
  r.first_plan_s = plan.stats.first_plan_s;
  double sum = 0;
  for (const auto& [id, v] : plan.stats.roadmap_vertices) sum += static_cast<double>(v);
  r.vertices_mean = plan.stats.roadmap_vertices.empty()
                        ? std::nan("")
                        : sum / static_cast<double>(plan.stats.roadmap_vertices.size());
  (void)sc;
}

void validate(Run& r, const Scenario& sc, const Plan& plan, const fs::path& out) {
  if (!r.solved) return;
  const auto t0 = Clock::now();
  ValidationOptions vo;
  vo.sample_dt = sc.planner.time_step / 10.0;
  try {
    const ValidationReport report = validate_plan(sc, plan, vo);
    r.validated = report.violation ? 0 : 1;
    if (report.violation) r.violation = report.violation->message;
  } catch (const std::exception& e) {
    r.validated = 0;
    r.violation = std::string("validator refused the scenario: ") + e.what();
  }
  r.validate_s = seconds_since(t0);
  if (r.validated == 0) {
    // Keep the evidence.
    const fs::path file = out / ("rejected-" + r.algorithm + "-" + std::to_string(r.size) + "-" +
                                 std::to_string(r.seed) + ".plan.json");
    try {
      io::save_plan(plan, file.string());
    } catch (const std::exception&) {
    }
  }
}

// The command line's planner settings that every scenario's requests share.
void set_planner(const PaperArgs& a, uint64_t seed, PlannerOptions* o) {
  o->seed = seed;
  o->time_limit = a.time_limit;
  o->mode = a.mode == "anytime"     ? PlannerMode::kAnytime
            : a.mode == "focal"     ? PlannerMode::kFocal
            : a.mode == "exact"     ? PlannerMode::kExact
            : a.suboptimality > 1.0 ? PlannerMode::kFocal
                                    : PlannerMode::kExact;
  o->suboptimality = a.suboptimality;
  o->low_level_suboptimality = a.low_level_suboptimality;
  o->improve_rounds = a.improve_rounds;
  o->split_interval = a.split_interval;
  o->threads = a.threads;
  o->portfolio = a.portfolio;
  o->allow_wait = a.allow_wait;
}

// The run's scenario (with its planner settings and seed) and plan, as files
// `mrmp validate` and `mrmp plan` read: plans/<algorithm>-<size>-<seed>.
void save_run(const PaperArgs& a, const Run& r, const Scenario& sc, const Plan& plan,
              const fs::path& out) {
  if (!a.save_plans || !r.solved) return;
  const fs::path dir = out / "plans";
  const std::string stem =
      r.algorithm + "-" + std::to_string(r.size) + "-" + std::to_string(r.seed);
  // A file that cannot be written loses that run's files, not the benchmark:
  // validate_plans.sh then counts fewer plans than the page's solved runs.
  try {
    fs::create_directories(dir);
    io::save_scenario(sc, (dir / (stem + ".scenario.yaml")).string());
    io::save_plan(plan, (dir / (stem + ".plan.json")).string());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "--save-plans: %s: %s\n", stem.c_str(), e.what());
  }
}

void print_run(int scenario, const Run& r) {
  std::printf("S%s %s=%d %-13s seed %-3llu %-8s", roman(scenario).c_str(),
              scenario == 4 ? "samples" : "N", r.size, r.algorithm.c_str(),
              static_cast<unsigned long long>(r.seed), r.status.c_str());
  if (r.solved) {
    std::printf(" %8.3f s  cost %9.2f  bound %9.2f  CT %6ld  growths %3d  vertices %7.1f  %s",
                r.time_s, r.cost, r.lower_bound, r.ct_nodes, r.growths, r.vertices_mean,
                r.validated == 1 ? "valid" : ("INVALID: " + r.violation).c_str());
  } else if (r.status != "skipped") {
    std::printf(" %8.3f s  %s", r.wall_s, r.error.c_str());
  }
  std::printf("\n");
  std::fflush(stdout);
}

std::optional<Algorithm> parse_algorithm(const std::string& name) {
  for (Algorithm a : {Algorithm::kCbsMp, Algorithm::kCompositePrm, Algorithm::kDecoupledPrm}) {
    if (name == to_string(a)) return a;
  }
  return std::nullopt;
}

paper::CrossingLayout layout_of(const PaperArgs& a) {
  return a.layout == "spacing" ? paper::CrossingLayout::kConstantSpacing
                               : paper::CrossingLayout::kConstantDensity;
}

// Scenarios I-III: one request per (size, algorithm, seed).
std::vector<Run> run_requests(const PaperArgs& a, const fs::path& out) {
  std::vector<Run> runs;
  std::map<std::string, int> failed_at;  // algorithm -> first size with no success
  for (int size : a.sizes) {
    for (const std::string& alg : a.algorithms) {
      const auto it = failed_at.find(alg);
      const bool skip = !a.no_skip && it != failed_at.end();
      int successes = 0;
      for (int s = 0; s < a.seeds; ++s) {
        Run r;
        r.size = size;
        r.algorithm = alg;
        r.seed = static_cast<uint64_t>(a.first_seed + s);
        Scenario sc = paper::scenario(a.scenario, size, layout_of(a));
        r.robots = static_cast<int>(sc.agents.size());
        if (skip) {
          r.status = "skipped";
          r.error = "no success at size " + std::to_string(it->second);
          runs.push_back(r);
          continue;
        }
        set_planner(a, r.seed, &sc.planner);
        sc.planner.algorithm = *parse_algorithm(alg);
        sc.planner.lazy_edges = a.lazy_edges;
        const auto t0 = Clock::now();
        const double c0 = cpu_seconds();
        const Plan plan = plan_team(sc);
        r.cpu_s = cpu_seconds() - c0;
        r.wall_s = seconds_since(t0);
        fill_stats(r, plan, sc);
        r.late = r.solved && r.wall_s > a.time_limit;
        r.vertices_total = 0;
        {
          std::set<std::string> models;
          for (const Agent& ag : sc.agents) {
            const bool mobile = sc.robot_models.at(ag.model)->is_mobile();
            const std::string key = mobile ? ag.model : ag.id;  // shared mobile roadmaps
            if (models.insert(key).second) {
              const auto v = plan.stats.roadmap_vertices.find(ag.id);
              if (v != plan.stats.roadmap_vertices.end()) r.vertices_total += v->second;
            }
          }
        }
        validate(r, sc, plan, out);
        save_run(a, r, sc, plan, out);
        if (r.success()) ++successes;
        print_run(a.scenario, r);
        runs.push_back(r);
      }
      if (!skip && successes == 0 && a.scenario != 3) failed_at.emplace(alg, size);
    }
  }
  return runs;
}

// Scenario IV: per seed one Team, grown to each roadmap size in turn; CBS-MP
// and DecoupledPRM query it without growing it.
std::vector<Run> run_fixed_roadmaps(const PaperArgs& a, const fs::path& out) {
  std::vector<Run> runs;
  std::vector<int> sizes = a.sizes;
  std::sort(sizes.begin(), sizes.end());
  for (int s = 0; s < a.seeds; ++s) {
    const uint64_t seed = static_cast<uint64_t>(a.first_seed + s);
    Scenario sc = paper::crossing(a.team, layout_of(a));
    set_planner(a, seed, &sc.planner);
    sc.planner.portfolio = 1;  // the same fixed roadmaps for both methods
    sc.planner.roadmap_samples = sizes.front();
    sc.planner.conflict_tree_limit = a.fixed_ct_limit;
    if (auto err = Team::check_request(sc)) {
      throw std::runtime_error("scenario IV request rejected: " + err->message);
    }
    Team team(sc);
    {
      // Draws the first roadmap size and connects starts and goals; no
      // connection rounds (0), so the roadmaps hold exactly what we draw.
      Termination build(3600.0, nullptr);
      (void)team.prepare(build, 0);
    }
    std::set<Prm*> roadmaps;
    for (TeamAgent& ta : team.agents()) roadmaps.insert(ta.prm);
    for (int size : sizes) {
      for (Prm* prm : roadmaps) {
        const long more = static_cast<long>(size) - static_cast<long>(prm->samples_drawn());
        if (more > 0) prm->grow(static_cast<int>(more));
      }
      bool connected = true;
      for (const TeamAgent& ta : team.agents()) {
        connected = connected && ta.prm->roadmap().same_component(ta.start, ta.goal);
      }
      long total = 0;
      for (Prm* prm : roadmaps) total += prm->roadmap().num_vertices();
      for (const std::string& alg : a.algorithms) {
        if (alg == "composite-prm") continue;  // no per-agent roadmaps to share
        Run r;
        r.size = size;
        r.robots = static_cast<int>(sc.agents.size());
        r.algorithm = alg;
        r.seed = seed;
        r.vertices_total = total;
        r.samples = static_cast<long>((*roadmaps.begin())->samples_drawn());
        Plan plan;
        const auto t0 = Clock::now();
        const double c0 = cpu_seconds();
        CbsMpStats stats;
        if (!connected) {
          plan = failed_plan(Status::kInfeasible,
                             {"disconnected", "a start and goal lie in different components", ""});
          plan.stats.roadmap_vertices = team.roadmap_sizes();
        } else if (alg == "cbs-mp") {
          Termination stop(a.time_limit, nullptr);
          plan = query_cbs_mp(team, stop, false, &stats);
          plan.stats.conflict_tree_nodes = stats.ct_expanded;
          plan.stats.low_level_s = stats.low_level_s;
          plan.stats.conflict_detection_s = stats.conflict_detection_s;
          plan.stats.improve_s = stats.improve_s;
        } else {
          Termination stop(a.time_limit, nullptr);
          plan = query_decoupled_prm(team, stop, false);
        }
        plan.stats.planning_time_s = seconds_since(t0);
        r.cpu_s = cpu_seconds() - c0;
        if (plan.stats.roadmap_vertices.empty()) plan.stats.roadmap_vertices = team.roadmap_sizes();
        r.wall_s = plan.stats.planning_time_s;
        fill_stats(r, plan, sc);
        r.late = r.solved && r.wall_s > a.time_limit;
        validate(r, sc, plan, out);
        save_run(a, r, sc, plan, out);
        print_run(4, r);
        runs.push_back(r);
      }
    }
  }
  return runs;
}

struct Summary {
  int size = 0, robots = 0;
  std::string algorithm;
  int runs = 0, skipped = 0, solved = 0, validated = 0, rejected = 0, timeouts = 0, other = 0;
  std::map<std::string, int> failures;  // status or error code -> count
  double cpu_solved = std::nan("");
  double time_solved = std::nan(""), time_all = std::nan(""), cost = std::nan(""),
         bound = std::nan(""), vertices = std::nan(""), ct = std::nan(""), low_level = std::nan(""),
         conflict = std::nan(""), growth = std::nan(""), improve = std::nan(""),
         speedup = std::nan("");      // median over seeds of t_alg / t_cbs-mp, where both succeed
  double cpu_speedup = std::nan("");  // the same of CPU times
  int speedup_pairs = 0;
};

std::vector<Summary> summarize(const PaperArgs& a, const std::vector<Run>& runs) {
  std::vector<Summary> out;
  std::vector<int> sizes;
  for (const Run& r : runs) {
    if (std::find(sizes.begin(), sizes.end(), r.size) == sizes.end()) sizes.push_back(r.size);
  }
  for (int size : sizes) {
    for (const std::string& alg : a.algorithms) {
      Summary s;
      s.size = size;
      s.algorithm = alg;
      std::vector<double> cs, ts, ta, c, b, v, ct, ll, cd, gr, im, sp, csp;
      for (const Run& r : runs) {
        if (r.size != size || r.algorithm != alg) continue;
        s.robots = r.robots;
        ++s.runs;
        if (r.status == "skipped") {
          ++s.skipped;
          continue;
        }
        ta.push_back(r.wall_s);
        if (r.solved) ++s.solved;
        if (r.validated == 0) ++s.rejected;
        if (r.success()) {
          ++s.validated;
          ts.push_back(r.time_s);
          cs.push_back(r.cpu_s);
          c.push_back(r.cost);
          b.push_back(r.lower_bound);
          v.push_back(r.vertices_mean);
          ct.push_back(static_cast<double>(r.ct_nodes));
          ll.push_back(r.low_level_s);
          cd.push_back(r.conflict_s);
          gr.push_back(r.growth_s);
          im.push_back(r.improve_s);
          if (alg != "cbs-mp") {
            for (const Run& o : runs) {
              if (o.size == size && o.algorithm == "cbs-mp" && o.seed == r.seed && o.success() &&
                  o.time_s > 0) {
                sp.push_back(r.time_s / o.time_s);
                if (o.cpu_s > 0) csp.push_back(r.cpu_s / o.cpu_s);
              }
            }
          }
        } else if (r.late && r.validated == 1) {
          ++s.timeouts;
          ++s.failures["solved after the limit"];
        } else if (r.status == "timeout") {
          ++s.timeouts;
          ++s.failures[r.error.empty() || r.error == "timeout" ? "timeout" : "timeout/" + r.error];
        } else if (!r.solved) {
          ++s.other;
          ++s.failures[r.status + (r.error.empty() ? "" : "/" + r.error)];
        } else {
          ++s.failures["rejected by validator"];
        }
      }
      if (s.runs == 0) continue;
      s.time_solved = median(ts);
      s.cpu_solved = median(cs);
      s.time_all = median(ta);
      s.cost = median(c);
      s.bound = median(b);
      s.vertices = median(v);
      s.ct = median(ct);
      s.low_level = median(ll);
      s.conflict = median(cd);
      s.growth = median(gr);
      s.improve = median(im);
      s.speedup = median(sp);
      s.cpu_speedup = median(csp);
      s.speedup_pairs = static_cast<int>(sp.size());
      out.push_back(s);
    }
  }
  return out;
}

void write_runs_csv(const fs::path& file, int scenario, const std::vector<Run>& runs) {
  std::ofstream f(file);
  f << "scenario,size,robots,algorithm,seed,status,error,solved,validated,success,time_s,wall_s,"
       "cpu_s,"
       "cost,lower_bound,conflict_tree_nodes,roadmap_growths,roadmap_vertices_mean,"
       "roadmap_vertices_total,roadmap_samples,low_level_s,conflict_detection_s,roadmap_growth_s,"
       "validate_s,violation,late,improve_s,portfolio_member,first_plan_s\n";
  for (const Run& r : runs) {
    f << scenario << "," << r.size << "," << r.robots << "," << r.algorithm << "," << r.seed << ","
      << r.status << "," << csv_field(r.error) << "," << (r.solved ? 1 : 0) << ","
      << (r.validated < 0 ? "" : std::to_string(r.validated)) << "," << (r.success() ? 1 : 0) << ","
      << csv_num(r.status == "skipped" ? std::nan("") : r.time_s) << ","
      << csv_num(r.status == "skipped" ? std::nan("") : r.wall_s) << ","
      << csv_num(r.status == "skipped" ? std::nan("") : r.cpu_s) << "," << csv_num(r.cost) << ","
      << csv_num(r.lower_bound) << "," << r.ct_nodes << "," << r.growths << ","
      << csv_num(r.vertices_mean) << "," << r.vertices_total << "," << r.samples << ","
      << csv_num(r.low_level_s) << "," << csv_num(r.conflict_s) << "," << csv_num(r.growth_s) << ","
      << csv_num(r.validate_s) << "," << csv_field(r.violation) << "," << (r.late ? 1 : 0) << ","
      << csv_num(r.improve_s) << ","
      << (r.portfolio_member < 0 ? "" : std::to_string(r.portfolio_member)) << ","
      << csv_num(r.first_plan_s < 0 ? std::nan("") : r.first_plan_s) << "\n";
  }
}

void write_summary_csv(const fs::path& file, int scenario, const std::vector<Summary>& sums) {
  std::ofstream f(file);
  f << "scenario,size,robots,algorithm,runs,skipped,solved,validated,rejected,timeouts,"
       "other_failures,success_rate,median_time_solved_s,median_cpu_solved_s,median_time_all_s,"
       "median_cost,"
       "median_lower_bound,median_roadmap_vertices,median_conflict_tree_nodes,"
       "median_low_level_s,median_conflict_detection_s,median_roadmap_growth_s,"
       "median_speedup_of_cbs_mp,speedup_pairs,median_improve_s,median_cpu_speedup_of_cbs_mp\n";
  for (const Summary& s : sums) {
    const int ran = s.runs - s.skipped;
    f << scenario << "," << s.size << "," << s.robots << "," << s.algorithm << "," << s.runs << ","
      << s.skipped << "," << s.solved << "," << s.validated << "," << s.rejected << ","
      << s.timeouts << "," << s.other << ","
      << csv_num(ran > 0 ? static_cast<double>(s.validated) / ran : std::nan("")) << ","
      << csv_num(s.time_solved) << "," << csv_num(s.cpu_solved) << "," << csv_num(s.time_all) << ","
      << csv_num(s.cost) << "," << csv_num(s.bound) << "," << csv_num(s.vertices) << ","
      << csv_num(s.ct) << "," << csv_num(s.low_level) << "," << csv_num(s.conflict) << ","
      << csv_num(s.growth) << "," << csv_num(s.speedup) << "," << s.speedup_pairs << ","
      << csv_num(s.improve) << "," << csv_num(s.cpu_speedup) << "\n";
  }
}

// The options as given, in a form that reruns the benchmark.
std::string command_line(const PaperArgs& a) {
  std::ostringstream s;
  s << "mrmp bench paper --scenario " << a.scenario << " --sizes ";
  for (size_t i = 0; i < a.sizes.size(); ++i) s << (i ? "," : "") << a.sizes[i];
  s << " --seeds " << a.seeds;
  if (a.first_seed != 1) s << " --first-seed " << a.first_seed;
  s << " --time-limit " << a.time_limit << " --algorithms ";
  for (size_t i = 0; i < a.algorithms.size(); ++i) s << (i ? "," : "") << a.algorithms[i];
  if (a.scenario == 1 || a.scenario == 4) s << " --layout " << a.layout;
  if (a.scenario == 4) s << " --team " << a.team << " --fixed-ct-limit " << a.fixed_ct_limit;
  if (!a.mode.empty()) s << " --mode " << a.mode;
  if (a.suboptimality != 1.0) s << " --suboptimality " << a.suboptimality;
  if (a.low_level_suboptimality != 1.0)
    s << " --low-level-suboptimality " << a.low_level_suboptimality;
  if (a.improve_rounds != PlannerOptions{}.improve_rounds)
    s << " --improve-rounds " << a.improve_rounds;
  if (a.split_interval != PlannerOptions{}.split_interval)
    s << " --split-interval " << a.split_interval;
  if (a.lazy_edges) s << " --lazy-edges";
  if (a.threads != 1) s << " --threads " << a.threads;
  if (a.portfolio != 1) s << " --portfolio " << a.portfolio;
  if (a.allow_wait) s << " --allow-wait";
  if (a.save_plans) s << " --save-plans";
  if (a.no_skip) s << " --no-skip";
  s << " --out " << a.out;
  if (a.plots) s << " --plots";
  return s.str();
}

std::string scenario_description(const PaperArgs& a) {
  switch (a.scenario) {
    case 1:
      return std::string(
                 "Scenario I: box robots (holonomic_2d), half left to right, half bottom "
                 "to top, open square, layout ") +
             paper::to_string(layout_of(a)) + "; conflict-tree limit 64";
    case 2:
      return "Scenario II: planar two-joint arms (serial_chain) on a ring around a shared centre, "
             "from an interlocked pinwheel to the mirrored one; conflict-tree limit 16";
    case 3:
      return "Scenario III: crane-like arm (serial_chain), ground robot (planar), aerial robot "
             "(free_flyer); conflict-tree limit 64";
    case 4:
      return "Scenario IV: Scenario I with " + std::to_string(a.team) + " robots (" +
             paper::to_string(layout_of(a)) +
             "); CBS-MP and DecoupledPRM query the same fixed roadmaps (no growth), "
             "conflict-tree limit " +
             std::to_string(a.fixed_ct_limit);
  }
  return "";
}

// Failure counts as "3 timeout, 1 infeasible/..." for the table.
std::string failure_text(const Summary& s) {
  std::string t;
  for (const auto& [what, n] : s.failures) {
    t += (t.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  }
  if (s.skipped) t += (t.empty() ? "" : ", ") + std::to_string(s.skipped) + " not run";
  return t.empty() ? "-" : t;
}

void write_markdown(const fs::path& file, const PaperArgs& a, const std::vector<Run>& runs,
                    const std::vector<Summary>& sums, double total_s) {
  std::ofstream f(file);
  const bool iv = a.scenario == 4;
  f << "# mrmp bench paper: Scenario " << roman(a.scenario) << "\n\n";
  f << scenario_description(a) << ".\n\n";
  f << "- command: `" << command_line(a) << "`\n";
  f << "- machine: " << hostname() << ", " << cpu_info() << "\n";
  f << "- finished: " << utc_now() << ", " << fmt(total_s, 0) << " s in all\n";
  f << "- seeds " << a.first_seed << ".." << a.first_seed + a.seeds - 1 << ", time limit "
    << fmt(a.time_limit, 0) << " s per " << (iv ? "query" : "request") << "; CBS-MP suboptimality "
    << fmt(a.suboptimality, 2) << ", low level " << fmt(a.low_level_suboptimality, 2)
    << ", improvement rounds " << a.improve_rounds << ", split interval " << a.split_interval
    << " steps"
    << (a.lazy_edges && !iv ? "; lazy roadmap edges (checked when a path uses them)" : "")
    << (a.threads != 1 ? "; CBS-MP on " + std::to_string(a.threads) +
                             " threads (the baselines on one: compare CPU times)"
                       : "")
    << (a.portfolio != 1 && !iv
            ? "; CBS-MP a portfolio of " + std::to_string(a.portfolio) +
                  " members on their own threads and roadmaps (the baselines on one thread: "
                  "compare CPU times)"
            : "")
    << (a.allow_wait ? "; waits allowed (the paper allows none)" : "") << "\n";
  long solved = 0, validated = 0, rejected = 0;
  for (const Run& r : runs) {
    solved += r.solved;
    validated += r.validated == 1;
    rejected += r.validated == 0;
  }
  f << "- solved plans: " << solved
    << "; validated by `validate_plan` at a tenth of the time step: " << validated << " passed, "
    << rejected << " rejected\n";
  if (a.save_plans) {
    f << "- every solved plan and its scenario are in `plans/`; `tests/bench/validate_plans.sh "
      << a.out << "/plans` runs `mrmp validate` on each\n";
  }
  f << "\n";
  f << "Success = solved and validated, out of the runs made. Times, costs and roadmap sizes are "
       "medians over the successful seeds (time: wall clock; CPU: this process's CPU time, "
       "the fair measure on a shared machine); \"time, all\" is the median wall time over every "
       "run "
       "made, failures included. Roadmap vertices: mean over the agents' roadmaps. Speed-up: "
       "median over seeds where both succeed of (this algorithm's time / CBS-MP's); CPU speed-up: "
       "the same of CPU times (the fair one when CBS-MP runs on more threads than the "
       "baselines, or the machine is shared).\n\n";
  f << "| " << (iv ? "roadmap samples" : "robots") << " | algorithm | success | failures | "
    << (iv ? "query" : "planning")
    << " time [s] | CPU [s] | time, all [s] | cost [s] | lower bound [s] | "
    << "roadmap vertices | CT nodes | low level [s] | conflicts [s] | growth [s] | improve [s] | "
       "speed-up of CBS-MP | CPU speed-up |\n";
  f << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Summary& s : sums) {
    const int ran = s.runs - s.skipped;
    f << "| " << s.size << " | " << paper_name(s.algorithm) << " | " << s.validated << "/" << ran
      << " | " << failure_text(s) << " | " << fmt(s.time_solved) << " | " << fmt(s.cpu_solved)
      << " | " << fmt(s.time_all) << " | " << fmt(s.cost, 1) << " | " << fmt(s.bound, 1) << " | "
      << fmt(s.vertices, 0) << " | " << fmt(s.ct, 0) << " | " << fmt(s.low_level) << " | "
      << fmt(s.conflict) << " | " << fmt(s.growth) << " | "
      << (s.algorithm == "cbs-mp" ? fmt(s.improve) : std::string("-")) << " | "
      << (s.algorithm == "cbs-mp" || s.speedup_pairs == 0
              ? std::string("-")
              : fmt(s.speedup, 1) + "x (" + std::to_string(s.speedup_pairs) + ")")
      << " | "
      << (s.algorithm == "cbs-mp" || std::isnan(s.cpu_speedup) ? std::string("-")
                                                               : fmt(s.cpu_speedup, 1) + "x")
      << " |\n";
  }
  if (iv) {
    // The paper's claim: on the same roadmaps CBS-MP is never worse.
    int pairs = 0, worse_cost = 0, dec_only = 0, cbs_only = 0, both = 0;
    for (const Run& c : runs) {
      if (c.algorithm != "cbs-mp") continue;
      for (const Run& d : runs) {
        if (d.algorithm != "decoupled-prm" || d.seed != c.seed || d.size != c.size) continue;
        ++pairs;
        if (c.success() && d.success()) {
          ++both;
          if (c.cost > d.cost + 1e-9) ++worse_cost;
        } else if (d.success()) {
          ++dec_only;
        } else if (c.success()) {
          ++cbs_only;
        }
      }
    }
    f << "\nSame roadmaps, " << pairs << " (size, seed) pairs: both solved " << both
      << ", CBS-MP costlier in " << worse_cost << "; only DecoupledPRM solved " << dec_only
      << "; only CBS-MP solved " << cbs_only << ".\n";
  }
  bool any_rejected = false;
  for (const Run& r : runs) any_rejected = any_rejected || r.validated == 0;
  if (any_rejected) {
    f << "\nRejected plans:\n\n";
    for (const Run& r : runs) {
      if (r.validated == 0)
        f << "- " << r.algorithm << " size " << r.size << " seed " << r.seed << ": " << r.violation
          << "\n";
    }
  }
}

// The OMPL benchmark log (the text format of ompl::tools::Benchmark::saveResultsToStream,
// OMPL 1.5), one experiment per size, so that ompl_benchmark_statistics.py
// and Planner Arena can read the runs.
void write_ompl_log(const fs::path& file, const PaperArgs& a, int size,
                    const std::vector<Run>& runs, double total_s, const std::string& started) {
  std::ofstream f(file);
  const bool iv = a.scenario == 4;
  int robots = 0;
  for (const Run& r : runs) {
    if (r.size == size) robots = r.robots;
  }
  f << "mrmp version 0.1.0\n";
  f << "Experiment mrmp-paper-scenario" << a.scenario << "-" << (iv ? "samples" : "robots") << size
    << "\n";
  f << (iv ? 3 : 2) << " experiment properties\n";
  f << "scenario INTEGER = " << a.scenario << "\n";
  f << "robots INTEGER = " << robots << "\n";
  if (iv) f << "roadmap_samples INTEGER = " << size << "\n";
  f << "Running on " << hostname() << "\n";
  f << "Starting at " << started << "\n";
  f << "<<<|\n" << scenario_description(a) << "\n" << command_line(a) << "\n|>>>\n";
  f << "<<<|\n" << cpu_info() << "\n|>>>\n";
  f << a.first_seed << " is the random seed\n";
  f << a.time_limit << " seconds per run\n";
  f << 0 << " MB per run\n";
  f << a.seeds << " runs per planner\n";
  f << total_s << " seconds spent to collect the data\n";
  f << "1 enum type\nstatus";
  for (int i = 0; i < ompl::base::PlannerStatus::TYPE_COUNT; ++i) {
    f << '|'
      << ompl::base::PlannerStatus(static_cast<ompl::base::PlannerStatus::StatusType>(i))
             .asString();
  }
  f << "\n";
  std::vector<std::string> planners;
  for (const std::string& alg : a.algorithms) {
    for (const Run& r : runs) {
      if (r.size == size && r.algorithm == alg && r.status != "skipped") {
        planners.push_back(alg);
        break;
      }
    }
  }
  f << planners.size() << " planners\n";
  // Property names sorted, as OMPL writes them.
  const std::vector<std::string> props = {"conflict detection time REAL",
                                          "conflict tree nodes INTEGER",
                                          "correct solution BOOLEAN",
                                          "cost REAL",
                                          "cpu time REAL",
                                          "low level time REAL",
                                          "lower bound REAL",
                                          "roadmap growth time REAL",
                                          "roadmap growths INTEGER",
                                          "roadmap vertices REAL",
                                          "seed INTEGER",
                                          "solved BOOLEAN",
                                          "status ENUM",
                                          "time REAL",
                                          "validation time REAL"};
  for (const std::string& alg : planners) {
    f << paper_name(alg) << "\n";
    // The planner's settings, counted as written: ompl_benchmark_statistics
    // reads exactly that many lines before the per-run property names.
    std::ostringstream common;
    common << "allow_wait = " << (a.allow_wait ? 1 : 0) << "\n";
    common << "conflict_tree_limit = " << (iv ? a.fixed_ct_limit : (a.scenario == 2 ? 16 : 64))
           << "\n";
    common << "suboptimality = " << a.suboptimality << "\n";
    common << "low_level_suboptimality = " << a.low_level_suboptimality << "\n";
    common << "improve_rounds = " << a.improve_rounds << "\n";
    common << "split_interval = " << a.split_interval << "\n";
    common << "lazy_edges = " << (a.lazy_edges && !iv ? 1 : 0) << "\n";
    common << "threads = " << a.threads << "\n";
    common << "portfolio = " << (iv ? 1 : a.portfolio) << "\n";
    common << "time_step = 0.1\n";
    common << "growth = " << (iv ? "none (fixed roadmaps)" : "200 samples per round") << "\n";
    const std::string settings = common.str();
    f << std::count(settings.begin(), settings.end(), '\n') << " common properties\n" << settings;
    f << props.size() << " properties for each run\n";
    for (const std::string& p : props) f << p << "\n";
    std::vector<const Run*> mine;
    for (const Run& r : runs) {
      if (r.size == size && r.algorithm == alg && r.status != "skipped") mine.push_back(&r);
    }
    f << mine.size() << " runs\n";
    for (const Run* r : mine) {
      auto num = [](double x) { return std::isnan(x) ? std::string() : csv_num(x); };
      const std::vector<std::string> values = {
          num(r->conflict_s),
          std::to_string(r->ct_nodes),
          r->solved ? std::to_string(r->validated == 1 ? 1 : 0) : std::string(),
          r->success() ? num(r->cost) : std::string(),
          num(r->cpu_s),
          num(r->low_level_s),
          r->success() ? num(r->lower_bound) : std::string(),
          num(r->growth_s),
          std::to_string(r->growths),
          num(r->vertices_mean),
          std::to_string(r->seed),
          std::to_string(r->success() ? 1 : 0),
          std::to_string(ompl_status(*r)),
          num(r->time_s),
          r->solved ? num(r->validate_s) : std::string()};
      for (const std::string& v : values) f << v << "; ";
      f << "\n";
    }
    f << ".\n";
  }
}

std::string find_plot_script(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("MRMP_PLOT_SCRIPT")) return env;
  const fs::path rel = fs::path("tests") / "bench" / "plot_paper.py";
  // The source tree this binary was built from, then the working directory.
  const fs::path src = fs::path(__FILE__).parent_path().parent_path().parent_path() / rel;
  if (fs::exists(src)) return src.string();
  if (fs::exists(rel)) return rel.string();
  return src.string();
}

int run_paper(PaperArgs a) {
  if (a.scenario < 1 || a.scenario > 4) {
    std::cerr << "mrmp bench paper: --scenario must be 1, 2, 3 or 4\n";
    return 2;
  }
  if (a.layout != "density" && a.layout != "spacing") {
    std::cerr << "mrmp bench paper: --layout must be density or spacing\n";
    return 2;
  }
  for (const std::string& alg : a.algorithms) {
    if (!parse_algorithm(alg)) {
      std::cerr << "mrmp bench paper: unknown algorithm '" << alg
                << "' (cbs-mp, decoupled-prm, composite-prm)\n";
      return 2;
    }
  }
  if (a.sizes.empty()) {
    switch (a.scenario) {
      case 1:
        a.sizes = {2, 4, 8, 16, 32, 64};
        break;
      case 2:
        a.sizes = {2, 4, 6, 8};
        break;
      case 3:
        a.sizes = {3};
        break;
      case 4:
        a.sizes = {25, 50, 100, 200, 400, 800};
        break;
    }
  }
  if (a.scenario == 3) a.sizes = {3};
  for (int s : a.sizes) {
    const bool ok = a.scenario == 1 ? s >= 2 && s % 2 == 0 : s >= (a.scenario == 4 ? 1 : 2);
    if (!ok) {
      std::cerr << "mrmp bench paper: size " << s << " is not valid for scenario " << a.scenario
                << (a.scenario == 1 ? " (even team sizes of at least 2)" : "") << "\n";
      return 2;
    }
  }
  if (a.scenario == 4 && (a.team < 2 || a.team % 2 != 0)) {
    std::cerr << "mrmp bench paper: --team must be even and at least 2\n";
    return 2;
  }
  const fs::path out(a.out);
  std::error_code ec;
  fs::create_directories(out / "ompl", ec);
  if (ec) {
    std::cerr << "mrmp bench paper: cannot create " << out << ": " << ec.message() << "\n";
    return 2;
  }
  const std::string started = utc_now();
  const auto t0 = Clock::now();
  std::vector<Run> runs;
  try {
    runs = a.scenario == 4 ? run_fixed_roadmaps(a, out) : run_requests(a, out);
  } catch (const std::exception& e) {
    std::cerr << "mrmp bench paper: " << e.what() << "\n";
    return 2;
  }
  const double total = seconds_since(t0);
  const std::vector<Summary> sums = summarize(a, runs);
  write_runs_csv(out / "runs.csv", a.scenario, runs);
  write_summary_csv(out / "summary.csv", a.scenario, sums);
  write_markdown(out / "results.md", a, runs, sums, total);
  std::vector<int> sizes;
  for (const Run& r : runs) {
    if (std::find(sizes.begin(), sizes.end(), r.size) == sizes.end()) sizes.push_back(r.size);
  }
  for (int size : sizes) {
    write_ompl_log(
        out / "ompl" /
            ("scenario" + std::to_string(a.scenario) + "-" + std::to_string(size) + ".log"),
        a, size, runs, total, started);
  }
  std::ifstream md(out / "results.md");
  std::cout << "\n" << md.rdbuf() << "\n";
  std::cout << "wrote " << (out / "runs.csv").string() << ", " << (out / "summary.csv").string()
            << ", " << (out / "results.md").string() << " and " << sizes.size()
            << " OMPL benchmark logs in " << (out / "ompl").string() << "\n";
  int rc = 0;
  for (const Run& r : runs) rc = r.validated == 0 ? 1 : rc;
  if (a.plots) {
    const std::string script = find_plot_script(a.plot_script);
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + out.string() + "'";
    const int prc = std::system(cmd.c_str());
    if (prc != 0) {
      std::cerr << "mrmp bench paper: plotting failed (" << cmd << ")\n";
      rc = rc ? rc : 1;
    } else {
      std::cout << "plots: " << (out / "plots").string() << "/*.png\n";
    }
  }
  return rc;
}

}  // namespace

void add_bench_paper(CLI::App& bench, int* exit_code) {
  auto args = std::make_shared<PaperArgs>();
  auto* cmd = bench.add_subcommand(
      "paper", "The CBS-MP paper's scenarios I-IV: CBS-MP vs CompositePRM and DecoupledPRM");
  cmd->add_option("--scenario", args->scenario, "1, 2, 3 or 4")->required();
  cmd->add_option("--sizes", args->sizes,
                  "team sizes (I: 2,4,8,16,32,64; II: 2,4,6,8; III: fixed) or, for IV, roadmap "
                  "samples per roadmap (25,50,100,200,400,800)")
      ->delimiter(',');
  cmd->add_option("--seeds", args->seeds, "seeds per size and algorithm")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--first-seed", args->first_seed, "first seed")->capture_default_str();
  cmd->add_option("--time-limit", args->time_limit, "seconds per request (the paper: 1000)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--algorithms", args->algorithms, "cbs-mp,decoupled-prm,composite-prm")
      ->delimiter(',');
  cmd->add_option("--out", args->out, "output directory")->capture_default_str();
  cmd->add_flag("--plots", args->plots,
                "draw PNGs with /usr/bin/python3 tests/bench/plot_paper.py");
  cmd->add_option("--plot-script", args->plot_script, "path of plot_paper.py");
  cmd->add_option("--layout", args->layout,
                  "Scenario I/IV: density (area grows with N, the paper) or spacing (lanes 2 m "
                  "apart, as crossing-16.yaml)")
      ->capture_default_str();
  cmd->add_option("--team", args->team, "Scenario IV: robots of the Scenario I team")
      ->capture_default_str();
  cmd->add_option("--fixed-ct-limit", args->fixed_ct_limit,
                  "Scenario IV: conflict-tree limit of CBS-MP's query on fixed roadmaps")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--mode", args->mode,
                  "CBS-MP planner.mode: exact, focal or anytime (default: focal when "
                  "--suboptimality is above 1, else exact)")
      ->check(CLI::IsMember({"exact", "focal", "anytime"}));
  cmd->add_option("--suboptimality", args->suboptimality,
                  "CBS-MP focal bound (1: the paper's plain CBS)")
      ->capture_default_str();
  cmd->add_option("--low-level-suboptimality", args->low_level_suboptimality,
                  "CBS-MP low level's focal bound, up to --suboptimality (ECBS; 1: exact A*)")
      ->capture_default_str();
  cmd->add_option("--improve-rounds", args->improve_rounds,
                  "CBS-MP focal mode: rounds of the improvement phase (0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--split-interval", args->split_interval,
                  "CBS-MP focal mode: steps a split's constraints may reach past the conflict "
                  "while the two robots keep colliding")
      ->capture_default_str()
      ->check(CLI::Range(1, kMaxSplitInterval));
  cmd->add_flag("--lazy-edges", args->lazy_edges,
                "Scenarios I-III: Lazy PRM roadmaps, an edge's motion checked when a path first "
                "uses it (IV builds its fixed roadmaps checked, the same for both methods)");
  cmd->add_option("--threads", args->threads,
                  "CBS-MP: threads per request (planner.threads; the baselines plan on one)")
      ->capture_default_str()
      ->check(CLI::Range(1, kMaxPlannerThreads));
  cmd->add_option("--portfolio", args->portfolio,
                  "Scenarios I-III, CBS-MP: members of a portfolio per request, each on its own "
                  "thread and roadmaps (planner.portfolio; IV queries its fixed roadmaps)")
      ->capture_default_str()
      ->check(CLI::Range(1, kMaxPlannerThreads));
  cmd->add_flag(
      "--allow-wait", args->allow_wait,
      "let robots wait in place (planner.allow_wait; the paper's experiments allow no "
      "waits; CompositePRM is unchanged, as its joint edges already let a robot move slower)");
  cmd->add_flag("--save-plans", args->save_plans,
                "write every solved run's scenario and plan under OUT/plans, for `mrmp validate` "
                "(tests/bench/validate_plans.sh checks them all)");
  cmd->add_flag("--no-skip", args->no_skip,
                "keep running an algorithm at larger sizes after it solved no seed at a size");
  cmd->callback([args, exit_code] { *exit_code = run_paper(*args); });
}

}  // namespace mrmp::cli
