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

// The options that apply to the mode (what a document carries), through the
// option table: the same keys, values the same to the bit.
inline void expect_same_options(const PlannerOptions& a, const PlannerOptions& b) {
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(planner_option_values(a), planner_option_values(b));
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
