// `mrmp bench prm`: mrmp's PRM against OMPL's PRM (the baseline) on an SE(2)
// box robot among boxes, at fixed vertex budgets.
//
// The comparison isolates the roadmap builders: both planners get the same
// seeded samples (OMPL through a ValidStateSampler that draws mrmp's sequence),
// the same metric (OMPL's SE(2) space measures mrmp's 1/v-scaled distance with
// the yaw on a circle), the same k, and the same collision checks (OMPL's
// StateValidityChecker and MotionValidator wrap mrmp's ValidityChecker and
// MotionValidator, timed segments included). So both should build the same
// roadmap, which the edge and component columns show. mrmp also runs with its
// clearance certificates off (every sampled configuration checked, as OMPL's
// side does), for the before/after in one run.
#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "bench_commands.h"
#include "mrmp/core/collision.h"
#include "mrmp/core/roadmap.h"

namespace mrmp::cli {

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of this thread: on a shared machine, wall time also counts the
// time other processes hold the cores.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The benchmark world: a 10 m x 10 m hall with 14 boxes (shelves and pillars),
// and a 0.6 m x 0.3 m planar box robot (an AGV).
struct World {
  std::shared_ptr<const CollisionWorld> world;
  std::shared_ptr<const MountedRobot> robot;
  std::shared_ptr<const ValidityChecker> checker;
  std::shared_ptr<const MotionValidator> motion;
};

Shape box(double sx, double sy, double sz, double x, double y, double z, double yaw = 0.0) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = Vec3(sx, sy, sz);
  s.pose.xyz = Vec3(x, y, z);
  s.pose.rpy = Vec3(0, 0, yaw);
  return s;
}

World make_world() {
  Workspace ws;
  ws.name = "bench-prm-hall";
  ws.bounds = Aabb{Vec3(0, 0, 0), Vec3(10, 10, 1)};
  // Four rows of shelves with aisles between them, a few pillars and two
  // rotated crates.
  for (int row = 0; row < 4; ++row) {
    const double y = 1.5 + 2.2 * row;
    ws.obstacles.push_back(box(2.6, 0.6, 1.0, 2.2, y, 0.5));
    ws.obstacles.push_back(box(2.6, 0.6, 1.0, 6.4, y, 0.5));
  }
  ws.obstacles.push_back(box(0.4, 0.4, 1.0, 4.3, 2.6, 0.5));
  ws.obstacles.push_back(box(0.4, 0.4, 1.0, 4.3, 7.0, 0.5));
  ws.obstacles.push_back(box(0.4, 0.4, 1.0, 8.6, 4.8, 0.5));
  ws.obstacles.push_back(box(0.4, 0.4, 1.0, 0.9, 4.8, 0.5));
  ws.obstacles.push_back(box(0.8, 0.5, 1.0, 9.0, 1.0, 0.5, 0.6));
  ws.obstacles.push_back(box(0.8, 0.5, 1.0, 9.0, 9.0, 0.5, -0.4));
  auto model = std::make_shared<const RobotModel>(
      "agv", RobotKind::kPlanar, std::vector<Shape>{box(0.6, 0.3, 0.3, 0, 0, 0.15)},
      std::vector<Joint>{}, Eigen::Vector3d(1.0, 1.0, 1.5));
  World w;
  w.world = std::make_shared<const CollisionWorld>(ws);
  w.robot = std::make_shared<const MountedRobot>(model, Pose{});
  w.checker = std::make_shared<const ValidityChecker>(w.world, w.robot);
  w.motion = std::make_shared<const MotionValidator>(w.checker,
                                                     default_motion_resolution(*model, *w.world));
  return w;
}

const Config& to_config(const ob::State* s, Config* q) {
  const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  (*q)[0] = se2->getX();
  (*q)[1] = se2->getY();
  (*q)[2] = se2->getYaw();
  return *q;
}

// SE(2) with mrmp's nearest-neighbour metric: each dimension scaled by
// 1 / max_velocity and the yaw embedded on a circle.
class ScaledSE2Space : public ob::SE2StateSpace {
 public:
  explicit ScaledSE2Space(const Eigen::VectorXd& v) : inv_v_(v.cwiseInverse()) {}
  double distance(const ob::State* a, const ob::State* b) const override {
    const auto* p = a->as<StateType>();
    const auto* q = b->as<StateType>();
    const double dx = (p->getX() - q->getX()) * inv_v_[0];
    const double dy = (p->getY() - q->getY()) * inv_v_[1];
    const double dc = (std::cos(p->getYaw()) - std::cos(q->getYaw())) * inv_v_[2];
    const double ds = (std::sin(p->getYaw()) - std::sin(q->getYaw())) * inv_v_[2];
    return std::sqrt(dx * dx + dy * dy + dc * dc + ds * ds);
  }

 private:
  Eigen::VectorXd inv_v_;
};

class OmplValidity : public ob::StateValidityChecker {
 public:
  OmplValidity(const ob::SpaceInformationPtr& si, std::shared_ptr<const ValidityChecker> checker)
      : ob::StateValidityChecker(si), checker_(std::move(checker)) {}
  bool isValid(const ob::State* s) const override {
    thread_local Config q(3);
    return checker_->is_valid(to_config(s, &q));
  }

 private:
  std::shared_ptr<const ValidityChecker> checker_;
};

// Segments are checked exactly as mrmp's PRM checks its edges: the same
// resolution, and the tenths of the segment's duration in whole time steps.
class OmplMotion : public ob::MotionValidator {
 public:
  OmplMotion(const ob::SpaceInformationPtr& si, std::shared_ptr<const mrmp::MotionValidator> motion,
             std::shared_ptr<const Prm> steps)
      : ob::MotionValidator(si), motion_(std::move(motion)), steps_(std::move(steps)) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    thread_local Config a(3), b(3);
    to_config(s1, &a);
    to_config(s2, &b);
    const bool ok = motion_->check_motion(a, b, steps_->steps_for(a, b));
    if (ok) {
      ++valid_;
    } else {
      ++invalid_;
    }
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const bool ok = checkMotion(s1, s2);
    if (!ok) {
      if (last_valid.first) si_->copyState(last_valid.first, s1);
      last_valid.second = 0.0;
    }
    return ok;
  }

 private:
  std::shared_ptr<const mrmp::MotionValidator> motion_;
  std::shared_ptr<const Prm> steps_;  // only for steps_for()
};

// Draws mrmp's sample sequence: sample i is uniform_sample(seed, i).
class SeededSampler : public ob::ValidStateSampler {
 public:
  SeededSampler(const ob::SpaceInformation* si, uint64_t seed, Config lower, Config upper)
      : ob::ValidStateSampler(si), seed_(seed), lower_(std::move(lower)), upper_(std::move(upper)) {
    name_ = "mrmp_seeded";
  }
  bool sample(ob::State* s) override {
    const Config q = uniform_sample(seed_, next_++, lower_, upper_);
    auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    se2->setXY(q[0], q[1]);
    se2->setYaw(q[2]);
    return si_->isValid(s);
  }
  bool sampleNear(ob::State* s, const ob::State*, double) override { return sample(s); }

 private:
  uint64_t seed_;
  uint64_t next_ = 0;
  Config lower_, upper_;
};

// One planner's roadmap at one budget.
struct Result {
  double wall = 0, cpu = 0;  // seconds; cpu is thread CPU time
  long edges = 0;
  int components = 0;
};

// The planners: mrmp's PRM as it is (edge checks skip configurations that a
// clearance certificate proves free), mrmp's PRM checking every sampled
// configuration (PrmOptions::clearance_certificates off: the previous edge
// check), and OMPL's PRM.
enum Planner { kMrmp, kMrmpSampled, kOmpl, kPlanners };

struct Row {
  int budget = 0;
  uint64_t seed = 0;
  Result r[kPlanners];
  bool ran[kPlanners] = {};
};

int components_of(const og::PRM::Graph& g) {
  const size_t n = boost::num_vertices(g);
  std::vector<size_t> parent(n);
  std::iota(parent.begin(), parent.end(), size_t{0});
  const auto find = [&](size_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  int components = static_cast<int>(n);
  const auto index = boost::get(boost::vertex_index, g);
  for (auto [it, end] = boost::edges(g); it != end; ++it) {
    const size_t a = find(index[boost::source(*it, g)]);
    const size_t b = find(index[boost::target(*it, g)]);
    if (a != b) {
      parent[std::max(a, b)] = std::min(a, b);
      --components;
    }
  }
  return components;
}

// Grows one mrmp roadmap through the budgets; times are cumulative.
void run_mrmp(const World& w, const PrmOptions& options, Planner planner,
              const std::vector<int>& budgets, std::vector<Row>* rows) {
  const auto t0 = Clock::now();
  const double c0 = thread_cpu_seconds();
  Prm prm(w.motion, options);
  for (size_t b = 0; b < budgets.size(); ++b) {
    const int budget = budgets[b];
    prm.grow(std::numeric_limits<int>::max(),
             [&] { return prm.roadmap().num_vertices() >= budget; });
    Result& r = (*rows)[b].r[planner];
    r.wall = seconds_since(t0);
    r.cpu = thread_cpu_seconds() - c0;
    r.edges = prm.roadmap().num_edges();
    r.components = prm.roadmap().num_components();
    (*rows)[b].ran[planner] = true;
  }
}

void run_ompl(const World& w, const PrmOptions& options, const std::vector<int>& budgets,
              std::vector<Row>* rows) {
  const RobotModel& model = w.robot->model();
  auto space = std::make_shared<ScaledSE2Space>(model.max_velocity());
  ob::RealVectorBounds bounds(2);
  for (unsigned i = 0; i < 2; ++i) {
    bounds.setLow(i, w.checker->lower()[i]);
    bounds.setHigh(i, w.checker->upper()[i]);
  }
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<OmplValidity>(si, w.checker));
  si->setMotionValidator(
      std::make_shared<OmplMotion>(si, w.motion, std::make_shared<const Prm>(w.motion, options)));
  const Config lower = w.checker->lower(), upper = w.checker->upper();
  const uint64_t seed = options.seed;
  si->setValidStateSamplerAllocator([seed, lower, upper](const ob::SpaceInformation* s) {
    return std::make_shared<SeededSampler>(s, seed, lower, upper);
  });
  si->setup();
  // PRM wants a problem definition for its cost objective; the query is never run.
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(0.5, 0.5);
  start->setYaw(0);
  goal->setXY(9.5, 9.5);
  goal->setYaw(0);
  pdef->setStartAndGoalStates(start, goal);

  const auto t0 = Clock::now();
  const double c0 = thread_cpu_seconds();
  og::PRM prm(si);
  prm.setProblemDefinition(pdef);
  prm.setMaxNearestNeighbors(static_cast<unsigned>(options.neighbors));
  prm.setup();
  for (size_t b = 0; b < budgets.size(); ++b) {
    const auto budget = static_cast<unsigned long>(budgets[b]);
    prm.growRoadmap(
        ob::PlannerTerminationCondition([&] { return prm.milestoneCount() >= budget; }));
    Result& r = (*rows)[b].r[kOmpl];
    r.wall = seconds_since(t0);
    r.cpu = thread_cpu_seconds() - c0;
    r.edges = static_cast<long>(prm.edgeCount());
    r.components = components_of(prm.getRoadmap());
    (*rows)[b].ran[kOmpl] = true;
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Options {
  std::vector<int> budgets{1000, 5000, 20000};
  int seeds = 3;
  uint64_t first_seed = 1;
  int neighbors = 10;
  bool sampled = true;  // also run mrmp without clearance certificates
  std::string csv;
};

int run(const Options& o) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const World w = make_world();
  std::vector<int> budgets = o.budgets;
  std::sort(budgets.begin(), budgets.end());
  std::vector<std::vector<Row>> runs;  // [seed][budget]
  for (int s = 0; s < o.seeds; ++s) {
    PrmOptions options;
    options.neighbors = o.neighbors;
    options.seed = o.first_seed + static_cast<uint64_t>(s);
    std::vector<Row> rows(budgets.size());
    for (size_t b = 0; b < budgets.size(); ++b) {
      rows[b].budget = budgets[b];
      rows[b].seed = options.seed;
    }
    // Rotate the order of the planners between seeds, so that drift in
    // machine load does not always favour one of them.
    std::vector<Planner> order{kMrmp, kOmpl};
    if (o.sampled) order.insert(order.begin() + 1, kMrmpSampled);
    std::rotate(order.begin(), order.begin() + s % static_cast<int>(order.size()), order.end());
    for (Planner p : order) {
      if (p == kOmpl) {
        run_ompl(w, options, budgets, &rows);
      } else {
        PrmOptions po = options;
        po.clearance_certificates = p == kMrmp;
        run_mrmp(w, po, p, budgets, &rows);
      }
    }
    for (const Row& r : rows) {
      std::cerr << "seed " << r.seed << " budget " << r.budget << ": mrmp " << r.r[kMrmp].cpu
                << " s CPU (" << r.r[kMrmp].wall << " s wall), ";
      if (o.sampled) {
        std::cerr << "mrmp sampled " << r.r[kMrmpSampled].cpu << " s CPU ("
                  << r.r[kMrmpSampled].wall << " s wall), ";
      }
      std::cerr << "OMPL " << r.r[kOmpl].cpu << " s CPU (" << r.r[kOmpl].wall << " s wall)\n";
    }
    runs.push_back(std::move(rows));
  }

  std::cout << "mrmp bench prm: planar box robot, " << w.world->workspace().obstacles.size()
            << " boxes, k = " << o.neighbors << ", motion resolution " << w.motion->resolution()
            << " m, time step 0.1 s, " << o.seeds
            << " seeds (medians; times to reach the budget; CPU = thread CPU time)\n\n";
  std::cout << "mrmp: clearance-certified edge checks (the default); sampled: mrmp with "
               "PrmOptions::clearance_certificates off (every sampled configuration checked)"
            << (o.sampled ? "" : ", not run (--no-sampled)") << "\n\n";
  std::cout << "| vertices | mrmp CPU s | sampled CPU s | OMPL CPU s | mrmp/OMPL CPU | "
               "sampled/OMPL CPU | mrmp/sampled CPU | mrmp wall s | OMPL wall s | mrmp/OMPL wall "
               "| mrmp edges/s | OMPL edges/s | edges (mrmp, sampled, OMPL) | components (mrmp, "
               "sampled, OMPL) |\n";
  std::cout << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  const auto ratio = [](const Result& x, const Result& y, double Result::*time) {
    return x.*time / y.*time;
  };
  std::ofstream csv;
  if (!o.csv.empty()) {
    csv.open(o.csv);
    csv << "budget,seed,mrmp_cpu_s,sampled_cpu_s,ompl_cpu_s,cpu_ratio,sampled_cpu_ratio,mrmp_"
           "wall_s,sampled_wall_s,ompl_wall_s,wall_ratio,mrmp_edges,sampled_edges,ompl_edges,"
           "mrmp_components,sampled_components,ompl_components\n";
    for (const auto& rows : runs) {
      for (const Row& r : rows) {
        const Result &m = r.r[kMrmp], &ms = r.r[kMrmpSampled], &om = r.r[kOmpl];
        csv << r.budget << ',' << r.seed << ',' << m.cpu << ',' << ms.cpu << ',' << om.cpu << ','
            << ratio(m, om, &Result::cpu) << ',' << ratio(ms, om, &Result::cpu) << ',' << m.wall
            << ',' << ms.wall << ',' << om.wall << ',' << ratio(m, om, &Result::wall) << ','
            << m.edges << ',' << ms.edges << ',' << om.edges << ',' << m.components << ','
            << ms.components << ',' << om.components << '\n';
      }
    }
  }
  bool same_roadmaps = true;
  for (size_t b = 0; b < budgets.size(); ++b) {
    std::vector<double> cm, cs, co, cratio, sratio, msratio, wm, wo, wratio, rm, ro;
    std::vector<double> edges[kPlanners], components[kPlanners];
    for (const auto& rows : runs) {
      const Row& r = rows[b];
      const Result &m = r.r[kMrmp], &ms = r.r[kMrmpSampled], &om = r.r[kOmpl];
      cm.push_back(m.cpu);
      cs.push_back(ms.cpu);
      co.push_back(om.cpu);
      cratio.push_back(ratio(m, om, &Result::cpu));
      sratio.push_back(ratio(ms, om, &Result::cpu));
      msratio.push_back(ratio(m, ms, &Result::cpu));
      wm.push_back(m.wall);
      wo.push_back(om.wall);
      wratio.push_back(ratio(m, om, &Result::wall));
      rm.push_back(static_cast<double>(m.edges) / m.cpu);
      ro.push_back(static_cast<double>(om.edges) / om.cpu);
      for (int p = 0; p < kPlanners; ++p) {
        if (!r.ran[p]) continue;
        edges[p].push_back(static_cast<double>(r.r[p].edges));
        components[p].push_back(r.r[p].components);
        same_roadmaps =
            same_roadmaps && r.r[p].edges == om.edges && r.r[p].components == om.components;
      }
    }
    // Median of v, "-" for the sampled planner when it did not run.
    const auto cell = [&](const std::vector<double>& v, int precision, bool sampled = false) {
      if (sampled && !o.sampled) return std::string("-");
      std::ostringstream c;
      c << std::fixed << std::setprecision(precision) << median(v);
      return c.str();
    };
    const auto triple = [&](const std::vector<double>* v) {
      return cell(v[kMrmp], 0) + ", " + cell(v[kMrmpSampled], 0, true) + ", " + cell(v[kOmpl], 0);
    };
    std::cout << "| " << budgets[b] << " | " << cell(cm, 3) << " | " << cell(cs, 3, true) << " | "
              << cell(co, 3) << " | " << cell(cratio, 2) << " | " << cell(sratio, 2, true) << " | "
              << cell(msratio, 2, true) << " | " << cell(wm, 3) << " | " << cell(wo, 3) << " | "
              << cell(wratio, 2) << " | " << cell(rm, 0) << " | " << cell(ro, 0) << " | "
              << triple(edges) << " | " << triple(components) << " |\n";
  }
  std::cout << '\n'
            << (same_roadmaps ? "Same roadmaps: equal edge and component counts for every seed.\n"
                              : "WARNING: the roadmaps differ (edges or components) for some "
                                "seed; see the CSV.\n");
  if (!o.csv.empty()) std::cout << "CSV (every seed): " << o.csv << '\n';
  return 0;
}

}  // namespace

void add_bench_prm(CLI::App& bench, int* exit_code) {
  auto* cmd = bench.add_subcommand(
      "prm", "mrmp's PRM against OMPL's PRM with the same collision checks, at vertex budgets");
  auto o = std::make_shared<Options>();
  cmd->add_option("--budgets", o->budgets, "vertex budgets")->capture_default_str();
  cmd->add_option("--seeds", o->seeds, "number of seeds")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", o->first_seed, "first seed")->capture_default_str();
  cmd->add_option("--neighbors", o->neighbors, "k of the k-nearest connection, for both")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("!--no-sampled", o->sampled,
                "skip mrmp without clearance certificates (the previous edge check)");
  cmd->add_option("--csv", o->csv, "write every seed's row to this CSV file");
  cmd->callback([o, exit_code] { *exit_code = run(*o); });
}

}  // namespace mrmp::cli
