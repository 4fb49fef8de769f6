// Unit tests of the generic conflict tree (cbs.h) on a toy environment: the
// optional weaker split, taken only when no child of a conflict's split has a
// path and none bypassed.
#include "mrmp/core/cbs.h"

#include <gtest/gtest.h>

#include <limits>
#include <optional>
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

}  // namespace
}  // namespace mrmp
