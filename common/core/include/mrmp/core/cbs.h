// Conflict-Based Search, the high level: a best-first search over a conflict
// tree, generic over the domain. The same search runs CBS-MP on per-agent
// roadmaps and classic CBS on a grid shared by all agents.
//
// Environment contract (every member is required):
//
//   using Path = ...;        // one agent's timed path
//   using Conflict = ...;    // a conflict between two agents' paths
//   using Constraint = ...;  // a constraint on one agent
//
//   size_t num_agents() const;
//   // Plans agent `agent` obeying every constraint in `constraints` (all are
//   // on that agent). `paths` are the node's current paths (entries not yet
//   // planned are empty), which the environment may use to break ties between
//   // equally short paths. Returns false when no path exists within the
//   // search's bounds, or when stop() fired (the search then checks stop()).
//   bool low_level(size_t agent, const std::vector<Constraint>& constraints,
//                  const std::vector<Path>& paths, Path* path);
//   // The agent's cost in integer units (time steps). Non-decreasing as
//   // constraints are added, which makes a node's cost a lower bound of its subtree.
//   long path_cost(const Path& path) const;
//   // The earliest conflict among `paths`, if any, and in `num_conflicts` how
//   // many agent pairs are in conflict (for tie-breaking).
//   std::optional<Conflict> first_conflict(const std::vector<Path>& paths, long* num_conflicts);
//   // The children of a conflict: each adds its (agent, constraint) pairs.
//   // A `lazy` child is planned only when the search reaches it (its parent's
//   // cost is its key until then): for children that are rarely useful but
//   // needed for completeness.
//   std::vector<CbsChild<Constraint>> constraints_from_conflict(const Conflict& conflict) const;
//   // The two agents of a conflict.
//   std::pair<size_t, size_t> conflict_agents(const Conflict& conflict) const;
//   // Deadline or cancellation.
//   bool stop() const;
//
// Optional members (used when present; else first_conflict, and no memory budget):
//
//   // The conflict to split on (e.g. a cardinal one first), in
//   // `num_conflicts` the conflicting pairs, and in `heuristic` an admissible
//   // estimate h >= 0: every conflict-free set of paths below the node (the
//   // node's constraints and more) costs at least the node's cost + h.
//   // `constraints` are the node's, per agent.
//   std::optional<Conflict> choose_conflict(
//       const std::vector<Path>& paths,
//       const std::vector<std::vector<Constraint>>& constraints,
//       long* num_conflicts, long* heuristic);
//
//   // The bytes a path holds, for the tree's memory budget (see Cbs).
//   size_t path_bytes(const Path& path) const;
//
//   // A weaker form of `conflict` (its children constrain less, and still
//   // exclude the conflict found), or none. For a split stronger than the
//   // conflict needs: when no child of a split has a path (and none
//   // bypassed), the node is split again with the weaker form, and again,
//   // before it is given up.
//   std::optional<Conflict> weaker_conflict(const Conflict& conflict) const;
//
//   // For a low level that may return a path costlier than the agent's
//   // cheapest under its constraints (a focal low level, as in ECBS): a lower
//   // bound of that cheapest cost. Nodes are then keyed by the team's sum (or
//   // largest) of these bounds, and focal search compares costs with it.
//   long path_lower_bound(const Path& path) const;
//
//   // Whether low_level may run for agents a and b at the same time, on two
//   // threads. When it does, a split whose first two planned children each
//   // replan one agent, a and b, plans the second on a helper thread beside
//   // the first. Everything else stays on the calling thread, and the
//   // children are taken in their order as before, so the search is the same
//   // (the second child's call is abandoned and discarded when the first is
//   // bypassed, see below).
//   bool concurrent_low_level(size_t a, size_t b) const;
//   // With concurrent_low_level: while set, the call on the helper may give
//   // up and return false, as its path is no longer wanted (the first child
//   // replaced its parent). It is set only while the calling thread waits.
//   void abandon_low_level(bool abandon);
//   // With concurrent_low_level: the call just made on the helper for
//   // `agent` is thrown away. An environment whose low_level has effects
//   // beyond the path (a lazy roadmap's edge checks) undoes them here, so
//   // that the search stays the one-thread search.
//   void discard_low_level(size_t agent);
//
// With choose_conflict, nodes are ordered by cost + h (a child's key is at least its
// parent's, as its subtree is part of the parent's), `cutoff` and
// `lower_bound` apply to that key, and a bypassed node is evaluated again
// under its own constraints. Without it h = 0 and the search is as below.
//
// The conflict tree is explored lowest cost first; among equal costs the node
// with fewer conflicting pairs goes first (ties broken this way keep the
// answer optimal and shrink the tree), then the node generated first, so the
// search is deterministic for a deterministic environment. Conflicts are found
// when a node is generated. The team cost is the sum of the agents' costs or
// the largest.
//
// Bypass (as in ICBS): a child whose new path keeps the parent's cost and has
// fewer conflicting pairs replaces the parent's path instead of branching. Its
// path obeys all of the parent's constraints, so no solution is lost. In focal
// search (as in EECBS) the child's cost need only stay within w times the
// smallest open key.
#pragma once

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <queue>
#include <set>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace mrmp {

namespace cbs_detail {
template <class E, class = void>
struct HasPathBytes : std::false_type {};
template <class E>
struct HasPathBytes<E, std::void_t<decltype(std::declval<const E&>().path_bytes(
                           std::declval<const typename E::Path&>()))>> : std::true_type {};
template <class E, class = void>
struct HasPathLowerBound : std::false_type {};
template <class E>
struct HasPathLowerBound<E, std::void_t<decltype(std::declval<const E&>().path_lower_bound(
                                std::declval<const typename E::Path&>()))>> : std::true_type {};
template <class E, class = void>
struct HasWeakerConflict : std::false_type {};
template <class E>
struct HasWeakerConflict<E, std::void_t<decltype(std::declval<const E&>().weaker_conflict(
                                std::declval<const typename E::Conflict&>()))>> : std::true_type {};
template <class E, class = void>
struct HasConcurrentLowLevel : std::false_type {};
template <class E>
struct HasConcurrentLowLevel<
    E, std::void_t<decltype(std::declval<const E&>().concurrent_low_level(size_t{0}, size_t{0}))>>
    : std::true_type {};
template <class E, class = void>
struct HasChooseConflict : std::false_type {};
template <class E>
struct HasChooseConflict<
    E, std::void_t<decltype(std::declval<E&>().choose_conflict(
           std::declval<const std::vector<typename E::Path>&>(),
           std::declval<const std::vector<std::vector<typename E::Constraint>>&>(),
           std::declval<long*>(), std::declval<long*>()))>> : std::true_type {};

// One helper thread, running one task at a time (see concurrent_low_level).
class Helper {
 public:
  Helper() : thread_([this] { loop(); }) {}
  ~Helper() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  Helper(const Helper&) = delete;
  Helper& operator=(const Helper&) = delete;

  void start(std::function<void()> task) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      task_ = std::move(task);
      busy_ = true;
    }
    wake_.notify_all();
  }
  // Waits for the task; rethrows what it threw.
  void wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return !busy_; });
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  void loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return quit_ || task_; });
      if (!task_) return;
      std::function<void()> task = std::move(task_);
      task_ = nullptr;
      lock.unlock();
      std::exception_ptr error;
      try {
        task();
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      error_ = error;
      busy_ = false;
      done_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::function<void()> task_;
  bool busy_ = false;
  bool quit_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // last: it starts once the rest is built
};
}  // namespace cbs_detail

enum class CbsCost { kSumOfCosts, kMakespan };

enum class CbsOutcome {
  kSolved,       // a conflict-free set of paths, optimal for the environment
  kNoSolution,   // the tree was exhausted: no conflict-free set of paths exists
  kNodeLimit,    // `node_limit` nodes expanded without a solution
  kStopped,      // stop() fired
  kMemoryLimit,  // the tree's nodes reached `memory_budget` bytes without a solution
};

template <class Constraint>
struct CbsChild {
  std::vector<std::pair<size_t, Constraint>> constraints;
  bool lazy = false;
};

template <class Path>
struct CbsResult {
  CbsOutcome outcome = CbsOutcome::kNoSolution;
  std::vector<Path> paths;
  long cost = 0;
  long lower_bound = 0;  // smallest cost left open when the search ended (== cost when solved)
  long expanded = 0;
  long generated = 0;
  long weakened = 0;          // splits retried with weaker_conflict
  std::set<size_t> involved;  // agents that took part in a conflict
};

template <class Environment>
class Cbs {
 public:
  using Path = typename Environment::Path;
  using Constraint = typename Environment::Constraint;

  // Nodes whose cost reaches `cutoff` are dropped: with an incumbent of that
  // cost, the search then only looks for something strictly better, and
  // kNoSolution means there is none.
  //
  // `suboptimality` w >= 1 turns the search into a focal search: it expands,
  // among the open nodes whose cost is at most w times the smallest open key
  // (cost, or the bound of path_lower_bound), the one with the fewest
  // conflicts. w = 1 is plain CBS.
  //
  // `memory_budget` (bytes, 0: none) bounds what the generated nodes hold,
  // counted as each node's own share (its new paths, by the environment's
  // path_bytes, and its constraints), so that a long search cannot exhaust
  // the machine: past it the search ends with kMemoryLimit.
  Cbs(Environment& env, CbsCost cost, long node_limit,
      long cutoff = std::numeric_limits<long>::max(), double suboptimality = 1.0,
      size_t memory_budget = 0)
      : env_(env),
        cost_kind_(cost),
        node_limit_(node_limit),
        cutoff_(cutoff),
        suboptimality_(suboptimality),
        memory_budget_(memory_budget) {}

  // Children planned on the helper so far (see concurrent_low_level).
  long side_by_side() const { return side_by_side_; }

  // Called before each expansion with the nodes expanded so far: false ends
  // the search as stopped (a portfolio's lockstep, see plan_cbs_mp).
  void set_expansion_gate(std::function<bool(long)> gate) { gate_ = std::move(gate); }

  CbsResult<Path> search() {
    CbsResult<Path> result;
    const size_t n = env_.num_agents();
    auto root = std::make_shared<Node>();
    root->constraints.resize(n);
    root->paths.resize(n);
    root->costs.resize(n);
    root->bounds.resize(n);
    for (size_t a = 0; a < n; ++a) {
      if (!env_.low_level(a, root->constraints[a], root->paths, &root->paths[a])) {
        result.outcome = env_.stop() ? CbsOutcome::kStopped : CbsOutcome::kNoSolution;
        return result;
      }
      root->costs[a] = env_.path_cost(root->paths[a]);
      root->bounds[a] = path_lower_bound(root->paths[a], root->costs[a]);
    }
    root->cost = team_cost(root->costs);
    root->bound = team_cost(root->bounds);
    evaluate(*root);
    root->id = result.generated++;
    if (root->key() >= cutoff_) return result;
    OpenList open(suboptimality_);
    open.push(root);
    while (!open.empty()) {
      result.lower_bound = open.min_cost();
      if (env_.stop()) {
        result.outcome = CbsOutcome::kStopped;
        return result;
      }
      if (result.expanded >= node_limit_) {
        result.outcome = CbsOutcome::kNodeLimit;
        return result;
      }
      if (memory_budget_ > 0 && bytes_ > memory_budget_) {
        result.outcome = CbsOutcome::kMemoryLimit;
        return result;
      }
      std::shared_ptr<Node> node = open.pop();
      if (!node->planned) {
        // A lazy child reached at its parent's cost: plan it now, and put it
        // back under its real cost.
        const long parent_key = node->key();
        if (plan_child(*node) && pathmax(*node, parent_key) < cutoff_) {
          node->planned = true;
          node->id = result.generated++;
          open.push(std::move(node));
        }
        continue;
      }
      if (gate_ && !gate_(result.expanded)) {
        result.outcome = CbsOutcome::kStopped;
        return result;
      }
      ++result.expanded;
      const auto& conflict = node->conflict;
      if (!conflict) {
        result.outcome = CbsOutcome::kSolved;
        result.paths = std::move(node->paths);
        result.cost = node->cost;
        // In focal search the smallest open key, taken before the pop; else the cost.
        result.lower_bound = std::min(result.lower_bound, node->cost);
        return result;
      }
      const auto [i, j] = env_.conflict_agents(*conflict);
      result.involved.insert(i);
      result.involved.insert(j);
      std::vector<std::shared_ptr<Node>> children;
      bool bypassed = false;
      // Focal search bypasses a child that stays within the bound.
      const bool focal = suboptimality_ > 1.0;
      const double focal_bound =
          suboptimality_ *
          static_cast<double>(open.empty() ? node->key() : std::min(open.min_cost(), node->key()));
      // The children of `specs` that have a path (or are lazy), into
      // `children`; a bypass ends it early and sets `bypassed`.
      auto split = [&](std::vector<CbsChild<Constraint>> specs) {
        std::vector<std::shared_ptr<Node>> made;
        for (auto& spec : specs) {
          auto child = std::make_shared<Node>(*node);
          child->replan.clear();
          for (auto& [agent, constraint] : spec.constraints) {
            child->constraints[agent].push_back(std::move(constraint));
            if (std::find(child->replan.begin(), child->replan.end(), agent) ==
                child->replan.end()) {
              child->replan.push_back(agent);
            }
          }
          if (spec.lazy) {
            child->planned = false;
            child->num_conflicts =
                std::numeric_limits<long>::max();  // after planned nodes of equal cost
          }
          made.push_back(std::move(child));
        }
        Ahead ahead(*this, made);
        for (std::shared_ptr<Node>& child : made) {
          if (!child->planned) {
            children.push_back(std::move(child));
            continue;
          }
          if (!(child == ahead.node ? ahead.finish() : plan_child(*child))) {
            if (env_.stop()) return;
            continue;  // this branch has no solution
          }
          if (child->replan.size() == 1 && child->num_conflicts < node->num_conflicts &&
              (focal ? static_cast<double>(child->cost) <= focal_bound
                     : child->cost == node->cost)) {
            const size_t agent = child->replan.front();
            node->paths[agent] = std::move(child->paths[agent]);
            node->costs[agent] = child->costs[agent];
            node->cost = child->cost;
            // In focal search the agent keeps its bound: the child's holds
            // under the child's constraints, more than the node's.
            if (!focal) {
              node->bound = child->bound;
              node->bounds[agent] = child->bounds[agent];
            }
            if constexpr (kHasChoose) {
              const long key = node->key();
              evaluate(*node);
              node->h = std::max(node->h, key - node->bound);
            } else {
              node->conflict = std::move(child->conflict);
              node->num_conflicts = child->num_conflicts;
            }
            open.push(node);
            --result.expanded;  // the node goes back to the open list
            bypassed = true;
            break;
          }
          children.push_back(std::move(child));
        }
      };
      split(env_.constraints_from_conflict(*conflict));
      if constexpr (cbs_detail::HasWeakerConflict<Environment>::value) {
        // A split that is stronger than the conflict demands (constraints
        // over a whole collision interval) may leave neither child a path
        // where a weaker one would: split again with less, down to the
        // environment's weakest, before giving the node up.
        // (After a bypass the node's conflict is its new one, or none.)
        if (!bypassed && children.empty()) {
          for (auto weaker = env_.weaker_conflict(*conflict);
               weaker && children.empty() && !bypassed && !env_.stop();
               weaker = env_.weaker_conflict(*weaker)) {
            ++result.weakened;
            split(env_.constraints_from_conflict(*weaker));
          }
        }
      }
      if (bypassed) continue;
      for (auto& child : children) {
        if constexpr (kHasChoose) {
          if (child->planned) child->h = std::max(child->h, node->key() - child->bound);
        }
        if (child->key() >= cutoff_) continue;
        child->id = result.generated++;
        open.push(std::move(child));
      }
    }
    result.outcome = env_.stop() ? CbsOutcome::kStopped : CbsOutcome::kNoSolution;
    return result;
  }

 private:
  struct Node {
    std::vector<std::vector<Constraint>> constraints;  // per agent
    std::vector<Path> paths;
    std::vector<long> costs;
    std::vector<long> bounds;  // per agent: path_lower_bound, else the cost
    long cost = 0;
    long bound = 0;  // the team's bound from `bounds`: at most the cheapest cost below
    long h = 0;      // from choose_conflict; 0 without it
    std::optional<typename Environment::Conflict> conflict;
    long num_conflicts = 0;
    long id = 0;
    bool planned = true;
    std::vector<size_t> replan;  // agents whose constraints this node added
    long key() const { return bound + h; }
  };

  static constexpr bool kHasChoose = cbs_detail::HasChooseConflict<Environment>::value;

  // The node's key, raised to its parent's (with choose_conflict only).
  static long pathmax(Node& node, long parent_key) {
    if constexpr (kHasChoose) node.h = std::max(node.h, parent_key - node.bound);
    return node.key();
  }

  void evaluate(Node& node) {
    if constexpr (kHasChoose) {
      node.h = 0;
      node.conflict =
          env_.choose_conflict(node.paths, node.constraints, &node.num_conflicts, &node.h);
    } else {
      node.conflict = env_.first_conflict(node.paths, &node.num_conflicts);
    }
  }

  // Open nodes ordered by (cost, conflicts, id); with w > 1 the pick is the
  // fewest conflicts among those within w of the smallest cost.
  class OpenList {
   public:
    explicit OpenList(double w) : w_(w) {}
    bool empty() const { return nodes_.empty(); }
    long min_cost() const { return (*nodes_.begin())->key(); }
    void push(std::shared_ptr<Node> n) { nodes_.insert(std::move(n)); }
    std::shared_ptr<Node> pop() {
      auto best = nodes_.begin();
      if (w_ > 1.0) {
        const double bound = w_ * static_cast<double>(min_cost());
        // The smallest key's node may itself cost more than the bound (a
        // focal low level's path): then it is the pick only if none in focal.
        bool any = false;
        for (auto it = nodes_.begin();
             it != nodes_.end() && static_cast<double>((*it)->key()) <= bound; ++it) {
          if (static_cast<double>((*it)->cost) > bound) continue;
          if (!any || (*it)->num_conflicts < (*best)->num_conflicts) best = it;
          any = true;
        }
      }
      std::shared_ptr<Node> n = *best;
      nodes_.erase(best);
      return n;
    }

   private:
    struct Less {
      bool operator()(const std::shared_ptr<Node>& a, const std::shared_ptr<Node>& b) const {
        if (a->key() != b->key()) return a->key() < b->key();
        if (a->num_conflicts != b->num_conflicts) return a->num_conflicts < b->num_conflicts;
        return a->id < b->id;
      }
    };
    double w_;
    std::set<std::shared_ptr<Node>, Less> nodes_;
  };

  // Replans the agents a child constrained; false if one has no path.
  bool plan_child(Node& child) {
    count_node(child);
    if (!plan_paths(child)) return false;
    finish_child(child);
    return true;
  }
  void count_node(const Node& child) {
    bytes_ += sizeof(Node) + child.paths.size() * sizeof(Path);
    for (const auto& cs : child.constraints) bytes_ += cs.size() * sizeof(Constraint);
  }
  // The low level of plan_child: touches the child and env_.low_level only,
  // so that it may run on the helper (see Ahead).
  bool plan_paths(Node& child) {
    for (size_t agent : child.replan) {
      if (!env_.low_level(agent, child.constraints[agent], child.paths, &child.paths[agent]))
        return false;
      child.costs[agent] = env_.path_cost(child.paths[agent]);
      child.bounds[agent] = path_lower_bound(child.paths[agent], child.costs[agent]);
    }
    return true;
  }
  void finish_child(Node& child) {
    if constexpr (cbs_detail::HasPathBytes<Environment>::value) {
      for (size_t agent : child.replan) bytes_ += env_.path_bytes(child.paths[agent]);
    }
    child.cost = team_cost(child.costs);
    child.bound = team_cost(child.bounds);
    evaluate(child);
  }

  // A split's second planned child, planned on the helper while the calling
  // thread plans the first, when each replans one agent and the environment
  // lets the two run at once (see concurrent_low_level). `node` is that
  // child, or null; finish() takes its outcome as plan_child's. Leaving the
  // split early (a bypass, stop()) waits for the helper, which holds the child.
  class Ahead {
   public:
    Ahead(Cbs& cbs, const std::vector<std::shared_ptr<Node>>& made) : cbs_(cbs) {
      if constexpr (cbs_detail::HasConcurrentLowLevel<Environment>::value) {
        const Node* first = nullptr;
        for (const std::shared_ptr<Node>& child : made) {
          if (!child->planned) continue;
          if (!first) {
            first = child.get();
            continue;
          }
          if (first->replan.size() == 1 && child->replan.size() == 1 &&
              cbs.env_.concurrent_low_level(first->replan.front(), child->replan.front())) {
            node = child;
          }
          break;
        }
        if (!node) return;
        if (!cbs.helper_) cbs.helper_ = std::make_unique<cbs_detail::Helper>();
        cbs.count_node(*node);
        ++cbs.side_by_side_;
        Node* target = node.get();
        cbs.helper_->start([this, target] { ok_ = cbs_.plan_paths(*target); });
        running_ = true;
      }
    }
    ~Ahead() {
      if constexpr (cbs_detail::HasConcurrentLowLevel<Environment>::value) {
        if (!running_) return;
        // The split ended early (a bypass, stop()): the child is not wanted.
        cbs_.env_.abandon_low_level(true);
        try {
          cbs_.helper_->wait();
        } catch (...) {  // nor is its error
        }
        cbs_.env_.abandon_low_level(false);
        cbs_.env_.discard_low_level(node->replan.front());
      }
    }
    Ahead(const Ahead&) = delete;
    Ahead& operator=(const Ahead&) = delete;

    bool finish() {
      running_ = false;
      cbs_.helper_->wait();
      if (ok_) cbs_.finish_child(*node);
      return ok_;
    }

    std::shared_ptr<Node> node;

   private:
    Cbs& cbs_;
    bool ok_ = false;
    bool running_ = false;
  };

  long path_lower_bound(const Path& path, long cost) const {
    if constexpr (cbs_detail::HasPathLowerBound<Environment>::value) {
      return std::min(cost, env_.path_lower_bound(path));
    } else {
      return cost;
    }
  }

  long team_cost(const std::vector<long>& costs) const {
    long c = 0;
    for (long x : costs) c = cost_kind_ == CbsCost::kSumOfCosts ? c + x : std::max(c, x);
    return c;
  }

  Environment& env_;
  CbsCost cost_kind_;
  long node_limit_;
  long cutoff_;
  double suboptimality_;
  size_t memory_budget_;
  size_t bytes_ = 0;  // what the generated nodes hold (an upper estimate)
  long side_by_side_ = 0;
  std::function<bool(long)> gate_;
  std::unique_ptr<cbs_detail::Helper> helper_;  // see Ahead; last, so it stops first
};

}  // namespace mrmp
