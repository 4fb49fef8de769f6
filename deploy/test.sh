#!/usr/bin/env bash
# The test command (README.md): builds (Release) with warnings as errors and
# runs every test, then builds with AddressSanitizer + UndefinedBehaviorSanitizer and runs
# the unit tests again under them, then the two-thread tests under ThreadSanitizer,
# then the fuzz targets briefly (MRMP_SKIP_FUZZ=1 skips them).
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
# HostileCoreDeadline checks that 200,000 obstacles end within time_limit + 1 s:
# a wall-clock outcome that the plain build checks and the sanitizers' slowdown
# would only blur. The sanitizer builds are configured without the benchmarks
# (MRMP_BUILD_BENCH=OFF: no OMPL, no Google Benchmark, no mrmp-bench): the ASan
# build also links mrmp and mrmpd, which shows that the product builds without
# them.
asan_exclude='^cli\.|^service\.|^hostile\.|_NOT_BUILT$|3agents|Property|HostileCoreDeadline'
if [ "${MRMP_SKIP_SANITIZERS:-0}" != "1" ]; then
  # Optimized (-O2 -g) so that the planners' tests run in minutes under the sanitizers.
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMRMP_SANITIZE=ON -DMRMP_WERROR=ON -DMRMP_BUILD_BENCH=OFF
  cmake --build build-asan -j"$jobs" --target mrmp_unit_tests mrmp_store_tests mrmp mrmpd
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j"$jobs" -E "$asan_exclude"
  # ThreadSanitizer on the tests that plan on two threads (planner.threads and planner.portfolio).
  cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMRMP_TSAN=ON -DMRMP_WERROR=ON -DMRMP_BUILD_BENCH=OFF
  cmake --build build-tsan -j"$jobs" --target mrmp_unit_tests
  TSAN_OPTIONS=halt_on_error=1 ctest --test-dir build-tsan --output-on-failure -j"$jobs" \
    -R '^(CbsMpThreads|CbsConcurrent|TeamThreads|PortfolioGate|CbsMpPortfolio)\.'
fi

# libFuzzer targets (tests/fuzz/README.md): a clang-14 build of mrmp's
# libraries instrumented for fuzzing under ASan + UBSan; each target replays
# its regressions, then fuzzes for MRMP_FUZZ_SECONDS (20).
# Fails on any crash, leak or timeout.
if [ "${MRMP_SKIP_FUZZ:-0}" != "1" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DMRMP_FUZZ=ON -DMRMP_BUILD_TESTS=OFF -DMRMP_BUILD_BENCH=OFF
  cmake --build build-fuzz -j"$jobs" --target mrmp_fuzzers
  bash tests/fuzz/run.sh build-fuzz "${MRMP_FUZZ_SECONDS:-20}"
fi
