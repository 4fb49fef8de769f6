// (c) Plan memo files (common/store/src/plan_memo_file.cpp):
// mrmp::store::decode_plan_memo, what RoadmapPersistence::load_memo reads from
// the state directory; then what the daemon does with the entries: put them
// in a PlanMemo, write the memo again (encode_plan_memo, which must decode to
// the same entries), and validate_plan each plan against fuzz_util.h's
// scenario as reuse_plan does before it answers from the memo.
//
// Each input is decoded twice: as it is (for workspace "fuzz-cell", the
// seeds'), and with a consistent header (magic, version, payload length, both
// CRCs) for the workspace its payload names, so that the fuzzer reaches the
// parser and the checks behind the CRCs. The second decode's bytes are
// repair_header(input).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "fuzz_util.h"
#include "mrmp/core/plan_memo.h"
#include "mrmp/core/plan_validator.h"
#include "mrmp/store/plan_memo_file.h"
#include "mrmp/store/snapshot_store.h"
#include "plan_memo.pb.h"

namespace {

using namespace mrmp;
using namespace mrmp::store;

constexpr uint64_t kCap = uint64_t{1} << 20;
const std::string kWorkspace = "fuzz-cell";

// The input with a header that the checks before the parse accept, and the
// workspace its payload names ("" if it does not parse).
std::string repair_header(std::string_view bytes, std::string* workspace) {
  std::string out(bytes);
  if (out.size() < kMemoHeaderSize) out.resize(kMemoHeaderSize, '\0');
  const std::string_view payload = std::string_view(out).substr(kMemoHeaderSize);
  PlanMemoFile file;
  workspace->clear();
  if (file.ParseFromArray(payload.data(), static_cast<int>(payload.size())))
    *workspace = file.workspace();
  std::memcpy(out.data(), kMemoMagic, sizeof kMemoMagic);
  put_u32(&out[8], kMemoFormatVersion);
  put_u32(&out[12], 0);
  put_u64(&out[16], payload.size());
  put_u32(&out[24], crc32(payload.data(), payload.size()));
  put_u32(&out[28], crc32(out.data(), 28));
  return out;
}

void exercise(const std::string& workspace, const MemoEntries& entries) {
  if (!SnapshotStore::valid_key(memo_file_name(workspace)))
    fuzz::fail("the memo file name of a workspace is not a valid store name", workspace);
  PlanMemo memo(8);
  for (const auto& [key, plan] : entries) {
    if (plan.status != Status::kSolved) fuzz::fail("a decoded memo plan is not solved");
    memo.put(key, plan);
  }
  for (const auto& [key, plan] : memo.entries()) memo.find(key);

  const std::string bytes = encode_plan_memo(workspace, entries);
  const MemoDecodeResult again = decode_plan_memo(bytes, workspace, bytes.size());
  if (!again.entries) fuzz::fail("a re-encoded memo does not decode", again.message);
  if (again.entries->size() != entries.size())
    fuzz::fail("a re-encoded memo has another number of plans");
  for (size_t i = 0; i < entries.size(); ++i) {
    std::string why;
    if ((*again.entries)[i].first != entries[i].first ||
        !fuzz::same_paths((*again.entries)[i].second, entries[i].second, &why))
      fuzz::fail("a re-encoded memo decodes to other plans", why);
  }

  // reuse_plan: validate_plan(team.scenario(), plan) on a stored plan; a
  // throw there would fail the request instead of planning it afresh.
  for (const auto& [key, plan] : entries) {
    if (fuzz::validation_samples(plan) > 2000) continue;  // keep an input within milliseconds
    try {
      validate_plan(fuzz::scenario(), plan);
    } catch (const std::invalid_argument& e) {
      fuzz::fail("validate_plan throws on a decoded memo plan", e.what());
    }
  }
}

void decode(std::string_view bytes, const std::string& workspace) {
  const MemoDecodeResult r = decode_plan_memo(bytes, workspace, kCap);
  if (fuzz::verbose()) {
    std::fprintf(
        stderr, "[plan_memo] workspace '%s': %s\n", workspace.c_str(),
        r.entries ? (std::to_string(r.entries->size()) + " plans").c_str() : r.message.c_str());
    for (size_t i = 0; r.entries && i < r.entries->size(); ++i) {
      const Plan& p = (*r.entries)[i].second;
      std::fprintf(stderr, "  plan %zu: time_step %g, cost %g, lower bound %g, %zu agents\n", i,
                   p.time_step, p.cost, p.lower_bound, p.agents.size());
    }
  }
  if (r.entries.has_value() == r.corruption.has_value())
    fuzz::fail("decode_plan_memo must set exactly one of entries and corruption");
  if (r.entries) exercise(workspace, *r.entries);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(nullptr);  // invalid UTF-8 in strings: logged, then refused
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  decode(bytes, kWorkspace);
  std::string workspace;
  const std::string repaired = repair_header(bytes, &workspace);
  if (repaired != bytes || workspace != kWorkspace) decode(repaired, workspace);
  return 0;
}
