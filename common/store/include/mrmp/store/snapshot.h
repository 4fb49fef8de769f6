// The plain in-memory form of a persisted roadmap, and its conversions from
// and to mrmp::Prm. Knows nothing of files: see snapshot_store.h.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mrmp/core/collision.h"
#include "mrmp/core/geometry.h"
#include "mrmp/core/roadmap.h"

namespace mrmp::store {

// Whose roadmap this is. Agents of the same robot model and mounting share a
// roadmap; agent_id is set only for a roadmap that belongs to one agent.
struct RoadmapOwner {
  std::string workspace;
  std::string model;
  Pose mounting;
  std::string agent_id;

  bool operator==(const RoadmapOwner& o) const {
    return workspace == o.workspace && model == o.model && mounting == o.mounting &&
           agent_id == o.agent_id;
  }
};

// See signature.h. `model` covers the robot model's geometry and limits, its
// mounting and the time step; `obstacles` the workspace bounds and obstacles.
struct Signatures {
  uint64_t model = 0;
  uint64_t obstacles = 0;

  bool operator==(const Signatures& o) const {
    return model == o.model && obstacles == o.obstacles;
  }
  bool operator!=(const Signatures& o) const { return !(*this == o); }
};

// kUnknown: not checked against the current workspace (its obstacles changed
// since the check); revalidate() settles it.
enum class ElementState : uint8_t { kValid, kUnknown };

struct SnapshotVertex {
  Config q;
  ElementState state = ElementState::kValid;
};

struct SnapshotEdge {
  int from = -1;
  int to = -1;
  int steps = 1;
  double time = 0.0;
  ElementState state = ElementState::kValid;
};

struct RoadmapSnapshot {
  RoadmapOwner owner;
  Signatures signatures;
  PrmOptions options;  // the sampler: seed, neighbors, time_step
  uint64_t samples_drawn = 0;
  int dof = 0;
  std::vector<SnapshotVertex> vertices;
  // In the order they were added to the roadmap (from < to), so that a
  // restored roadmap has the same adjacency order as the original.
  std::vector<SnapshotEdge> edges;
  int64_t created_unix_ms = 0;
  int64_t updated_unix_ms = 0;
};

// True if some vertex or edge is kUnknown.
bool needs_revalidation(const RoadmapSnapshot& snapshot);
// Marks every vertex and edge kUnknown.
void mark_unknown(RoadmapSnapshot* snapshot);
// Connected components of the snapshot's graph (every vertex and edge counted).
int count_components(const RoadmapSnapshot& snapshot);

// The owner of `prm`'s roadmap: its workspace, model and mounting.
RoadmapOwner owner_of(const Prm& prm, const std::string& agent_id = "");

// Everything needed to resume `prm`: vertices, edges in insertion order,
// sampler state and signatures (computed from prm's model, mounting, time
// step and workspace). Every element is kValid. Timestamps are left 0.
RoadmapSnapshot snapshot_of(const Prm& prm, const std::string& agent_id = "");

// Rebuilds the Prm for `motion` (the same robot model and mounting, checked by
// the caller through the signatures) from `snapshot`, with the snapshot's
// sampler state, so that it grows exactly as the original would have.
// Returns nullptr and sets *error when the snapshot has unknown elements (call
// revalidate() first), the wrong number of degrees of freedom, a vertex outside
// the C-space or workspace bounds (ValidityChecker::check_bounds), or bad indices.
std::unique_ptr<Prm> restore_prm(const RoadmapSnapshot& snapshot,
                                 std::shared_ptr<const MotionValidator> motion,
                                 std::string* error = nullptr);

struct RevalidationReport {
  int vertices_kept = 0;
  int vertices_dropped = 0;
  long edges_kept = 0;
  long edges_dropped = 0;
  int vertices_checked = 0;  // kUnknown vertices checked
  long edges_checked = 0;    // kUnknown edges checked
  bool complete = true;      // false if stop() cut it short; unchecked elements stay kUnknown
};

// Checks every kUnknown vertex (configuration validity) and edge (motion) with
// `motion`, drops the invalid ones (and the edges of dropped vertices),
// renumbers the remaining vertices in their order and marks what was checked
// kValid. kValid elements are trusted, except a kValid vertex outside the
// C-space or workspace bounds, which is dropped (damage). `stop` is polled
// between checks.
RevalidationReport revalidate(RoadmapSnapshot* snapshot, const MotionValidator& motion,
                              const StopFn& stop = nullptr);

}  // namespace mrmp::store
