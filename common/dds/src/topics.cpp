#include "mrmp/dds/topics.h"

#include <algorithm>
#include <charconv>
#include <cstring>

namespace mrmp::dds {

Qos workspace_qos() {
  return std::move(Qos().reliable().transient_local().keep_last(1));
}
Qos robot_goal_qos() {
  return std::move(Qos().reliable().transient_local().keep_last(1));
}
Qos team_request_qos() {
  // Bounded KEEP_ALL: requests are not dropped by history, and a writer blocks
  // (then fails) rather than let memory grow without bound.
  return std::move(Qos().reliable().volatile_durability().keep_all(1024, 16));
}
Qos plan_qos() {
  return std::move(Qos().reliable().transient_local().keep_last(1).durability_service_keep_last(1));
}
Qos request_status_qos() {
  return std::move(Qos().reliable().transient_local().keep_last(1));
}
Qos cancel_qos() {
  return std::move(Qos().reliable().volatile_durability().keep_last(1));
}
Qos server_status_qos(std::chrono::milliseconds lease) {
  return std::move(Qos().reliable().transient_local().keep_last(1).liveliness_automatic(lease));
}
Qos ping_qos() {
  return std::move(Qos().reliable().volatile_durability().keep_last(1));
}

}  // namespace mrmp::dds

namespace mrmp::msg {

namespace {

Config to_config(const mrmp_msg_Config& c) {
  Config q(static_cast<Eigen::Index>(c._length));
  for (uint32_t i = 0; i < c._length; ++i) q[i] = c._buffer[i];
  return q;
}

Pose to_pose(const mrmp_msg_Pose& p) {
  Pose pose;
  for (int i = 0; i < 3; ++i) {
    pose.xyz[i] = p.xyz[i];
    pose.rpy[i] = p.rpy[i];
  }
  return pose;
}

void from_pose(const Pose& pose, mrmp_msg_Pose* p) {
  for (int i = 0; i < 3; ++i) {
    p->xyz[i] = pose.xyz[i];
    p->rpy[i] = pose.rpy[i];
  }
}

template <class Seq>
std::vector<std::string> to_ids(const Seq& s) {
  std::vector<std::string> out;
  for (uint32_t i = 0; i < s._length; ++i) out.emplace_back(s._buffer[i]);
  return out;
}

}  // namespace

const char* to_string(mrmp_msg_PlanStatus s) {
  switch (s) {
    case mrmp_msg_STATUS_SOLVED:
      return "solved";
    case mrmp_msg_STATUS_TIMEOUT:
      return "timeout";
    case mrmp_msg_STATUS_INFEASIBLE:
      return "infeasible";
    case mrmp_msg_STATUS_INVALID_REQUEST:
      return "invalid_request";
    case mrmp_msg_STATUS_CANCELLED:
      return "cancelled";
    case mrmp_msg_STATUS_INTERNAL_ERROR:
      return "internal_error";
    case mrmp_msg_STATUS_BUSY:
      return "busy";
  }
  return "internal_error";
}

mrmp_msg_PlanStatus to_msg(Status s) {
  switch (s) {
    case Status::kSolved:
      return mrmp_msg_STATUS_SOLVED;
    case Status::kTimeout:
      return mrmp_msg_STATUS_TIMEOUT;
    case Status::kInfeasible:
      return mrmp_msg_STATUS_INFEASIBLE;
    case Status::kInvalidRequest:
      return mrmp_msg_STATUS_INVALID_REQUEST;
    case Status::kCancelled:
      return mrmp_msg_STATUS_CANCELLED;
    case Status::kInternalError:
      return mrmp_msg_STATUS_INTERNAL_ERROR;
  }
  return mrmp_msg_STATUS_INTERNAL_ERROR;
}

std::optional<Status> to_status(mrmp_msg_PlanStatus s) {
  if (s == mrmp_msg_STATUS_BUSY) return std::nullopt;
  return status_from_string(to_string(s));
}

const char* to_string(mrmp_msg_RequestState s) {
  switch (s) {
    case mrmp_msg_STATE_QUEUED:
      return "queued";
    case mrmp_msg_STATE_PLANNING:
      return "planning";
    case mrmp_msg_STATE_SOLVED:
      return "solved";
    case mrmp_msg_STATE_FAILED:
      return "failed";
    case mrmp_msg_STATE_CANCELLED:
      return "cancelled";
  }
  return "failed";
}

RobotGoal from_msg(const mrmp_msg_RobotGoal& m) {
  RobotGoal g;
  g.workspace = m.workspace;
  g.robot = m.robot;
  g.model = m.model;
  if (m.has_base) g.base = to_pose(m.base);
  g.start = to_config(m.start);
  g.goal = to_config(m.goal);
  g.team_id = m.team_id;
  g.sequence_number = m.sequence_number;
  return g;
}

TeamRequest from_msg(const mrmp_msg_TeamRequest& m) {
  TeamRequest r;
  r.request_id = m.request_id;
  r.client_id = m.client_id;
  r.workspace = m.workspace;
  r.team_id = m.team_id;
  for (uint32_t i = 0; i < m.agents._length; ++i) {
    const mrmp_msg_AgentSpec& a = m.agents._buffer[i];
    AgentSpec s;
    s.id = a.id;
    s.use_robot_goal = a.use_robot_goal;
    s.model = a.model;
    if (a.has_base) s.base = to_pose(a.base);
    s.start = to_config(a.start);
    s.goal = to_config(a.goal);
    r.agents.push_back(std::move(s));
  }
  for (uint32_t i = 0; i < m.options._length; ++i) {
    const mrmp_msg_PlannerOption& o = m.options._buffer[i];
    r.options.values.emplace_back(get(o.key), get(o.value));
  }
  return r;
}

RobotPlan from_msg(const mrmp_msg_RobotPlan& m) {
  RobotPlan p;
  p.workspace = m.workspace;
  p.robot = m.robot;
  p.request_id = m.request_id;
  p.plan_revision = m.plan_revision;
  p.server_id = m.server_id;
  p.epoch = m.epoch;
  p.goal_sequence = m.goal_sequence;
  p.status = m.status;
  p.algorithm = m.algorithm;
  p.objective = m.objective;
  p.time_step = m.time_step;
  for (uint32_t i = 0; i < m.waypoints._length; ++i) {
    p.waypoints.push_back(Waypoint{m.waypoints._buffer[i].t, to_config(m.waypoints._buffer[i].q)});
  }
  p.team = to_ids(m.team);
  p.team_cost = m.team_cost;
  p.lower_bound = m.lower_bound;
  p.planning_time_s = m.planning_time_s;
  p.conflict_tree_nodes = static_cast<long>(m.conflict_tree_nodes);
  p.roadmap_growths = m.roadmap_growths;
  p.roadmap_vertices = static_cast<long>(m.roadmap_vertices);
  p.reused_plan = m.reused_plan;
  return p;
}

RequestStatus from_msg(const mrmp_msg_RequestStatus& m) {
  RequestStatus s;
  s.request_id = m.request_id;
  s.client_id = m.client_id;
  s.server_id = m.server_id;
  s.workspace = m.workspace;
  s.state = m.state;
  s.status = m.status;
  s.error_code = m.error_code;
  s.message = m.message;
  s.agent = m.agent;
  s.elapsed_s = m.elapsed_s;
  s.conflict_tree_nodes = static_cast<long>(m.conflict_tree_nodes);
  s.roadmap_vertices = static_cast<long>(m.roadmap_vertices);
  s.roadmap_growths = m.roadmap_growths;
  s.best_cost = m.best_cost;
  s.lower_bound = m.lower_bound;
  s.robots = to_ids(m.robots);
  return s;
}

ServerStatus from_msg(const mrmp_msg_ServerStatus& m) {
  ServerStatus s;
  s.server_id = m.server_id;
  s.version = m.version;
  s.uptime_s = m.uptime_s;
  s.queue_depth = m.queue_depth;
  s.queue_capacity = m.queue_capacity;
  s.workers = m.workers;
  s.busy_workers = m.busy_workers;
  s.requests_served = m.requests_served;
  for (uint32_t i = 0; i < m.workspaces._length; ++i) {
    const mrmp_msg_WorkspaceInfo& w = m.workspaces._buffer[i];
    WorkspaceInfo info;
    info.name = w.name;
    info.revision = w.revision;
    info.models = to_ids(w.models);
    for (uint32_t j = 0; j < w.roadmaps._length; ++j) {
      const mrmp_msg_RoadmapInfo& r = w.roadmaps._buffer[j];
      info.roadmaps.push_back(RoadmapInfo{r.key, static_cast<long>(r.vertices),
                                          static_cast<long>(r.edges), r.components});
    }
    s.workspaces.push_back(std::move(info));
  }
  s.owns = to_ids(m.owns);
  return s;
}

WorkspaceSpec from_msg(const mrmp_msg_WorkspaceSpec& m) {
  WorkspaceSpec w;
  w.workspace = m.workspace;
  w.revision = m.revision;
  w.document = m.document;
  for (uint32_t i = 0; i < m.files._length; ++i) {
    const mrmp_msg_WorkspaceFile& f = m.files._buffer[i];
    w.files.push_back(WorkspaceFile{
        f.path, std::string(reinterpret_cast<const char*>(f.data._buffer), f.data._length)});
  }
  return w;
}

template <class M>
Message<M>::Message() : msg_(std::make_unique<M>()) {
  std::memset(static_cast<void*>(msg_.get()), 0, sizeof(M));
}

template <class M>
template <class E>
E* Message<M>::alloc(size_t n) {
  if (n == 0) return nullptr;
  buffers_.push_back(std::make_unique<char[]>(n * sizeof(E)));
  std::memset(buffers_.back().get(), 0, n * sizeof(E));
  return reinterpret_cast<E*>(buffers_.back().get());
}

namespace {

void check_bound(size_t n, size_t bound, const char* field) {
  if (n > bound) {
    throw std::length_error(std::string(field) + " has " + std::to_string(n) +
                            " entries; at most " + std::to_string(bound) + " fit");
  }
}

}  // namespace

#define MRMP_SEQ(owner, seq, ElemType, n, bound, field)        \
  do {                                                         \
    check_bound((n), (bound), (field));                        \
    (seq)._buffer = (owner).template alloc<ElemType>(n);       \
    (seq)._length = (seq)._maximum = static_cast<uint32_t>(n); \
    (seq)._release = false;                                    \
  } while (0)

const std::string* RequestOptions::find(const std::string& key) const {
  for (const auto& [k, v] : values) {
    if (k == key) return &v;
  }
  return nullptr;
}

void RequestOptions::erase(const std::string& key) {
  values.erase(std::remove_if(values.begin(), values.end(),
                              [&](const auto& kv) { return kv.first == key; }),
               values.end());
}

void RequestOptions::put(const std::string& key, std::string value) {
  for (auto& [k, v] : values) {
    if (k == key) {
      v = std::move(value);
      return;
    }
  }
  values.emplace_back(key, std::move(value));
}

std::string RequestOptions::number_text(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

Message<mrmp_msg_RobotGoal> to_msg(const RobotGoal& v) {
  Message<mrmp_msg_RobotGoal> out;
  mrmp_msg_RobotGoal& m = out.get();
  set(m.workspace, v.workspace, "workspace");
  set(m.robot, v.robot, "robot");
  set(m.model, v.model, "model");
  m.has_base = v.base.has_value();
  if (v.base) from_pose(*v.base, &m.base);
  MRMP_SEQ(out, m.start, double, static_cast<size_t>(v.start.size()), mrmp_msg_MAX_DOF, "start");
  for (Eigen::Index i = 0; i < v.start.size(); ++i) m.start._buffer[i] = v.start[i];
  MRMP_SEQ(out, m.goal, double, static_cast<size_t>(v.goal.size()), mrmp_msg_MAX_DOF, "goal");
  for (Eigen::Index i = 0; i < v.goal.size(); ++i) m.goal._buffer[i] = v.goal[i];
  set(m.team_id, v.team_id, "team_id");
  m.sequence_number = v.sequence_number;
  return out;
}

Message<mrmp_msg_TeamRequest> to_msg(const TeamRequest& v) {
  Message<mrmp_msg_TeamRequest> out;
  mrmp_msg_TeamRequest& m = out.get();
  set(m.request_id, v.request_id, "request_id");
  set(m.client_id, v.client_id, "client_id");
  set(m.workspace, v.workspace, "workspace");
  set(m.team_id, v.team_id, "team_id");
  MRMP_SEQ(out, m.agents, mrmp_msg_AgentSpec, v.agents.size(), mrmp_msg_MAX_TEAM, "agents");
  for (size_t i = 0; i < v.agents.size(); ++i) {
    const AgentSpec& a = v.agents[i];
    mrmp_msg_AgentSpec& s = m.agents._buffer[i];
    set(s.id, a.id, "agents.id");
    s.use_robot_goal = a.use_robot_goal;
    set(s.model, a.model, "agents.model");
    s.has_base = a.base.has_value();
    if (a.base) from_pose(*a.base, &s.base);
    MRMP_SEQ(out, s.start, double, static_cast<size_t>(a.start.size()), mrmp_msg_MAX_DOF,
             "agents.start");
    for (Eigen::Index k = 0; k < a.start.size(); ++k) s.start._buffer[k] = a.start[k];
    MRMP_SEQ(out, s.goal, double, static_cast<size_t>(a.goal.size()), mrmp_msg_MAX_DOF,
             "agents.goal");
    for (Eigen::Index k = 0; k < a.goal.size(); ++k) s.goal._buffer[k] = a.goal[k];
  }
  const OptionValues& options = v.options.values;
  MRMP_SEQ(out, m.options, mrmp_msg_PlannerOption, options.size(), 32, "options");
  for (size_t i = 0; i < options.size(); ++i) {
    set(m.options._buffer[i].key, options[i].first, "options.key");
    set(m.options._buffer[i].value, options[i].second, "options.value");
  }
  return out;
}

Message<mrmp_msg_RobotPlan> to_msg(const RobotPlan& v) {
  Message<mrmp_msg_RobotPlan> out;
  mrmp_msg_RobotPlan& m = out.get();
  set(m.workspace, v.workspace, "workspace");
  set(m.robot, v.robot, "robot");
  set(m.request_id, v.request_id, "request_id");
  m.plan_revision = v.plan_revision;
  set(m.server_id, v.server_id, "server_id");
  m.epoch = v.epoch;
  m.goal_sequence = v.goal_sequence;
  m.status = v.status;
  set(m.algorithm, v.algorithm, "algorithm");
  set(m.objective, v.objective, "objective");
  m.time_step = v.time_step;
  MRMP_SEQ(out, m.waypoints, mrmp_msg_Waypoint, v.waypoints.size(), mrmp_msg_MAX_WAYPOINTS,
           "waypoints");
  for (size_t i = 0; i < v.waypoints.size(); ++i) {
    mrmp_msg_Waypoint& w = m.waypoints._buffer[i];
    w.t = v.waypoints[i].t;
    const Config& q = v.waypoints[i].q;
    MRMP_SEQ(out, w.q, double, static_cast<size_t>(q.size()), mrmp_msg_MAX_DOF, "waypoints.q");
    for (Eigen::Index k = 0; k < q.size(); ++k) w.q._buffer[k] = q[k];
  }
  MRMP_SEQ(out, m.team, mrmp_msg_Ident, v.team.size(), mrmp_msg_MAX_TEAM, "team");
  for (size_t i = 0; i < v.team.size(); ++i) set(m.team._buffer[i], v.team[i], "team");
  m.team_cost = v.team_cost;
  m.lower_bound = v.lower_bound;
  m.planning_time_s = v.planning_time_s;
  m.conflict_tree_nodes = v.conflict_tree_nodes;
  m.roadmap_growths = v.roadmap_growths;
  m.roadmap_vertices = v.roadmap_vertices;
  m.reused_plan = v.reused_plan;
  return out;
}

Message<mrmp_msg_RequestStatus> to_msg(const RequestStatus& v) {
  Message<mrmp_msg_RequestStatus> out;
  mrmp_msg_RequestStatus& m = out.get();
  set(m.request_id, v.request_id, "request_id");
  set(m.client_id, v.client_id, "client_id");
  set(m.server_id, v.server_id, "server_id");
  set(m.workspace, v.workspace.substr(0, mrmp_msg_ID_LENGTH), "workspace");
  m.state = v.state;
  m.status = v.status;
  set(m.error_code, v.error_code.substr(0, 64), "error_code");
  set(m.message, v.message.substr(0, mrmp_msg_MESSAGE_LENGTH), "message");
  set(m.agent, v.agent.substr(0, mrmp_msg_ID_LENGTH), "agent");
  m.elapsed_s = v.elapsed_s;
  m.conflict_tree_nodes = v.conflict_tree_nodes;
  m.roadmap_vertices = v.roadmap_vertices;
  m.roadmap_growths = v.roadmap_growths;
  m.best_cost = v.best_cost;
  m.lower_bound = v.lower_bound;
  MRMP_SEQ(out, m.robots, mrmp_msg_Ident, v.robots.size(), mrmp_msg_MAX_TEAM, "robots");
  for (size_t i = 0; i < v.robots.size(); ++i) set(m.robots._buffer[i], v.robots[i], "robots");
  return out;
}

Message<mrmp_msg_ServerStatus> to_msg(const ServerStatus& v) {
  Message<mrmp_msg_ServerStatus> out;
  mrmp_msg_ServerStatus& m = out.get();
  set(m.server_id, v.server_id, "server_id");
  set(m.version, v.version, "version");
  m.uptime_s = v.uptime_s;
  m.queue_depth = v.queue_depth;
  m.queue_capacity = v.queue_capacity;
  m.workers = v.workers;
  m.busy_workers = v.busy_workers;
  m.requests_served = v.requests_served;
  MRMP_SEQ(out, m.workspaces, mrmp_msg_WorkspaceInfo, v.workspaces.size(), 64, "workspaces");
  for (size_t i = 0; i < v.workspaces.size(); ++i) {
    const WorkspaceInfo& w = v.workspaces[i];
    mrmp_msg_WorkspaceInfo& mw = m.workspaces._buffer[i];
    set(mw.name, w.name, "workspaces.name");
    mw.revision = w.revision;
    MRMP_SEQ(out, mw.models, mrmp_msg_Ident, w.models.size(), 64, "workspaces.models");
    for (size_t k = 0; k < w.models.size(); ++k) set(mw.models._buffer[k], w.models[k], "models");
    MRMP_SEQ(out, mw.roadmaps, mrmp_msg_RoadmapInfo, w.roadmaps.size(), 256, "workspaces.roadmaps");
    for (size_t k = 0; k < w.roadmaps.size(); ++k) {
      mrmp_msg_RoadmapInfo& r = mw.roadmaps._buffer[k];
      set(r.key, w.roadmaps[k].key.substr(0, 256), "roadmaps.key");
      r.vertices = w.roadmaps[k].vertices;
      r.edges = w.roadmaps[k].edges;
      r.components = w.roadmaps[k].components;
    }
  }
  MRMP_SEQ(out, m.owns, mrmp_msg_Ident, v.owns.size(), 64, "owns");
  for (size_t i = 0; i < v.owns.size(); ++i) set(m.owns._buffer[i], v.owns[i], "owns");
  return out;
}

Message<mrmp_msg_WorkspaceSpec> to_msg(const WorkspaceSpec& v) {
  Message<mrmp_msg_WorkspaceSpec> out;
  mrmp_msg_WorkspaceSpec& m = out.get();
  set(m.workspace, v.workspace, "workspace");
  m.revision = v.revision;
  set(m.document, v.document, "document");
  MRMP_SEQ(out, m.files, mrmp_msg_WorkspaceFile, v.files.size(), 32, "files");
  for (size_t i = 0; i < v.files.size(); ++i) {
    mrmp_msg_WorkspaceFile& f = m.files._buffer[i];
    set(f.path, v.files[i].path, "files.path");
    MRMP_SEQ(out, f.data, uint8_t, v.files[i].data.size(), 16777216, "files.data");
    if (!v.files[i].data.empty())
      std::memcpy(f.data._buffer, v.files[i].data.data(), v.files[i].data.size());
  }
  return out;
}

#undef MRMP_SEQ

TeamRequest team_request_for(const Scenario& sc) {
  TeamRequest req;
  req.workspace = sc.workspace.name;
  for (const Agent& a : sc.agents) {
    AgentSpec s;
    s.id = a.id;
    s.model = a.model;
    auto model = sc.robot_models.find(a.model);
    if (model != sc.robot_models.end() && !model->second->is_mobile()) s.base = a.base;
    s.start = a.start;
    s.goal = a.goal;
    req.agents.push_back(std::move(s));
  }
  // Every option that applies to the scenario's mode, as its file (with the
  // defaults) gives them; the roadmap settings equal the workspace's when
  // the scenario is the workspace.
  req.options.values = planner_option_values(sc.planner);
  return req;
}

Plan assemble_plan(const std::vector<RobotPlan>& robots) {
  Plan plan;
  if (robots.empty()) return plan;
  const RobotPlan& first = robots.front();
  plan.status = to_status(first.status).value_or(Status::kInternalError);
  for (const RobotPlan& r : robots) {
    if (r.status != mrmp_msg_STATUS_SOLVED) plan.status = to_status(r.status).value_or(plan.status);
  }
  if (auto a = algorithm_from_string(first.algorithm)) plan.algorithm = *a;
  if (auto o = objective_from_string(first.objective)) plan.objective = *o;
  plan.time_step = first.time_step;
  plan.cost = first.team_cost;
  plan.lower_bound = first.lower_bound;
  plan.stats.planning_time_s = first.planning_time_s;
  plan.stats.conflict_tree_nodes = first.conflict_tree_nodes;
  plan.stats.roadmap_growths = first.roadmap_growths;
  plan.stats.reused = first.reused_plan;
  for (const RobotPlan& r : robots) {
    plan.agents.push_back(AgentPath{r.robot, r.waypoints});
    plan.stats.roadmap_vertices[r.robot] = r.roadmap_vertices;
  }
  return plan;
}

}  // namespace mrmp::msg
