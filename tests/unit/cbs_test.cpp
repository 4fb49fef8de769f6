// Unit tests of the generic conflict tree (cbs.h) on a toy environment: the
// optional weaker split, taken only when no child of a conflict's split has a
// path and none bypassed.
#include "mrmp/core/cbs.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

namespace mrmp {
namespace {

// Two agents whose cheapest paths (cost 1) conflict. A constraint of strength
// s leaves its agent a path only when s <= `feasible_at` (of cost 2, free of
// the other agent); the conflict's split starts at strength `strength`.
class Toy {
 public:
  using Path = long;  // the path's cost; 0: not planned
  struct Conflict {
    int strength = 0;
  };
  using Constraint = int;  // a strength

  Toy(int strength, int feasible_at) : strength_(strength), feasible_at_(feasible_at) {}
  size_t num_agents() const { return 2; }
  bool stop() const { return false; }
  long path_cost(const Path& p) const { return p; }
  bool low_level(size_t, const std::vector<Constraint>& constraints, const std::vector<Path>&,
                 Path* path) {
    ++low_level_calls;
    long cost = 1;
    for (Constraint c : constraints) {
      if (c > feasible_at_) return false;
      cost = 2;
    }
    *path = cost;
    return true;
  }
  // The agents conflict while both take their cheapest paths.
  std::optional<Conflict> first_conflict(const std::vector<Path>& paths, long* num_conflicts) {
    *num_conflicts = paths[0] == 1 && paths[1] == 1 ? 1 : 0;
    if (*num_conflicts == 0) return std::nullopt;
    return Conflict{strength_};
  }
  std::pair<size_t, size_t> conflict_agents(const Conflict&) const { return {0, 1}; }
  std::vector<CbsChild<Constraint>> constraints_from_conflict(const Conflict& c) const {
    return {{{{0, c.strength}}, false}, {{{1, c.strength}}, false}};
  }
  int low_level_calls = 0;

 private:
  int strength_;
  int feasible_at_;
};

// The same, with strength - 1 as the weaker form, down to 1.
class ToyWithWeaker : public Toy {
 public:
  using Toy::Toy;
  std::optional<Conflict> weaker_conflict(const Conflict& c) const {
    ++asked;
    if (c.strength <= 1) return std::nullopt;
    return Conflict{c.strength - 1};
  }
  mutable int asked = 0;
};

// The conflict tree over `env`, sum of costs, at most 100 nodes, focal bound w.
template <class Env>
CbsResult<long> search(Env& env, double w = 1.0) {
  Cbs<Env> cbs(env, CbsCost::kSumOfCosts, 100, std::numeric_limits<long>::max(), w);
  return cbs.search();
}

TEST(Cbs, WithoutAWeakerFormADeadSplitEndsTheSearch) {
  Toy env(3, 1);
  const auto r = search(env);
  EXPECT_EQ(r.outcome, CbsOutcome::kNoSolution);
  EXPECT_EQ(r.weakened, 0);
  EXPECT_EQ(env.low_level_calls, 4);  // the root's two agents, then both children
}

TEST(Cbs, ADeadSplitIsSplitAgainWeakerUntilAChildHasAPath) {
  for (double w : {1.0, 2.0}) {
    SCOPED_TRACE(w);
    ToyWithWeaker env(3, 1);
    const auto r = search(env, w);
    ASSERT_EQ(r.outcome, CbsOutcome::kSolved);
    EXPECT_EQ(r.weakened, 2);  // strength 3 -> 2 -> 1
    // One agent took the weakest constraint's longer path: cost 1 + 2.
    EXPECT_EQ(r.cost, 3);
    EXPECT_EQ(r.paths[0] + r.paths[1], 3);
  }
}

TEST(Cbs, TheWeakestFormFailingToo) {
  ToyWithWeaker env(3, 0);  // no constraint leaves a path
  const auto r = search(env);
  EXPECT_EQ(r.outcome, CbsOutcome::kNoSolution);
  EXPECT_EQ(r.weakened, 2);
  EXPECT_EQ(env.asked, 3);  // the third answer is none
}

TEST(Cbs, ASplitWithAPathIsNotWeakened) {
  ToyWithWeaker env(1, 1);
  const auto r = search(env);
  ASSERT_EQ(r.outcome, CbsOutcome::kSolved);
  EXPECT_EQ(r.weakened, 0);
  EXPECT_EQ(env.asked, 0);
  EXPECT_EQ(r.cost, 3);
}

// A child that bypasses its parent leaves no children, and may leave the
// parent without a conflict: that is no dead split, and nothing is weakened.
TEST(Cbs, ABypassIsNotADeadSplit) {
  // At w = 2 the first child's cost (3) is within the focal bound (2 x 2) and
  // it clears the only conflict, so it bypasses the root.
  ToyWithWeaker env(1, 1);
  const auto r = search(env, 2.0);
  ASSERT_EQ(r.outcome, CbsOutcome::kSolved);
  EXPECT_EQ(r.weakened, 0);
  EXPECT_EQ(env.asked, 0);
  EXPECT_EQ(r.cost, 3);
  EXPECT_EQ(env.low_level_calls, 3);  // the root's two agents, then the bypassing child
}

// The toy, letting its two agents' low levels run at once (see
// Cbs::concurrent_low_level). Agent 1's call, when a child's, lasts until
// it is abandoned or 200 ms have passed.
class ConcurrentToy : public Toy {
 public:
  using Toy::Toy;
  bool concurrent_low_level(size_t a, size_t b) const { return a != b; }
  bool low_level(size_t agent, const std::vector<Constraint>& constraints,
                 const std::vector<Path>& paths, Path* path) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      threads.emplace_back(agent, std::this_thread::get_id());
      ++calls;
    }
    if (agent == 1 && !constraints.empty()) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
      while (!abandon && std::chrono::steady_clock::now() < until) std::this_thread::yield();
      if (abandon) {
        saw_abandon = true;
        return false;
      }
    }
    Toy toy(1, feasible_at);
    return toy.low_level(agent, constraints, paths, path);
  }
  void abandon_low_level(bool on) { abandon = on; }
  void discard_low_level(size_t agent) { discarded.push_back(agent); }

  int feasible_at = 1;
  std::mutex mutex;
  std::vector<std::pair<size_t, std::thread::id>> threads;  // per call: agent, thread
  int calls = 0;
  std::atomic<bool> abandon{false};
  std::atomic<bool> saw_abandon{false};
  std::vector<size_t> discarded;
};

// Without a bypass both children are planned, the second on the helper, and
// the answer is the one-thread answer.
TEST(CbsConcurrent, TheSecondChildIsPlannedOnTheHelper) {
  Toy alone(1, 1);
  const auto one = search(alone);
  ConcurrentToy env(1, 1);
  const auto r = search(env);
  ASSERT_EQ(r.outcome, one.outcome);
  EXPECT_EQ(r.cost, one.cost);
  EXPECT_EQ(r.paths, one.paths);
  EXPECT_EQ(r.generated, one.generated);
  ASSERT_EQ(env.calls, alone.low_level_calls);  // the root's two agents, then each child's
  const std::thread::id caller = std::this_thread::get_id();
  EXPECT_EQ(env.threads[0].second, caller);
  EXPECT_EQ(env.threads[1].second, caller);
  for (size_t k = 2; k < 4; ++k) {
    EXPECT_EQ(env.threads[k].second == caller, env.threads[k].first == 0) << k;
  }
  EXPECT_TRUE(env.discarded.empty());
  EXPECT_FALSE(env.saw_abandon);
}

// A first child that bypasses its parent: the second child's call, still
// running on the helper, is abandoned and then discarded, and the answer is
// the one-thread answer (see Cbs.ABypassIsNotADeadSplit).
TEST(CbsConcurrent, ASiblingOfABypassIsAbandonedAndDiscarded) {
  Toy alone(1, 1);
  const auto one = search(alone, 2.0);
  ConcurrentToy env(1, 1);
  const auto r = search(env, 2.0);
  ASSERT_EQ(r.outcome, one.outcome);
  EXPECT_EQ(r.cost, one.cost);
  EXPECT_EQ(r.paths, one.paths);
  EXPECT_EQ(env.calls, alone.low_level_calls + 1);  // and the abandoned child
  EXPECT_TRUE(env.saw_abandon);
  EXPECT_EQ(env.discarded, std::vector<size_t>{1});
  EXPECT_FALSE(env.abandon);  // cleared once the helper is idle
}

}  // namespace
}  // namespace mrmp
