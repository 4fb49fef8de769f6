#include "mrmp/store/snapshot.h"

#include <numeric>
#include <string>
#include <utility>

#include "mrmp/store/signature.h"

namespace mrmp::store {

namespace {

void set_error(std::string* error, std::string message) {
  if (error) *error = std::move(message);
}

int find_root(std::vector<int>& parent, int v) {
  while (parent[static_cast<size_t>(v)] != v) {
    parent[static_cast<size_t>(v)] = parent[static_cast<size_t>(parent[static_cast<size_t>(v)])];
    v = parent[static_cast<size_t>(v)];
  }
  return v;
}

}  // namespace

bool needs_revalidation(const RoadmapSnapshot& snapshot) {
  for (const SnapshotVertex& v : snapshot.vertices)
    if (v.state == ElementState::kUnknown) return true;
  for (const SnapshotEdge& e : snapshot.edges)
    if (e.state == ElementState::kUnknown) return true;
  return false;
}

void mark_unknown(RoadmapSnapshot* snapshot) {
  for (SnapshotVertex& v : snapshot->vertices) v.state = ElementState::kUnknown;
  for (SnapshotEdge& e : snapshot->edges) e.state = ElementState::kUnknown;
}

int count_components(const RoadmapSnapshot& snapshot) {
  const int n = static_cast<int>(snapshot.vertices.size());
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  int components = n;
  for (const SnapshotEdge& e : snapshot.edges) {
    if (e.from < 0 || e.to < 0 || e.from >= n || e.to >= n) continue;
    const int a = find_root(parent, e.from), b = find_root(parent, e.to);
    if (a != b) {
      parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
      --components;
    }
  }
  return components;
}

RoadmapOwner owner_of(const Prm& prm, const std::string& agent_id) {
  const ValidityChecker& checker = prm.motion().checker();
  RoadmapOwner owner;
  owner.workspace = checker.world().workspace().name;
  owner.model = prm.model().name();
  owner.mounting = checker.robot().base_pose();
  owner.agent_id = agent_id;
  return owner;
}

RoadmapSnapshot snapshot_of(const Prm& prm, const std::string& agent_id) {
  RoadmapSnapshot s;
  s.owner = owner_of(prm, agent_id);
  s.signatures = signatures_of(prm);
  s.options = prm.options();
  s.samples_drawn = prm.samples_drawn();
  s.dof = prm.model().dof();
  const Roadmap& rm = prm.roadmap();
  s.vertices.reserve(static_cast<size_t>(rm.num_vertices()));
  s.edges.reserve(static_cast<size_t>(rm.num_edges()));
  // An edge is added while its newer endpoint is linked, before any later
  // vertex exists; so the edges of v towards older vertices, in v's adjacency
  // order, for v = 0, 1, ..., are the insertion order. A lazy roadmap's
  // unchecked edges are stored unknown, so that loading checks them.
  for (int v = 0; v < rm.num_vertices(); ++v) {
    s.vertices.push_back({rm.vertex(v), ElementState::kValid});
    for (const RoadmapEdge& e : rm.edges(v)) {
      if (e.to < v) {
        s.edges.push_back(
            {e.to, v, e.steps, e.time, e.checked ? ElementState::kValid : ElementState::kUnknown});
      }
    }
  }
  return s;
}

std::unique_ptr<Prm> restore_prm(const RoadmapSnapshot& snapshot,
                                 std::shared_ptr<const MotionValidator> motion,
                                 std::string* error) {
  if (!motion) {
    set_error(error, "no motion validator");
    return nullptr;
  }
  const RobotModel& model = motion->checker().robot().model();
  if (snapshot.dof != model.dof()) {
    set_error(error, "snapshot has " + std::to_string(snapshot.dof) +
                         " degrees of freedom, model '" + model.name() + "' has " +
                         std::to_string(model.dof()));
    return nullptr;
  }
  if (needs_revalidation(snapshot)) {
    set_error(error, "snapshot has unknown vertices or edges: revalidate it first");
    return nullptr;
  }
  Roadmap roadmap(model);
  const ValidityChecker& checker = motion->checker();
  for (size_t i = 0; i < snapshot.vertices.size(); ++i) {
    const Config& q = snapshot.vertices[i].q;
    if (q.size() != model.dof()) {
      set_error(error, "vertex " + std::to_string(i) + " has " + std::to_string(q.size()) +
                           " coordinates, expected " + std::to_string(model.dof()));
      return nullptr;
    }
    // Every vertex the Prm added was valid, so within the C-space and
    // workspace bounds (revalidate() drops those that are not): a vertex
    // outside them is damage, and far-off coordinates would overflow the
    // step counts of the edges grown to it.
    const Validity bounds = checker.check_bounds(q);
    if (bounds != Validity::kValid) {
      set_error(error, "vertex " + std::to_string(i) + " is not a configuration of the robot (" +
                           to_string(bounds) + ")");
      return nullptr;
    }
    roadmap.add_vertex(q);
  }
  const int n = roadmap.num_vertices();
  for (size_t i = 0; i < snapshot.edges.size(); ++i) {
    const SnapshotEdge& e = snapshot.edges[i];
    if (e.from < 0 || e.to < 0 || e.from >= n || e.to >= n || e.from == e.to || e.steps < 1) {
      set_error(error, "edge " + std::to_string(i) + " (" + std::to_string(e.from) + ", " +
                           std::to_string(e.to) + ", " + std::to_string(e.steps) +
                           " steps) is not an edge of a roadmap of " + std::to_string(n) +
                           " vertices");
      return nullptr;
    }
    if (roadmap.has_edge(e.from, e.to)) {
      set_error(error, "edge " + std::to_string(i) + " repeats (" + std::to_string(e.from) + ", " +
                           std::to_string(e.to) + ")");
      return nullptr;
    }
    roadmap.add_edge(e.from, e.to, e.steps, e.time);
  }
  return std::make_unique<Prm>(std::move(motion), snapshot.options, std::move(roadmap),
                               snapshot.samples_drawn);
}

RevalidationReport revalidate(RoadmapSnapshot* snapshot, const MotionValidator& motion,
                              const StopFn& stop) {
  RevalidationReport report;
  const ValidityChecker& checker = motion.checker();
  const int dof = checker.robot().model().dof();

  // Vertices first: an edge is only worth checking between surviving vertices.
  std::vector<int> renumber(snapshot->vertices.size(), -1);
  std::vector<SnapshotVertex> vertices;
  vertices.reserve(snapshot->vertices.size());
  for (size_t i = 0; i < snapshot->vertices.size(); ++i) {
    SnapshotVertex& v = snapshot->vertices[i];
    // A vertex stored valid is trusted, but only within the bounds (a cheap
    // check): outside them it is damage, and the motions checked to it could
    // be as long as its coordinates are large.
    if (v.state == ElementState::kValid && checker.check_bounds(v.q) != Validity::kValid) {
      ++report.vertices_dropped;
      continue;
    }
    if (v.state == ElementState::kUnknown && report.complete) {
      if (stop && stop()) {
        report.complete = false;
      } else {
        ++report.vertices_checked;
        if (v.q.size() != dof || !checker.is_valid(v.q)) {
          ++report.vertices_dropped;
          continue;
        }
        v.state = ElementState::kValid;
      }
    }
    renumber[i] = static_cast<int>(vertices.size());
    vertices.push_back(std::move(v));
  }
  report.vertices_kept = static_cast<int>(vertices.size());

  std::vector<SnapshotEdge> edges;
  edges.reserve(snapshot->edges.size());
  const auto n_old = static_cast<int>(snapshot->vertices.size());
  for (SnapshotEdge e : snapshot->edges) {
    if (e.from < 0 || e.to < 0 || e.from >= n_old || e.to >= n_old) {
      ++report.edges_dropped;
      continue;
    }
    const int a = renumber[static_cast<size_t>(e.from)];
    const int b = renumber[static_cast<size_t>(e.to)];
    if (a < 0 || b < 0) {
      ++report.edges_dropped;
      continue;
    }
    e.from = a;
    e.to = b;
    if (e.state == ElementState::kUnknown && report.complete) {
      if (stop && stop()) {
        report.complete = false;
      } else {
        ++report.edges_checked;
        const bool ends_checked = vertices[static_cast<size_t>(a)].state == ElementState::kValid &&
                                  vertices[static_cast<size_t>(b)].state == ElementState::kValid;
        // check_motion assumes valid endpoints; with an unchecked endpoint the
        // edge stays unknown for the next call.
        if (ends_checked) {
          if (!motion.check_motion(vertices[static_cast<size_t>(a)].q,
                                   vertices[static_cast<size_t>(b)].q, e.steps)) {
            ++report.edges_dropped;
            continue;
          }
          e.state = ElementState::kValid;
        } else {
          --report.edges_checked;
        }
      }
    }
    edges.push_back(e);
  }
  report.edges_kept = static_cast<long>(edges.size());
  snapshot->vertices = std::move(vertices);
  snapshot->edges = std::move(edges);
  return report;
}

}  // namespace mrmp::store
