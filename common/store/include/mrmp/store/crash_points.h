// Test only: named points inside the store's writes where the process kills
// itself, so that a crash test can place a SIGKILL at an exact step of a
// snapshot or plan-memo write instead of hoping that a timed kill lands in one.
//
// Armed by the environment variable MRMP_TEST_STORE_CRASH_POINT=<point>[:<nth>]
// (read once, at the first write of the process), or by arm_crash_point() in a
// test that forks its writer. The nth time (default 1) the process reaches
// <point>, the store writes
//
//   mrmp_store: test crash point <point> reached (hit <nth>); raising SIGKILL
//
// to stderr and raises SIGKILL on its own process. Unset, each point costs two
// atomic loads. Never set it in production.
#pragma once

#include <string>
#include <vector>

namespace mrmp::store::test_hooks {

inline constexpr const char* kCrashPointEnv = "MRMP_TEST_STORE_CRASH_POINT";
inline constexpr const char* kCrashMarker = "mrmp_store: test crash point ";

// Every point, in the order a write passes them: for each of "snapshot"
// (SnapshotStore::save) and "memo" (SnapshotStore::save_file, the plan memos)
//   <write>.opened         the temporary file was created, nothing written
//   <write>.half_written   the first half of the bytes were written
//   <write>.before_fsync   every byte written, the temporary file not yet synced
//   <write>.before_rename  the temporary file synced and closed (and, for a
//                          snapshot, the current one kept as `.prev`); not
//                          yet renamed over the current file
//   <write>.after_rename   renamed in; the directory not yet synced
const std::vector<std::string>& crash_points();

// Arms the hook as MRMP_TEST_STORE_CRASH_POINT=<spec> would, replacing the
// environment's setting and restarting the count; an empty spec disarms.
// False (and the hook disarmed) if the point is unknown or nth is not a
// positive integer; *error says why.
bool arm_crash_point(const std::string& spec, std::string* error = nullptr);

}  // namespace mrmp::store::test_hooks
