// A workspace's plan memo on disk (idl/plan_memo.proto): a 32-byte
// little-endian header, then the serialized mrmp.store.PlanMemoFile.
//
//   offset size  field
//   0      8     magic "MRMPMEMO"
//   8      4     format version (kMemoFormatVersion)
//   12     4     reserved, 0
//   16     8     payload length in bytes
//   24     4     CRC-32 of the payload bytes
//   28     4     CRC-32 of header bytes 0..27
//
// The memo is a cache: a file that fails any check is quarantined and the
// memo starts empty, which costs one search per repeated request, nothing else.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mrmp/core/plan.h"
#include "mrmp/store/file_format.h"

namespace mrmp::store {

inline constexpr char kMemoMagic[8] = {'M', 'R', 'M', 'P', 'M', 'E', 'M', 'O'};
inline constexpr uint32_t kMemoFormatVersion = 1;
inline constexpr uint32_t kMemoSchemaVersion = 1;
inline constexpr size_t kMemoHeaderSize = 32;

using MemoEntries = std::vector<std::pair<uint64_t, Plan>>;

// The whole file. Only solved plans' status, algorithm, objective, time step,
// cost, lower bound and paths are kept (not their stats).
std::string encode_plan_memo(const std::string& workspace, const MemoEntries& entries);

struct MemoDecodeResult {
  std::optional<MemoEntries> entries;    // set on success
  std::optional<Corruption> corruption;  // set on failure
  std::string message;
};

// Checks size, magic, version, header CRC, length, payload CRC, parse, schema
// version, workspace name, finite numbers and positive time steps. Never throws.
MemoDecodeResult decode_plan_memo(std::string_view bytes, const std::string& workspace,
                                  uint64_t max_bytes);

// The memo file's name for a workspace: its store key (key_for the owner
// {workspace, "plans"}) plus ".memo".
std::string memo_file_name(const std::string& workspace);

}  // namespace mrmp::store
