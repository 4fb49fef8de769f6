// The snapshot file format: a fixed 48-byte little-endian header, then the
// serialized mrmp.store.RoadmapFile (idl/roadmap.proto).
//
//   offset size  field
//   0      8     magic "MRMPRMAP"
//   8      4     format version (kFormatVersion)
//   12     4     header size (48)
//   16     8     model signature
//   24     8     obstacles signature
//   32     8     payload length in bytes
//   40     4     CRC-32 (IEEE, as zlib) of the payload bytes
//   44     4     CRC-32 of header bytes 0..43
//
// The signatures are in the header so that a reader can tell a stale snapshot
// without parsing it; they are repeated in the payload and must agree.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "mrmp/store/snapshot.h"

namespace mrmp::store {

inline constexpr char kMagic[8] = {'M', 'R', 'M', 'P', 'R', 'M', 'A', 'P'};
inline constexpr uint32_t kFormatVersion = 1;
inline constexpr uint32_t kSchemaVersion = 1;  // RoadmapFile.schema_version
inline constexpr size_t kHeaderSize = 48;

// Little-endian fields of the file headers (this one and the plan memo's).
void put_u32(char* p, uint32_t v);
void put_u64(char* p, uint64_t v);
uint32_t get_u32(const char* p);
uint64_t get_u64(const char* p);

// CRC-32 (IEEE 802.3, reflected, the polynomial of zlib and PNG); `crc` chains calls.
uint32_t crc32(const void* data, size_t size, uint32_t crc = 0);

struct FileHeader {
  uint32_t format_version = kFormatVersion;
  uint32_t header_size = static_cast<uint32_t>(kHeaderSize);
  Signatures signatures;
  uint64_t payload_length = 0;
  uint32_t payload_crc = 0;
};

// The 48 header bytes, with the header's own CRC filled in.
std::string encode_header(const FileHeader& header);

// Why a file cannot be loaded.
enum class Corruption {
  kEmpty,               // zero bytes
  kTruncated,           // shorter than its header says
  kBadMagic,            // not a snapshot file
  kUnsupportedVersion,  // format or schema version this build does not read
  kHeaderChecksum,      // header bytes damaged
  kOversize,            // larger than the configured cap
  kLengthMismatch,      // longer than its header says, or a bad header size
  kPayloadChecksum,     // payload bytes damaged
  kUnparsable,          // payload is not a RoadmapFile
  kInconsistent,        // parses, but indices, sizes or numbers are wrong
};
const char* to_string(Corruption c);

struct DecodeResult {
  std::optional<RoadmapSnapshot> snapshot;  // set on success
  std::optional<Corruption> corruption;     // set on failure
  std::string message;                      // why, for the log
};

// The whole file: header then payload. Fails (with message) only if the
// snapshot is not representable (e.g. a negative index).
bool encode_file(const RoadmapSnapshot& snapshot, std::string* out, std::string* error);

// Checks, in order: size (empty, header present, cap), magic, format version,
// header CRC, header size, payload length against the file size, payload CRC,
// parse, schema version, consistency (indices, dimensions, finite numbers,
// header and payload signatures agree). Never throws.
DecodeResult decode_file(std::string_view bytes, uint64_t max_bytes);

// Only the header checks (no payload CRC or parse): for listings.
std::optional<FileHeader> decode_header(std::string_view bytes, std::string* error);

}  // namespace mrmp::store
