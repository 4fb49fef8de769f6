// Unit tests of the generic conflict tree (cbs.h) on a toy environment: the
// optional fallback split, taken only when every child of a conflict's split
// has no path.
#include "mrmp/core/cbs.h"

#include <gtest/gtest.h>

#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace mrmp {
namespace {

// Two agents whose cheapest paths (cost 1) conflict. The primary split
// constrains an agent so strongly that it has no path; the weak constraint
// the fallback gives still leaves it one, of cost 2, free of the other.
class Toy {
 public:
  using Path = long;  // the path's cost; 0: not planned
  struct Conflict {};
  enum class Constraint { kStrong, kWeak };

  size_t num_agents() const { return 2; }
  bool stop() const { return false; }
  long path_cost(const Path& p) const { return p; }
  bool low_level(size_t, const std::vector<Constraint>& constraints, const std::vector<Path>&,
                 Path* path) {
    ++low_level_calls;
    long cost = 1;
    for (Constraint c : constraints) {
      if (c == Constraint::kStrong) return false;
      cost = 2;
    }
    *path = cost;
    return true;
  }
  // The agents conflict while both take their cheapest paths.
  std::optional<Conflict> first_conflict(const std::vector<Path>& paths, long* num_conflicts) {
    *num_conflicts = paths[0] == 1 && paths[1] == 1 ? 1 : 0;
    if (*num_conflicts == 0) return std::nullopt;
    return Conflict{};
  }
  std::pair<size_t, size_t> conflict_agents(const Conflict&) const { return {0, 1}; }
  std::vector<CbsChild<Constraint>> constraints_from_conflict(const Conflict&) const {
    return {{{{0, Constraint::kStrong}}, false}, {{{1, Constraint::kStrong}}, false}};
  }
  int low_level_calls = 0;
};

class ToyWithFallback : public Toy {
 public:
  std::vector<CbsChild<Constraint>> fallback_from_conflict(const Conflict&) const {
    ++fallbacks_asked;
    return {{{{0, Constraint::kWeak}}, false}, {{{1, Constraint::kWeak}}, false}};
  }
  mutable int fallbacks_asked = 0;
};

TEST(Cbs, WithoutAFallbackADeadSplitEndsTheSearch) {
  Toy env;
  Cbs<Toy> cbs(env, CbsCost::kSumOfCosts, 100);
  const auto r = cbs.search();
  EXPECT_EQ(r.outcome, CbsOutcome::kNoSolution);
  EXPECT_EQ(r.fallbacks, 0);
  EXPECT_EQ(env.low_level_calls, 4);  // the root's two agents, then both children
}

TEST(Cbs, ADeadSplitIsSplitAgainByTheFallback) {
  for (double w : {1.0, 2.0}) {
    SCOPED_TRACE(w);
    ToyWithFallback env;
    Cbs<ToyWithFallback> cbs(env, CbsCost::kSumOfCosts, 100, std::numeric_limits<long>::max(), w);
    const auto r = cbs.search();
    ASSERT_EQ(r.outcome, CbsOutcome::kSolved);
    EXPECT_EQ(r.fallbacks, 1);
    EXPECT_EQ(env.fallbacks_asked, 1);
    // One agent took the weak constraint's longer path: cost 1 + 2.
    EXPECT_EQ(r.cost, 3);
    EXPECT_EQ(r.paths[0] + r.paths[1], 3);
  }
}

}  // namespace
}  // namespace mrmp
