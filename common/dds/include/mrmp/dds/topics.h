// mrmp's DDS topics: names, QoS and C++ forms of the wire types (idl/mrmp.idl).
// idl/README.md documents every topic, key and QoS; this file is where they are
// set, for the daemon and the clients alike.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "mrmp.h"  // idlc-generated
#include "mrmp/core/plan.h"
#include "mrmp/core/scenario.h"
#include "mrmp/dds/dds.h"

namespace mrmp::dds {

#define MRMP_TOPIC(Type, topic_name)                                                      \
  template <>                                                                             \
  struct TopicTraits<mrmp_msg_##Type> {                                                   \
    static const dds_topic_descriptor_t* descriptor() { return &mrmp_msg_##Type##_desc; } \
    static const char* name() { return topic_name; }                                      \
  };
MRMP_TOPIC(WorkspaceSpec, "mrmp/workspace")
MRMP_TOPIC(RobotGoal, "mrmp/robot_goal")
MRMP_TOPIC(TeamRequest, "mrmp/team_request")
MRMP_TOPIC(RobotPlan, "mrmp/plan")
MRMP_TOPIC(RequestStatus, "mrmp/request_status")
MRMP_TOPIC(CancelRequest, "mrmp/cancel")
MRMP_TOPIC(ServerStatus, "mrmp/server_status")
#undef MRMP_TOPIC
// Ping and pong share one type on two topics: a distinct tag type for pong.
struct PongTag {};
template <>
struct TopicTraits<PongTag> {
  static const dds_topic_descriptor_t* descriptor() { return &mrmp_msg_Ping_desc; }
  static const char* name() { return "mrmp/pong"; }
};
template <>
struct TopicTraits<mrmp_msg_Ping> {
  static const dds_topic_descriptor_t* descriptor() { return &mrmp_msg_Ping_desc; }
  static const char* name() { return "mrmp/ping"; }
};

// QoS per topic (the same on topic, writer and reader unless noted).
Qos workspace_qos();       // RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1
Qos robot_goal_qos();      // RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1
Qos team_request_qos();    // RELIABLE, VOLATILE, KEEP_ALL bounded
Qos plan_qos();            // RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1, durability_service depth 1
Qos request_status_qos();  // RELIABLE, TRANSIENT_LOCAL (see idl/README.md), KEEP_LAST 1
Qos cancel_qos();          // RELIABLE, VOLATILE, KEEP_LAST 1
Qos server_status_qos(std::chrono::milliseconds lease);  // + liveliness AUTOMATIC
Qos ping_qos();                                          // RELIABLE, VOLATILE, KEEP_LAST 1

}  // namespace mrmp::dds

namespace mrmp::msg {

// Strings of the wire types are bounded: these throw std::length_error naming
// the field when a value does not fit.
template <size_t N>
void set(char (&dst)[N], const std::string& value, const char* field) {
  if (value.size() >= N) {
    throw std::length_error(std::string(field) + " is longer than " + std::to_string(N - 1) +
                            " characters");
  }
  value.copy(dst, value.size());
  dst[value.size()] = '\0';
}
inline std::string get(const char* src) {
  return std::string(src);
}

// The plan status names of the contract, plus "busy" (queue full).
const char* to_string(mrmp_msg_PlanStatus s);
mrmp_msg_PlanStatus to_msg(Status s);
std::optional<Status> to_status(mrmp_msg_PlanStatus s);  // nullopt for busy
const char* to_string(mrmp_msg_RequestState s);

struct RobotGoal {
  std::string workspace, robot, model;
  std::optional<Pose> base;
  Config start, goal;
  std::string team_id;
  uint32_t sequence_number = 0;
};

struct AgentSpec {
  std::string id;
  bool use_robot_goal = false;
  std::string model;
  std::optional<Pose> base;
  Config start, goal;
};

// A request's planner options by key below `planner` (planner_options.h's
// table: "time_limit", "mode", "focal.suboptimality"), values as text. What
// it leaves out is the workspace's.
struct RequestOptions {
  OptionValues values;

  // Sets `key` (replacing an earlier value): text as given, numbers in
  // their shortest exact form, booleans as true/false.
  template <class T>
  void set(const std::string& key, const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      put(key, v ? "true" : "false");
    } else if constexpr (std::is_integral_v<T>) {
      put(key, std::to_string(v));
    } else if constexpr (std::is_floating_point_v<T>) {
      put(key, number_text(static_cast<double>(v)));
    } else {
      put(key, std::string(v));
    }
  }
  // The value of `key`, or nullptr.
  const std::string* find(const std::string& key) const;
  void erase(const std::string& key);

 private:
  void put(const std::string& key, std::string value);
  static std::string number_text(double v);
};

struct TeamRequest {
  std::string request_id, client_id, workspace, team_id;
  std::vector<AgentSpec> agents;
  RequestOptions options;
};

struct RobotPlan {
  std::string workspace, robot, request_id;
  uint64_t plan_revision = 0;
  std::string server_id;
  uint64_t epoch = 0;
  uint32_t goal_sequence = 0;  // the robot_goal answered; 0 for an inline agent
  mrmp_msg_PlanStatus status = mrmp_msg_STATUS_INTERNAL_ERROR;
  std::string algorithm, objective;
  double time_step = 0.1;
  std::vector<Waypoint> waypoints;
  std::vector<std::string> team;
  double team_cost = 0, lower_bound = 0, planning_time_s = 0;
  long conflict_tree_nodes = 0;
  int roadmap_growths = 0;
  long roadmap_vertices = 0;
  bool reused_plan = false;
};

struct RequestStatus {
  std::string request_id, client_id, server_id, workspace;
  mrmp_msg_RequestState state = mrmp_msg_STATE_QUEUED;
  mrmp_msg_PlanStatus status = mrmp_msg_STATUS_SOLVED;
  std::string error_code, message, agent;
  double elapsed_s = 0;
  long conflict_tree_nodes = 0, roadmap_vertices = 0;
  int roadmap_growths = 0;
  double best_cost = 0, lower_bound = 0;
  std::vector<std::string> robots;
  bool final() const {
    return state == mrmp_msg_STATE_SOLVED || state == mrmp_msg_STATE_FAILED ||
           state == mrmp_msg_STATE_CANCELLED;
  }
};

struct RoadmapInfo {
  std::string key;
  long vertices = 0, edges = 0;
  int components = 0;
};
struct WorkspaceInfo {
  std::string name;
  uint64_t revision = 0;
  std::vector<std::string> models;
  std::vector<RoadmapInfo> roadmaps;
};
struct ServerStatus {
  std::string server_id, version;
  double uptime_s = 0;
  int queue_depth = 0, queue_capacity = 0, workers = 0, busy_workers = 0;
  uint64_t requests_served = 0;
  std::vector<WorkspaceInfo> workspaces;
  std::vector<std::string> owns;  // ["*"]: every workspace
};

struct WorkspaceFile {
  std::string path;  // relative, as the document names it
  std::string data;  // bytes
};
struct WorkspaceSpec {
  std::string workspace;
  uint64_t revision = 0;
  std::string document;
  std::vector<WorkspaceFile> files;
};

// From the wire (a loaned sample) to C++.
RobotGoal from_msg(const mrmp_msg_RobotGoal& m);
TeamRequest from_msg(const mrmp_msg_TeamRequest& m);
RobotPlan from_msg(const mrmp_msg_RobotPlan& m);
RequestStatus from_msg(const mrmp_msg_RequestStatus& m);
ServerStatus from_msg(const mrmp_msg_ServerStatus& m);
WorkspaceSpec from_msg(const mrmp_msg_WorkspaceSpec& m);

// A wire sample built from C++: owns every buffer its sequences point into.
// Throws std::length_error when a bounded field would overflow.
template <class M>
class Message {
 public:
  Message(const Message&) = delete;
  Message& operator=(const Message&) = delete;
  Message(Message&&) noexcept = default;
  Message& operator=(Message&&) noexcept = default;
  const M& get() const { return *msg_; }
  M& get() { return *msg_; }

 private:
  friend Message<mrmp_msg_RobotGoal> to_msg(const RobotGoal&);
  friend Message<mrmp_msg_TeamRequest> to_msg(const TeamRequest&);
  friend Message<mrmp_msg_RobotPlan> to_msg(const RobotPlan&);
  friend Message<mrmp_msg_RequestStatus> to_msg(const RequestStatus&);
  friend Message<mrmp_msg_ServerStatus> to_msg(const ServerStatus&);
  friend Message<mrmp_msg_WorkspaceSpec> to_msg(const WorkspaceSpec&);
  Message();
  template <class E>
  E* alloc(size_t n);
  std::unique_ptr<M> msg_;  // on the heap: some types hold large bounded strings
  std::vector<std::unique_ptr<char[]>> buffers_;
};

Message<mrmp_msg_RobotGoal> to_msg(const RobotGoal& v);
Message<mrmp_msg_TeamRequest> to_msg(const TeamRequest& v);
Message<mrmp_msg_RobotPlan> to_msg(const RobotPlan& v);
Message<mrmp_msg_RequestStatus> to_msg(const RequestStatus& v);
Message<mrmp_msg_ServerStatus> to_msg(const ServerStatus& v);
Message<mrmp_msg_WorkspaceSpec> to_msg(const WorkspaceSpec& v);

// A team request for the scenario's agents, with inline starts and goals
// (and bases for arms), and the scenario's planner options.
TeamRequest team_request_for(const Scenario& sc);

// The team plan of one request, assembled from its robots' plans (in `order`).
Plan assemble_plan(const std::vector<RobotPlan>& robots);

}  // namespace mrmp::msg
