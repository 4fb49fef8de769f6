// Google Benchmark of conflict detection: 32 box robots (holonomic_2d) over
// 200 time steps (10 sub-steps each, 2001 samples per agent), the broadphase
// ConflictDetector against the brute-force pairwise check.
// Run: build/tests/mrmp_conflict_bench
//
// Scenarios, all in the crossing layout of Scenario I (half of the team goes
// left to right, half bottom to top):
//   0 timed:    the two halves cross one after the other (steps 0-100, then
//               100-200): conflict-free, so every step is scanned; lanes 1.2 m
//               apart.
//   1 dense:    as timed, lanes 0.7 m apart (0.2 m gaps): neighbours' step
//               boxes overlap at every step, so the narrow phase runs.
//   2 crossing: everybody at once: the first conflict comes early.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <iostream>
#include <memory>
#include <vector>

#include "mrmp/core/conflict_detection.h"

namespace {

using namespace mrmp;

constexpr int kAgents = 32;
constexpr int kSteps = 200;
constexpr int kSubsteps = 10;

struct Team {
  std::vector<std::shared_ptr<const MountedRobot>> robots;
  std::vector<std::vector<Config>> paths;
  std::vector<const std::vector<Config>*> samples;
};

Config xy(double x, double y) {
  Config q(2);
  q << x, y;
  return q;
}

Team make_team(int scenario) {
  Shape box;
  box.kind = ShapeKind::kBox;
  box.size = Vec3(0.5, 0.5, 0.5);
  box.pose.xyz = Vec3(0, 0, 0.25);
  auto model =
      std::make_shared<const RobotModel>("box", RobotKind::kHolonomic2d, std::vector<Shape>{box},
                                         std::vector<Joint>{}, Eigen::Vector2d(2.5, 2.5));
  auto robot = std::make_shared<const MountedRobot>(model, Pose{});
  const double spacing = scenario == 1 ? 0.7 : 1.2;
  const bool together = scenario == 2;
  const long total = long{kSteps} * kSubsteps;
  const long half = together ? total : total / 2;  // sub-steps one crossing takes
  const double from = 0.5, to = 21.5;
  Team team;
  for (int a = 0; a < kAgents; ++a) {
    const int lane = a % (kAgents / 2);
    const bool left_right = a < kAgents / 2;
    const double offset = 2.0 + spacing * lane;
    // Bottom-to-top agents wait at their starts until the others have crossed.
    const long begin = left_right || together ? 0 : half;
    std::vector<Config> path;
    for (long k = 0; k <= total; ++k) {
      const double s =
          static_cast<double>(std::clamp(k - begin, 0L, half)) / static_cast<double>(half);
      const double along = from + s * (to - from);
      path.push_back(left_right ? xy(along, offset) : xy(offset, along));
    }
    team.robots.push_back(robot);
    team.paths.push_back(std::move(path));
  }
  for (const auto& p : team.paths) team.samples.push_back(&p);
  return team;
}

const char* kNames[] = {"timed", "dense", "crossing"};

// Both detectors must agree before anything is timed.
void check_agreement(const ConflictDetector& d, const Team& team, int scenario) {
  const auto a = d.first_conflict(team.samples);
  const auto b = d.first_conflict_brute_force(team.samples);
  const bool same = a.has_value() == b.has_value() &&
                    (!a || (a->i == b->i && a->j == b->j && a->substep == b->substep));
  if (!same) {
    std::cerr << "conflict_bench: broadphase and brute force disagree on " << kNames[scenario]
              << '\n';
    std::abort();
  }
}

void report(benchmark::State& state, const ConflictDetector& d, long calls_before,
            const std::optional<TeamConflict>& c) {
  state.counters["narrow_calls"] = static_cast<double>(d.narrow_phase_calls() - calls_before) /
                                   static_cast<double>(state.iterations());
  state.counters["conflict_substep"] = c ? static_cast<double>(c->substep) : -1.0;
}

void BM_Broadphase(benchmark::State& state) {
  const int scenario = static_cast<int>(state.range(0));
  const Team team = make_team(scenario);
  ConflictDetector d(team.robots, kSubsteps);
  check_agreement(d, team, scenario);
  state.SetLabel(kNames[scenario]);
  const long before = d.narrow_phase_calls();
  std::optional<TeamConflict> c;
  for (auto _ : state) {
    c = d.first_conflict(team.samples);
    benchmark::DoNotOptimize(c);
  }
  report(state, d, before, c);
}
BENCHMARK(BM_Broadphase)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// What CBS-MP calls: the scan goes on to the end and counts conflicting pairs.
void BM_BroadphaseCounting(benchmark::State& state) {
  const int scenario = static_cast<int>(state.range(0));
  const Team team = make_team(scenario);
  ConflictDetector d(team.robots, kSubsteps);
  state.SetLabel(kNames[scenario]);
  const long before = d.narrow_phase_calls();
  std::optional<TeamConflict> c;
  long pairs = 0;
  for (auto _ : state) {
    c = d.first_conflict(team.samples, &pairs);
    benchmark::DoNotOptimize(c);
  }
  report(state, d, before, c);
  state.counters["conflicting_pairs"] = static_cast<double>(pairs);
}
BENCHMARK(BM_BroadphaseCounting)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void BM_BruteForce(benchmark::State& state) {
  const int scenario = static_cast<int>(state.range(0));
  const Team team = make_team(scenario);
  ConflictDetector d(team.robots, kSubsteps);
  state.SetLabel(kNames[scenario]);
  const long before = d.narrow_phase_calls();
  std::optional<TeamConflict> c;
  for (auto _ : state) {
    c = d.first_conflict_brute_force(team.samples);
    benchmark::DoNotOptimize(c);
  }
  report(state, d, before, c);
}
BENCHMARK(BM_BruteForce)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
