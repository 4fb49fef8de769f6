// The limits a planning request must respect.
#pragma once

#include "mrmp/core/input_checks.h"

namespace mrmp {

// Limits a request must respect, else it is rejected as invalid_request.
struct RequestLimits {
  int max_agents = 128;
  double max_time_limit = 3600.0;
  double min_time_step = kMinTimeStep;
  // What one request's conflict trees may hold (MiB), so that a hard
  // request ends with `memory_limit` instead of exhausting the machine.
  double max_tree_memory_mb = 2048.0;
  // Upper bounds on the planner options a request may set (invalid_option
  // past them), so that no request asks for unbounded work or memory.
  int max_roadmap_samples = 100000;
  int max_growth_samples = 100000;
  int max_neighbors = 64;
  int max_conflict_tree_limit = 1 << 20;
  int max_certify_limit = 1 << 20;
  int max_improve_rounds = 1000;
  // A roadmap that holds this many vertices grows no more: a request that
  // needs it to ends with `resource_limit` (status timeout).
  long max_roadmap_vertices = 2000000;
};

}  // namespace mrmp
