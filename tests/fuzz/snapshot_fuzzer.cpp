// (b) Roadmap snapshot files (common/store: file_format, snapshot,
// snapshot_store): mrmp::store::decode_file and decode_header, the bytes
// SnapshotStore::load and list read from the state directory; then what the
// daemon and `mrmp roadmap` do with a snapshot that decoded: re-encode it
// (it must decode to the same snapshot), list's figures, the JSON and GraphML
// exports, and, for the models of fuzz_util.h's scenario, revalidate,
// restore_prm and one growth of the restored roadmap.
//
// Each input is decoded twice: as it is, and with a consistent header (magic,
// versions, payload length, both CRCs and, when the payload parses, the
// payload's signatures), so that the fuzzer reaches the parser and the
// consistency checks behind the CRCs. A reproducer is the file as given; the
// second decode's bytes are repair_header(input).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>

#include "fuzz_util.h"
#include "mrmp/core/plan_memo.h"
#include "mrmp/store/export.h"
#include "mrmp/store/file_format.h"
#include "mrmp/store/snapshot.h"
#include "roadmap.pb.h"

namespace {

using namespace mrmp;
using namespace mrmp::store;

constexpr uint64_t kCap = uint64_t{1} << 20;

// The input with a header that the checks before the parse accept.
std::string repair_header(std::string_view bytes) {
  std::string out(bytes);
  if (out.size() < kHeaderSize) out.resize(kHeaderSize, '\0');
  const std::string_view payload = std::string_view(out).substr(kHeaderSize);
  FileHeader h;
  h.signatures.model = get_u64(out.data() + 16);
  h.signatures.obstacles = get_u64(out.data() + 24);
  RoadmapFile file;
  if (file.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
    h.signatures.model = file.signature().model();
    h.signatures.obstacles = file.signature().obstacles();
  }
  h.payload_length = payload.size();
  h.payload_crc = crc32(payload.data(), payload.size());
  const std::string header = encode_header(h);
  out.replace(0, kHeaderSize, header);
  return out;
}

bool same_snapshot(const RoadmapSnapshot& a, const RoadmapSnapshot& b, std::string* why) {
  auto no = [&](const char* m) {
    *why = m;
    return false;
  };
  if (a.owner.workspace != b.owner.workspace || a.owner.model != b.owner.model ||
      a.owner.agent_id != b.owner.agent_id ||
      !fuzz::same(Config(a.owner.mounting.xyz), Config(b.owner.mounting.xyz)) ||
      !fuzz::same(Config(a.owner.mounting.rpy), Config(b.owner.mounting.rpy)))
    return no("owner");
  if (a.signatures != b.signatures) return no("signatures");
  if (a.options.seed != b.options.seed || a.options.neighbors != b.options.neighbors ||
      !fuzz::same(a.options.time_step, b.options.time_step))
    return no("sampler");
  if (a.samples_drawn != b.samples_drawn || a.dof != b.dof) return no("samples drawn or dof");
  if (a.created_unix_ms != b.created_unix_ms || a.updated_unix_ms != b.updated_unix_ms)
    return no("timestamps");
  if (a.vertices.size() != b.vertices.size() || a.edges.size() != b.edges.size())
    return no("sizes");
  for (size_t i = 0; i < a.vertices.size(); ++i)
    if (!fuzz::same(a.vertices[i].q, b.vertices[i].q) || a.vertices[i].state != b.vertices[i].state)
      return no("a vertex");
  for (size_t i = 0; i < a.edges.size(); ++i) {
    const SnapshotEdge& x = a.edges[i];
    const SnapshotEdge& y = b.edges[i];
    if (x.from != y.from || x.to != y.to || x.steps != y.steps || !fuzz::same(x.time, y.time) ||
        x.state != y.state)
      return no("an edge");
  }
  return true;
}

// What the daemon does with a snapshot of one of the rigs' models: revalidate
// (after kObstaclesChanged), restore, grow.
void resume(const RoadmapSnapshot& decoded) {
  const fuzz::Rig* rig = fuzz::rig_for(decoded.dof);
  if (!rig) return;
  // Each check is a collision query: keep an input within milliseconds.
  if (decoded.vertices.size() > 64 || decoded.edges.size() > 256) return;
  long steps = 0;
  for (const SnapshotEdge& e : decoded.edges) steps += e.steps;
  if (steps > 20000) return;

  RoadmapSnapshot s = decoded;
  if (needs_revalidation(s)) {
    int polls = 0;
    revalidate(&s, *rig->motion, [&] { return ++polls > 400; });
  }
  std::string error;
  std::unique_ptr<Prm> prm = restore_prm(s, rig->motion, &error);
  if (!prm) {
    // A decoded snapshot may still repeat an edge or hold a vertex outside
    // the robot's bounds (stored valid: not revalidated); nothing else.
    if (!needs_revalidation(s) && error.find("repeats") == std::string::npos &&
        error.find("is not a configuration") == std::string::npos)
      fuzz::fail("restore_prm refused a decoded, revalidated snapshot", error);
    return;
  }
  if (prm->roadmap().num_vertices() != static_cast<int>(s.vertices.size()) ||
      prm->roadmap().num_edges() != static_cast<long>(s.edges.size()))
    fuzz::fail("the restored roadmap differs from its snapshot");
  roadmap_fingerprint(*prm);
  snapshot_of(*prm);
  prm->grow(2);
}

void exercise(const RoadmapSnapshot& s) {
  count_components(s);
  needs_revalidation(s);
  std::string bytes, error;
  if (!encode_file(s, &bytes, &error)) fuzz::fail("a decoded snapshot does not encode", error);
  const DecodeResult again = decode_file(bytes, bytes.size());
  if (!again.snapshot) fuzz::fail("a re-encoded snapshot does not decode", again.message);
  std::string why;
  if (!same_snapshot(s, *again.snapshot, &why))
    fuzz::fail("a re-encoded snapshot decodes to another snapshot", why);
  to_json(s).dump();
  to_graphml(s);
  resume(s);
}

void describe(const DecodeResult& r) {
  if (!r.snapshot) {
    std::fprintf(stderr, "[snapshot] %s: %s\n", to_string(*r.corruption), r.message.c_str());
    return;
  }
  const RoadmapSnapshot& s = *r.snapshot;
  std::fprintf(stderr, "[snapshot] dof %d, time_step %g, neighbors %d, seed %llu, drawn %llu\n",
               s.dof, s.options.time_step, s.options.neighbors,
               static_cast<unsigned long long>(s.options.seed),
               static_cast<unsigned long long>(s.samples_drawn));
  for (size_t i = 0; i < s.vertices.size(); ++i) {
    std::fprintf(stderr, "  vertex %zu%s:", i,
                 s.vertices[i].state == ElementState::kValid ? "" : " (unknown)");
    for (Eigen::Index d = 0; d < s.vertices[i].q.size(); ++d)
      std::fprintf(stderr, " %g", s.vertices[i].q[d]);
    std::fprintf(stderr, "\n");
  }
  for (const SnapshotEdge& e : s.edges)
    std::fprintf(stderr, "  edge %d-%d, %d steps, %g s%s\n", e.from, e.to, e.steps, e.time,
                 e.state == ElementState::kValid ? "" : " (unknown)");
}

void decode(std::string_view bytes) {
  const DecodeResult r = decode_file(bytes, kCap);
  if (fuzz::verbose()) describe(r);
  if (r.snapshot.has_value() == r.corruption.has_value())
    fuzz::fail("decode_file must set exactly one of snapshot and corruption");
  if (r.corruption) to_string(*r.corruption);
  std::string error;
  const auto header = decode_header(bytes, &error);
  if (r.snapshot && !header) fuzz::fail("decode_header refuses a file decode_file reads", error);
  if (r.snapshot) exercise(*r.snapshot);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(nullptr);  // invalid UTF-8 in strings: logged, then refused
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  decode(bytes);
  const std::string repaired = repair_header(bytes);
  if (repaired != bytes) decode(repaired);
  return 0;
}
