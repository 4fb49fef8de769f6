// The scenarios of the CBS-MP paper's experiments, generated in code so that
// `mrmp bench paper` and the tests can build any team size (the hand-written
// examples/ files are single instances of them).
//
// Every generator returns a complete Scenario with the paper's planner
// settings: sum of costs, no waiting, agents present from start to end, the
// paper's conflict-tree limit. The caller sets seed and time limit.
#pragma once

#include <string>

#include "mrmp/core/scenario.h"

namespace mrmp::paper {

// Scenario I layouts. Both put N/2 box robots on the left edge going right and
// N/2 on the bottom edge going up, in lanes that start 1.5 m from the corner
// (clear of the other group's start row) and end 2.5 m before the far edge.
enum class CrossingLayout {
  // The paper's: the square's area grows with N, so robots per m² stay at the
  // value of examples/crossing-8.yaml (8 robots on 10 m x 10 m = 0.08 / m²);
  // lanes get closer as N grows. N = 8 is crossing-8.yaml exactly.
  kConstantDensity,
  // The hand-written examples' rule: lanes 2 m apart, side N + 2 m, so the
  // area density falls as 1/N. N = 8 and 16 are crossing-8.yaml and
  // crossing-16.yaml exactly (but for their planner options).
  kConstantSpacing,
};

const char* to_string(CrossingLayout layout);

// Robots per m² of the constant-density layout.
constexpr double kCrossingDensity = 0.08;

// Scenario I: N box robots (holonomic_2d) crossing an open square. N must be
// even and at least 2 (std::invalid_argument otherwise). Conflict-tree limit 64.
Scenario crossing(int robots, CrossingLayout layout = CrossingLayout::kConstantDensity);

// Side of the square of `crossing(robots, layout)`.
double crossing_side(int robots, CrossingLayout layout);

// Scenario II: N = 2..8 planar two-joint arms (serial_chain; the arm of
// examples/urdf/planar_arm.urdf, written inline: upper arm 1 m, forearm 0.8 m)
// on a ring of radius 1.6 m around a shared centre, each base facing it (as
// examples/four-arms.yaml). They start in a pinwheel with every forearm tip
// within 0.2 m of the centre and every arm 5 to 10 cm from its neighbours, and
// must reach the mirrored pinwheel: every forearm crosses the crowded middle,
// and moving all arms straight to their goals at once collides. Conflict-tree
// limit 16. At N = 4 it is examples/four-arms.yaml.
Scenario arms(int arms);

constexpr double kArmRingRadius = 1.6;
constexpr double kArmReach = 1.8;  // shoulder to tool tip
// The start of every arm; the goal is {-shoulder, -elbow}.
struct ArmPinwheel {
  double shoulder;
  double elbow;
};
ArmPinwheel arm_pinwheel(int arms);

// Scenario III: examples/heterogeneous.yaml: a crane-like arm on a pedestal in
// the middle, a ground robot (planar) and an aerial robot (free_flyer) crossing
// its space past two obstacles. Conflict-tree limit 64.
Scenario heterogeneous();

// The paper's scenario `number` (1, 2 or 3) with `size` robots (ignored for 3).
// Scenario IV, the roadmap-size sweep, runs on Scenario I (see bench_paper).
Scenario scenario(int number, int size, CrossingLayout layout = CrossingLayout::kConstantDensity);

}  // namespace mrmp::paper
