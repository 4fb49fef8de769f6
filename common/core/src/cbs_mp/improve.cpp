// Focal mode's improvement phase.
#include "mrmp/core/team.h"
#include "query.h"

namespace mrmp::cbs_mp_detail {

// The improvement phase of focal mode: the focal search's plan, made cheaper
// one agent at a time (as a large-neighbourhood search with neighbourhoods of
// one agent). Each round replans, in agent order, every agent that arrives
// later than its shortest walk alone, with the exact low level, against the
// other agents' current paths as moving obstacles at every sub-step (the
// instants at which plans are validated), and keeps the new walk when it
// arrives earlier. So every plan it keeps is conflict-free and no costlier
// than the one before. It ends after a round without a change, after
// `rounds` rounds, or at the deadline (keeping what it has).
void improve_plan(Team& team, const Termination& stop, int rounds,
                  std::vector<std::vector<TimedState>>& paths,
                  const std::vector<RoadmapEnvironment::Path>& planned, CbsMpStats& stats) {
  const auto t0 = Clock::now();
  const int sub = kSubsteps;
  const size_t n = paths.size();
  std::vector<std::shared_ptr<const TimedObstacles::Track>> tracks;
  for (size_t a = 0; a < n; ++a)
    tracks.push_back(TimedObstacles::track(team.agents()[a].robot, planned[a]->samples));
  for (int round = 0; round < rounds; ++round) {
    bool changed = false;
    for (size_t a = 0; a < n && !stop.stop(); ++a) {
      const TeamAgent& ta = team.agents()[a];
      const int arrival = paths[a].back().step;
      const int alone = ta.prm->steps_to(ta.goal)->steps[static_cast<size_t>(ta.start)];
      if (arrival <= alone) continue;
      TimedObstacles moving(sub);
      for (size_t b = 0; b < n; ++b) {
        if (b != a) moving.add(tracks[b]);
      }
      ++stats.improve_calls;
      const int hold = moving.rest_step(*ta.robot, ta.prm->roadmap().vertex(ta.goal));
      // Most replans find nothing earlier, and proving it checks every
      // sub-step of every motion in reach: the whole-step screen proves most
      // of them for a fraction of that.
      if (!may_avoid(ta, moving, team.options().allow_wait, hold, arrival - 1, stop.fn())) {
        ++stats.improve_screened;
        continue;
      }
      SpaceTimeResult r =
          plan_avoiding(ta, moving, team.options().allow_wait, hold, arrival - 1, stop.fn());
      stats.low_level_expansions += r.expansions;
      if (!r.found || r.path.back().step >= arrival) continue;
      paths[a] = std::move(r.path);
      tracks[a] = TimedObstacles::track(ta.robot, sample_path(*ta.prm, paths[a], sub));
      ++stats.improved_paths;
      changed = true;
    }
    if (!changed || stop.stop()) break;
  }
  stats.improve_s += seconds_since(t0);
}

}  // namespace mrmp::cbs_mp_detail
