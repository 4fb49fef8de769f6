#include "mrmp/core/plan_memo.h"

#include <stdexcept>

#include "mrmp/core/plan_validator.h"
#include "mrmp/core/roadmap.h"
#include "mrmp/core/signature.h"
#include "mrmp/core/team.h"

namespace mrmp {

namespace {

void hash_config(SignatureHasher& h, const Config& q) {
  h.u64(static_cast<uint64_t>(q.size()));
  for (Eigen::Index i = 0; i < q.size(); ++i) h.f64(q[i]);
}

}  // namespace

uint64_t roadmap_fingerprint(const Prm& prm) {
  SignatureHasher h;
  h.str("mrmp.roadmap-content/1");
  h.u64(prm.options().seed);
  h.u64(prm.samples_drawn());
  h.u64(static_cast<uint64_t>(prm.options().neighbors));
  h.f64(prm.options().time_step);
  const Roadmap& r = prm.roadmap();
  h.u64(static_cast<uint64_t>(r.num_vertices()));
  for (int v = 0; v < r.num_vertices(); ++v) {
    hash_config(h, r.vertex(v));
    h.u64(r.edges(v).size());
    for (const RoadmapEdge& e : r.edges(v)) {
      h.u32(static_cast<uint32_t>(e.to));
      h.u32(static_cast<uint32_t>(e.steps));
      h.f64(e.time);
    }
  }
  return h.value();
}

uint64_t request_fingerprint(const Team& team) {
  const Scenario& sc = team.scenario();
  const PlannerOptions& o = sc.planner;
  SignatureHasher h;
  h.str("mrmp.request/1");
  // Every option but time_limit: a longer deadline does not change a solved
  // search's answer.
  h.u8(static_cast<uint8_t>(o.algorithm));
  h.u8(static_cast<uint8_t>(o.objective));
  h.f64(o.time_step);
  h.u64(static_cast<uint64_t>(o.conflict_tree_limit));
  h.u8(o.allow_wait ? 1 : 0);
  h.u64(o.seed);
  h.u64(static_cast<uint64_t>(o.roadmap_samples));
  h.u64(static_cast<uint64_t>(o.growth_samples));
  h.u64(static_cast<uint64_t>(o.neighbors));
  h.f64(o.suboptimality);
  h.f64(o.low_level_suboptimality);
  h.u64(static_cast<uint64_t>(o.certify_limit));
  h.u64(static_cast<uint64_t>(o.improve_rounds));
  // Hashed only when it is not the default, so that memos kept before the
  // option existed (their plans were made with the default) stay valid.
  if (o.split_interval != PlannerOptions{}.split_interval) {
    h.u64(static_cast<uint64_t>(o.split_interval));
  }
  // Likewise: a lazy search looks at edges an eager one never had.
  if (o.lazy_edges) h.str("lazy_edges");
  // A portfolio's plan may be another member's (see planner.portfolio).
  if (o.portfolio > 1) {
    h.str("portfolio");
    h.u64(static_cast<uint64_t>(o.portfolio));
  }
  h.u64(obstacles_signature(sc.workspace));
  h.u64(team.agents().size());
  for (const TeamAgent& ta : team.agents()) {
    h.str(ta.agent->id);
    h.u64(model_signature(ta.robot->model(), ta.robot->base_pose(), o.time_step));
    hash_config(h, ta.agent->start);
    hash_config(h, ta.agent->goal);
    h.u64(roadmap_fingerprint(*ta.prm));
  }
  return h.value();
}

std::optional<Plan> PlanMemo::find(uint64_t key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [k, plan] : entries_)
    if (k == key) return plan;
  return std::nullopt;
}

void PlanMemo::put(uint64_t key, Plan plan) {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.remove_if([key](const auto& e) { return e.first == key; });
  entries_.emplace_back(key, std::move(plan));
  while (entries_.size() > capacity_) entries_.pop_front();
  ++revision_;
}

void PlanMemo::erase(uint64_t key) {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.remove_if([key](const auto& e) { return e.first == key; });
  ++revision_;
}

std::vector<std::pair<uint64_t, Plan>> PlanMemo::entries() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {entries_.begin(), entries_.end()};
}

size_t PlanMemo::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

uint64_t PlanMemo::revision() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return revision_;
}

std::optional<Plan> reuse_plan(const Team& team, const PlanContext& context) {
  if (!context.roadmaps || !context.reuse_plans) return std::nullopt;
  PlanMemo& memo = context.roadmaps->plans();
  const uint64_t key = request_fingerprint(team);
  std::optional<Plan> plan = memo.find(key);
  if (!plan) return std::nullopt;
  bool usable = plan->status == Status::kSolved;
  try {
    usable = usable && !validate_plan(team.scenario(), *plan).violation;
  } catch (const std::invalid_argument&) {
    usable = false;  // a damaged entry (no sampling step, too many samples): plan afresh
  }
  if (!usable) {
    memo.erase(key);
    return std::nullopt;
  }
  return plan;
}

void remember_plan(const Team& team, const PlanContext& context, const Plan& plan) {
  if (!context.roadmaps || !context.reuse_plans || plan.status != Status::kSolved) return;
  context.roadmaps->plans().put(request_fingerprint(team), plan);
}

}  // namespace mrmp
