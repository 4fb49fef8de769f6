// The daemon's DDS entities: one participant, the topics of
// mrmp/dds/topics.h, a reader per input topic and the global writers,
// created in this order when the daemon starts. The inputs of workspaces
// (workspace samples, robot goals, team requests) are read under one
// subscriber in the partitions of the owned workspaces (every workspace:
// mrmp.ws.*); cancel, ping, server status, pong and the statuses of samples
// that name no owned workspace stay in the default partition. Plans and the
// statuses of owned workspaces go out on the per-workspace writers of
// publisher.h.
#pragma once

#include <string>
#include <vector>

#include "mrmp/dds/topics.h"

namespace mrmp::server {

struct Endpoints {
  // `liveliness_lease_s`: the lease of mrmp/server_status; `owns`: the owned
  // workspaces (empty: every one).
  Endpoints(double liveliness_lease_s, const std::vector<std::string>& owns);

  dds::Participant participant;
  dds::Topic<mrmp_msg_WorkspaceSpec> workspace_topic;
  dds::Topic<mrmp_msg_RobotGoal> goal_topic;
  dds::Topic<mrmp_msg_TeamRequest> request_topic;
  dds::Topic<mrmp_msg_RobotPlan> plan_topic;
  dds::Topic<mrmp_msg_RequestStatus> status_topic;
  dds::Topic<mrmp_msg_CancelRequest> cancel_topic;
  dds::Topic<mrmp_msg_ServerStatus> server_topic;
  dds::Topic<mrmp_msg_Ping> ping_topic;
  dds::Topic<dds::PongTag> pong_topic;
  dds::Subscriber owned_inputs;  // the owned workspaces' partitions
  dds::Reader<mrmp_msg_WorkspaceSpec> workspace_reader;
  dds::Reader<mrmp_msg_RobotGoal> goal_reader;
  dds::Reader<mrmp_msg_TeamRequest> request_reader;
  dds::Reader<mrmp_msg_CancelRequest> cancel_reader;
  dds::Reader<mrmp_msg_Ping> ping_reader;
  // Default partition: statuses of samples whose workspace has no partition
  // of this daemon (an invalid or unowned name).
  dds::Writer<mrmp_msg_RequestStatus> global_status_writer;
  dds::Writer<mrmp_msg_ServerStatus> server_writer;
  dds::Entity pong_writer;
};

}  // namespace mrmp::server
