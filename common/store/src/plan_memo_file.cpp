#include "mrmp/store/plan_memo_file.h"

#include <cmath>
#include <cstring>

#include "mrmp/store/snapshot_store.h"
#include "plan_memo.pb.h"

namespace mrmp::store {

namespace {

MemoDecodeResult failure(Corruption c, std::string message) {
  MemoDecodeResult r;
  r.corruption = c;
  r.message = std::move(message);
  return r;
}

}  // namespace

std::string encode_plan_memo(const std::string& workspace, const MemoEntries& entries) {
  PlanMemoFile file;
  file.set_schema_version(kMemoSchemaVersion);
  file.set_workspace(workspace);
  for (const auto& [key, plan] : entries) {
    if (plan.status != Status::kSolved) continue;
    MemoPlan* m = file.add_plans();
    m->set_fingerprint(key);
    m->set_algorithm(static_cast<uint32_t>(plan.algorithm));
    m->set_objective(static_cast<uint32_t>(plan.objective));
    m->set_time_step(plan.time_step);
    m->set_cost(plan.cost);
    m->set_lower_bound(plan.lower_bound);
    for (const AgentPath& a : plan.agents) {
      MemoAgentPath* path = m->add_agents();
      path->set_id(a.id);
      for (const Waypoint& w : a.waypoints) {
        MemoWaypoint* mw = path->add_waypoints();
        mw->set_t(w.t);
        for (Eigen::Index i = 0; i < w.q.size(); ++i) mw->add_q(w.q[i]);
      }
    }
  }
  std::string payload;
  file.SerializeToString(&payload);
  std::string out(kMemoHeaderSize, '\0');
  std::memcpy(out.data(), kMemoMagic, sizeof kMemoMagic);
  put_u32(&out[8], kMemoFormatVersion);
  put_u64(&out[16], payload.size());
  put_u32(&out[24], crc32(payload.data(), payload.size()));
  put_u32(&out[28], crc32(out.data(), 28));
  return out + payload;
}

MemoDecodeResult decode_plan_memo(std::string_view bytes, const std::string& workspace,
                                  uint64_t max_bytes) {
  if (bytes.empty()) return failure(Corruption::kEmpty, "empty file");
  if (bytes.size() > max_bytes)
    return failure(
        Corruption::kOversize,
        std::to_string(bytes.size()) + " bytes exceed the cap of " + std::to_string(max_bytes));
  if (bytes.size() < kMemoHeaderSize)
    return failure(Corruption::kTruncated, "shorter than the header");
  if (std::memcmp(bytes.data(), kMemoMagic, sizeof kMemoMagic) != 0)
    return failure(Corruption::kBadMagic, "not a plan memo (bad magic)");
  const uint32_t version = get_u32(bytes.data() + 8);
  if (version != kMemoFormatVersion)
    return failure(Corruption::kUnsupportedVersion, "format version " + std::to_string(version) +
                                                        ", this build reads " +
                                                        std::to_string(kMemoFormatVersion));
  if (get_u32(bytes.data() + 28) != crc32(bytes.data(), 28))
    return failure(Corruption::kHeaderChecksum, "header checksum mismatch");
  const uint64_t length = get_u64(bytes.data() + 16);
  if (length > bytes.size() - kMemoHeaderSize)
    return failure(Corruption::kTruncated, "payload shorter than the header says");
  if (length < bytes.size() - kMemoHeaderSize)
    return failure(Corruption::kLengthMismatch, "payload longer than the header says");
  const std::string_view payload = bytes.substr(kMemoHeaderSize);
  if (get_u32(bytes.data() + 24) != crc32(payload.data(), payload.size()))
    return failure(Corruption::kPayloadChecksum, "payload checksum mismatch");
  PlanMemoFile file;
  if (!file.ParseFromArray(payload.data(), static_cast<int>(payload.size())))
    return failure(Corruption::kUnparsable, "payload is not a PlanMemoFile");
  if (file.schema_version() != kMemoSchemaVersion)
    return failure(Corruption::kUnsupportedVersion,
                   "schema version " + std::to_string(file.schema_version()));
  if (file.workspace() != workspace)
    return failure(Corruption::kInconsistent,
                   "memo of workspace '" + file.workspace() + "', expected '" + workspace + "'");
  MemoEntries entries;
  for (const MemoPlan& m : file.plans()) {
    if (m.algorithm() > static_cast<uint32_t>(Algorithm::kDecoupledPrm) ||
        m.objective() > static_cast<uint32_t>(Objective::kMakespan) ||
        !std::isfinite(m.time_step()) || !(m.time_step() > 0.0) || !std::isfinite(m.cost()) ||
        !std::isfinite(m.lower_bound()))
      return failure(Corruption::kInconsistent,
                     "a plan has an unknown enum, a non-finite number or a time step <= 0");
    Plan p;
    p.status = Status::kSolved;
    p.algorithm = static_cast<Algorithm>(m.algorithm());
    p.objective = static_cast<Objective>(m.objective());
    p.time_step = m.time_step();
    p.cost = m.cost();
    p.lower_bound = m.lower_bound();
    for (const MemoAgentPath& ma : m.agents()) {
      AgentPath a;
      a.id = ma.id();
      for (const MemoWaypoint& mw : ma.waypoints()) {
        Waypoint w;
        w.t = mw.t();
        w.q = Config(mw.q_size());
        for (int i = 0; i < mw.q_size(); ++i) w.q[i] = mw.q(i);
        if (!std::isfinite(w.t) || !w.q.allFinite())
          return failure(Corruption::kInconsistent, "a waypoint is not finite");
        a.waypoints.push_back(std::move(w));
      }
      p.agents.push_back(std::move(a));
    }
    entries.emplace_back(m.fingerprint(), std::move(p));
  }
  MemoDecodeResult r;
  r.entries = std::move(entries);
  return r;
}

std::string memo_file_name(const std::string& workspace) {
  RoadmapOwner owner;
  owner.workspace = workspace;
  owner.model = "plans";
  return key_for(owner) + ".memo";
}

}  // namespace mrmp::store
