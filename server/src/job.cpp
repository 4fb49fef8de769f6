#include "job.h"

namespace mrmp::server {

std::variant<std::shared_ptr<Job>, WireError> resolve(const msg::TeamRequest& r,
                                                      const Workspaces& workspaces,
                                                      const GoalMap& goals) {
  std::shared_ptr<WorkspaceState> ws = workspaces.find(r.workspace);
  if (!ws) return WireError{"unknown_workspace", "unknown workspace '" + r.workspace + "'", ""};
  auto mapped = map_request(r, ws->base, goals);
  if (auto* e = std::get_if<WireError>(&mapped)) return *e;
  MappedRequest& m = std::get<MappedRequest>(mapped);
  auto job = std::make_shared<Job>();
  job->request_id = r.request_id;
  job->client_id = r.client_id;
  job->workspace_name = r.workspace;
  job->workspace = ws;
  job->scenario = std::move(m.scenario);
  job->robots = std::move(m.robots);
  job->from_robot_goals = m.from_robot_goals;
  job->goal_sequences = std::move(m.goal_sequences);
  return job;
}

}  // namespace mrmp::server
