#include "mrmp/store/roadmap_persistence.h"

#include <spdlog/spdlog.h>

#include <cstring>
#include <sstream>

#include "mrmp/store/plan_memo_file.h"
#include "mrmp/store/signature.h"

namespace mrmp::store {

std::string persistence_key(const RoadmapOwner& owner, double time_step) {
  uint64_t bits = 0;
  static_assert(sizeof(bits) == sizeof(time_step));
  std::memcpy(&bits, &time_step, sizeof(bits));
  std::ostringstream s;
  s << key_for(owner) << "-dt" << std::hex << bits;
  return s.str();
}

RoadmapPersistence::RoadmapPersistence(std::filesystem::path dir, StoreOptions options)
    : store_(std::move(dir), std::move(options)), writer_([this] { writer_loop(); }) {}

RoadmapPersistence::~RoadmapPersistence() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  queue_cv_.notify_all();
  writer_.join();
}

void RoadmapPersistence::writer_loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    queue_cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, and everything written
    std::vector<Pending> batch;
    batch.swap(queue_);
    writing_ = true;
    const size_t n = batch.size();
    lock.unlock();
    write(std::move(batch));
    lock.lock();
    counters_.checkpoints += static_cast<long>(n);
    writing_ = false;
    queue_cv_.notify_all();
  }
}

void RoadmapPersistence::flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  queue_cv_.wait(lock, [this] { return queue_.empty() && !writing_; });
}

RoadmapPersistence::Pending RoadmapPersistence::copy_of(const Prm& prm) {
  const RoadmapOwner owner = owner_of(prm);
  Pending p;
  p.key = persistence_key(owner, prm.options().time_step);
  p.snapshot = snapshot_of(prm);
  p.size = std::make_pair(prm.roadmap().num_vertices(), prm.roadmap().num_edges());
  p.seq = ++copies_;
  return p;
}

void RoadmapPersistence::checkpoint(const Prm& prm) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const RoadmapOwner owner = owner_of(prm);
    const std::string key = persistence_key(owner, prm.options().time_step);
    const auto size = std::make_pair(prm.roadmap().num_vertices(), prm.roadmap().num_edges());
    auto it = sizes_.find(key);
    if (size.first == 0 || (it != sizes_.end() && it->second == size)) return;
    for (const Pending& q : queue_)
      if (q.key == key && q.size == size) return;
    queue_.push_back(copy_of(prm));
  }
  queue_cv_.notify_all();
}

std::unique_ptr<Prm> RoadmapPersistence::load(const std::string& key,
                                              const std::shared_ptr<const MountedRobot>& robot,
                                              double time_step,
                                              std::shared_ptr<const MotionValidator> motion) {
  const Workspace& ws = motion->checker().world().workspace();
  const Signatures expected = signatures_of(robot->model(), robot->base_pose(), time_step, ws);
  LoadResult r = store_.load(key, expected);
  std::lock_guard<std::mutex> lock(mutex_);
  switch (r.status) {
    case LoadStatus::kMissing:
      return nullptr;
    case LoadStatus::kQuarantined:
      ++counters_.quarantined;
      spdlog::warn("roadmap {}: quarantined and rebuilt: {}", key, r.message);
      return nullptr;
    case LoadStatus::kDiscardedModelChanged:
      ++counters_.discarded;
      spdlog::warn("roadmap {}: discarded, the robot model, mounting or time step changed: {}", key,
                   r.message);
      return nullptr;
    case LoadStatus::kError:
      spdlog::error("roadmap {}: cannot be read, rebuilt: {}", key, r.message);
      return nullptr;
    case LoadStatus::kObstaclesChanged:
    case LoadStatus::kLoaded:
      break;
  }
  RoadmapSnapshot& snap = *r.snapshot;
  if (r.status == LoadStatus::kObstaclesChanged || needs_revalidation(snap)) {
    const RevalidationReport rep = revalidate(&snap, *motion);
    ++counters_.revalidated;
    spdlog::info("roadmap {}: {}; revalidated: kept {} of {} vertices, {} of {} edges", key,
                 r.status == LoadStatus::kObstaclesChanged
                     ? "obstacles changed"
                     : "unchecked edges (a lazy roadmap) or an interrupted revalidation",
                 rep.vertices_kept, rep.vertices_kept + rep.vertices_dropped, rep.edges_kept,
                 rep.edges_kept + rep.edges_dropped);
    snap.signatures = expected;
  }
  std::string error;
  std::unique_ptr<Prm> prm = restore_prm(snap, std::move(motion), &error);
  if (!prm) {
    spdlog::error("roadmap {}: stored snapshot cannot be restored ({}); rebuilt", key, error);
    return nullptr;
  }
  ++counters_.loaded;
  // A revalidated roadmap differs from its file: save it again after use.
  sizes_[key] = r.status == LoadStatus::kLoaded
                    ? std::make_pair(prm->roadmap().num_vertices(), prm->roadmap().num_edges())
                    : std::make_pair(-1, -1L);
  spdlog::info("roadmap {}: loaded{}, {} vertices, {} edges, {} samples drawn", key,
               r.from_previous ? " from the previous snapshot" : "", prm->roadmap().num_vertices(),
               prm->roadmap().num_edges(), prm->samples_drawn());
  return prm;
}

void RoadmapPersistence::load_memo(RoadmapSet* set) {
  const std::string& workspace = set->world()->workspace().name;
  const std::string name = memo_file_name(workspace);
  std::string error;
  std::optional<std::string> bytes = store_.read_file(name, &error);
  if (!bytes) {
    if (!error.empty())
      spdlog::error("plan memo {}: cannot be read, starts empty: {}", name, error);
    std::lock_guard<std::mutex> lock(mutex_);
    memo_revisions_[name] = set->plans().revision();
    return;
  }
  MemoDecodeResult r = decode_plan_memo(*bytes, workspace, store_.options().max_file_bytes);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!r.entries) {
    const std::string aside = store_.quarantine_file(name);
    ++counters_.memo_quarantined;
    spdlog::warn("plan memo {}: {} ({}); moved aside as '{}', the memo starts empty", name,
                 r.message, to_string(*r.corruption), aside);
    memo_revisions_[name] = set->plans().revision();
    return;
  }
  for (auto& [key, plan] : *r.entries) set->plans().put(key, std::move(plan));
  counters_.plans_loaded += static_cast<long>(r.entries->size());
  memo_revisions_[name] = set->plans().revision();
  spdlog::info("plan memo {}: loaded {} plans of workspace '{}'", name, r.entries->size(),
               workspace);
}

void RoadmapPersistence::attach(RoadmapSet* set) {
  load_memo(set);
  set->set_growth_observer([this](const Prm& prm) { checkpoint(prm); });
  set->set_loader([this](const std::string&, const std::shared_ptr<const MountedRobot>& robot,
                         const PlannerOptions& options,
                         std::shared_ptr<const MotionValidator> motion) -> std::unique_ptr<Prm> {
    RoadmapOwner owner;
    owner.workspace = motion->checker().world().workspace().name;
    owner.model = robot->model().name();
    owner.mounting = robot->base_pose();
    return load(persistence_key(owner, options.time_step), robot, options.time_step,
                std::move(motion));
  });
}

int RoadmapPersistence::preload(const Scenario& base, RoadmapSet* set) {
  int n = 0;
  for (const StoredRoadmapInfo& info : store_.list()) {
    if (info.owner.workspace != base.workspace.name) continue;
    auto model = base.robot_models.find(info.owner.model);
    if (model == base.robot_models.end()) {
      spdlog::info("roadmap {}: model '{}' is no longer in workspace '{}'; left on disk", info.key,
                   info.owner.model, base.workspace.name);
      continue;
    }
    if (persistence_key(info.owner, base.planner.time_step) != info.key) continue;  // other dt
    Agent a;
    a.model = info.owner.model;
    a.base = info.owner.mounting;
    auto robot = std::make_shared<const MountedRobot>(model->second, a.base);
    const long before = set->total_vertices();
    set->get(roadmap_key(a, robot->model(), base.planner.time_step), robot, base.planner);
    if (set->total_vertices() > before) ++n;
  }
  return n;
}

std::vector<RoadmapPersistence::Pending> RoadmapPersistence::collect(const RoadmapSet& set) {
  std::vector<Pending> out;
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [name, prm] : set.roadmaps()) {
    const RoadmapOwner owner = owner_of(*prm);
    const std::string key = persistence_key(owner, prm->options().time_step);
    const auto size = std::make_pair(prm->roadmap().num_vertices(), prm->roadmap().num_edges());
    auto it = sizes_.find(key);
    if (it != sizes_.end() && it->second == size) continue;
    if (size.first == 0) continue;
    out.push_back(copy_of(*prm));
  }
  const std::string memo = memo_file_name(set.world()->workspace().name);
  const uint64_t revision = set.plans().revision();
  auto it = memo_revisions_.find(memo);
  if (it == memo_revisions_.end() || it->second != revision) {
    Pending p;
    p.key = memo;
    p.memo = encode_plan_memo(set.world()->workspace().name, set.plans().entries());
    p.memo_revision = revision;
    p.seq = ++copies_;
    out.push_back(std::move(p));
  }
  return out;
}

void RoadmapPersistence::write(std::vector<Pending> pending) {
  std::lock_guard<std::mutex> one_writer(write_mutex_);
  for (Pending& p : pending) {
    {
      // A newer copy of this roadmap (or memo) is on disk already: keep it.
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = written_seq_.find(p.key);
      if (it != written_seq_.end() && it->second > p.seq) continue;
    }
    if (p.memo) {
      SaveResult r = store_.save_file(p.key, *p.memo);
      std::lock_guard<std::mutex> lock(mutex_);
      if (r.ok) {
        ++counters_.memo_saves;
        counters_.bytes_written += r.bytes;
        memo_revisions_[p.key] = p.memo_revision;
        written_seq_[p.key] = p.seq;
      } else {
        ++counters_.save_errors;
        spdlog::error("plan memo {}: not saved ({}); the previous one is kept", p.key, r.message);
      }
      continue;
    }
    const std::pair<int, long> size = p.size;
    SaveResult r = store_.save(p.key, p.snapshot);
    std::lock_guard<std::mutex> lock(mutex_);
    if (r.ok) {
      ++counters_.saves;
      counters_.bytes_written += r.bytes;
      sizes_[p.key] = size;
      written_seq_[p.key] = p.seq;
      spdlog::debug("roadmap {}: saved, {} vertices, {} bytes", p.key, size.first, r.bytes);
    } else {
      ++counters_.save_errors;
      spdlog::error("roadmap {}: snapshot not saved ({}); the previous one is kept", p.key,
                    r.message);
    }
  }
}

PersistenceCounters RoadmapPersistence::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

}  // namespace mrmp::store
