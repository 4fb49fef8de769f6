// Small builders and checks shared by the unit tests.
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "../common/plan_compare.h"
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

// Identical waypoints and cost, to the bit: what a fixed seed promises (the
// comparison the service tests use too).
inline void expect_same_paths(const Plan& a, const Plan& b) {
  expect_same_plan(a, b);
}

// A test name from an example file name: "crossing-8.yaml" -> "crossing_8".
inline std::string example_test_name(const std::string& file) {
  std::string n = file.substr(0, file.find('.'));
  for (char& c : n) c = c == '-' ? '_' : c;
  return n;
}

}  // namespace mrmp::test
