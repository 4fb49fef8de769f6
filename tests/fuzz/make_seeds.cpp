// Writes the binary and plan seeds of tests/fuzz/corpus (README.md, "Seeds"):
//   <out>/snapshot/*.roadmap  roadmap snapshots of fuzz_util.h's agents, as
//                             SnapshotStore::save writes them
//   <out>/plan_memo/*.memo    plan memos of workspace "fuzz-cell"
//   <out>/plan_json/*.json    plans as `mrmp plan` writes them
// The plans are planned on fuzz_util.h's scenario (a few of its agents at a
// time), so that validate_plan gets past the structural checks.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "mrmp/core/planner.h"
#include "mrmp/core/roadmap.h"
#include "mrmp/io/plan_json.h"
#include "mrmp/store/file_format.h"
#include "mrmp/store/plan_memo_file.h"
#include "mrmp/store/snapshot.h"

namespace fs = std::filesystem;
using namespace mrmp;

namespace {

void write(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  if (!out) throw std::runtime_error("cannot write " + path.string());
  std::cout << path.string() << " (" << bytes.size() << " bytes)\n";
}

// The scenario with only the agents named.
Scenario with_agents(const std::vector<std::string>& ids) {
  Scenario sc = fuzz::scenario();
  sc.agents.clear();
  for (const Agent& a : fuzz::scenario().agents)
    for (const std::string& id : ids)
      if (a.id == id) sc.agents.push_back(a);
  sc.planner.time_limit = 30;
  sc.planner.roadmap_samples = 60;
  sc.planner.growth_samples = 60;
  return sc;
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc != 2) {
    std::cerr << "usage: mrmp_fuzz_make_seeds OUT_DIR\n";
    return 2;
  }
  const fs::path out = argv[1];

  // Snapshots: a small roadmap per model, saved as is and as a store would
  // keep it after the obstacles changed (every element unknown).
  for (int dof = 1; dof <= 6; ++dof) {
    const fuzz::Rig* rig = fuzz::rig_for(dof);
    if (!rig) continue;
    PrmOptions options;
    options.seed = static_cast<uint64_t>(dof);
    options.neighbors = 4;
    options.time_step = 0.1;
    Prm prm(rig->motion, options);
    prm.grow(dof <= 4 ? 12 : 6);
    store::RoadmapSnapshot s = store::snapshot_of(prm);
    s.created_unix_ms = 1700000000000;
    s.updated_unix_ms = 1700000000000 + dof;
    std::string bytes, error;
    if (!store::encode_file(s, &bytes, &error)) throw std::runtime_error(error);
    write(out / "snapshot" / (rig->model->name() + ".roadmap"), bytes);
    if (dof == 3) {
      store::mark_unknown(&s);
      s.edges.resize(std::min<size_t>(s.edges.size(), 6));
      if (!store::encode_file(s, &bytes, &error)) throw std::runtime_error(error);
      write(out / "snapshot" / (rig->model->name() + "-unknown.roadmap"), bytes);
    }
  }

  // Plans, and memos of them.
  const std::vector<std::vector<std::string>> teams = {{"shuttle-1"},
                                                       {"shuttle-1", "agv-1"},
                                                       {"post-1", "drone-1"},
                                                       {"arm5-1", "shuttle-1"},
                                                       {"arm6-1"}};
  store::MemoEntries all;
  uint64_t fingerprint = 0x1234;
  for (const auto& team : teams) {
    const Scenario sc = with_agents(team);
    Plan plan = plan_team(sc);
    std::string name;
    for (const std::string& id : team) name += (name.empty() ? "" : "+") + id;
    if (plan.status != Status::kSolved) {
      std::cerr << name << ": " << to_string(plan.status) << " ("
                << (plan.error ? plan.error->message : "") << "), skipped\n";
      continue;
    }
    write(out / "plan_json" / (name + ".json"), io::plan_to_json(plan).dump(2) + "\n");
    store::MemoEntries one = {{fingerprint, plan}};
    write(out / "plan_memo" / (name + ".memo"), store::encode_plan_memo("fuzz-cell", one));
    all.emplace_back(fingerprint++, std::move(plan));
  }
  write(out / "plan_memo" / "all.memo", store::encode_plan_memo("fuzz-cell", all));
  write(out / "plan_memo" / "empty.memo", store::encode_plan_memo("fuzz-cell", {}));

  // A failed plan, as `mrmp plan` writes it.
  Plan failed;
  failed.status = Status::kInfeasible;
  failed.error = PlanError{"infeasible", "agent 'boxed-out' cannot reach its goal", "boxed-out"};
  failed.stats.roadmap_vertices = {{"shuttle", 200}};
  write(out / "plan_json" / "infeasible.json", io::plan_to_json(failed).dump(2) + "\n");
  return 0;
} catch (const std::exception& e) {
  std::cerr << "mrmp_fuzz_make_seeds: " << e.what() << "\n";
  return 1;
}
