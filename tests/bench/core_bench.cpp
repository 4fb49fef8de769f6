// Google Benchmarks of the planning core: validity checks per second and PRM
// build rate, on the bundled examples. Run: build/tests/mrmp_core_bench
#include <benchmark/benchmark.h>

#include <memory>

#include "mrmp/core/collision.h"
#include "mrmp/core/roadmap.h"
#include "mrmp/io/scenario_loader.h"

namespace {

using namespace mrmp;

struct Fixture {
  Scenario scenario;
  std::shared_ptr<const CollisionWorld> world;
  std::shared_ptr<const ValidityChecker> checker;
  std::shared_ptr<const MotionValidator> motion;

  Fixture(const std::string& file, size_t agent) {
    scenario = io::load_scenario(std::string(MRMP_SOURCE_DIR) + "/examples/" + file);
    const Agent& a = scenario.agents.at(agent);
    world = std::make_shared<const CollisionWorld>(scenario.workspace);
    auto robot = std::make_shared<const MountedRobot>(scenario.robot_models.at(a.model), a.base);
    checker = std::make_shared<const ValidityChecker>(world, robot);
    motion = std::make_shared<const MotionValidator>(
        checker, default_motion_resolution(robot->model(), *world));
  }
};

// (example, agent index) pairs: a box among boxes, a planar AGV near a mesh, a 2-joint crane.
const std::pair<const char*, size_t> kCases[] = {
    {"demo.yaml", 0}, {"demo.yaml", 2}, {"heterogeneous.yaml", 0}, {"heterogeneous.yaml", 2}};

void BM_ValidityCheck(benchmark::State& state) {
  const auto& [file, agent] = kCases[state.range(0)];
  Fixture f(file, agent);
  state.SetLabel(std::string(file) + ":" + f.scenario.agents[agent].id);
  // Uniform samples, drawn up front so that only the checks are timed.
  std::vector<Config> samples;
  uint64_t s = 12345;
  for (int i = 0; i < 4096; ++i) {
    Config q(f.checker->lower().size());
    for (int d = 0; d < q.size(); ++d) {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      const double u = static_cast<double>(s >> 11) * 0x1.0p-53;
      q[d] = f.checker->lower()[d] + u * (f.checker->upper()[d] - f.checker->lower()[d]);
    }
    samples.push_back(q);
  }
  size_t i = 0, valid = 0;
  for (auto _ : state) {
    valid += f.checker->is_valid(samples[i++ & 4095]) ? 1 : 0;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
  state.counters["valid_fraction"] =
      static_cast<double>(valid) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ValidityCheck)->DenseRange(0, 3)->Unit(benchmark::kNanosecond);

void BM_PrmBuild(benchmark::State& state) {
  const auto& [file, agent] = kCases[state.range(0)];
  const int samples = static_cast<int>(state.range(1));
  Fixture f(file, agent);
  state.SetLabel(std::string(file) + ":" + f.scenario.agents[agent].id);
  long vertices = 0, edges = 0;
  for (auto _ : state) {
    Prm prm(f.motion, PrmOptions{0.1, 10, 7});
    prm.grow(samples);
    vertices = prm.roadmap().num_vertices();
    edges = prm.roadmap().num_edges();
    benchmark::DoNotOptimize(vertices);
  }
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["edges"] = static_cast<double>(edges);
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(samples) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["edges_per_s"] =
      benchmark::Counter(static_cast<double>(edges) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PrmBuild)->ArgsProduct({{0, 1, 2, 3}, {500, 2000}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
