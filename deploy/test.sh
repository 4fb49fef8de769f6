#!/usr/bin/env bash
# The test command (README.md): builds (Release) with warnings as errors and
# runs every test, then builds with AddressSanitizer + UndefinedBehaviorSanitizer and runs
# the unit tests again under them, then the two-thread tests under ThreadSanitizer.
# Assumes deploy/install-deps.sh has run.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${MRMP_JOBS:-2}"

# Release (-O3) here, -O2 under the sanitizers below: GCC's flow-based
# warnings (-Warray-bounds, -Wstringop-overflow, ...) differ between the two.
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DMRMP_WERROR=ON
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

# Under the sanitizers: the unit and store tests, but not the CLI and service
# tests (those binaries are not built there) nor the largest searches (3-agent
# exhaustive, properties: minutes each under ASan), which the plain build runs.
# PaperScenarios.TinyInstancesSolveAndValidate is skipped too: its fixed 20 s
# planner deadline is about what scenario II needs under ASan (16-20 s on an
# idle core), so it fails whenever the machine is busy. The planner end-to-end
# suites run here again since the sanitizer build stopped instrumenting
# use-after-scope (see MRMP_SANITIZE in CMakeLists.txt), which had made them
# too slow for their own time limits.
asan_exclude='^cli\.|^service\.|^mrmp_service_tests_NOT_BUILT$|3agents|Property|TinyInstancesSolveAndValidate'
if [ "${MRMP_SKIP_SANITIZERS:-0}" != "1" ]; then
  # Optimized (-O2 -g) so that the planners' tests run in minutes under the sanitizers.
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMRMP_SANITIZE=ON -DMRMP_WERROR=ON -DMRMP_BUILD_BENCH=OFF
  cmake --build build-asan -j"$jobs" --target mrmp_unit_tests mrmp_store_tests
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j"$jobs" -E "$asan_exclude"
  # ThreadSanitizer on the tests that plan on two threads (planner.threads and planner.portfolio).
  cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMRMP_TSAN=ON -DMRMP_WERROR=ON -DMRMP_BUILD_BENCH=OFF
  cmake --build build-tsan -j"$jobs" --target mrmp_unit_tests
  TSAN_OPTIONS=halt_on_error=1 ctest --test-dir build-tsan --output-on-failure -j"$jobs" \
    -R '^(CbsMpThreads|CbsConcurrent|TeamThreads|PortfolioGate|CbsMpPortfolio)\.'
fi
