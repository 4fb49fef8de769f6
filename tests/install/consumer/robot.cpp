// One robot of the demo workspace, built against the installed mrmp package:
// publishes its goal to a live mrmpd and waits for its plan. Exit 0 when the
// plan arrives and ends at the goal.
#include <cmath>
#include <cstdio>

#include "mrmp/client/clients.h"

int main() {
  using namespace std::chrono_literals;
  mrmp::client::RobotClient robot("demo-warehouse", "shuttle-1");
  if (!robot.wait_for_daemon(20s)) {
    std::fprintf(stderr, "consumer: no daemon\n");
    return 3;
  }
  const mrmp::Config start = mrmp::make_config({1, 1});
  const mrmp::Config goal = mrmp::make_config({9, 7});
  robot.publish_goal("shuttle", start, goal);
  const auto plan = robot.wait_for_plan(60s);
  if (!plan) {
    std::fprintf(stderr, "consumer: no plan\n");
    return 1;
  }
  if (plan->waypoints.empty()) {
    std::fprintf(stderr, "consumer: empty plan\n");
    return 1;
  }
  const mrmp::Config& last = plan->waypoints.back().q;
  const double dx = last[0] - 9, dy = last[1] - 7;
  std::printf("consumer: plan of %zu waypoints, ends %.3f m from the goal\n",
              plan->waypoints.size(), std::sqrt(dx * dx + dy * dy));
  return std::sqrt(dx * dx + dy * dy) < 1e-6 ? 0 : 1;
}
