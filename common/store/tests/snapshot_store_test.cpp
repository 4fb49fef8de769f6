// Tests of mrmp_store on real files in a temporary directory: round trip and
// deterministic resume of a real PRM, quarantine of every kind of damage, a
// full disk, model and obstacle changes, and SIGKILL in the middle of saves.
#include "mrmp/store/snapshot_store.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "mrmp/core/collision.h"
#include "mrmp/core/roadmap.h"
#include "mrmp/store/crash_points.h"
#include "mrmp/store/export.h"
#include "mrmp/store/file_format.h"
#include "mrmp/store/plan_memo_file.h"
#include "mrmp/store/roadmap_persistence.h"
#include "mrmp/store/signature.h"
#include "mrmp/store/snapshot.h"

namespace fs = std::filesystem;

namespace mrmp::store {
namespace {

// ---------------------------------------------------------------- helpers

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "mrmp_store_test_XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << p;
}

std::vector<std::string> file_names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// Collects what the store logs.
struct LogCapture {
  std::shared_ptr<std::ostringstream> stream = std::make_shared<std::ostringstream>();
  std::shared_ptr<spdlog::logger> logger;
  LogCapture() {
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(*stream);
    logger = std::make_shared<spdlog::logger>("store-test", sink);
    logger->set_level(spdlog::level::trace);
  }
  std::string text() const {
    logger->flush();
    return stream->str();
  }
};

StoreOptions options_with(const LogCapture& log) {
  StoreOptions o;
  o.logger = log.logger;
  return o;
}

// A logger with no sinks, for forked children.
StoreOptions quiet_options() {
  StoreOptions o;
  o.logger = std::make_shared<spdlog::logger>("quiet");
  return o;
}

Shape box(double sx, double sy, double sz, const Vec3& xyz, double yaw = 0.0) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = Vec3(sx, sy, sz);
  s.pose.xyz = xyz;
  s.pose.rpy = Vec3(0, 0, yaw);
  return s;
}

Config cfg(std::initializer_list<double> v) {
  Config q(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) q[i++] = x;
  return q;
}

Workspace room(std::vector<Shape> obstacles) {
  Workspace ws;
  ws.name = "store-test";
  ws.bounds = {Vec3(0, 0, 0), Vec3(10, 10, 1)};
  ws.obstacles = std::move(obstacles);
  return ws;
}

std::vector<Shape> clutter() {
  return {box(1, 3, 1, Vec3(3, 4, 0.5)), box(2, 0.5, 1, Vec3(7, 7, 0.5)),
          box(0.6, 0.6, 1, Vec3(6, 2, 0.5), 0.6)};
}

std::shared_ptr<const RobotModel> agv(double yaw_rate = 2.0) {
  return std::make_shared<const RobotModel>("agv", RobotKind::kPlanar,
                                            std::vector<Shape>{box(0.8, 0.4, 0.4, Vec3(0, 0, 0.2))},
                                            std::vector<Joint>{}, cfg({1, 0.5, yaw_rate}));
}

std::shared_ptr<const RobotModel> shuttle() {
  return std::make_shared<const RobotModel>(
      "shuttle", RobotKind::kHolonomic2d, std::vector<Shape>{box(0.5, 0.5, 0.5, Vec3(0, 0, 0.25))},
      std::vector<Joint>{}, cfg({1, 1}));
}

// A robot in a collision world with its checkers.
struct Rig {
  Workspace workspace;
  std::shared_ptr<const RobotModel> model;
  std::shared_ptr<const CollisionWorld> world;
  std::shared_ptr<const ValidityChecker> checker;
  std::shared_ptr<const MotionValidator> motion;
};

Rig make_rig(const Workspace& ws, std::shared_ptr<const RobotModel> model) {
  Rig s;
  s.workspace = ws;
  s.model = std::move(model);
  s.world = std::make_shared<const CollisionWorld>(ws);
  auto robot = std::make_shared<const MountedRobot>(s.model, Pose());
  s.checker = std::make_shared<const ValidityChecker>(s.world, robot);
  s.motion = std::make_shared<const MotionValidator>(s.checker,
                                                     default_motion_resolution(*s.model, *s.world));
  return s;
}

PrmOptions prm_options(uint64_t seed) {
  PrmOptions o;
  o.seed = seed;
  o.neighbors = 8;
  o.time_step = 0.1;
  return o;
}

std::unique_ptr<Prm> grown(const Rig& s, uint64_t seed, int samples) {
  auto prm = std::make_unique<Prm>(s.motion, prm_options(seed));
  prm->grow(samples);
  return prm;
}

// Identical vertices (to the bit), adjacency (in order), components.
void expect_same_roadmap(const Roadmap& a, const Roadmap& b) {
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  ASSERT_EQ(a.num_edges(), b.num_edges());
  EXPECT_EQ(a.num_components(), b.num_components());
  for (int v = 0; v < a.num_vertices(); ++v) {
    ASSERT_EQ(a.vertex(v), b.vertex(v)) << "vertex " << v;
    ASSERT_EQ(a.edges(v).size(), b.edges(v).size()) << "vertex " << v;
    for (size_t k = 0; k < a.edges(v).size(); ++k) {
      EXPECT_EQ(a.edges(v)[k].to, b.edges(v)[k].to) << "vertex " << v << " edge " << k;
      EXPECT_EQ(a.edges(v)[k].steps, b.edges(v)[k].steps);
      EXPECT_EQ(a.edges(v)[k].time, b.edges(v)[k].time);
    }
    EXPECT_EQ(a.component(v), b.component(v));
  }
}

// Equal in everything but the timestamps.
void expect_same_snapshot(const RoadmapSnapshot& a, const RoadmapSnapshot& b) {
  EXPECT_TRUE(a.owner == b.owner);
  EXPECT_EQ(a.signatures, b.signatures);
  EXPECT_EQ(a.options.seed, b.options.seed);
  EXPECT_EQ(a.options.neighbors, b.options.neighbors);
  EXPECT_EQ(a.options.time_step, b.options.time_step);
  EXPECT_EQ(a.samples_drawn, b.samples_drawn);
  EXPECT_EQ(a.dof, b.dof);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (size_t i = 0; i < a.vertices.size(); ++i) {
    ASSERT_EQ(a.vertices[i].q, b.vertices[i].q) << "vertex " << i;
    ASSERT_EQ(a.vertices[i].state, b.vertices[i].state) << "vertex " << i;
  }
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (size_t i = 0; i < a.edges.size(); ++i) {
    ASSERT_EQ(a.edges[i].from, b.edges[i].from) << "edge " << i;
    ASSERT_EQ(a.edges[i].to, b.edges[i].to) << "edge " << i;
    ASSERT_EQ(a.edges[i].steps, b.edges[i].steps) << "edge " << i;
    ASSERT_EQ(a.edges[i].time, b.edges[i].time) << "edge " << i;
    ASSERT_EQ(a.edges[i].state, b.edges[i].state) << "edge " << i;
  }
}

std::optional<RoadmapSnapshot> decode_path(const fs::path& p) {
  return decode_file(read_bytes(p), uint64_t{1} << 30).snapshot;
}

// One planar robot in the cluttered room, its roadmap grown once for all tests.
class StoreTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    setup_ = new Rig(make_rig(room(clutter()), agv()));
    prm_ = grown(*setup_, 7, 200).release();
    snapshot_ = new RoadmapSnapshot(snapshot_of(*prm_));
  }
  static void TearDownTestSuite() {
    delete snapshot_;
    delete prm_;
    delete setup_;
  }
  static const Rig& setup() { return *setup_; }
  static const Prm& prm() { return *prm_; }
  static const RoadmapSnapshot& snapshot() { return *snapshot_; }
  static Signatures signatures() { return signatures_of(*prm_); }

  static Rig* setup_;
  static Prm* prm_;
  static RoadmapSnapshot* snapshot_;

  TempDir dir_;
  LogCapture log_;
  const std::string key_ = "store-test.agv";
};

Rig* StoreTest::setup_ = nullptr;
Prm* StoreTest::prm_ = nullptr;
RoadmapSnapshot* StoreTest::snapshot_ = nullptr;

// ---------------------------------------------------------------- round trip

TEST_F(StoreTest, SnapshotOfPrmHasItsGraphAndSampler) {
  const RoadmapSnapshot& s = snapshot();
  EXPECT_GT(prm().roadmap().num_vertices(), 100);
  EXPECT_EQ(static_cast<int>(s.vertices.size()), prm().roadmap().num_vertices());
  EXPECT_EQ(static_cast<long>(s.edges.size()), prm().roadmap().num_edges());
  EXPECT_EQ(count_components(s), prm().roadmap().num_components());
  EXPECT_EQ(s.samples_drawn, 200u);
  EXPECT_EQ(s.options.seed, 7u);
  EXPECT_EQ(s.dof, 3);
  EXPECT_EQ(s.owner.workspace, "store-test");
  EXPECT_EQ(s.owner.model, "agv");
  EXPECT_FALSE(needs_revalidation(s));
  for (const SnapshotEdge& e : s.edges) {
    EXPECT_LT(e.from, e.to);
    EXPECT_TRUE(prm().roadmap().has_edge(e.from, e.to));
  }
}

TEST_F(StoreTest, RoundTripResumesGrowthExactly) {
  // Its own PRM, since both copies grow afterwards.
  std::unique_ptr<Prm> original = grown(setup(), 11, 200);
  SnapshotStore store(dir_.path(), options_with(log_));
  const SaveResult saved = store.save(key_, snapshot_of(*original));
  ASSERT_TRUE(saved.ok) << saved.message;
  EXPECT_EQ(saved.bytes, fs::file_size(store.current_path(key_)));

  const LoadResult loaded = store.load(key_, signatures_of(*original));
  ASSERT_EQ(loaded.status, LoadStatus::kLoaded) << loaded.message;
  ASSERT_TRUE(loaded.usable());
  EXPECT_FALSE(loaded.from_previous);
  expect_same_snapshot(*loaded.snapshot, snapshot_of(*original));
  EXPECT_GT(loaded.snapshot->created_unix_ms, 0);
  EXPECT_GE(loaded.snapshot->updated_unix_ms, loaded.snapshot->created_unix_ms);

  std::string error;
  std::unique_ptr<Prm> restored = restore_prm(*loaded.snapshot, setup().motion, &error);
  ASSERT_TRUE(restored) << error;
  EXPECT_EQ(restored->samples_drawn(), original->samples_drawn());
  expect_same_roadmap(original->roadmap(), restored->roadmap());

  // The same next samples: both grow to the same roadmap.
  const int added_original = original->grow(120);
  const int added_restored = restored->grow(120);
  EXPECT_GT(added_original, 0);
  EXPECT_EQ(added_original, added_restored);
  expect_same_roadmap(original->roadmap(), restored->roadmap());
  // And connect the same query to the same vertex and neighbours.
  const std::optional<int> a = original->connect(cfg({1.0, 1.0, 0.3}));
  const std::optional<int> b = restored->connect(cfg({1.0, 1.0, 0.3}));
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a, b);
  expect_same_roadmap(original->roadmap(), restored->roadmap());
}

TEST_F(StoreTest, RestoreRefusesAnotherDimensionOrBadEdges) {
  const Rig flat = make_rig(room(clutter()), shuttle());
  std::string error;
  EXPECT_EQ(restore_prm(snapshot(), flat.motion, &error), nullptr);
  EXPECT_TRUE(contains(error, "degrees of freedom")) << error;

  RoadmapSnapshot bad = snapshot();
  bad.edges.push_back({0, static_cast<int>(bad.vertices.size()), 1, 0.1, ElementState::kValid});
  EXPECT_EQ(restore_prm(bad, setup().motion, &error), nullptr);
  EXPECT_TRUE(contains(error, "is not an edge")) << error;

  RoadmapSnapshot repeated = snapshot();
  repeated.edges.push_back(repeated.edges.front());
  EXPECT_EQ(restore_prm(repeated, setup().motion, &error), nullptr);
  EXPECT_TRUE(contains(error, "repeats")) << error;
}

// Found by tests/fuzz (snapshot target, tests/fuzz/regressions/snapshot/):
// a vertex stored valid but far outside the bounds was restored, and the
// first growth's edge to it overflowed its step count (UB in Prm::steps_for).
TEST_F(StoreTest, RestoreRefusesAValidVertexOutsideTheBounds) {
  std::string error;
  RoadmapSnapshot far = snapshot();
  ASSERT_GE(far.vertices.size(), 2u);
  far.vertices[1].q[1] = 1.61582e+151;
  EXPECT_EQ(restore_prm(far, setup().motion, &error), nullptr);
  EXPECT_TRUE(contains(error, "vertex 1 is not a configuration")) << error;
  EXPECT_TRUE(contains(error, "outside")) << error;

  RoadmapSnapshot outside = snapshot();  // just past the room's wall
  outside.vertices[0].q[0] = 10.5;
  EXPECT_EQ(restore_prm(outside, setup().motion, &error), nullptr);
  EXPECT_TRUE(contains(error, "vertex 0 is not a configuration")) << error;

  // Found by the same target (regressions/snapshot/valid-vertex-far-away-
  // revalidated-edge.roadmap): revalidating an unknown edge to such a vertex
  // overflowed check_motion's sample count (UB). revalidate drops the vertex,
  // stored valid or not, with its edges, and the rest restores and grows.
  for (bool vertices_unknown : {false, true}) {
    RoadmapSnapshot s = far;
    mark_unknown(&s);
    if (!vertices_unknown)
      for (SnapshotVertex& v : s.vertices) v.state = ElementState::kValid;
    const RevalidationReport report = revalidate(&s, *setup().motion);
    EXPECT_EQ(report.vertices_dropped, 1);
    EXPECT_EQ(s.vertices.size(), snapshot().vertices.size() - 1);
    std::unique_ptr<Prm> restored = restore_prm(s, setup().motion, &error);
    ASSERT_NE(restored, nullptr) << error;
    restored->grow(20);
  }
}

TEST_F(StoreTest, KeepsThePreviousSnapshotAndFallsBackToIt) {
  SnapshotStore store(dir_.path(), options_with(log_));
  RoadmapSnapshot first = snapshot(), second = snapshot();
  first.samples_drawn = 1001;
  second.samples_drawn = 1002;
  ASSERT_TRUE(store.save(key_, first).ok);
  EXPECT_FALSE(fs::exists(store.previous_path(key_)));
  ASSERT_TRUE(store.save(key_, second).ok);
  ASSERT_TRUE(fs::exists(store.previous_path(key_)));
  EXPECT_EQ(decode_path(store.current_path(key_))->samples_drawn, 1002u);
  EXPECT_EQ(decode_path(store.previous_path(key_))->samples_drawn, 1001u);
  EXPECT_EQ(file_names(dir_.path()),
            (std::vector<std::string>{key_ + ".roadmap", key_ + ".roadmap.prev"}));

  // Damage the current one: the previous one is loaded, the damaged one set aside.
  std::string bytes = read_bytes(store.current_path(key_));
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
  write_bytes(store.current_path(key_), bytes);
  const LoadResult r = store.load(key_, signatures());
  ASSERT_EQ(r.status, LoadStatus::kLoaded) << r.message;
  EXPECT_TRUE(r.from_previous);
  EXPECT_EQ(r.snapshot->samples_drawn, 1001u);
  EXPECT_TRUE(contains(r.message, "payload checksum mismatch")) << r.message;
  EXPECT_TRUE(fs::exists(store.current_path(key_).string() + ".corrupt"));
  EXPECT_TRUE(contains(log_.text(), "payload checksum mismatch"));

  // The next save works without a current file, and keeps no stale previous.
  RoadmapSnapshot third = snapshot();
  third.samples_drawn = 1003;
  ASSERT_TRUE(store.save(key_, third).ok);
  const LoadResult after = store.load(key_, signatures());
  ASSERT_EQ(after.status, LoadStatus::kLoaded);
  EXPECT_FALSE(after.from_previous);
  EXPECT_EQ(after.snapshot->samples_drawn, 1003u);
}

TEST_F(StoreTest, MissingKeyIsMissing) {
  SnapshotStore store(dir_.path(), options_with(log_));
  const LoadResult r = store.load(key_, signatures());
  EXPECT_EQ(r.status, LoadStatus::kMissing);
  EXPECT_FALSE(r.usable());
  EXPECT_TRUE(file_names(dir_.path()).empty());
}

TEST_F(StoreTest, ListReportsEveryKey) {
  SnapshotStore store(dir_.path(), options_with(log_));
  RoadmapSnapshot small = snapshot();
  small.vertices.resize(10);
  small.edges.erase(std::remove_if(small.edges.begin(), small.edges.end(),
                                   [](const SnapshotEdge& e) { return e.to >= 10; }),
                    small.edges.end());
  ASSERT_TRUE(store.save("b-small", small).ok);
  ASSERT_TRUE(store.save("a-full", snapshot()).ok);
  ASSERT_TRUE(store.save("a-full", snapshot()).ok);
  write_bytes(dir_.path() / "c-bad.roadmap", "not a roadmap");
  write_bytes(dir_.path() / "notes.txt", "ignored");

  const std::vector<StoredRoadmapInfo> list = store.list();
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0].key, "a-full");
  EXPECT_EQ(list[0].vertices, static_cast<int>(snapshot().vertices.size()));
  EXPECT_EQ(list[0].edges, static_cast<long>(snapshot().edges.size()));
  EXPECT_EQ(list[0].components, prm().roadmap().num_components());
  EXPECT_EQ(list[0].file_bytes, fs::file_size(store.current_path("a-full")));
  EXPECT_TRUE(list[0].has_previous);
  EXPECT_EQ(list[0].owner.model, "agv");
  EXPECT_TRUE(list[0].error.empty());
  const int64_t now_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                             std::chrono::system_clock::now().time_since_epoch())
                             .count();
  EXPECT_LE(std::abs(now_ms - list[0].mtime_unix_ms), 60000);
  EXPECT_EQ(list[1].key, "b-small");
  EXPECT_EQ(list[1].vertices, 10);
  EXPECT_EQ(list[1].components, count_components(small));
  EXPECT_FALSE(list[1].has_previous);
  EXPECT_EQ(list[2].key, "c-bad");
  EXPECT_TRUE(contains(list[2].error, "bad_magic")) << list[2].error;
  // list() only reads.
  EXPECT_TRUE(fs::exists(dir_.path() / "c-bad.roadmap"));
}

// ---------------------------------------------------------------- damage

struct Damage {
  const char* name;
  Corruption expected;
  const char* message;  // a part of the logged reason
  void (*apply)(std::string* bytes);
};

void set_u32(std::string* b, size_t offset, uint32_t v) {
  for (int i = 0; i < 4; ++i)
    (*b)[offset + static_cast<size_t>(i)] = static_cast<char>(v >> (8 * i));
}

void fix_header_crc(std::string* b) {
  set_u32(b, 44, crc32(b->data(), 44));
}

// A valid header for `payload`.
std::string with_header(const std::string& payload, const Signatures& sig) {
  FileHeader h;
  h.signatures = sig;
  h.payload_length = payload.size();
  h.payload_crc = crc32(payload.data(), payload.size());
  return encode_header(h) + payload;
}

const Damage kDamages[] = {
    {"empty", Corruption::kEmpty, "empty file", [](std::string* b) { b->clear(); }},
    {"truncated_header", Corruption::kTruncated, "shorter than the 48-byte header",
     [](std::string* b) { b->resize(20); }},
    {"truncated_payload", Corruption::kTruncated, "truncated",
     [](std::string* b) { b->resize(b->size() - 7); }},
    {"wrong_magic", Corruption::kBadMagic, "bad magic", [](std::string* b) { (*b)[0] = 'm'; }},
    {"garbage", Corruption::kBadMagic, "bad magic",
     [](std::string* b) {
       std::mt19937 rng(3);
       for (char& c : *b) c = static_cast<char>(rng());
       (*b)[0] = 'x';
     }},
    {"wrong_version", Corruption::kUnsupportedVersion, "unsupported format version 2",
     [](std::string* b) {
       set_u32(b, 8, 2);
       fix_header_crc(b);
     }},
    {"header_bit_flip", Corruption::kHeaderChecksum, "header checksum mismatch",
     [](std::string* b) { (*b)[20] = static_cast<char>((*b)[20] ^ 0x04); }},
    {"payload_bit_flip", Corruption::kPayloadChecksum, "payload checksum mismatch",
     [](std::string* b) { (*b)[b->size() / 2] = static_cast<char>((*b)[b->size() / 2] ^ 0x01); }},
    {"trailing_bytes", Corruption::kLengthMismatch, "bytes after the payload",
     [](std::string* b) { b->append("xyz"); }},
    {"oversize_length", Corruption::kOversize, "exceeds the cap",
     [](std::string* b) {
       for (int i = 0; i < 8; ++i) (*b)[32 + static_cast<size_t>(i)] = static_cast<char>(0x7f);
       fix_header_crc(b);
     }},
    {"unparsable_payload", Corruption::kUnparsable, "does not parse",
     [](std::string* b) {
       Signatures sig;
       std::memcpy(&sig.model, b->data() + 16, 8);
       std::memcpy(&sig.obstacles, b->data() + 24, 8);
       *b = with_header(std::string(64, '\xff'), sig);
     }},
};

class DamageTest : public StoreTest, public ::testing::WithParamInterface<Damage> {};

TEST_P(DamageTest, IsQuarantinedWithItsReasonAndRebuilt) {
  const Damage& d = GetParam();
  SnapshotStore store(dir_.path(), options_with(log_));
  ASSERT_TRUE(store.save(key_, snapshot()).ok);
  const fs::path file = store.current_path(key_);
  std::string bytes = read_bytes(file);
  d.apply(&bytes);
  write_bytes(file, bytes);

  const LoadResult r = store.load(key_, signatures());
  EXPECT_EQ(r.status, LoadStatus::kQuarantined) << r.message;
  EXPECT_FALSE(r.usable());
  ASSERT_TRUE(r.corruption.has_value());
  EXPECT_EQ(*r.corruption, d.expected) << to_string(*r.corruption);
  EXPECT_TRUE(contains(r.message, d.message)) << r.message;
  EXPECT_TRUE(contains(log_.text(), d.message)) << log_.text();
  EXPECT_TRUE(contains(log_.text(), "rebuilding"));
  // Set aside with its bytes; the next load finds nothing and the caller rebuilds.
  EXPECT_FALSE(fs::exists(file));
  EXPECT_EQ(read_bytes(file.string() + ".corrupt"), bytes);
  EXPECT_EQ(store.load(key_, signatures()).status, LoadStatus::kMissing);
}

INSTANTIATE_TEST_SUITE_P(Files, DamageTest, ::testing::ValuesIn(kDamages),
                         [](const auto& p) { return std::string(p.param.name); });

TEST_F(StoreTest, OversizeFileIsQuarantinedUnread) {
  StoreOptions o = options_with(log_);
  o.max_file_bytes = 1 << 20;
  SnapshotStore store(dir_.path(), o);
  ASSERT_TRUE(store.save(key_, snapshot()).ok);
  // Sparse: larger than the cap without writing it.
  ASSERT_EQ(::truncate(store.current_path(key_).c_str(), (1 << 20) + 1), 0);
  const LoadResult r = store.load(key_, signatures());
  EXPECT_EQ(r.status, LoadStatus::kQuarantined);
  ASSERT_TRUE(r.corruption.has_value());
  EXPECT_EQ(*r.corruption, Corruption::kOversize);
  EXPECT_TRUE(contains(r.message, "1048577 bytes exceeds the cap of 1048576")) << r.message;
  EXPECT_TRUE(fs::exists(store.current_path(key_).string() + ".corrupt"));

  // And a snapshot that would be larger than the cap is not written.
  o.max_file_bytes = 1000;
  SnapshotStore tiny(dir_.path(), o);
  const SaveResult s = tiny.save(key_, snapshot());
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.error_code, EFBIG);
  EXPECT_FALSE(fs::exists(tiny.current_path(key_)));
}

TEST_F(StoreTest, InconsistentPayloadIsQuarantined) {
  SnapshotStore store(dir_.path(), options_with(log_));
  RoadmapSnapshot bad = snapshot();
  bad.edges.push_back({3, 100000, 2, 0.2, ElementState::kValid});
  std::string bytes, error;
  ASSERT_TRUE(encode_file(bad, &bytes, &error)) << error;
  write_bytes(store.current_path(key_), bytes);
  const LoadResult r = store.load(key_, signatures());
  EXPECT_EQ(r.status, LoadStatus::kQuarantined);
  ASSERT_TRUE(r.corruption.has_value());
  EXPECT_EQ(*r.corruption, Corruption::kInconsistent);
  EXPECT_TRUE(contains(r.message, "(3, 100000) is not an edge")) << r.message;
}

// An edge of kMaxEdgeSteps or more steps is no edge Prm makes (and would
// overflow the searches' int step counts, or the motion check's sample list).
TEST(FileFormat, AnEdgeOfTooManyStepsIsInconsistent) {
  RoadmapSnapshot s;
  s.dof = 2;
  s.options.time_step = 0.1;
  s.options.neighbors = 4;
  s.vertices = {{cfg({1, 1}), ElementState::kValid}, {cfg({2, 1}), ElementState::kValid}};
  for (int steps : {kMaxEdgeSteps - 1, kMaxEdgeSteps, std::numeric_limits<int>::max()}) {
    s.edges = {{0, 1, steps, 1.0, ElementState::kValid}};
    std::string bytes, error;
    ASSERT_TRUE(encode_file(s, &bytes, &error)) << error;
    const DecodeResult r = decode_file(bytes, uint64_t{1} << 20);
    if (steps < kMaxEdgeSteps) {
      EXPECT_TRUE(r.snapshot) << r.message;
    } else {
      EXPECT_EQ(r.corruption, Corruption::kInconsistent) << steps;
      EXPECT_TRUE(contains(r.message, "steps")) << r.message;
    }
  }
}

TEST_F(StoreTest, EverySingleBitFlipIsCaught) {
  std::string good, error;
  ASSERT_TRUE(encode_file(snapshot(), &good, &error));
  // Every bit of the header and of a spread of payload bytes.
  std::vector<size_t> bits;
  for (size_t bit = 0; bit < kHeaderSize * 8; ++bit) bits.push_back(bit);
  for (size_t byte = kHeaderSize; byte < good.size(); byte += good.size() / 97)
    bits.push_back(byte * 8 + byte % 8);
  for (size_t bit : bits) {
    std::string bytes = good;
    bytes[bit / 8] = static_cast<char>(bytes[bit / 8] ^ (1 << (bit % 8)));
    const DecodeResult r = decode_file(bytes, uint64_t{1} << 30);
    EXPECT_FALSE(r.snapshot.has_value()) << "bit " << bit;
    EXPECT_TRUE(r.corruption.has_value()) << "bit " << bit;
  }
  EXPECT_TRUE(decode_file(good, uint64_t{1} << 30).snapshot.has_value());
}

TEST_F(StoreTest, SecondQuarantineGetsATimestampedName) {
  SnapshotStore store(dir_.path(), options_with(log_));
  for (int i = 0; i < 3; ++i) {
    write_bytes(store.current_path(key_), "garbage " + std::to_string(i));
    EXPECT_EQ(store.load(key_, signatures()).status, LoadStatus::kQuarantined);
  }
  const std::vector<std::string> names = file_names(dir_.path());
  ASSERT_EQ(names.size(), 3u);
  const std::string base = key_ + ".roadmap.corrupt";
  EXPECT_EQ(names[0], base);
  EXPECT_EQ(read_bytes(dir_.path() / names[0]), "garbage 0");
  // <base>.<YYYYmmddTHHMMSSZ>, then the same with -1 within one second.
  EXPECT_EQ(names[1].rfind(base + ".", 0), 0u) << names[1];
  EXPECT_EQ(names[1].size(), base.size() + 17) << names[1];
  EXPECT_EQ(names[1].back(), 'Z');
  EXPECT_EQ(read_bytes(dir_.path() / names[1]), "garbage 1");
  EXPECT_EQ(read_bytes(dir_.path() / names[2]), "garbage 2");
}

TEST_F(StoreTest, StaleTemporaryFilesAreRemovedOnOpen) {
  write_bytes(dir_.path() / ("." + key_ + ".roadmap.tmp.123.4"), "partial");
  write_bytes(dir_.path() / ("." + key_ + ".roadmap.tmp.123.4.prev"), "link");
  write_bytes(dir_.path() / "keep.txt", "mine");
  SnapshotStore store(dir_.path(), options_with(log_));
  EXPECT_EQ(file_names(dir_.path()), std::vector<std::string>{"keep.txt"});
  EXPECT_TRUE(contains(log_.text(), "removed stale temporary file"));
}

// ---------------------------------------------------------------- full disk

TEST_F(StoreTest, FullDiskIsReportedAndThePreviousSnapshotStays) {
  SnapshotStore store(dir_.path(), options_with(log_));
  RoadmapSnapshot small = snapshot();
  small.vertices.resize(5);
  small.edges.erase(std::remove_if(small.edges.begin(), small.edges.end(),
                                   [](const SnapshotEdge& e) { return e.to >= 5; }),
                    small.edges.end());
  small.samples_drawn = 5;
  ASSERT_TRUE(store.save(key_, small).ok);
  const uint64_t small_size = fs::file_size(store.current_path(key_));
  ASSERT_LT(small_size, 4096u);
  std::string full;
  std::string error;
  ASSERT_TRUE(encode_file(snapshot(), &full, &error));
  ASSERT_GT(full.size(), 8192u);

  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(fds[0]);
    // Past RLIMIT_FSIZE a write fails with EFBIG once SIGXFSZ is ignored.
    ::signal(SIGXFSZ, SIG_IGN);
    struct rlimit limit {
      4096, 4096
    };
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(2);
    LogCapture child_log;
    SnapshotStore child(dir_.path(), options_with(child_log));
    const SaveResult r = child.save(key_, snapshot());
    const bool logged =
        contains(child_log.text(), r.message + "; the previous snapshot is unchanged");
    const std::string report = std::to_string(r.ok) + " " + std::to_string(r.error_code) + " " +
                               (logged ? "logged " : "not-logged ") + r.message;
    if (::write(fds[1], report.data(), report.size()) < 0) ::_exit(3);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string report;
  char buf[512];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;)
    report.append(buf, static_cast<size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "child died of signal " << WTERMSIG(status);
  ASSERT_EQ(WEXITSTATUS(status), 0);

  EXPECT_EQ(report.rfind("0 " + std::to_string(EFBIG) + " logged ", 0), 0u) << report;
  EXPECT_TRUE(contains(report, std::strerror(EFBIG))) << report;
  // The previous snapshot is intact and no temporary file is left.
  EXPECT_EQ(file_names(dir_.path()), std::vector<std::string>{key_ + ".roadmap"});
  EXPECT_EQ(fs::file_size(store.current_path(key_)), small_size);
  const LoadResult r = store.load(key_, signatures());
  ASSERT_EQ(r.status, LoadStatus::kLoaded) << r.message;
  expect_same_snapshot(*r.snapshot, small);
}

// ---------------------------------------------------------------- signatures

TEST(Signature, HasherIsFnv1a64) {
  // Published FNV-1a 64-bit test vectors.
  const std::pair<const char*, uint64_t> vectors[] = {
      {"", 0xcbf29ce484222325ULL}, {"a", 0xaf63dc4c8601ec8cULL}, {"foobar", 0x85944171f73967e8ULL}};
  for (const auto& [text, expected] : vectors) {
    SignatureHasher h;
    h.bytes(text, std::strlen(text));
    EXPECT_EQ(h.value(), expected) << text;
  }
}

TEST(Signature, DependsOnGeometryLimitsMountingAndTimeStepOnly) {
  const uint64_t base = model_signature(*agv(), Pose(), 0.1);
  EXPECT_EQ(model_signature(*agv(), Pose(), 0.1), base);
  // The name is not hashed.
  const RobotModel renamed("other-name", RobotKind::kPlanar,
                           std::vector<Shape>{box(0.8, 0.4, 0.4, Vec3(0, 0, 0.2))}, {},
                           cfg({1, 0.5, 2}));
  EXPECT_EQ(model_signature(renamed, Pose(), 0.1), base);
  // -0.0 is 0.0.
  Pose negative_zero;
  negative_zero.xyz = Vec3(-0.0, 0.0, -0.0);
  EXPECT_EQ(model_signature(*agv(), negative_zero, 0.1), base);

  EXPECT_NE(model_signature(*agv(2.5), Pose(), 0.1), base);  // a velocity limit
  EXPECT_NE(model_signature(*agv(), Pose(), 0.05), base);    // the time step
  Pose moved;
  moved.xyz = Vec3(0, 0, 0.01);
  EXPECT_NE(model_signature(*agv(), moved, 0.1), base);  // the mounting
  const RobotModel bigger("agv", RobotKind::kPlanar,
                          std::vector<Shape>{box(0.8, 0.41, 0.4, Vec3(0, 0, 0.2))}, {},
                          cfg({1, 0.5, 2}));
  EXPECT_NE(model_signature(bigger, Pose(), 0.1), base);  // the geometry

  const uint64_t obstacles = obstacles_signature(room(clutter()));
  Workspace renamed_ws = room(clutter());
  renamed_ws.name = "elsewhere";
  EXPECT_EQ(obstacles_signature(renamed_ws), obstacles);
  std::vector<Shape> more = clutter();
  more.push_back(box(1, 1, 1, Vec3(5, 5, 0.5)));
  EXPECT_NE(obstacles_signature(room(more)), obstacles);
  Workspace wider = room(clutter());
  wider.bounds.max.x() = 11;
  EXPECT_NE(obstacles_signature(wider), obstacles);
}

TEST(Signature, MeshesAreHashedByContent) {
  auto mesh = std::make_shared<MeshData>();
  mesh->vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  mesh->triangles = {{0, 1, 2}};
  Shape a;
  a.kind = ShapeKind::kMesh;
  a.mesh = mesh;
  a.mesh_file = "a.stl";
  Shape b = a;
  b.mesh_file = "b.stl";  // same triangles, another file name
  SignatureHasher ha, hb;
  ha.shape(a);
  hb.shape(b);
  EXPECT_EQ(ha.value(), hb.value());
  auto moved = std::make_shared<MeshData>(*mesh);
  moved->vertices[2].z() = 0.001;
  b.mesh = moved;
  SignatureHasher hc;
  hc.shape(b);
  EXPECT_NE(ha.value(), hc.value());
}

TEST_F(StoreTest, ModelChangeDiscardsWithTheReason) {
  SnapshotStore store(dir_.path(), options_with(log_));
  ASSERT_TRUE(store.save(key_, snapshot()).ok);
  const Workspace ws = room(clutter());
  const Signatures faster = signatures_of(*agv(2.5), Pose(), 0.1, ws);
  ASSERT_NE(faster.model, signatures().model);
  ASSERT_EQ(faster.obstacles, signatures().obstacles);
  const LoadResult r = store.load(key_, faster);
  EXPECT_EQ(r.status, LoadStatus::kDiscardedModelChanged) << r.message;
  EXPECT_FALSE(r.usable());
  EXPECT_TRUE(contains(r.message, "another robot model, mounting or time step")) << r.message;
  EXPECT_TRUE(contains(log_.text(), "another robot model, mounting or time step"));
  // Kept on disk (not damage): it is replaced by the next save.
  EXPECT_TRUE(fs::exists(store.current_path(key_)));

  const Signatures slower_steps = signatures_of(*agv(), Pose(), 0.2, ws);
  EXPECT_EQ(store.load(key_, slower_steps).status, LoadStatus::kDiscardedModelChanged);
  // The snapshot still loads for its own model.
  EXPECT_EQ(store.load(key_, signatures()).status, LoadStatus::kLoaded);
}

TEST_F(StoreTest, ObstaclesChangeKeepsRevalidatesAndDropsInvalidParts) {
  SnapshotStore store(dir_.path(), options_with(log_));
  ASSERT_TRUE(store.save(key_, snapshot()).ok);
  // A new 1.6 m box in the middle of the room.
  std::vector<Shape> obstacles = clutter();
  obstacles.push_back(box(1.6, 1.6, 1, Vec3(5, 5.5, 0.5)));
  const Rig changed = make_rig(room(obstacles), setup().model);
  const Signatures expected = signatures_of(*changed.model, Pose(), 0.1, changed.workspace);
  ASSERT_EQ(expected.model, signatures().model);
  ASSERT_NE(expected.obstacles, signatures().obstacles);

  LoadResult r = store.load(key_, expected);
  ASSERT_EQ(r.status, LoadStatus::kObstaclesChanged) << r.message;
  ASSERT_TRUE(r.usable());
  EXPECT_TRUE(contains(r.message, "obstacles changed")) << r.message;
  char stored_hex[32];
  std::snprintf(stored_hex, sizeof stored_hex, "%016llx",
                static_cast<unsigned long long>(signatures().obstacles));
  EXPECT_TRUE(contains(r.message, std::string(stored_hex) + " stored")) << r.message;
  RoadmapSnapshot& s = *r.snapshot;
  EXPECT_EQ(s.vertices.size(), snapshot().vertices.size());
  EXPECT_EQ(s.signatures.obstacles, expected.obstacles);
  for (const SnapshotVertex& v : s.vertices) EXPECT_EQ(v.state, ElementState::kUnknown);
  for (const SnapshotEdge& e : s.edges) EXPECT_EQ(e.state, ElementState::kUnknown);
  std::string error;
  EXPECT_EQ(restore_prm(s, changed.motion, &error), nullptr);
  EXPECT_TRUE(contains(error, "revalidate")) << error;

  // What should survive, computed here straight from the new world.
  const RoadmapSnapshot& old = snapshot();
  std::vector<bool> valid(old.vertices.size());
  int expected_vertices = 0;
  for (size_t i = 0; i < old.vertices.size(); ++i) {
    valid[i] = changed.checker->is_valid(old.vertices[i].q);
    expected_vertices += valid[i];
  }
  long expected_edges = 0;
  for (const SnapshotEdge& e : old.edges) {
    if (valid[static_cast<size_t>(e.from)] && valid[static_cast<size_t>(e.to)] &&
        changed.motion->check_motion(old.vertices[static_cast<size_t>(e.from)].q,
                                     old.vertices[static_cast<size_t>(e.to)].q, e.steps))
      ++expected_edges;
  }

  const RevalidationReport report = revalidate(&s, *changed.motion);
  EXPECT_TRUE(report.complete);
  EXPECT_EQ(report.vertices_kept, expected_vertices);
  EXPECT_EQ(report.edges_kept, expected_edges);
  EXPECT_EQ(report.vertices_kept + report.vertices_dropped, static_cast<int>(old.vertices.size()));
  EXPECT_EQ(report.edges_kept + report.edges_dropped, static_cast<long>(old.edges.size()));
  EXPECT_GT(report.vertices_dropped, 0);
  EXPECT_GT(report.edges_dropped, 0);
  EXPECT_GE(report.vertices_kept, static_cast<int>(0.8 * static_cast<double>(old.vertices.size())));
  EXPECT_FALSE(needs_revalidation(s));
  for (const SnapshotVertex& v : s.vertices) EXPECT_TRUE(changed.checker->is_valid(v.q));
  for (const SnapshotEdge& e : s.edges) {
    EXPECT_TRUE(changed.motion->check_motion(s.vertices[static_cast<size_t>(e.from)].q,
                                             s.vertices[static_cast<size_t>(e.to)].q, e.steps));
  }

  std::unique_ptr<Prm> restored = restore_prm(s, changed.motion, &error);
  ASSERT_TRUE(restored) << error;
  EXPECT_EQ(restored->roadmap().num_vertices(), expected_vertices);
  EXPECT_EQ(restored->roadmap().num_edges(), expected_edges);
  EXPECT_GT(restored->grow(50), 0);

  // Saved with the new signatures, it loads plainly.
  ASSERT_TRUE(store.save(key_, snapshot_of(*restored)).ok);
  const LoadResult again = store.load(key_, expected);
  ASSERT_EQ(again.status, LoadStatus::kLoaded) << again.message;
  expect_same_snapshot(*again.snapshot, snapshot_of(*restored));
}

TEST_F(StoreTest, RevalidationCanStopAndResume) {
  std::vector<Shape> obstacles = clutter();
  obstacles.push_back(box(1.6, 1.6, 1, Vec3(5, 5.5, 0.5)));
  const Rig changed = make_rig(room(obstacles), setup().model);
  RoadmapSnapshot stopped = snapshot(), whole = snapshot();
  mark_unknown(&stopped);
  mark_unknown(&whole);
  int polls = 0;
  const RevalidationReport first =
      revalidate(&stopped, *changed.motion, [&] { return ++polls > 60; });
  EXPECT_FALSE(first.complete);
  EXPECT_TRUE(needs_revalidation(stopped));
  const RevalidationReport second = revalidate(&stopped, *changed.motion);
  EXPECT_TRUE(second.complete);
  const RevalidationReport reference = revalidate(&whole, *changed.motion);
  EXPECT_EQ(second.vertices_kept, reference.vertices_kept);
  EXPECT_EQ(second.edges_kept, reference.edges_kept);
  expect_same_snapshot(stopped, whole);
}

// ---------------------------------------------------------------- crash safety

// The snapshot a crash-test writer saves as number n: its samples_drawn is n,
// and its size varies with n so that kills land in writes of different lengths.
RoadmapSnapshot numbered(const RoadmapSnapshot& base, uint64_t n) {
  RoadmapSnapshot s = base;
  s.samples_drawn = n;
  const size_t half = base.vertices.size() / 2;
  const size_t keep = half + static_cast<size_t>(n * 7919) % (half + 1);
  s.vertices.resize(keep);
  s.edges.erase(
      std::remove_if(s.edges.begin(), s.edges.end(),
                     [&](const SnapshotEdge& e) { return static_cast<size_t>(e.to) >= keep; }),
      s.edges.end());
  return s;
}

int env_int(const char* name, int fallback) {
  const char* env = std::getenv(name);
  const int n = env ? std::atoi(env) : 0;
  return n > 0 ? n : fallback;
}

// Kills at random moments: wherever a kill lands, the store holds the last or
// the one before (these assertions hold for any kill time; only how many kills
// fall in each window varies with the machine). The crash-point tests at the
// end of this file place a kill at each step of a write instead.
// The parameter is StoreOptions::link_previous.
class CrashTest : public StoreTest, public ::testing::WithParamInterface<bool> {};

TEST_P(CrashTest, SigkillDuringSavesLeavesTheLastOrThePreviousSnapshot) {
  const bool link_previous = GetParam();
  const int kills = env_int("MRMP_STORE_CRASH_KILLS", 25);
  const int seed = env_int("MRMP_STORE_CRASH_SEED", 20261212);
  std::mt19937 rng(static_cast<uint32_t>(seed));
  // How long a save takes here and now (fsync dominates, and the machine may
  // be busy), so that kills land at random points within a save.
  double save_us = 0;
  {
    TempDir scratch;
    SnapshotStore timing(scratch.path(), quiet_options());
    const auto t0 = std::chrono::steady_clock::now();
    for (uint64_t i = 1; i <= 5; ++i) ASSERT_TRUE(timing.save(key_, numbered(snapshot(), i)).ok);
    save_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
        5;
  }
  // Kill after 0 to 3 completed saves (0: possibly while the writer starts),
  // at a uniformly random point of the next one.
  std::uniform_int_distribution<int> saves_before(0, 3);
  std::uniform_real_distribution<double> into_save(0.0, 1.2);
  uint64_t start = 1;             // the first number the next writer saves
  uint64_t on_disk = 0;           // what the last load found (0: nothing yet)
  int kills_with_progress = 0;    // kills after at least one reported save
  int kills_in_link_window = 0;   // kills that left `.prev` and current the same snapshot
  int kills_between_renames = 0;  // loads that found only `.prev`
  for (int kill = 0; kill < kills; ++kill) {
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(fds[0]);
      StoreOptions o = quiet_options();
      o.link_previous = link_previous;
      SnapshotStore child(dir_.path(), o);
      for (uint64_t n = start;; ++n) {
        if (!child.save(key_, numbered(snapshot(), n)).ok) ::_exit(3);
        // Reported only once save() has returned: a completed snapshot.
        if (::write(fds[1], &n, sizeof n) != static_cast<ssize_t>(sizeof n)) ::_exit(4);
      }
    }
    ::close(fds[1]);
    const int wait_for = saves_before(rng);
    std::vector<uint64_t> reported;
    uint64_t n = 0;
    while (static_cast<int>(reported.size()) < wait_for &&
           ::read(fds[0], &n, sizeof n) == static_cast<ssize_t>(sizeof n))
      reported.push_back(n);
    ::usleep(static_cast<useconds_t>(into_save(rng) * save_us));
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "the writer exited by itself with " << WEXITSTATUS(status);
    // The writer is dead, so this reads to the end of what it reported.
    while (::read(fds[0], &n, sizeof n) == static_cast<ssize_t>(sizeof n)) reported.push_back(n);
    ::close(fds[0]);
    ASSERT_GE(static_cast<int>(reported.size()), wait_for);
    if (!reported.empty()) ++kills_with_progress;

    // Last completed is `last` (reported) or `last + 1` (completed, not yet reported).
    const uint64_t last = reported.empty() ? on_disk : reported.back();
    const uint64_t next = reported.empty() ? start : reported.back() + 1;

    LogCapture log;
    StoreOptions o = options_with(log);
    o.link_previous = link_previous;
    SnapshotStore store(dir_.path(), o);
    for (const std::string& name : file_names(dir_.path())) {
      EXPECT_NE(name[0], '.') << "temporary file left after reopening: " << name;
      EXPECT_FALSE(contains(name, "corrupt")) << name;
    }
    const LoadResult r = store.load(key_, signatures());
    if (last == 0 && r.status == LoadStatus::kMissing) continue;  // killed before any save
    ASSERT_EQ(r.status, LoadStatus::kLoaded) << "kill " << kill << ": " << r.message;
    // Only renaming leaves a moment without a current snapshot.
    if (link_previous) {
      EXPECT_FALSE(r.from_previous) << "kill " << kill << ": the current snapshot went missing";
    }
    if (r.from_previous) ++kills_between_renames;
    const uint64_t got = r.snapshot->samples_drawn;
    EXPECT_TRUE(got == last || got == next)
        << "kill " << kill << ": loaded snapshot " << got << ", last reported " << last;
    expect_same_snapshot(*r.snapshot, numbered(snapshot(), got));
    if (!r.from_previous && fs::exists(store.previous_path(key_))) {
      const std::optional<RoadmapSnapshot> prev = decode_path(store.previous_path(key_));
      ASSERT_TRUE(prev.has_value()) << "kill " << kill << ": the previous snapshot is damaged";
      // Equal when the kill fell between linking `.prev` to the current
      // snapshot and renaming the new one in.
      if (link_previous) {
        EXPECT_LE(prev->samples_drawn, got);
      } else {
        EXPECT_LT(prev->samples_drawn, got);
      }
      if (prev->samples_drawn == got) ++kills_in_link_window;
    }
    on_disk = got;
    start = got + 1;
  }
  // Most kills hit a writer that had completed saves (all those with wait_for > 0).
  EXPECT_GT(kills_with_progress, 0);
  std::cout << "[ crash    ] " << (link_previous ? "hard link" : "rename") << ", seed " << seed
            << ", save " << static_cast<int>(save_us) << " us: " << kills << " kills, "
            << kills_with_progress << " after completed saves, " << kills_in_link_window
            << " between the link and the rename, " << kills_between_renames
            << " with only .prev left, last snapshot " << on_disk << "\n";
}

INSTANTIATE_TEST_SUITE_P(Rotation, CrashTest, ::testing::Values(true, false),
                         [](const auto& p) { return p.param ? "HardLink" : "Rename"; });

// ---------------------------------------------------------------- export, keys

TEST_F(StoreTest, ExportsJsonAndGraphml) {
  RoadmapSnapshot s = snapshot();
  s.owner.workspace = "<ware & house>";
  s.vertices[0].state = ElementState::kUnknown;
  const nlohmann::json j = nlohmann::json::parse(to_json(s).dump());
  EXPECT_EQ(j["format"], "mrmp.roadmap/1");
  EXPECT_EQ(j["owner"]["workspace"], "<ware & house>");
  EXPECT_EQ(j["vertices"].size(), s.vertices.size());
  EXPECT_EQ(j["edges"].size(), s.edges.size());
  EXPECT_EQ(j["stats"]["components"], count_components(s));
  EXPECT_EQ(j["sampler"]["samples_drawn"], s.samples_drawn);
  EXPECT_EQ(j["vertices"][0]["valid"], false);
  EXPECT_EQ(j["vertices"][1]["q"][2].get<double>(), s.vertices[1].q[2]);
  EXPECT_EQ(j["edges"][0]["from"], s.edges[0].from);
  EXPECT_EQ(j["edges"][0]["time"].get<double>(), s.edges[0].time);

  const std::string g = to_graphml(s);
  auto count = [&](const std::string& what) {
    size_t c = 0;
    for (size_t p = g.find(what); p != std::string::npos; p = g.find(what, p + 1)) ++c;
    return c;
  };
  EXPECT_EQ(g.rfind("<?xml", 0), 0u);
  EXPECT_EQ(count("<node "), s.vertices.size());
  EXPECT_EQ(count("<edge "), s.edges.size());
  EXPECT_EQ(count("<graph "), 1u);
  EXPECT_EQ(count("</graphml>"), 1u);
  EXPECT_TRUE(contains(g, "&lt;ware &amp; house&gt;"));
  EXPECT_FALSE(contains(g, "<ware"));
  const std::string first_edge = "source=\"n" + std::to_string(s.edges[0].from) + "\" target=\"n" +
                                 std::to_string(s.edges[0].to) + "\"";
  EXPECT_TRUE(contains(g, first_edge));
  EXPECT_TRUE(contains(g, "<data key=\"v_validity\">unknown</data>"));
}

TEST(Keys, ValidKeysAndKeysForOwners) {
  EXPECT_TRUE(SnapshotStore::valid_key("warehouse.agv.0123"));
  EXPECT_FALSE(SnapshotStore::valid_key(""));
  EXPECT_FALSE(SnapshotStore::valid_key(".hidden"));
  EXPECT_FALSE(SnapshotStore::valid_key("a/b"));
  EXPECT_FALSE(SnapshotStore::valid_key("../up"));
  EXPECT_FALSE(SnapshotStore::valid_key(std::string(201, 'a')));

  RoadmapOwner a;
  a.workspace = "ware house/1";
  a.model = "arm";
  RoadmapOwner b = a;
  b.mounting.xyz = Vec3(1, 0, 0);
  RoadmapOwner c = a;
  c.agent_id = "r1";
  const std::string ka = key_for(a), kb = key_for(b), kc = key_for(c);
  for (const std::string& k : {ka, kb, kc}) EXPECT_TRUE(SnapshotStore::valid_key(k)) << k;
  EXPECT_EQ(ka.rfind("ware_house_1.arm.", 0), 0u) << ka;
  EXPECT_NE(ka, kb);
  EXPECT_NE(ka, kc);
  EXPECT_EQ(ka, key_for(a));

  TempDir dir;
  SnapshotStore store(dir.path(), quiet_options());
  RoadmapSnapshot s;
  s.dof = 2;
  const SaveResult r = store.save("../escape", s);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error_code, EINVAL);
  EXPECT_EQ(store.load("../escape", {}).status, LoadStatus::kError);
  EXPECT_TRUE(file_names(dir.path()).empty());
}

// ---------------------------------------------------------------- figures

// The figures for a 2000-vertex roadmap of the holonomic shuttle.
TEST(Figures, SaveAndLoadOfA2000VertexRoadmap) {
  const Rig s = make_rig(room(clutter()), shuttle());
  auto prm = std::make_unique<Prm>(s.motion, prm_options(5));
  while (prm->roadmap().num_vertices() < 2000) prm->grow(2000 - prm->roadmap().num_vertices());
  const RoadmapSnapshot snap = snapshot_of(*prm);
  TempDir dir;
  SnapshotStore store(dir.path(), quiet_options());
  const auto t0 = std::chrono::steady_clock::now();
  const SaveResult saved = store.save("figures", snap);
  const auto t1 = std::chrono::steady_clock::now();
  const LoadResult loaded = store.load("figures", signatures_of(*prm));
  const auto t2 = std::chrono::steady_clock::now();
  std::string error;
  const std::unique_ptr<Prm> restored = restore_prm(*loaded.snapshot, s.motion, &error);
  const auto t3 = std::chrono::steady_clock::now();
  ASSERT_TRUE(saved.ok) << saved.message;
  ASSERT_EQ(loaded.status, LoadStatus::kLoaded);
  ASSERT_TRUE(restored) << error;
  expect_same_roadmap(prm->roadmap(), restored->roadmap());
  auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
  std::cout << "[ figures  ] " << snap.vertices.size() << " vertices, " << snap.edges.size()
            << " edges: " << saved.bytes << " bytes; save " << ms(t1 - t0) << " ms, load "
            << ms(t2 - t1) << " ms, restore_prm " << ms(t3 - t2) << " ms\n";
  RecordProperty("snapshot_bytes", std::to_string(saved.bytes));
  RecordProperty("save_ms", std::to_string(ms(t1 - t0)));
  RecordProperty("load_ms", std::to_string(ms(t2 - t1)));
}

// ---------------------------------------------------------------- plan memo

MemoEntries sample_memo() {
  MemoEntries entries;
  for (uint64_t k = 1; k <= 3; ++k) {
    Plan p;
    p.status = Status::kSolved;
    p.algorithm = k == 2 ? Algorithm::kDecoupledPrm : Algorithm::kCbsMp;
    p.objective = k == 3 ? Objective::kMakespan : Objective::kSumOfCosts;
    p.time_step = 0.1;
    p.cost = 4.2 * static_cast<double>(k);
    p.lower_bound = 4.1 * static_cast<double>(k);
    for (int a = 0; a < 2; ++a) {
      AgentPath path;
      path.id = "agv-" + std::to_string(a);
      for (int w = 0; w < 4; ++w)
        path.waypoints.push_back({0.1 * w, cfg({1.0 + w, 2.0 + a, 0.3 * w + 1e-13})});
      p.agents.push_back(path);
    }
    entries.emplace_back(0x9e3779b97f4a7c15ULL * k, p);
  }
  return entries;
}

TEST(PlanMemoFile, RoundTripKeepsEveryPlanExactly) {
  const MemoEntries in = sample_memo();
  const std::string bytes = encode_plan_memo("store-test", in);
  const MemoDecodeResult r = decode_plan_memo(bytes, "store-test", uint64_t{1} << 20);
  ASSERT_TRUE(r.entries) << r.message;
  ASSERT_EQ(r.entries->size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    const Plan& a = in[i].second;
    const Plan& b = (*r.entries)[i].second;
    EXPECT_EQ((*r.entries)[i].first, in[i].first);
    EXPECT_EQ(b.status, Status::kSolved);
    EXPECT_EQ(b.algorithm, a.algorithm);
    EXPECT_EQ(b.objective, a.objective);
    EXPECT_EQ(b.cost, a.cost);
    EXPECT_EQ(b.lower_bound, a.lower_bound);
    ASSERT_EQ(b.agents.size(), a.agents.size());
    for (size_t k = 0; k < a.agents.size(); ++k) {
      EXPECT_EQ(b.agents[k].id, a.agents[k].id);
      ASSERT_EQ(b.agents[k].waypoints.size(), a.agents[k].waypoints.size());
      for (size_t w = 0; w < a.agents[k].waypoints.size(); ++w) {
        EXPECT_EQ(b.agents[k].waypoints[w].t, a.agents[k].waypoints[w].t);
        EXPECT_EQ(b.agents[k].waypoints[w].q, a.agents[k].waypoints[w].q);
      }
    }
  }
  // Another workspace's memo is refused.
  EXPECT_EQ(decode_plan_memo(bytes, "elsewhere", uint64_t{1} << 20).corruption,
            Corruption::kInconsistent);
}

TEST(PlanMemoFile, EveryDamageIsCaught) {
  const std::string bytes = encode_plan_memo("store-test", sample_memo());
  const uint64_t cap = uint64_t{1} << 20;
  EXPECT_EQ(decode_plan_memo("", "store-test", cap).corruption, Corruption::kEmpty);
  EXPECT_EQ(decode_plan_memo(bytes.substr(0, 20), "store-test", cap).corruption,
            Corruption::kTruncated);
  EXPECT_EQ(decode_plan_memo(bytes.substr(0, bytes.size() - 1), "store-test", cap).corruption,
            Corruption::kTruncated);
  EXPECT_EQ(decode_plan_memo(bytes + "x", "store-test", cap).corruption,
            Corruption::kLengthMismatch);
  EXPECT_EQ(decode_plan_memo(bytes, "store-test", 40).corruption, Corruption::kOversize);
  std::string magic = bytes;
  magic[0] = 'X';
  EXPECT_EQ(decode_plan_memo(magic, "store-test", cap).corruption, Corruption::kBadMagic);
  std::string version = bytes;
  version[8] = 9;
  EXPECT_EQ(decode_plan_memo(version, "store-test", cap).corruption,
            Corruption::kUnsupportedVersion);
  // Every single bit flip anywhere in the file is refused.
  for (size_t i = 0; i < bytes.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::string flipped = bytes;
      flipped[i] = static_cast<char>(flipped[i] ^ (1 << bit));
      ASSERT_FALSE(decode_plan_memo(flipped, "store-test", cap).entries)
          << "byte " << i << " bit " << bit;
    }
  }
}

// Found by tests/fuzz (plan_memo target, tests/fuzz/regressions/plan_memo/):
// a plan with a time step <= 0 decoded, and validate_plan, which reuse_plan
// runs on it, threw std::invalid_argument.
TEST(PlanMemoFile, RefusesAPlanWithATimeStepThatIsNotPositive) {
  for (double dt : {0.0, -0.0, -5.65455e-28, -0.1}) {
    MemoEntries in = sample_memo();
    in[1].second.time_step = dt;
    const MemoDecodeResult r =
        decode_plan_memo(encode_plan_memo("store-test", in), "store-test", uint64_t{1} << 20);
    EXPECT_FALSE(r.entries) << dt;
    EXPECT_EQ(r.corruption, Corruption::kInconsistent) << dt;
    EXPECT_TRUE(contains(r.message, "time step")) << r.message;
  }
}

TEST(PlanMemoFile, PersistsWithTheRoadmapsAndADamagedFileIsMovedAside) {
  TempDir dir;
  const Workspace ws = room(clutter());
  const MemoEntries in = sample_memo();
  {
    RoadmapPersistence persistence(dir.path());
    RoadmapSet set(ws);
    persistence.attach(&set);
    EXPECT_EQ(set.plans().size(), 0u);
    for (const auto& [key, plan] : in) set.plans().put(key, plan);
    persistence.write(persistence.collect(set));
    EXPECT_EQ(persistence.counters().memo_saves, 1);
    // Nothing changed since: nothing to write.
    EXPECT_TRUE(persistence.collect(set).empty());
  }
  const fs::path file = dir.path() / memo_file_name(ws.name);
  ASSERT_TRUE(fs::exists(file));
  {
    RoadmapPersistence persistence(dir.path());
    RoadmapSet set(ws);
    persistence.attach(&set);
    EXPECT_EQ(persistence.counters().plans_loaded, 3);
    ASSERT_EQ(set.plans().size(), 3u);
    for (const auto& [key, plan] : in) {
      ASSERT_TRUE(set.plans().find(key));
      EXPECT_EQ(set.plans().find(key)->cost, plan.cost);
    }
  }
  // A flipped byte in the payload: quarantined, the memo starts empty.
  std::string bytes = read_bytes(file);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
  write_bytes(file, bytes);
  {
    RoadmapPersistence persistence(dir.path());
    RoadmapSet set(ws);
    persistence.attach(&set);
    EXPECT_EQ(set.plans().size(), 0u);
    EXPECT_EQ(persistence.counters().memo_quarantined, 1);
    EXPECT_FALSE(fs::exists(file));
    EXPECT_TRUE(fs::exists(file.string() + ".corrupt"));
  }
}

// ---------------------------------------------------------------- checkpoints

// A growth in the middle of a request is written in the background before the
// request ends; and a write never replaces a snapshot with an older copy.
TEST(Checkpoints, GrowthIsWrittenMidRequestAndNeverReplacedByAnOlderCopy) {
  TempDir dir;
  const Workspace ws = room(clutter());
  RoadmapPersistence persistence(dir.path());
  RoadmapSet set(ws);
  persistence.attach(&set);
  Agent a;
  a.id = "agv-1";
  a.model = "agv";
  auto robot = std::make_shared<const MountedRobot>(agv(), Pose());
  PlannerOptions options;
  const std::string name = roadmap_key(a, robot->model(), options.time_step);
  Prm& prm = set.get(name, robot, options);
  prm.grow(150);
  set.grew(prm);  // what a planning team does after each growth
  persistence.flush();
  EXPECT_EQ(persistence.counters().checkpoints, 1);
  const std::string key = persistence_key(owner_of(prm), options.time_step);
  const Signatures sig = signatures_of(prm);
  SnapshotStore reader(dir.path());
  LoadResult first = reader.load(key, sig);
  ASSERT_EQ(first.status, LoadStatus::kLoaded) << first.message;
  EXPECT_EQ(first.snapshot->vertices.size(), static_cast<size_t>(prm.roadmap().num_vertices()));
  const size_t small = first.snapshot->vertices.size();

  // Unchanged since written: nothing more is queued.
  set.grew(prm);
  persistence.flush();
  EXPECT_EQ(persistence.counters().checkpoints, 1);

  std::vector<RoadmapPersistence::Pending> older = persistence.collect(set);  // nothing new
  EXPECT_TRUE(older.empty());
  prm.grow(100);
  std::vector<RoadmapPersistence::Pending> mid = persistence.collect(set);
  prm.grow(100);
  std::vector<RoadmapPersistence::Pending> late = persistence.collect(set);
  ASSERT_EQ(mid.size(), 1u);
  ASSERT_EQ(late.size(), 1u);
  const size_t biggest = static_cast<size_t>(prm.roadmap().num_vertices());
  ASSERT_GT(biggest, small);
  persistence.write(std::move(late));
  persistence.write(std::move(mid));  // older: must not replace the newer snapshot
  LoadResult last = reader.load(key, sig);
  ASSERT_EQ(last.status, LoadStatus::kLoaded) << last.message;
  EXPECT_EQ(last.snapshot->vertices.size(), biggest);
}

// ---------------------------------------------------------------- crash points

// A writer process killed by the test hook (mrmp/store/crash_points.h).
struct ArmedWriter {
  int status = 0;      // as waitpid reports it
  std::string errors;  // what it wrote to stderr: the hook's marker
  bool killed() const { return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL; }
  std::string how() const {
    return WIFEXITED(status) ? "exited with " + std::to_string(WEXITSTATUS(status))
                             : "died of signal " + std::to_string(WTERMSIG(status));
  }
};

// Forks a child that arms the hook with `spec` and runs `write` (which returns
// false if a save failed); its stderr comes back in `errors`.
template <class Write>
ArmedWriter run_armed(const std::string& spec, Write write) {
  ArmedWriter w;
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::close(fds[0]);
    ::dup2(fds[1], 2);
    ::close(fds[1]);
    if (!test_hooks::arm_crash_point(spec)) ::_exit(5);
    ::_exit(write() ? 0 : 3);  // 0: the hook never fired
  }
  ::close(fds[1]);
  char buf[512];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;)
    w.errors.append(buf, static_cast<size_t>(n));
  ::close(fds[0]);
  ::waitpid(pid, &w.status, 0);
  return w;
}

std::string marker(const std::string& point, int hit) {
  return std::string(test_hooks::kCrashMarker) + point + " reached (hit " + std::to_string(hit) +
         "); raising SIGKILL";
}

// The hidden temporary files a killed write left.
std::vector<fs::path> temporaries(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const std::string& name : file_names(dir))
    if (name[0] == '.' && contains(name, ".tmp.")) out.push_back(dir / name);
  return out;
}

const std::vector<std::string> kStages = {"opened", "half_written", "before_fsync", "before_rename",
                                          "after_rename"};

TEST(CrashPoints, EveryWriteHasEachStageAndBadSpecsAreRefused) {
  std::vector<std::string> expected;
  for (const char* write : {"snapshot.", "memo."})
    for (const std::string& stage : kStages) expected.push_back(write + stage);
  EXPECT_EQ(test_hooks::crash_points(), expected);
  std::string error;
  EXPECT_FALSE(test_hooks::arm_crash_point("snapshot.halfway", &error));
  EXPECT_TRUE(contains(error, "no crash point is named 'snapshot.halfway'")) << error;
  for (const char* count : {"0", "-1", "x", "", "2x"}) {
    EXPECT_FALSE(test_hooks::arm_crash_point(std::string("memo.opened:") + count, &error));
    EXPECT_TRUE(contains(error, "is not a positive count")) << error;
  }
  // Armed and disarmed again with no write between: this process lives on.
  EXPECT_TRUE(test_hooks::arm_crash_point("snapshot.opened:2"));
  EXPECT_TRUE(test_hooks::arm_crash_point(""));
}

// (stage, StoreOptions::link_previous)
class SnapshotCrashPoint : public StoreTest,
                           public ::testing::WithParamInterface<std::tuple<std::string, bool>> {};

// A writer killed at one step of saving snapshot 3 over 2 (and `.prev` 1):
// the kill happened there (SIGKILL, the hook's marker, the temporary file as
// that step leaves it), and the reopened store holds exactly the old or the
// new snapshot as that step implies, nothing quarantined, and saves again.
TEST_P(SnapshotCrashPoint, KillAtThisStepLeavesTheOldOrTheNewSnapshot) {
  const auto& [stage, link_previous] = GetParam();
  const std::string point = "snapshot." + stage;
  StoreOptions o = quiet_options();
  o.link_previous = link_previous;
  {
    SnapshotStore store(dir_.path(), o);
    ASSERT_TRUE(store.save(key_, numbered(snapshot(), 1)).ok);
    ASSERT_TRUE(store.save(key_, numbered(snapshot(), 2)).ok);
  }
  const ArmedWriter w = run_armed(point, [&] {
    SnapshotStore child(dir_.path(), o);
    return child.save(key_, numbered(snapshot(), 3)).ok;
  });
  ASSERT_TRUE(w.killed()) << "the writer " << w.how() << "; stderr: " << w.errors;
  EXPECT_TRUE(contains(w.errors, marker(point, 1))) << w.errors;

  // The temporary file is as the step leaves it.
  const std::vector<fs::path> temps = temporaries(dir_.path());
  if (stage == "after_rename") {
    EXPECT_TRUE(temps.empty());
  } else {
    ASSERT_EQ(temps.size(), 1u) << ::testing::PrintToString(file_names(dir_.path()));
    const std::string partial = read_bytes(temps[0]);
    const std::optional<RoadmapSnapshot> decoded = decode_path(temps[0]);
    if (stage == "opened") {
      EXPECT_TRUE(partial.empty());
    } else if (stage == "half_written") {
      EXPECT_FALSE(partial.empty());
      EXPECT_FALSE(decoded.has_value()) << "half a file decoded";
    } else {
      ASSERT_TRUE(decoded.has_value()) << "the whole file was written";
      EXPECT_EQ(decoded->samples_drawn, 3u);
    }
  }

  LogCapture log;
  StoreOptions reopened = options_with(log);
  reopened.link_previous = link_previous;
  SnapshotStore store(dir_.path(), reopened);
  for (const std::string& name : file_names(dir_.path())) {
    EXPECT_NE(name[0], '.') << "temporary file left after reopening: " << name;
    EXPECT_FALSE(contains(name, "corrupt")) << name;
  }
  // Before the rename the current file is the old snapshot, except that
  // renaming (not linking) `.prev` leaves no current file for that moment;
  // after it, the new one.
  const bool renamed_in = stage == "after_rename";
  const bool only_prev = stage == "before_rename" && !link_previous;
  const LoadResult r = store.load(key_, signatures());
  ASSERT_EQ(r.status, LoadStatus::kLoaded) << r.message;
  EXPECT_EQ(r.from_previous, only_prev) << r.message;
  const uint64_t expected = renamed_in ? 3 : 2;
  EXPECT_EQ(r.snapshot->samples_drawn, expected);
  expect_same_snapshot(*r.snapshot, numbered(snapshot(), expected));
  const std::optional<RoadmapSnapshot> prev = decode_path(store.previous_path(key_));
  ASSERT_TRUE(prev.has_value()) << "the previous snapshot is missing or damaged";
  // `.prev` is rotated just before the rename: 1 until then, 2 from then on.
  EXPECT_EQ(prev->samples_drawn, stage == "before_rename" || renamed_in ? 2u : 1u);
  EXPECT_FALSE(contains(log.text(), "quarantined")) << log.text();

  ASSERT_TRUE(store.save(key_, numbered(snapshot(), 4)).ok);
  const LoadResult after = store.load(key_, signatures());
  ASSERT_EQ(after.status, LoadStatus::kLoaded) << after.message;
  EXPECT_EQ(after.snapshot->samples_drawn, 4u);
}

INSTANTIATE_TEST_SUITE_P(Steps, SnapshotCrashPoint,
                         ::testing::Combine(::testing::ValuesIn(kStages), ::testing::Bool()),
                         [](const auto& p) {
                           return std::get<0>(p.param) +
                                  (std::get<1>(p.param) ? "_HardLink" : "_Rename");
                         });

// <point>:<nth> fires on the nth write only: the writer saves 3, 4 and 5 and
// dies half-way through 5.
TEST_F(StoreTest, CrashPointFiresOnItsNthHit) {
  SnapshotStore store(dir_.path(), quiet_options());
  ASSERT_TRUE(store.save(key_, numbered(snapshot(), 2)).ok);
  const ArmedWriter w = run_armed("snapshot.half_written:3", [&] {
    SnapshotStore child(dir_.path(), quiet_options());
    for (uint64_t n = 3; n <= 6; ++n)
      if (!child.save(key_, numbered(snapshot(), n)).ok) return false;
    return true;
  });
  ASSERT_TRUE(w.killed()) << "the writer " << w.how() << "; stderr: " << w.errors;
  EXPECT_TRUE(contains(w.errors, marker("snapshot.half_written", 3))) << w.errors;
  EXPECT_EQ(temporaries(dir_.path()).size(), 1u);
  SnapshotStore reopened(dir_.path(), quiet_options());
  const LoadResult r = reopened.load(key_, signatures());
  ASSERT_EQ(r.status, LoadStatus::kLoaded) << r.message;
  EXPECT_EQ(r.snapshot->samples_drawn, 4u);
  EXPECT_EQ(decode_path(reopened.previous_path(key_))->samples_drawn, 3u);
}

class MemoCrashPoint : public StoreTest, public ::testing::WithParamInterface<std::string> {};

// A writer saves a snapshot (a memo point does not fire there), then is killed
// at one step of replacing a memo of 2 plans with one of 3: the memo is then
// exactly the old one before the rename, the new one after, never damaged.
TEST_P(MemoCrashPoint, KillAtThisStepLeavesTheOldOrTheNewMemo) {
  const std::string stage = GetParam();
  const std::string point = "memo." + stage;
  const std::string name = memo_file_name("store-test");
  MemoEntries old_entries = sample_memo();
  old_entries.pop_back();
  const std::string old_memo = encode_plan_memo("store-test", old_entries);
  const std::string new_memo = encode_plan_memo("store-test", sample_memo());
  {
    SnapshotStore store(dir_.path(), quiet_options());
    ASSERT_TRUE(store.save_file(name, old_memo).ok);
  }
  const ArmedWriter w = run_armed(point, [&] {
    SnapshotStore child(dir_.path(), quiet_options());
    return child.save(key_, numbered(snapshot(), 1)).ok && child.save_file(name, new_memo).ok;
  });
  ASSERT_TRUE(w.killed()) << "the writer " << w.how() << "; stderr: " << w.errors;
  EXPECT_TRUE(contains(w.errors, marker(point, 1))) << w.errors;
  const std::vector<fs::path> temps = temporaries(dir_.path());
  if (stage == "after_rename") {
    EXPECT_TRUE(temps.empty());
  } else {
    ASSERT_EQ(temps.size(), 1u) << ::testing::PrintToString(file_names(dir_.path()));
    const std::string partial = read_bytes(temps[0]);
    const size_t written = stage == "opened"         ? 0
                           : stage == "half_written" ? new_memo.size() / 2
                                                     : new_memo.size();
    EXPECT_EQ(partial, new_memo.substr(0, written));
  }

  SnapshotStore store(dir_.path(), quiet_options());
  EXPECT_TRUE(temporaries(dir_.path()).empty());
  std::string error;
  const std::optional<std::string> bytes = store.read_file(name, &error);
  ASSERT_TRUE(bytes.has_value()) << error;
  EXPECT_EQ(*bytes, stage == "after_rename" ? new_memo : old_memo);
  const MemoDecodeResult decoded = decode_plan_memo(*bytes, "store-test", uint64_t{1} << 20);
  ASSERT_TRUE(decoded.entries.has_value()) << decoded.message;
  EXPECT_EQ(decoded.entries->size(), stage == "after_rename" ? 3u : 2u);
  // The snapshot saved before the memo is whole.
  const LoadResult r = store.load(key_, signatures());
  ASSERT_EQ(r.status, LoadStatus::kLoaded) << r.message;
  EXPECT_EQ(r.snapshot->samples_drawn, 1u);
}

INSTANTIATE_TEST_SUITE_P(Steps, MemoCrashPoint, ::testing::ValuesIn(kStages),
                         [](const auto& p) { return p.param; });

}  // namespace
}  // namespace mrmp::store
