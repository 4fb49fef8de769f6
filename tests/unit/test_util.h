// Small builders and checks shared by the unit tests.
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "mrmp/core/geometry.h"
#include "mrmp/core/plan.h"
#include "mrmp/core/plan_validator.h"
#include "mrmp/core/robot_model.h"
#include "mrmp/core/scenario.h"

namespace mrmp::test {

inline Shape box(double sx, double sy, double sz, const Vec3& xyz = Vec3::Zero(),
                 const Vec3& rpy = Vec3::Zero()) {
  return make_box(sx, sy, sz, xyz, rpy);
}
inline Shape sphere(double r, const Vec3& xyz = Vec3::Zero()) {
  return make_sphere(r, xyz);
}
inline Shape cylinder(double r, double length, const Vec3& xyz = Vec3::Zero()) {
  return make_cylinder(r, length, xyz);
}
inline Config cfg(std::initializer_list<double> v) {
  return make_config(v);
}

// A bundled example, by file name.
inline std::string example(const std::string& name) {
  return std::string(MRMP_SOURCE_DIR) + "/examples/" + name;
}

// The plan is solved, passes the independent validator, and its bound is below its cost.
inline void expect_valid(const Scenario& sc, const Plan& plan) {
  ASSERT_EQ(plan.status, Status::kSolved)
      << (plan.error ? plan.error->code + ": " + plan.error->message : "");
  const ValidationReport report = validate_plan(sc, plan);
  EXPECT_FALSE(report.violation.has_value()) << report.violation->message;
  EXPECT_GT(report.samples, 0);
  EXPECT_LE(plan.lower_bound, plan.cost + 1e-9);
}

// Identical waypoints, to the bit: what a fixed seed promises.
inline void expect_same_paths(const Plan& a, const Plan& b) {
  ASSERT_EQ(a.agents.size(), b.agents.size());
  for (size_t i = 0; i < a.agents.size(); ++i) {
    ASSERT_EQ(a.agents[i].waypoints.size(), b.agents[i].waypoints.size());
    for (size_t k = 0; k < a.agents[i].waypoints.size(); ++k) {
      EXPECT_EQ(a.agents[i].waypoints[k].t, b.agents[i].waypoints[k].t);
      EXPECT_EQ(a.agents[i].waypoints[k].q, b.agents[i].waypoints[k].q);
    }
  }
  EXPECT_EQ(a.cost, b.cost);
}

// A test name from an example file name: "crossing-8.yaml" -> "crossing_8".
inline std::string example_test_name(const std::string& file) {
  std::string n = file.substr(0, file.find('.'));
  for (char& c : n) c = c == '-' ? '_' : c;
  return n;
}

}  // namespace mrmp::test
