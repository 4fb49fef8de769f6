// The store's side of the test-only crash points (mrmp/store/crash_points.h).
#pragma once

namespace mrmp::store::detail {

enum class CrashWrite { kSnapshot, kMemo };
enum class CrashStage { kOpened, kHalfWritten, kBeforeFsync, kBeforeRename, kAfterRename };

// Raises SIGKILL on this process if the hook is armed for this point and this
// is its nth hit; otherwise returns at once.
void crash_point(CrashWrite write, CrashStage stage);

}  // namespace mrmp::store::detail
