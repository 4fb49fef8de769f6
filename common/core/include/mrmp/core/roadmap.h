// Per-agent probabilistic roadmaps. Edges carry their duration in whole time
// steps, so that paths of different robots can be synchronized step by step.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "mrmp/core/collision.h"
#include "mrmp/core/robot_model.h"

namespace mrmp {

// Returns true when work must stop (deadline passed or request cancelled).
using StopFn = std::function<bool()>;

struct RoadmapEdge {
  int to = -1;
  int steps = 1;      // duration in time steps, at least 1
  double time = 0.0;  // full-speed motion time in seconds (<= steps * time_step)
  // False for an edge a lazy PRM added without checking its motion (see
  // Prm::set_lazy_edges); the first path that uses it checks it.
  bool checked = true;
};

// k-nearest index over roadmap vertices (nanoflann), in a space where each
// dimension is scaled by 1 / max_velocity and wrapped angles are embedded on a
// circle, so that "near" means "quick to reach".
class NearestNeighbors {
 public:
  struct Dimension {
    double scale = 1.0;  // 1 / max_velocity
    bool wrapped = false;
  };
  static std::vector<Dimension> dimensions_of(const RobotModel& model);

  explicit NearestNeighbors(std::vector<Dimension> dimensions);
  ~NearestNeighbors();
  NearestNeighbors(const NearestNeighbors&) = delete;
  NearestNeighbors& operator=(const NearestNeighbors&) = delete;
  NearestNeighbors(NearestNeighbors&&) noexcept;

  void add(const Config& q);
  // Up to k nearest vertex ids, nearest first.
  std::vector<int> nearest(const Config& q, int k) const;
  size_t size() const;

 private:
  struct Index;
  std::vector<double> embed(const Config& q) const;
  std::vector<Dimension> dims_;
  std::unique_ptr<Index> index_;
};

// An edge remove_edge took out, and where: restore_edge puts it back.
struct RemovedEdge {
  int a = -1, b = -1;  // a == -1: there was no such edge
  RoadmapEdge ab, ba;
  size_t at_a = 0, at_b = 0;  // its places in a's and b's adjacency lists
};

class Roadmap {
 public:
  explicit Roadmap(const RobotModel& model) : nn_(NearestNeighbors::dimensions_of(model)) {}
  // A roadmap over another space, e.g. a team's joint configurations.
  explicit Roadmap(std::vector<NearestNeighbors::Dimension> dimensions)
      : nn_(std::move(dimensions)) {}

  int add_vertex(const Config& q);
  void add_edge(int a, int b, int steps, double time, bool checked = true);
  // A lazy edge's check: found valid, it is marked checked; found invalid,
  // it is removed (the other edges keep their adjacency order).
  void mark_checked(int a, int b);
  RemovedEdge remove_edge(int a, int b);
  // Undoes remove_edge: the edge is back in both adjacency lists where it
  // was, so the roadmap is the one before (edges removed since must be
  // restored first, last removed first).
  void restore_edge(const RemovedEdge& removed);

  int num_vertices() const { return static_cast<int>(vertices_.size()); }
  long num_edges() const { return num_edges_; }
  long num_unchecked_edges() const { return num_unchecked_; }
  // Changes with every vertex or edge added or removed (not with a check that
  // passes): what a cache of searches over the roadmap is valid for.
  uint64_t revision() const { return revision_; }
  const Config& vertex(int v) const { return vertices_[static_cast<size_t>(v)]; }
  const std::vector<RoadmapEdge>& edges(int v) const { return adjacency_[static_cast<size_t>(v)]; }
  bool has_edge(int a, int b) const { return edge(a, b) != nullptr; }
  // The edge from a to b, or nullptr.
  const RoadmapEdge* edge(int a, int b) const;
  int component(int v) const;
  bool same_component(int a, int b) const { return component(a) == component(b); }
  int num_components() const;
  std::vector<int> nearest(const Config& q, int k) const { return nn_.nearest(q, k); }

 private:
  RoadmapEdge* find_edge(int a, int b) {
    return const_cast<RoadmapEdge*>(static_cast<const Roadmap*>(this)->edge(a, b));
  }
  // Union-find: merges a's and b's components.
  void join(int a, int b) const;
  void rebuild_components() const;

  std::vector<Config> vertices_;
  std::vector<std::vector<RoadmapEdge>> adjacency_;
  mutable std::vector<int> parent_;  // union-find
  long num_edges_ = 0;
  long num_unchecked_ = 0;
  mutable int num_components_ = 0;
  // A removed edge may split a component, which a union-find cannot undo:
  // the components are rebuilt from the edges when next asked for.
  mutable bool components_stale_ = false;
  uint64_t revision_ = 0;
  NearestNeighbors nn_;
};

// Sample `index` of the uniform sequence `seed` in the box [lo, hi]: a pure
// function of its arguments, the same on every platform.
Config uniform_sample(uint64_t seed, uint64_t index, const Config& lo, const Config& hi);

struct PrmOptions {
  double time_step = 0.1;
  int neighbors = 10;
  uint64_t seed = 1;
  // Edge checks skip sampled configurations that a clearance certificate
  // proves free (see check_edge). Off: every sampled configuration is checked.
  // Either way the roadmap is the same.
  bool clearance_certificates = true;
};

// The edge check of Prm: exactly the verdict of motion.check_motion(a, b,
// steps), i.e. whether every configuration check_motion samples is valid. With
// `certify`, a distance query at a sampled configuration gives the robot's
// clearance from the obstacles, and the sampled configurations closer along
// the segment than clearance / max_displacement(a, b) skip their obstacle
// checks; where the clearance is too small they are checked as check_motion
// checks them. Among sparse obstacles most checks are skipped (the `prm` row
// of docs/benchmarks.md compares the two).
bool check_edge(const MotionValidator& motion, const Config& a, const Config& b, int steps,
                bool certify = true);

// Fewest steps from every vertex to one goal vertex (-1 where unreachable):
// the low level's admissible heuristic.
struct StepsToGoal {
  std::vector<int> steps;
  int max_steps = 0;  // over reachable vertices
};

// The most time steps a roadmap edge may take: Prm::steps_for saturates here
// (far-apart configurations or a tiny time step would overflow an int) and
// Prm adds no edge that long.
constexpr int kMaxEdgeSteps = 1 << 20;

// Seeded uniform-sampling PRM with k-nearest connection. Sample i is a pure
// function of (seed, i), so a roadmap can be resumed from (seed, samples drawn).
class Prm {
 public:
  Prm(std::shared_ptr<const MotionValidator> motion, PrmOptions options);
  // Resumes a stored roadmap: `roadmap` was built for this robot and world, and
  // the sampler continues after `samples_drawn` samples of options.seed.
  Prm(std::shared_ptr<const MotionValidator> motion, PrmOptions options, Roadmap roadmap,
      uint64_t samples_drawn);

  // Draws `samples` more samples; returns how many became vertices.
  int grow(int samples, const StopFn& stop = nullptr);
  // Grows until `seconds` have passed (or stop()); returns vertices added.
  int grow_for(double seconds, const StopFn& stop = nullptr);
  // Adds q as a vertex connected to its neighbours, or returns the existing
  // vertex at q. std::nullopt if q is invalid.
  std::optional<int> connect(const Config& q);

  // Lazy PRM (Bohlin and Kavraki): with lazy edges, grow() and connect() add
  // an edge between valid neighbours without checking its motion, and a path
  // a search finds is checked edge by edge (check_walk) before anyone uses
  // it. A search over the lazy roadmap searches a superset of the checked
  // one, so its costs are lower bounds there; a walk whose edges all pass is
  // a walk of the checked roadmap. Off by default; a request sets it (see
  // PlannerOptions::lazy_edges), and it does not change what a check decides.
  void set_lazy_edges(bool lazy) { lazy_edges_ = lazy; }
  bool lazy_edges() const { return lazy_edges_; }
  // Checks every unchecked edge between consecutive vertices of `walk` (a
  // vertex repeated is a wait): marks those that pass, removes those that
  // fail. True if every edge of the walk is now checked and valid.
  // With `removed`, the edges removed are appended to it (see restore_edges).
  bool check_walk(const std::vector<int>& walk, std::vector<RemovedEdge>* removed = nullptr);
  // Puts back edges check_walk removed, last removed first: for a search
  // whose answer is thrown away and must leave the roadmap as it found it
  // (see Cbs::concurrent_low_level). The checks that passed stay marked.
  void restore_edges(const std::vector<RemovedEdge>& removed);
  // Whether a walk of checked edges joins a and b. On a lazy roadmap the
  // components may join them through edges that fail: the fewest-steps walk
  // is checked, until one passes or the components part.
  bool connected(int a, int b);
  // Checks every unchecked edge of the roadmap (until stop()); returns how
  // many were removed.
  long check_all_edges(const StopFn& stop = nullptr);

  const Roadmap& roadmap() const { return roadmap_; }
  const MotionValidator& motion() const { return *motion_; }
  const RobotModel& model() const { return motion_->checker().robot().model(); }
  const PrmOptions& options() const { return options_; }
  uint64_t samples_drawn() const { return samples_drawn_; }
  // Time steps of the straight motion a -> b at full speed: at least 1, at most kMaxEdgeSteps.
  int steps_for(const Config& a, const Config& b) const;
  // Reverse Dijkstra from `goal`, cached per goal until the roadmap changes, so
  // that conflict-tree nodes, re-runs and later requests share it. Thread-safe.
  std::shared_ptr<const StepsToGoal> steps_to(int goal) const;

 private:
  Config sample(uint64_t index) const;
  void link(int v);

  std::shared_ptr<const MotionValidator> motion_;
  PrmOptions options_;
  Roadmap roadmap_;
  uint64_t samples_drawn_ = 0;
  bool lazy_edges_ = false;
  mutable std::mutex cache_mutex_;
  mutable uint64_t cache_version_ = 0;  // the roadmap's revision the cache was built for
  mutable std::map<int, std::shared_ptr<const StepsToGoal>> cache_;
};

}  // namespace mrmp
