// mrmp roadmap stats | export: the daemon's stored roadmaps (its --state-dir),
// read from the snapshot files. Reading never modifies the store.
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "daemon_link.h"
#include "mrmp/store/export.h"
#include "mrmp/store/file_format.h"
#include "mrmp/store/snapshot_store.h"

namespace mrmp::cli {

namespace {

std::string utc(int64_t unix_ms) {
  const std::time_t t = static_cast<std::time_t>(unix_ms / 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::filesystem::path roadmap_dir(const std::string& state_dir) {
  return std::filesystem::path(state_dir) / "roadmaps";
}

int run_stats(const std::string& state_dir) {
  const auto dir = roadmap_dir(state_dir);
  if (!std::filesystem::is_directory(dir)) {
    std::cerr << "mrmp roadmap stats: no roadmap store at " << dir << "\n";
    return kExitBadInput;
  }
  store::SnapshotStore st(dir);
  std::printf("%-24s %-14s %-28s %9s %9s %6s %10s  %s\n", "workspace", "model", "mounting",
              "vertices", "edges", "comps", "bytes", "last growth (UTC)");
  for (const store::StoredRoadmapInfo& r : st.list()) {
    std::ostringstream mount;
    mount.precision(3);
    mount << r.owner.mounting.xyz.transpose() << " / " << r.owner.mounting.rpy.transpose();
    std::printf("%-24s %-14s %-28s %9d %9ld %6d %10llu  %s%s%s\n", r.owner.workspace.c_str(),
                r.owner.model.c_str(), mount.str().c_str(), r.vertices, r.edges, r.components,
                static_cast<unsigned long long>(r.file_bytes), utc(r.mtime_unix_ms).c_str(),
                r.from_previous ? "  (previous snapshot)" : "",
                r.error.empty() ? "" : ("  ERROR: " + r.error).c_str());
  }
  return kExitOk;
}

int run_export(const std::string& state_dir, const std::string& key, const std::string& format,
               const std::string& out_path) {
  store::SnapshotStore st(roadmap_dir(state_dir));
  std::vector<std::string> keys;
  for (const store::StoredRoadmapInfo& r : st.list()) {
    if (key.empty() || r.key == key || r.key.rfind(key, 0) == 0) keys.push_back(r.key);
  }
  if (keys.size() != 1) {
    std::cerr << "mrmp roadmap export: " << (keys.empty() ? "no" : "more than one")
              << " stored roadmap matches '" << key << "'; keys:\n";
    for (const store::StoredRoadmapInfo& r : st.list()) std::cerr << "  " << r.key << "\n";
    return kExitBadInput;
  }
  std::ifstream in(st.current_path(keys[0]), std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  const store::DecodeResult d = store::decode_file(bytes.str(), uint64_t{1} << 30);
  if (!d.snapshot) {
    std::cerr << "mrmp roadmap export: " << keys[0] << ": " << d.message << "\n";
    return kExitNotSolved;
  }
  std::string text = format == "graphml" ? store::to_graphml(*d.snapshot)
                                         : store::to_json(*d.snapshot).dump(1) + "\n";
  if (out_path.empty() || out_path == "-") {
    std::cout << text;
  } else {
    std::ofstream out(out_path, std::ios::trunc);
    out << text;
    if (!out) {
      std::cerr << "mrmp roadmap export: cannot write " << out_path << "\n";
      return kExitBadInput;
    }
  }
  return kExitOk;
}

}  // namespace

void add_roadmap_command(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("roadmap", "Inspect and export the daemon's stored roadmaps");
  cmd->require_subcommand(1);
  auto state_dir = std::make_shared<std::string>();
  auto* stats = cmd->add_subcommand("stats",
                                    "Per workspace and model: vertices, edges, "
                                    "components, file size, last growth");
  stats->add_option("--state-dir", *state_dir, "the daemon's --state-dir")->required();
  stats->callback([=] { *exit_code = run_stats(*state_dir); });
  auto key = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>("json");
  auto out = std::make_shared<std::string>();
  auto* ex = cmd->add_subcommand("export", "Write one stored roadmap as JSON or GraphML");
  ex->add_option("--state-dir", *state_dir, "the daemon's --state-dir")->required();
  ex->add_option("--key", *key, "roadmap key (or a unique prefix; see stats)");
  ex->add_option("--format", *format, "json or graphml")
      ->check(CLI::IsMember({"json", "graphml"}))
      ->capture_default_str();
  ex->add_option("--out,-o", *out, "output file (default: standard output)");
  ex->callback([=] { *exit_code = run_export(*state_dir, *key, *format, *out); });
}

}  // namespace mrmp::cli
