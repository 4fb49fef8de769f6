// Exports of a roadmap snapshot for `mrmp roadmap export --format json|graphml`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "mrmp/store/snapshot.h"

namespace mrmp::store {

// {"format": "mrmp.roadmap/1", "owner", "signature" (hex strings), "sampler",
//  "dof", "created_unix_ms", "updated_unix_ms", "stats": {vertices, edges,
//  components}, "vertices": [{"id", "q", "valid"}], "edges": [{"from", "to",
//  "steps", "time", "valid"}]}
nlohmann::json to_json(const RoadmapSnapshot& snapshot);

// GraphML 1.0, one undirected graph: nodes "n<i>" with doubles q0..q<dof-1>
// and a validity string; edges with steps, time and validity; the owner and
// sampler as graph data.
std::string to_graphml(const RoadmapSnapshot& snapshot);

}  // namespace mrmp::store
