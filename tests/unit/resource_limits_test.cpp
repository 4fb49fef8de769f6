// RequestLimits: upper bounds on planner options, and the roadmap size past
// which no roadmap grows (resource_limit), for every planner.
#include <gtest/gtest.h>

#include "mrmp/core/planner.h"
#include "mrmp/core/team.h"
#include "mrmp/io/scenario_loader.h"

namespace mrmp {
namespace {

Scenario demo() {
  return io::load_scenario(std::string(MRMP_SOURCE_DIR) + "/examples/demo.yaml");
}

TEST(RequestLimits, OptionsPastTheirBoundsAreInvalid) {
  const RequestLimits limits;
  struct Case {
    const char* name;
    void (*set)(PlannerOptions&);
  };
  const Case cases[] = {
      {"roadmap.samples", [](PlannerOptions& o) { o.roadmap_samples = 100001; }},
      {"roadmap.growth_samples", [](PlannerOptions& o) { o.growth_samples = 100001; }},
      {"roadmap.neighbors", [](PlannerOptions& o) { o.neighbors = 65; }},
      {"conflict_tree_limit", [](PlannerOptions& o) { o.conflict_tree_limit = (1 << 20) + 1; }},
      {"experimental.certify_limit", [](PlannerOptions& o) { o.certify_limit = (1 << 20) + 1; }},
      {"focal.improve_rounds", [](PlannerOptions& o) { o.improve_rounds = 1001; }},
  };
  Scenario sc = demo();
  EXPECT_FALSE(Team::check_request(sc, limits));
  for (const Case& c : cases) {
    Scenario bad = sc;
    c.set(bad.planner);
    auto e = Team::check_request(bad, limits);
    ASSERT_TRUE(e) << c.name;
    EXPECT_EQ(e->code, "invalid_option");
    EXPECT_NE(e->message.find(c.name), std::string::npos) << e->message;
  }
}

// Requests whose tiny initial roadmaps must grow to be solved: with a vertex
// cap at that size, the planner ends with resource_limit instead.
TEST(RequestLimits, ARoadmapAtTheVertexCapGrowsNoMore) {
  const std::pair<const char*, Algorithm> cases[] = {{"crossing-8.yaml", Algorithm::kCbsMp},
                                                     {"demo.yaml", Algorithm::kCompositePrm}};
  for (const auto& [file, alg] : cases) {
    SCOPED_TRACE(file);
    Scenario sc = io::load_scenario(std::string(MRMP_SOURCE_DIR) + "/examples/" + file);
    sc.planner.algorithm = alg;
    sc.planner.roadmap_samples = 1;
    sc.planner.growth_samples = 50;
    sc.planner.time_limit = 60;
    const Plan free = plan_team(sc, PlanContext{});
    ASSERT_EQ(free.status, Status::kSolved) << (free.error ? free.error->message : "");
    ASSERT_GT(free.stats.roadmap_growths, 0) << "the case does not need growth";
    PlanContext capped;
    capped.limits.max_roadmap_vertices = 3;
    const Plan p = plan_team(sc, capped);
    ASSERT_TRUE(p.error) << "solved under the cap";
    EXPECT_EQ(p.error->code, "resource_limit") << p.error->message;
    EXPECT_EQ(p.status, Status::kTimeout);
  }
}

}  // namespace
}  // namespace mrmp
