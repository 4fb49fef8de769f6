// A team planning problem prepared for the planners: the collision world,
// each agent's mounted robot, checkers and roadmap. Agents of the same robot
// model and mounting share one roadmap.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mrmp/core/collision.h"
#include "mrmp/core/input_checks.h"
#include "mrmp/core/plan.h"
#include "mrmp/core/plan_memo.h"
#include "mrmp/core/roadmap.h"
#include "mrmp/core/scenario.h"
#include "mrmp/core/space_time_search.h"

namespace mrmp {

// The status that goes with an error code of check_request() or prepare().
Status status_for_error(const std::string& code);

// A plan that failed with `status` for the reason in `error`.
Plan failed_plan(Status status, PlanError error);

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

// Live counters of a running request, written by the planner and read by
// another thread (the daemon publishes them as request progress).
struct Progress {
  std::atomic<long> conflict_tree_nodes{0};
  std::atomic<long> roadmap_vertices{0};  // sum over the team's roadmaps
  std::atomic<int> roadmap_growths{0};
  std::atomic<double> best_cost{0.0};  // 0 until a plan is known
  std::atomic<double> lower_bound{0.0};
};

// Deadline and cancellation, checked inside every planner loop.
class Termination {
 public:
  // `seconds` is taken as given when in [0, kMaxSeconds]; a negative or NaN
  // one as 0 (already expired) and a larger one as kMaxSeconds, so that the
  // conversion to the clock's ticks never overflows (check_request refuses
  // such time limits; the deadline may be set before it runs).
  static constexpr double kMaxSeconds = 1e8;
  Termination(double seconds, const std::atomic<bool>* cancel, Progress* progress = nullptr)
      : deadline_(std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(seconds >= 0 ? std::min(seconds, kMaxSeconds)
                                                                 : 0.0))),
        cancel_(cancel),
        progress_(progress) {}
  // The outer deadline and cancellation, and also `abort` (a portfolio
  // member's: see plan_cbs_mp), reporting progress to `progress`.
  Termination(const Termination& outer, const std::atomic<bool>* abort, Progress* progress)
      : deadline_(outer.deadline_), cancel_(outer.cancel_), abort_(abort), progress_(progress) {}
  // Where planners report progress; null when nobody listens.
  Progress* progress() const { return progress_; }
  bool cancelled() const { return cancel_ && cancel_->load(std::memory_order_relaxed); }
  bool expired() const { return std::chrono::steady_clock::now() >= deadline_; }
  bool aborted() const { return abort_ && abort_->load(std::memory_order_relaxed); }
  bool stop() const { return cancelled() || aborted() || expired(); }
  StopFn fn() const {
    return [this] { return stop(); };
  }
  Status stop_status() const { return cancelled() ? Status::kCancelled : Status::kTimeout; }
  std::chrono::steady_clock::time_point deadline() const { return deadline_; }

 private:
  std::chrono::steady_clock::time_point deadline_;
  const std::atomic<bool>* cancel_;
  const std::atomic<bool>* abort_ = nullptr;
  Progress* progress_;
};

// The key under which agents share a roadmap: the model, its mounting (for
// arms) and the time step the roadmap's edges are counted in.
std::string roadmap_key(const Agent& agent, const RobotModel& model, double time_step);

// Roadmaps of one workspace, keyed by roadmap_key. A Team builds a private set
// per request; the daemon keeps one per workspace so that roadmaps grow across
// requests. Not thread-safe: one request uses a set at a time.
class RoadmapSet {
 public:
  RoadmapSet(const RoadmapSet&) = delete;
  RoadmapSet& operator=(const RoadmapSet&) = delete;
  explicit RoadmapSet(const Workspace& workspace);
  // On a world already built (of the workspace the set is for).
  explicit RoadmapSet(std::shared_ptr<const CollisionWorld> world);
  const std::shared_ptr<const CollisionWorld>& world() const { return world_; }
  // The roadmap for `key`, created empty (sampler seeded from `seed` and the
  // key) when the set has none.
  Prm& get(const std::string& key, const std::shared_ptr<const MountedRobot>& robot,
           const PlannerOptions& options);
  void put(const std::string& key, std::unique_ptr<Prm> prm);
  // Where a roadmap missing from the set is looked for first (the daemon's
  // snapshot store): given the key, the robot, the options and the motion
  // validator the roadmap must use, returns a stored roadmap or nullptr.
  using Loader = std::function<std::unique_ptr<Prm>(
      const std::string& key, const std::shared_ptr<const MountedRobot>& robot,
      const PlannerOptions& options, std::shared_ptr<const MotionValidator> motion)>;
  void set_loader(Loader loader) { loader_ = std::move(loader); }
  // Called by a planning team each time it built or grew one of these
  // roadmaps, in the planning thread, before planning goes on (the daemon
  // copies a snapshot there and writes it in the background).
  using GrowthObserver = std::function<void(const Prm&)>;
  void set_growth_observer(GrowthObserver observer) { observer_ = std::move(observer); }
  void grew(const Prm& prm) const {
    if (observer_) observer_(prm);
  }
  const std::map<std::string, std::unique_ptr<Prm>>& roadmaps() const { return roadmaps_; }
  long total_vertices() const;
  // Solved plans of requests on these roadmaps (see plan_memo.h).
  PlanMemo& plans() { return plans_; }
  const PlanMemo& plans() const { return plans_; }

 private:
  std::shared_ptr<const CollisionWorld> world_;
  std::map<std::string, std::unique_ptr<Prm>> roadmaps_;
  Loader loader_;
  GrowthObserver observer_;
  PlanMemo plans_;
};

struct TeamAgent {
  const Agent* agent = nullptr;
  std::shared_ptr<const MountedRobot> robot;
  Prm* prm = nullptr;
  int start = -1;  // roadmap vertex
  int goal = -1;
};

// What a request plans with beyond its scenario: cancellation, roadmaps that
// outlive it (the daemon's) and where progress goes. All optional.
struct PlanContext {
  const std::atomic<bool>* cancel = nullptr;
  RoadmapSet* roadmaps = nullptr;  // null: private roadmaps for this request
  Progress* progress = nullptr;
  RequestLimits limits;
  // With roadmaps: answer a repeated request on unchanged roadmaps from the
  // set's plan memo instead of searching again.
  bool reuse_plans = true;
};

class Team {
 public:
  // Checks the request (limits, dimensions, finiteness, valid and separated
  // starts and goals) and builds nothing heavy; see prepare().
  // Cheap checks first (options, numbers and their ranges, models: see
  // input_checks.h), then the collision world, then the starts and goals.
  // With `stop`, the world's construction stops at the deadline (a
  // `timeout` or `cancelled` error). With `world`: *world, when set, is the
  // workspace's world and is used as it is; else the world built here is
  // left in it, for the Team (one build per request, not two).
  static std::optional<PlanError> check_request(
      const Scenario& scenario, const RequestLimits& limits = {}, const Termination* stop = nullptr,
      std::shared_ptr<const CollisionWorld>* world = nullptr);

  // With `roadmaps`, the team plans on (and grows) that set, which must be of
  // the scenario's workspace; without, on a private set built for this
  // request, on `world` when given (check_request's).
  explicit Team(const Scenario& scenario, RoadmapSet* roadmaps = nullptr,
                std::shared_ptr<const CollisionWorld> world = nullptr);

  // Builds the initial roadmaps and connects starts and goals; when a start and
  // goal lie in different components it grows that roadmap a few rounds, then
  // reports infeasible naming the agent.
  std::optional<PlanError> prepare(const Termination& stop, int connect_rounds = 3);

  // Grows the roadmap of agent i by the scenario's growth_samples. False
  // when it holds max_roadmap_vertices already and so did not grow.
  bool grow(size_t i, const Termination& stop);
  // Grows the roadmaps of these agents once each (agents sharing one grow it
  // once), up to planner.threads at a time: each roadmap's growth depends on
  // that roadmap alone, so the roadmaps are the one-thread ones. The set's
  // growth observer is called in the agents' order, on this thread.
  // Roadmaps at max_roadmap_vertices are left as they are; false when no
  // roadmap grew for that reason.
  bool grow_agents(const std::vector<size_t>& agents, const Termination& stop);
  // The roadmap size past which no roadmap of this team grows.
  void set_max_roadmap_vertices(long n) { max_roadmap_vertices_ = n; }
  // The error a planner reports when growth is needed and refused.
  PlanError resource_limit_error() const;

  const Scenario& scenario() const { return scenario_; }
  const PlannerOptions& options() const { return scenario_.planner; }
  std::vector<TeamAgent>& agents() { return agents_; }
  const std::vector<TeamAgent>& agents() const { return agents_; }
  std::map<std::string, long> roadmap_sizes() const;

 private:
  void report_progress(const Termination& stop) const;

  const Scenario& scenario_;
  std::unique_ptr<RoadmapSet> own_roadmaps_;
  RoadmapSet* roadmaps_;
  std::vector<TeamAgent> agents_;
  long max_roadmap_vertices_ = RequestLimits{}.max_roadmap_vertices;
};

// Timed paths of robots treated as moving obstacles, sampled at tenths of a
// time step (the instants at which plans are validated). After its last sample
// a robot stays where it is.
class TimedObstacles {
 public:
  // One robot's timed path, placed at every sample once: `samples[k]` is the
  // configuration at sub-step k, `placed[k]` its shapes there and `boxes[k]`
  // their bounds (a filter in front of the narrow phase).
  struct Track {
    std::shared_ptr<const MountedRobot> robot;
    std::vector<Config> samples;
    std::vector<PlacedRobot> placed;
    std::vector<Aabb> boxes;
  };
  static std::shared_ptr<const Track> track(std::shared_ptr<const MountedRobot> robot,
                                            std::vector<Config> samples);

  explicit TimedObstacles(int substeps_per_step = 10) : substeps_(substeps_per_step) {}
  void add(std::shared_ptr<const MountedRobot> robot, std::vector<Config> samples);
  void add(std::shared_ptr<const Track> track);
  // True if `robot` at q touches any obstacle robot at sub-step k.
  bool collides(const MountedRobot& robot, const Config& q, long substep) const;
  // The same, for the robot already placed, with `box` its bounds there.
  bool collides(const PlacedRobot& robot, const Aabb& box, long substep) const;
  // Last sub-step at which `robot` resting at q touches an obstacle robot, or -1.
  long last_collision(const MountedRobot& robot, const Config& q) const;
  // The first whole step from which `robot` may rest at q for good: after
  // last_collision's sub-step.
  int rest_step(const MountedRobot& robot, const Config& q) const;
  int substeps() const { return substeps_; }
  long horizon() const;  // last sub-step at which any obstacle still moves

 private:
  int substeps_;
  std::vector<std::shared_ptr<const Track>> tracks_;
};

// Configurations of a timed roadmap path at every sub-step up to its arrival.
std::vector<Config> sample_path(const Prm& prm, const std::vector<TimedState>& path, int substeps);

// The earliest-arriving timed walk of `agent` on its roadmap that touches no
// robot of `moving` at any sub-step and comes to rest at its goal no earlier
// than `goal_hold_from` (moving.rest_step of the goal); no walk arriving after
// `max_step` is returned. DecoupledPRM plans each agent this way, and CBS-MP's
// improvement phase replans one. On a lazy roadmap the walk's edges are
// checked, and the search runs again without those that fail.
SpaceTimeResult plan_avoiding(const TeamAgent& agent, const TimedObstacles& moving, bool allow_wait,
                              int goal_hold_from, int max_step, const StopFn& stop);

// A screen for plan_avoiding: the same search, with the moving robots checked
// at whole steps only, on the roadmap as it is (unchecked edges too). Either
// relaxation only lets more walks through, so false means plan_avoiding finds
// no walk either; true (or stopped) means it may.
bool may_avoid(const TeamAgent& agent, const TimedObstacles& moving, bool allow_wait,
               int goal_hold_from, int max_step, const StopFn& stop);

// The roadmap vertices a timed path visits, in order.
std::vector<int> walk_of(const std::vector<TimedState>& path);

// Converts a timed roadmap path into plan waypoints.
AgentPath to_agent_path(const std::string& id, const Prm& prm, const std::vector<TimedState>& path,
                        double time_step);

}  // namespace mrmp
