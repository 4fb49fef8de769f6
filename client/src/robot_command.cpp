// mrmp robot: act as one robot of a fleet. Publishes this robot's goal on
// mrmp/robot_goal, waits for its own plan on mrmp/plan (both in the
// workspace's partition, mrmp.ws.<workspace>) and prints (or writes)
// it. Used by fleets' bring-up scripts and by the service tests.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "commands.h"
#include "daemon_link.h"
#include "mrmp/io/plan_json.h"

namespace mrmp::cli {

namespace {

struct RobotArgs {
  std::string workspace, id, model, team_id, out;
  std::vector<double> start, goal, base;
  double timeout = 60.0;
  bool no_goal = false;  // only wait for the latest plan (a late joiner)
};

Config to_config(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

int run_robot(const RobotArgs& a) {
  check_dds_environment();
  try {
    client::RobotClient robot(a.workspace, a.id);
    uint64_t newer_than = 0;
    if (!a.no_goal) {
      if (a.model.empty() || a.start.empty() || a.goal.empty()) {
        std::cerr << "mrmp robot: --model, --start and --goal are required unless --no-goal\n";
        return kExitBadInput;
      }
      std::optional<Pose> base;
      if (!a.base.empty()) {
        if (a.base.size() != 6) {
          std::cerr << "mrmp robot: --base takes x y z roll pitch yaw\n";
          return kExitBadInput;
        }
        Pose p;
        p.xyz = Vec3(a.base[0], a.base[1], a.base[2]);
        p.rpy = Vec3(a.base[3], a.base[4], a.base[5]);
        base = p;
      }
      if (!robot.wait_for_daemon(std::chrono::milliseconds(static_cast<long>(a.timeout * 1000)))) {
        std::cerr << "mrmp robot: no daemon subscribes to mrmp/robot_goal\n";
        return kExitNoDaemon;
      }
      // A plan already there is from an earlier goal: wait for a newer one.
      if (auto old = robot.wait_for_plan(std::chrono::milliseconds(300))) {
        newer_than = old->plan_revision;
      }
      robot.publish_goal(a.model, to_config(a.start), to_config(a.goal), a.team_id, base);
      spdlog::info("robot {}: goal published (team '{}')", a.id, a.team_id);
      spdlog::default_logger()->flush();  // supervisors (and the tests) watch for this line
    }
    auto plan = robot.wait_for_plan(std::chrono::milliseconds(static_cast<long>(a.timeout * 1000)),
                                    newer_than);
    if (!plan) {
      std::cerr << "mrmp robot: no plan for " << a.id << " within " << a.timeout << " s\n";
      return kExitNoDaemon;
    }
    std::printf("robot %s: request %s revision %llu status %s, %zu waypoints, team cost %.3f\n",
                a.id.c_str(), plan->request_id.c_str(),
                static_cast<unsigned long long>(plan->plan_revision), msg::to_string(plan->status),
                plan->waypoints.size(), plan->team_cost);
    if (!a.out.empty()) {
      Plan p = msg::assemble_plan({*plan});
      io::save_plan(p, a.out);
    }
    return plan->status == mrmp_msg_STATUS_SOLVED ? kExitOk : kExitNotSolved;
  } catch (const dds::PartitionError& e) {
    // --workspace names no partition (a wildcard, too long): bad input.
    std::cerr << "mrmp robot: " << e.code() << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "mrmp robot: " << e.what() << "\n";
    return kExitNoDaemon;
  }
}

}  // namespace

void add_robot_command(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<RobotArgs>();
  auto* cmd = app.add_subcommand("robot", "Act as one robot: publish its goal, wait for its plan");
  cmd->add_option("--workspace", a->workspace, "workspace name")->required();
  cmd->add_option("--id", a->id, "robot id")->required();
  cmd->add_option("--model", a->model, "robot model");
  cmd->add_option("--start", a->start, "start configuration")->expected(1, 32);
  cmd->add_option("--goal", a->goal, "goal configuration")->expected(1, 32);
  cmd->add_option("--base", a->base, "mounting: x y z roll pitch yaw (arms)")->expected(6);
  cmd->add_option("--team", a->team_id, "team id (empty: auto batching)");
  cmd->add_option("--out,-o", a->out, "write this robot's plan as plan JSON");
  cmd->add_option("--timeout", a->timeout, "seconds to wait for the plan")->capture_default_str();
  cmd->add_flag("--no-goal", a->no_goal, "publish nothing; wait for the latest plan");
  cmd->callback([a, exit_code] { *exit_code = run_robot(*a); });
}

}  // namespace mrmp::cli
