#include "mrmp/store/file_format.h"

#include <array>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>

#include "mrmp/store/signature.h"
#include "roadmap.pb.h"

namespace mrmp::store {

namespace {

std::array<uint32_t, 256> make_crc_table() {
  std::array<uint32_t, 256> table{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}

std::string hex(uint64_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s = "0x";
  bool started = false;
  for (int i = 15; i >= 0; --i) {
    const int d = static_cast<int>((v >> (4 * i)) & 0xF);
    if (d != 0 || started || i == 0) {
      s += digits[d];
      started = true;
    }
  }
  return s;
}

store::Validity to_proto(ElementState s) {
  return s == ElementState::kValid ? store::VALIDITY_VALID : store::VALIDITY_UNKNOWN;
}
ElementState from_proto(int v) {
  return v == store::VALIDITY_VALID ? ElementState::kValid : ElementState::kUnknown;
}

DecodeResult failure(Corruption c, std::string message) {
  DecodeResult r;
  r.corruption = c;
  r.message = std::move(message);
  return r;
}

// The consistency checks that a parse alone does not make.
std::string check_payload(const RoadmapFile& file, const FileHeader& header) {
  if (file.schema_version() != kSchemaVersion)
    return "schema version " + std::to_string(file.schema_version()) + " (this build reads " +
           std::to_string(kSchemaVersion) + ")";
  if (file.signature().model() != header.signatures.model ||
      file.signature().obstacles() != header.signatures.obstacles)
    return "payload signatures differ from the header's";
  if (file.signature().algorithm() != kSignatureAlgorithm)
    return "signature algorithm '" + file.signature().algorithm() + "' (this build uses '" +
           kSignatureAlgorithm + "')";
  const uint32_t dof = file.dof();
  if (dof < 1 || dof > 64) return "dof " + std::to_string(dof) + " out of range [1, 64]";
  const Sampler& sampler = file.sampler();
  if (!std::isfinite(sampler.time_step()) || sampler.time_step() <= 0.0)
    return "time_step " + std::to_string(sampler.time_step()) + " is not positive";
  if (sampler.neighbors() < 1) return "neighbors " + std::to_string(sampler.neighbors()) + " < 1";
  const int n = file.vertices_size();
  for (int i = 0; i < n; ++i) {
    const Vertex& v = file.vertices(i);
    if (static_cast<uint32_t>(v.q_size()) != dof)
      return "vertex " + std::to_string(i) + " has " + std::to_string(v.q_size()) +
             " coordinates, dof is " + std::to_string(dof);
    for (double x : v.q())
      if (!std::isfinite(x)) return "vertex " + std::to_string(i) + " is not finite";
  }
  for (int i = 0; i < file.edges_size(); ++i) {
    const Edge& e = file.edges(i);
    if (e.from() >= static_cast<uint32_t>(n) || e.to() >= static_cast<uint32_t>(n) ||
        e.from() == e.to())
      return "edge " + std::to_string(i) + " (" + std::to_string(e.from()) + ", " +
             std::to_string(e.to()) + ") is not an edge between " + std::to_string(n) + " vertices";
    // Prm adds no edge of kMaxEdgeSteps or more (the searches add steps in ints).
    if (e.steps() < 1 || e.steps() >= static_cast<uint32_t>(kMaxEdgeSteps))
      return "edge " + std::to_string(i) + " has " + std::to_string(e.steps()) + " steps";
    if (!std::isfinite(e.time()) || e.time() < 0.0)
      return "edge " + std::to_string(i) + " has time " + std::to_string(e.time());
  }
  return {};
}

}  // namespace

void put_u32(char* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<char>(static_cast<unsigned char>(v >> (8 * i)));
}
void put_u64(char* p, uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<char>(static_cast<unsigned char>(v >> (8 * i)));
}
uint32_t get_u32(const char* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<uint32_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return v;
}
uint64_t get_u64(const char* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i)
    v |= static_cast<uint64_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return v;
}

uint32_t crc32(const void* data, size_t size, uint32_t crc) {
  static const std::array<uint32_t, 256> table = make_crc_table();
  const auto* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xFFU] ^ (crc >> 8);
  return ~crc;
}

std::string encode_header(const FileHeader& h) {
  std::string out(kHeaderSize, '\0');
  std::memcpy(out.data(), kMagic, sizeof kMagic);
  put_u32(&out[8], h.format_version);
  put_u32(&out[12], h.header_size);
  put_u64(&out[16], h.signatures.model);
  put_u64(&out[24], h.signatures.obstacles);
  put_u64(&out[32], h.payload_length);
  put_u32(&out[40], h.payload_crc);
  put_u32(&out[44], crc32(out.data(), 44));
  return out;
}

const char* to_string(Corruption c) {
  switch (c) {
    case Corruption::kEmpty:
      return "empty";
    case Corruption::kTruncated:
      return "truncated";
    case Corruption::kBadMagic:
      return "bad_magic";
    case Corruption::kUnsupportedVersion:
      return "unsupported_version";
    case Corruption::kHeaderChecksum:
      return "header_checksum";
    case Corruption::kOversize:
      return "oversize";
    case Corruption::kLengthMismatch:
      return "length_mismatch";
    case Corruption::kPayloadChecksum:
      return "payload_checksum";
    case Corruption::kUnparsable:
      return "unparsable";
    case Corruption::kInconsistent:
      return "inconsistent";
  }
  return "unknown";
}

bool encode_file(const RoadmapSnapshot& s, std::string* out, std::string* error) {
  RoadmapFile file;
  file.set_schema_version(kSchemaVersion);
  Owner* owner = file.mutable_owner();
  owner->set_workspace(s.owner.workspace);
  owner->set_model(s.owner.model);
  owner->set_agent_id(s.owner.agent_id);
  store::Pose* pose = owner->mutable_mounting();
  pose->set_x(s.owner.mounting.xyz.x());
  pose->set_y(s.owner.mounting.xyz.y());
  pose->set_z(s.owner.mounting.xyz.z());
  pose->set_roll(s.owner.mounting.rpy.x());
  pose->set_pitch(s.owner.mounting.rpy.y());
  pose->set_yaw(s.owner.mounting.rpy.z());
  Signature* sig = file.mutable_signature();
  sig->set_model(s.signatures.model);
  sig->set_obstacles(s.signatures.obstacles);
  sig->set_algorithm(kSignatureAlgorithm);
  Sampler* sampler = file.mutable_sampler();
  sampler->set_seed(s.options.seed);
  sampler->set_samples_drawn(s.samples_drawn);
  sampler->set_neighbors(s.options.neighbors);
  sampler->set_time_step(s.options.time_step);
  if (s.dof < 1) {
    if (error) *error = "dof " + std::to_string(s.dof) + " < 1";
    return false;
  }
  file.set_dof(static_cast<uint32_t>(s.dof));
  file.mutable_vertices()->Reserve(static_cast<int>(s.vertices.size()));
  for (const SnapshotVertex& v : s.vertices) {
    Vertex* pv = file.add_vertices();
    pv->mutable_q()->Reserve(static_cast<int>(v.q.size()));
    for (Eigen::Index i = 0; i < v.q.size(); ++i) pv->add_q(v.q[i]);
    pv->set_validity(to_proto(v.state));
  }
  file.mutable_edges()->Reserve(static_cast<int>(s.edges.size()));
  for (const SnapshotEdge& e : s.edges) {
    if (e.from < 0 || e.to < 0 || e.steps < 1) {
      if (error)
        *error = "edge (" + std::to_string(e.from) + ", " + std::to_string(e.to) + ", " +
                 std::to_string(e.steps) + " steps) cannot be stored";
      return false;
    }
    Edge* pe = file.add_edges();
    pe->set_from(static_cast<uint32_t>(e.from));
    pe->set_to(static_cast<uint32_t>(e.to));
    pe->set_steps(static_cast<uint32_t>(e.steps));
    pe->set_time(e.time);
    pe->set_validity(to_proto(e.state));
  }
  file.set_created_unix_ms(s.created_unix_ms);
  file.set_updated_unix_ms(s.updated_unix_ms);

  std::string payload;
  if (!file.SerializeToString(&payload)) {
    if (error) *error = "protobuf serialization failed";
    return false;
  }
  FileHeader h;
  h.signatures = s.signatures;
  h.payload_length = payload.size();
  h.payload_crc = crc32(payload.data(), payload.size());
  *out = encode_header(h);
  out->append(payload);
  return true;
}

std::optional<FileHeader> decode_header(std::string_view bytes, std::string* error) {
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return std::nullopt;
  };
  if (bytes.size() < kHeaderSize) return fail("shorter than the header");
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) return fail("bad magic");
  FileHeader h;
  h.format_version = get_u32(bytes.data() + 8);
  if (h.format_version != kFormatVersion) return fail("unsupported format version");
  if (get_u32(bytes.data() + 44) != crc32(bytes.data(), 44)) return fail("header checksum");
  h.header_size = get_u32(bytes.data() + 12);
  h.signatures.model = get_u64(bytes.data() + 16);
  h.signatures.obstacles = get_u64(bytes.data() + 24);
  h.payload_length = get_u64(bytes.data() + 32);
  h.payload_crc = get_u32(bytes.data() + 40);
  return h;
}

DecodeResult decode_file(std::string_view bytes, uint64_t max_bytes) try {
  const uint64_t size = bytes.size();
  if (size == 0) return failure(Corruption::kEmpty, "empty file (0 bytes)");
  if (size > max_bytes)
    return failure(Corruption::kOversize, "file of " + std::to_string(size) +
                                              " bytes exceeds the cap of " +
                                              std::to_string(max_bytes));
  const size_t magic_bytes = std::min<size_t>(bytes.size(), sizeof kMagic);
  if (std::memcmp(bytes.data(), kMagic, magic_bytes) != 0)
    return failure(Corruption::kBadMagic, "bad magic: not an mrmp roadmap snapshot");
  if (size < kHeaderSize)
    return failure(Corruption::kTruncated, "truncated: " + std::to_string(size) +
                                               " bytes, shorter than the " +
                                               std::to_string(kHeaderSize) + "-byte header");
  const uint32_t version = get_u32(bytes.data() + 8);
  if (version != kFormatVersion)
    return failure(Corruption::kUnsupportedVersion,
                   "unsupported format version " + std::to_string(version) + " (this build reads " +
                       std::to_string(kFormatVersion) + ")");
  const uint32_t stored_header_crc = get_u32(bytes.data() + 44);
  const uint32_t header_crc = crc32(bytes.data(), 44);
  if (stored_header_crc != header_crc)
    return failure(Corruption::kHeaderChecksum, "header checksum mismatch (stored " +
                                                    hex(stored_header_crc) + ", computed " +
                                                    hex(header_crc) + ")");
  std::string unused;
  const FileHeader h = *decode_header(bytes, &unused);
  if (h.header_size != kHeaderSize)
    return failure(Corruption::kLengthMismatch, "header size " + std::to_string(h.header_size) +
                                                    ", expected " + std::to_string(kHeaderSize));
  if (h.payload_length > max_bytes - kHeaderSize)
    return failure(Corruption::kOversize, "payload length " + std::to_string(h.payload_length) +
                                              " exceeds the cap of " + std::to_string(max_bytes));
  const uint64_t expected = kHeaderSize + h.payload_length;
  if (size < expected)
    return failure(Corruption::kTruncated, "truncated: " + std::to_string(size) +
                                               " bytes, header says " + std::to_string(expected));
  if (size > expected)
    return failure(Corruption::kLengthMismatch, std::to_string(size - expected) +
                                                    " bytes after the payload (header says " +
                                                    std::to_string(expected) + ")");
  const std::string_view payload = bytes.substr(kHeaderSize);
  const uint32_t crc = crc32(payload.data(), payload.size());
  if (crc != h.payload_crc)
    return failure(
        Corruption::kPayloadChecksum,
        "payload checksum mismatch (stored " + hex(h.payload_crc) + ", computed " + hex(crc) + ")");
  RoadmapFile file;
  if (payload.size() > static_cast<size_t>(std::numeric_limits<int>::max()) ||
      !file.ParseFromArray(payload.data(), static_cast<int>(payload.size())))
    return failure(Corruption::kUnparsable, "payload does not parse as mrmp.store.RoadmapFile");
  if (file.schema_version() > kSchemaVersion)
    return failure(Corruption::kUnsupportedVersion,
                   "unsupported schema version " + std::to_string(file.schema_version()) +
                       " (this build reads " + std::to_string(kSchemaVersion) + ")");
  const std::string problem = check_payload(file, h);
  if (!problem.empty())
    return failure(Corruption::kInconsistent, "inconsistent payload: " + problem);

  RoadmapSnapshot s;
  const Owner& owner = file.owner();
  s.owner.workspace = owner.workspace();
  s.owner.model = owner.model();
  s.owner.agent_id = owner.agent_id();
  s.owner.mounting.xyz = Vec3(owner.mounting().x(), owner.mounting().y(), owner.mounting().z());
  s.owner.mounting.rpy =
      Vec3(owner.mounting().roll(), owner.mounting().pitch(), owner.mounting().yaw());
  s.signatures = h.signatures;
  s.options.seed = file.sampler().seed();
  s.options.neighbors = file.sampler().neighbors();
  s.options.time_step = file.sampler().time_step();
  s.samples_drawn = file.sampler().samples_drawn();
  s.dof = static_cast<int>(file.dof());
  s.vertices.resize(static_cast<size_t>(file.vertices_size()));
  for (int i = 0; i < file.vertices_size(); ++i) {
    const Vertex& v = file.vertices(i);
    SnapshotVertex& out = s.vertices[static_cast<size_t>(i)];
    out.q.resize(s.dof);
    for (int d = 0; d < s.dof; ++d) out.q[d] = v.q(d);
    out.state = from_proto(v.validity());
  }
  s.edges.resize(static_cast<size_t>(file.edges_size()));
  for (int i = 0; i < file.edges_size(); ++i) {
    const Edge& e = file.edges(i);
    s.edges[static_cast<size_t>(i)] = {static_cast<int>(e.from()), static_cast<int>(e.to()),
                                       static_cast<int>(e.steps()), e.time(),
                                       from_proto(e.validity())};
  }
  s.created_unix_ms = file.created_unix_ms();
  s.updated_unix_ms = file.updated_unix_ms();
  DecodeResult r;
  r.snapshot = std::move(s);
  return r;
} catch (const std::exception& e) {
  return failure(Corruption::kUnparsable, std::string("decoding failed: ") + e.what());
}

}  // namespace mrmp::store
