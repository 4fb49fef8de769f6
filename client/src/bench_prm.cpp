// `mrmp bench prm`: mrmp's PRM against OMPL's PRM (the baseline) on an SE(2)
// box robot among boxes, at fixed vertex budgets.
//
// The comparison isolates the roadmap builders: both planners get the same
// seeded samples (OMPL through a ValidStateSampler that draws mrmp's sequence),
// the same metric (OMPL's SE(2) space measures mrmp's 1/v-scaled distance with
// the yaw on a circle), the same k, and the same collision checks (OMPL's
// StateValidityChecker and MotionValidator wrap mrmp's ValidityChecker and
// MotionValidator, timed segments included). So both should build the same
// roadmap, which the edge and component columns show.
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

#include "commands.h"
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

struct Row {
  int budget = 0;
  uint64_t seed = 0;
  double mrmp_s = 0, ompl_s = 0;      // wall
  double mrmp_cpu = 0, ompl_cpu = 0;  // thread CPU
  long mrmp_edges = 0, ompl_edges = 0;
  int mrmp_components = 0, ompl_components = 0;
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
void run_mrmp(const World& w, const PrmOptions& options, const std::vector<int>& budgets,
              std::vector<Row>* rows) {
  const auto t0 = Clock::now();
  const double c0 = thread_cpu_seconds();
  Prm prm(w.motion, options);
  for (size_t b = 0; b < budgets.size(); ++b) {
    const int budget = budgets[b];
    prm.grow(std::numeric_limits<int>::max(),
             [&] { return prm.roadmap().num_vertices() >= budget; });
    Row& r = (*rows)[b];
    r.mrmp_s = seconds_since(t0);
    r.mrmp_cpu = thread_cpu_seconds() - c0;
    r.mrmp_edges = prm.roadmap().num_edges();
    r.mrmp_components = prm.roadmap().num_components();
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
    Row& r = (*rows)[b];
    r.ompl_s = seconds_since(t0);
    r.ompl_cpu = thread_cpu_seconds() - c0;
    r.ompl_edges = static_cast<long>(prm.edgeCount());
    r.ompl_components = components_of(prm.getRoadmap());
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
    // Alternate which planner runs first, so that drift in machine load does
    // not always favour one of them.
    if (s % 2 == 0) {
      run_mrmp(w, options, budgets, &rows);
      run_ompl(w, options, budgets, &rows);
    } else {
      run_ompl(w, options, budgets, &rows);
      run_mrmp(w, options, budgets, &rows);
    }
    for (const Row& r : rows) {
      std::cerr << "seed " << r.seed << " budget " << r.budget << ": mrmp " << r.mrmp_cpu
                << " s CPU (" << r.mrmp_s << " s wall), OMPL " << r.ompl_cpu << " s CPU ("
                << r.ompl_s << " s wall)\n";
    }
    runs.push_back(std::move(rows));
  }

  std::cout << "mrmp bench prm: planar box robot, " << w.world->workspace().obstacles.size()
            << " boxes, k = " << o.neighbors << ", motion resolution " << w.motion->resolution()
            << " m, time step 0.1 s, " << o.seeds
            << " seeds (medians; times to reach the budget; CPU = thread CPU time)\n\n";
  std::cout << "| vertices | mrmp CPU s | OMPL CPU s | mrmp/OMPL CPU | mrmp wall s | OMPL wall s "
               "| mrmp/OMPL wall | mrmp edges/s | OMPL edges/s | mrmp edges | OMPL edges | mrmp "
               "components | OMPL components |\n";
  std::cout << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  std::ofstream csv;
  if (!o.csv.empty()) {
    csv.open(o.csv);
    csv << "budget,seed,mrmp_cpu_s,ompl_cpu_s,cpu_ratio,mrmp_wall_s,ompl_wall_s,wall_ratio,mrmp_"
           "edges,ompl_edges,mrmp_components,ompl_components\n";
    for (const auto& rows : runs) {
      for (const Row& r : rows) {
        csv << r.budget << ',' << r.seed << ',' << r.mrmp_cpu << ',' << r.ompl_cpu << ','
            << r.mrmp_cpu / r.ompl_cpu << ',' << r.mrmp_s << ',' << r.ompl_s << ','
            << r.mrmp_s / r.ompl_s << ',' << r.mrmp_edges << ',' << r.ompl_edges << ','
            << r.mrmp_components << ',' << r.ompl_components << '\n';
      }
    }
  }
  bool same_roadmaps = true;
  for (size_t b = 0; b < budgets.size(); ++b) {
    std::vector<double> cm, co, cratio, wm, wo, wratio, rm, ro, em, eo, km, ko;
    for (const auto& rows : runs) {
      const Row& r = rows[b];
      cm.push_back(r.mrmp_cpu);
      co.push_back(r.ompl_cpu);
      cratio.push_back(r.mrmp_cpu / r.ompl_cpu);
      wm.push_back(r.mrmp_s);
      wo.push_back(r.ompl_s);
      wratio.push_back(r.mrmp_s / r.ompl_s);
      rm.push_back(static_cast<double>(r.mrmp_edges) / r.mrmp_cpu);
      ro.push_back(static_cast<double>(r.ompl_edges) / r.ompl_cpu);
      em.push_back(static_cast<double>(r.mrmp_edges));
      eo.push_back(static_cast<double>(r.ompl_edges));
      km.push_back(r.mrmp_components);
      ko.push_back(r.ompl_components);
      same_roadmaps =
          same_roadmaps && r.mrmp_edges == r.ompl_edges && r.mrmp_components == r.ompl_components;
    }
    std::ostringstream line;
    line << std::fixed << "| " << budgets[b] << " | " << std::setprecision(3) << median(cm) << " | "
         << median(co) << " | " << std::setprecision(2) << median(cratio) << " | "
         << std::setprecision(3) << median(wm) << " | " << median(wo) << " | "
         << std::setprecision(2) << median(wratio) << " | " << std::setprecision(0) << median(rm)
         << " | " << median(ro) << " | " << median(em) << " | " << median(eo) << " | " << median(km)
         << " | " << median(ko) << " |";
    std::cout << line.str() << '\n';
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
  cmd->add_option("--csv", o->csv, "write every seed's row to this CSV file");
  cmd->callback([o, exit_code] { *exit_code = run(*o); });
}

}  // namespace mrmp::cli
