#include "mrmp/core/planning_team.h"

#include <algorithm>
#include <exception>
#include <thread>
#include <utility>

#include "request_error.h"

namespace mrmp {

using team_detail::invalid;

Team::Team(const Scenario& scenario, RoadmapSet* roadmaps,
           std::shared_ptr<const CollisionWorld> world)
    : scenario_(scenario) {
  if (!roadmaps) {
    own_roadmaps_ = world ? std::make_unique<RoadmapSet>(std::move(world))
                          : std::make_unique<RoadmapSet>(scenario.workspace);
    roadmaps = own_roadmaps_.get();
  }
  roadmaps_ = roadmaps;
  for (const Agent& a : scenario_.agents) {
    auto robot = std::make_shared<const MountedRobot>(scenario_.robot_models.at(a.model), a.base);
    TeamAgent ta;
    ta.agent = &a;
    ta.robot = robot;
    ta.prm = &roadmaps_->get(roadmap_key(a, robot->model(), scenario_.planner.time_step), robot,
                             scenario_.planner);
    // A request's own setting: a shared roadmap may have been grown either way.
    ta.prm->set_lazy_edges(scenario_.planner.lazy_edges);
    agents_.push_back(ta);
  }
}

void Team::report_progress(const Termination& stop) const {
  if (Progress* p = stop.progress()) {
    long n = 0;
    std::vector<const Prm*> seen;
    for (const TeamAgent& ta : agents_) {
      if (std::find(seen.begin(), seen.end(), ta.prm) != seen.end()) continue;
      seen.push_back(ta.prm);
      n += ta.prm->roadmap().num_vertices();
    }
    p->roadmap_vertices.store(n, std::memory_order_relaxed);
  }
}

namespace {

// Runs grow on each roadmap, up to `threads` at a time (strided, so the
// split does not depend on timing). Distinct roadmaps share only what is
// thread-safe: the collision world and the validity checkers.
void grow_each(const std::vector<Prm*>& prms, int threads, int samples, const StopFn& stop) {
  const size_t n = std::min(prms.size(), static_cast<size_t>(std::max(threads, 1)));
  if (n <= 1) {
    for (Prm* prm : prms) prm->grow(samples, stop);
    return;
  }
  std::vector<std::thread> workers;
  std::vector<std::exception_ptr> errors(n);
  for (size_t w = 0; w < n; ++w) {
    workers.emplace_back([&, w] {
      try {
        for (size_t k = w; k < prms.size(); k += n) prms[k]->grow(samples, stop);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  }
  for (std::thread& t : workers) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

// The roadmaps of these agents, each once (agents may share one), in order.
std::vector<Prm*> distinct_roadmaps(const std::vector<TeamAgent>& team,
                                    const std::vector<size_t>& agents) {
  std::vector<Prm*> prms;
  for (size_t i : agents) {
    if (std::find(prms.begin(), prms.end(), team[i].prm) == prms.end()) prms.push_back(team[i].prm);
  }
  return prms;
}

}  // namespace

std::optional<PlanError> Team::prepare(const Termination& stop, int connect_rounds) {
  const StopFn fn = stop.fn();
  std::vector<size_t> unbuilt;
  for (size_t i = 0; i < agents_.size(); ++i) {
    if (agents_[i].prm->roadmap().num_vertices() == 0) unbuilt.push_back(i);
  }
  const std::vector<Prm*> empty = distinct_roadmaps(agents_, unbuilt);
  grow_each(empty, scenario_.planner.threads, scenario_.planner.roadmap_samples, fn);
  for (Prm* prm : empty) roadmaps_->grew(*prm);
  for (TeamAgent& ta : agents_) {
    ta.start = ta.prm->connect(ta.agent->start).value_or(-1);
    ta.goal = ta.prm->connect(ta.agent->goal).value_or(-1);
    if (ta.start < 0 || ta.goal < 0) {
      return invalid("internal_error", "start or goal rejected by the roadmap", ta.agent->id);
    }
  }
  for (size_t i = 0; i < agents_.size(); ++i) {
    TeamAgent& ta = agents_[i];
    for (int round = 0; !ta.prm->connected(ta.start, ta.goal); ++round) {
      if (stop.stop())
        return invalid(to_string(stop.stop_status()), "stopped while connecting roadmaps",
                       ta.agent->id);
      if (round == connect_rounds) {
        return invalid("infeasible",
                       "start and goal are in different roadmap components after " +
                           std::to_string(ta.prm->samples_drawn()) + " samples",
                       ta.agent->id);
      }
      if (!grow(i, stop)) {
        PlanError e = resource_limit_error();
        e.agent = ta.agent->id;
        return e;
      }
    }
  }
  report_progress(stop);
  return std::nullopt;
}

bool Team::grow(size_t i, const Termination& stop) {
  return grow_agents({i}, stop);
}

PlanError Team::resource_limit_error() const {
  return invalid("resource_limit", "a roadmap reached the daemon's limit of " +
                                       std::to_string(max_roadmap_vertices_) +
                                       " vertices and may grow no more");
}

bool Team::grow_agents(const std::vector<size_t>& agents, const Termination& stop) {
  std::vector<Prm*> prms = distinct_roadmaps(agents_, agents);
  const size_t asked = prms.size();
  prms.erase(std::remove_if(prms.begin(), prms.end(),
                            [&](const Prm* prm) {
                              return prm->roadmap().num_vertices() >= max_roadmap_vertices_;
                            }),
             prms.end());
  if (prms.empty() && asked > 0) return false;
  grow_each(prms, scenario_.planner.threads, scenario_.planner.growth_samples, stop.fn());
  for (Prm* prm : prms) {
    roadmaps_->grew(*prm);
    if (Progress* p = stop.progress()) p->roadmap_growths.fetch_add(1, std::memory_order_relaxed);
  }
  report_progress(stop);
  return true;
}

std::map<std::string, long> Team::roadmap_sizes() const {
  std::map<std::string, long> sizes;
  for (const TeamAgent& ta : agents_) sizes[ta.agent->id] = ta.prm->roadmap().num_vertices();
  return sizes;
}

}  // namespace mrmp
