// Helpers shared by the fuzz targets: an empty base directory, a failed
// property, and a fixed scenario (one robot of each number of degrees of
// freedom, 1 to 6) with its collision checkers, for the consumers of decoded
// roadmaps and plans.
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "mrmp/core/collision.h"
#include "mrmp/core/plan.h"
#include "mrmp/core/scenario.h"
#include "mrmp/io/scenario_loader.h"

namespace mrmp::fuzz {

// A property of the code under test does not hold: report it as a crash, with
// the input saved by libFuzzer.
[[noreturn]] inline void fail(const char* what, const std::string& detail = "") {
  std::fprintf(stderr, "\n[mrmp fuzz] property failed: %s%s%s\n", what, detail.empty() ? "" : ": ",
               detail.c_str());
  std::abort();
}

// MRMP_FUZZ_VERBOSE set: the targets describe what they decoded on stderr
// (for triage: run the target on the reproducer alone).
inline bool verbose() {
  static const bool v = std::getenv("MRMP_FUZZ_VERBOSE") != nullptr;
  return v;
}

// MRMP_FUZZ_STRICT unset: a target lets pass the known failure `issue`, a
// crash handed over but not fixed yet (README.md, "Open crashes"), so that
// fuzzing goes on past it; set: it fails as any other.
inline bool tolerate(const char* issue) {
  static const bool strict = std::getenv("MRMP_FUZZ_STRICT") != nullptr;
  if (verbose() || strict) std::fprintf(stderr, "[mrmp fuzz] known open issue: %s\n", issue);
  return !strict;
}

// An empty directory that lives as long as the process (removed at exit).
inline const std::string& empty_dir() {
  static const std::string dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "mrmp_fuzz_XXXXXX").string();
    if (!::mkdtemp(pattern.data())) fail("mkdtemp failed");
    std::atexit([] { ::rmdir(empty_dir().c_str()); });
    return pattern;
  }();
  return dir;
}

// The scenario the decoded roadmaps and plans are checked against: the
// workspace and models of the seeds (tests/fuzz/make_seeds.cpp), one agent of
// each number of degrees of freedom.
inline constexpr const char* kScenarioYaml = R"(
workspace:
  name: fuzz-cell
  bounds: {min: [0, 0, 0], max: [10, 8, 3]}
  obstacles:
    - {shape: box, size: [1.0, 3.0, 1.5], pose: {xyz: [5, 4, 0.75]}}
    - {shape: cylinder, radius: 0.3, length: 3, pose: {xyz: [2.5, 6.5, 1.5]}}
    - {shape: sphere, radius: 0.5, pose: {xyz: [8, 2, 2]}}
robot_models:
  post:
    kind: serial_chain
    joints:
      - {origin: {xyz: [0, 0, 0.5]}, axis: [0, 0, 1], limits: [-3.14, 3.14], max_velocity: 1.0,
         link: [{shape: box, size: [1.0, 0.2, 0.2], pose: {xyz: [0.5, 0, 0]}}]}
  shuttle:
    kind: holonomic_2d
    geometry: [{shape: box, size: [0.5, 0.5, 0.5], pose: {xyz: [0, 0, 0.25]}}]
    max_velocity: [1.0, 1.0]
  agv:
    kind: planar
    geometry: [{shape: box, size: [0.8, 0.5, 0.4], pose: {xyz: [0, 0, 0.2]}}]
    max_velocity: [1.0, 1.0, 1.5]
  drone:
    kind: free_flyer
    geometry: [{shape: sphere, radius: 0.3}]
    max_velocity: [1.5, 1.5, 1.0, 3.0]
  arm5:
    kind: serial_chain
    joints:
      - {origin: {xyz: [0, 0, 0.3]}, axis: [0, 0, 1], limits: [-3.14, 3.14], max_velocity: 1.0,
         link: [{shape: box, size: [0.6, 0.1, 0.1], pose: {xyz: [0.3, 0, 0]}}]}
      - {origin: {xyz: [0.6, 0, 0]}, axis: [0, 1, 0], limits: [-1.5, 1.5], max_velocity: 1.0,
         link: [{shape: box, size: [0.5, 0.1, 0.1], pose: {xyz: [0.25, 0, 0]}}]}
      - {origin: {xyz: [0.5, 0, 0]}, axis: [0, 1, 0], limits: [-1.5, 1.5], max_velocity: 1.0,
         link: [{shape: box, size: [0.4, 0.1, 0.1], pose: {xyz: [0.2, 0, 0]}}]}
      - {origin: {xyz: [0.4, 0, 0]}, axis: [0, 0, 1], limits: [-1.5, 1.5], max_velocity: 1.0,
         link: [{shape: sphere, radius: 0.05}]}
      - {origin: {xyz: [0, 0, 0]}, axis: [1, 0, 0], limits: [-1.5, 1.5], max_velocity: 1.0,
         link: [{shape: cylinder, radius: 0.05, length: 0.2, pose: {xyz: [0.1, 0, 0]}}]}
  arm6:
    kind: serial_chain
    joints:
      - {origin: {xyz: [0, 0, 0.3]}, axis: [0, 0, 1], limits: [-3.14, 3.14], max_velocity: 1.0,
         link: [{shape: box, size: [0.5, 0.1, 0.1], pose: {xyz: [0.25, 0, 0]}}]}
      - {origin: {xyz: [0.5, 0, 0]}, axis: [0, 1, 0], limits: [-1.5, 1.5], max_velocity: 1.0}
      - {origin: {xyz: [0, 0, 0]}, axis: [0, 0, 1], limits: [-1.5, 1.5], max_velocity: 1.0,
         link: [{shape: box, size: [0.4, 0.1, 0.1], pose: {xyz: [0.2, 0, 0]}}]}
      - {origin: {xyz: [0.4, 0, 0]}, axis: [0, 1, 0], limits: [-1.5, 1.5], max_velocity: 2.0}
      - {origin: {xyz: [0, 0, 0]}, axis: [1, 0, 0], limits: [-1.5, 1.5], max_velocity: 2.0}
      - {origin: {xyz: [0.1, 0, 0]}, axis: [0, 0, 1], limits: [-1.5, 1.5], max_velocity: 2.0,
         link: [{shape: sphere, radius: 0.05}]}
agents:
  - {id: post-1, model: post, base: {xyz: [8, 6, 0]}, start: [0], goal: [1.5]}
  - {id: shuttle-1, model: shuttle, start: [1, 1], goal: [9, 7]}
  - {id: agv-1, model: agv, start: [1, 4, 0], goal: [9, 4, 3.14]}
  - {id: drone-1, model: drone, start: [1, 7, 2, 0], goal: [9, 1, 2.5, 1.57]}
  - {id: arm5-1, model: arm5, base: {xyz: [2, 1.5, 0]}, start: [0, 0, 0, 0, 0], goal: [1, -0.5, -0.5, 0, 0]}
  - {id: arm6-1, model: arm6, base: {xyz: [8, 4, 0]}, start: [0, 0, 0, 0, 0, 0], goal: [-1, 0, 0.5, 0, 0, 0.5]}
planner: {time_step: 0.1, seed: 1}
)";

inline const Scenario& scenario() {
  static const Scenario sc = io::parse_scenario(kScenarioYaml, "fuzz-cell", empty_dir());
  return sc;
}

// An agent of scenario() with its collision checkers.
struct Rig {
  const Agent* agent = nullptr;
  std::shared_ptr<const RobotModel> model;
  std::shared_ptr<const MotionValidator> motion;
};

// The rig of the agent with `dof` degrees of freedom; nullptr if none.
inline const Rig* rig_for(int dof) {
  static const std::map<int, Rig> rigs = [] {
    std::map<int, Rig> out;
    const Scenario& sc = scenario();
    auto world = std::make_shared<const CollisionWorld>(sc.workspace);
    for (const Agent& a : sc.agents) {
      Rig r;
      r.agent = &a;
      r.model = sc.robot_models.at(a.model);
      auto robot = std::make_shared<const MountedRobot>(r.model, a.base);
      auto checker = std::make_shared<const ValidityChecker>(world, robot);
      r.motion = std::make_shared<const MotionValidator>(
          checker, default_motion_resolution(*r.model, *world));
      out.emplace(r.model->dof(), std::move(r));
    }
    return out;
  }();
  const auto it = rigs.find(dof);
  return it == rigs.end() ? nullptr : &it->second;
}

// How many instants validate_plan would sample `plan` at (its default step,
// a tenth of the time step); infinity if that is not finite.
inline double validation_samples(const Plan& plan) {
  double horizon = 0.0;
  for (const AgentPath& a : plan.agents)
    for (const Waypoint& w : a.waypoints) horizon = std::max(horizon, std::fabs(w.t));
  const double samples = horizon / (plan.time_step / 10.0);
  return std::isfinite(samples) ? samples : HUGE_VAL;
}

// Bitwise equality of doubles (NaN equals NaN).
inline bool same(double a, double b) {
  return a == b || (std::isnan(a) && std::isnan(b));
}

inline bool same(const Config& a, const Config& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!same(a[i], b[i])) return false;
  return true;
}

// Same status, algorithm, objective, numbers and paths (not stats, not error).
inline bool same_paths(const Plan& a, const Plan& b, std::string* why) {
  auto no = [&](const std::string& m) {
    *why = m;
    return false;
  };
  if (a.status != b.status) return no("status");
  if (a.algorithm != b.algorithm) return no("algorithm");
  if (a.objective != b.objective) return no("objective");
  if (!same(a.time_step, b.time_step)) return no("time_step");
  if (!same(a.cost, b.cost)) return no("cost");
  if (!same(a.lower_bound, b.lower_bound)) return no("lower_bound");
  if (a.agents.size() != b.agents.size()) return no("number of agents");
  for (size_t i = 0; i < a.agents.size(); ++i) {
    const AgentPath& x = a.agents[i];
    const AgentPath& y = b.agents[i];
    if (x.id != y.id) return no("agent id " + std::to_string(i));
    if (x.waypoints.size() != y.waypoints.size()) return no("waypoints of agent " + x.id);
    for (size_t k = 0; k < x.waypoints.size(); ++k) {
      if (!same(x.waypoints[k].t, y.waypoints[k].t) || !same(x.waypoints[k].q, y.waypoints[k].q))
        return no("waypoint " + std::to_string(k) + " of agent " + x.id);
    }
  }
  return true;
}

}  // namespace mrmp::fuzz
