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
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = Vec3(sx, sy, sz);
  s.pose.xyz = xyz;
  s.pose.rpy = rpy;
  return s;
}

inline Shape sphere(double r, const Vec3& xyz = Vec3::Zero()) {
  Shape s;
  s.kind = ShapeKind::kSphere;
  s.radius = r;
  s.pose.xyz = xyz;
  return s;
}

inline Config cfg(std::initializer_list<double> v) {
  Config q(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) q[i++] = x;
  return q;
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

}  // namespace mrmp::test
