// The scenario writer's round trip, shared by its tests (scenario_writer_test
// and bench/paper_scenario_writer_test).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "mrmp/core/scenario.h"
#include "mrmp/core/signature.h"
#include "mrmp/io/scenario_loader.h"
#include "mrmp/io/scenario_writer.h"

namespace mrmp::test {

inline void expect_same_options(const PlannerOptions& a, const PlannerOptions& b) {
  EXPECT_EQ(a.algorithm, b.algorithm);
  EXPECT_EQ(a.objective, b.objective);
  EXPECT_EQ(a.time_step, b.time_step);
  EXPECT_EQ(a.conflict_tree_limit, b.conflict_tree_limit);
  EXPECT_EQ(a.time_limit, b.time_limit);
  EXPECT_EQ(a.allow_wait, b.allow_wait);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.roadmap_samples, b.roadmap_samples);
  EXPECT_EQ(a.growth_samples, b.growth_samples);
  EXPECT_EQ(a.neighbors, b.neighbors);
  EXPECT_EQ(a.suboptimality, b.suboptimality);
  EXPECT_EQ(a.low_level_suboptimality, b.low_level_suboptimality);
  EXPECT_EQ(a.certify_limit, b.certify_limit);
  EXPECT_EQ(a.improve_rounds, b.improve_rounds);
  EXPECT_EQ(a.split_interval, b.split_interval);
  EXPECT_EQ(a.lazy_edges, b.lazy_edges);
  EXPECT_EQ(a.threads, b.threads);
  EXPECT_EQ(a.portfolio, b.portfolio);
}

// Written, read back, and the same problem to the bit; written again, the
// same text.
inline void expect_round_trip(const Scenario& sc) {
  const std::string text = io::scenario_to_yaml(sc);
  Scenario back;
  ASSERT_NO_THROW(back = io::parse_scenario(text, "written.yaml", ".")) << text;
  EXPECT_EQ(back.workspace.name, sc.workspace.name);
  EXPECT_EQ(obstacles_signature(back.workspace), obstacles_signature(sc.workspace));
  ASSERT_EQ(back.robot_models.size(), sc.robot_models.size());
  ASSERT_EQ(back.agents.size(), sc.agents.size());
  for (size_t i = 0; i < sc.agents.size(); ++i) {
    const Agent& a = sc.agents[i];
    const Agent& b = back.agents[i];
    EXPECT_EQ(b.id, a.id);
    EXPECT_EQ(b.model, a.model);
    EXPECT_EQ(b.start, a.start) << a.id;
    EXPECT_EQ(b.goal, a.goal) << a.id;
    EXPECT_TRUE(b.base == a.base) << a.id;
    const RobotModel& ma = *sc.robot_models.at(a.model);
    const RobotModel& mb = *back.robot_models.at(b.model);
    EXPECT_EQ(model_signature(mb, b.base, back.planner.time_step),
              model_signature(ma, a.base, sc.planner.time_step))
        << a.model;
    EXPECT_EQ(mb.shapes().size(), ma.shapes().size()) << a.model;
  }
  expect_same_options(back.planner, sc.planner);
  EXPECT_EQ(io::scenario_to_yaml(back), text);
}

}  // namespace mrmp::test
