#!/usr/bin/env bash
# Runs the fuzz targets of a MRMP_FUZZ build one after the other (README.md):
# first replays each target's regressions/<target>/ reproducers, then fuzzes it
# for SECONDS from corpus/<target>/ (with dict/<target>.dict if there is one)
# and the hostile-input suite's files (tests/hostile/files) as extra seeds.
# Exits 1 if any reproducer or fuzzing run crashed, leaked, timed out or ran
# out of memory; crash inputs are kept in BUILD_DIR/fuzz-work/<target>/.
# Known open crashes are let pass unless MRMP_FUZZ_STRICT=1 (README.md).
#
# Usage: tests/fuzz/run.sh [BUILD_DIR] [SECONDS] [TARGET...]
#   BUILD_DIR  default build-fuzz; SECONDS per target, default 20;
#   TARGET     default every target of BUILD_DIR/tests/fuzz/targets.txt.
# Extra libFuzzer flags: MRMP_FUZZ_FLAGS (e.g. "-max_len=8192"); the working
# corpora and crash inputs go to MRMP_FUZZ_WORK (default BUILD_DIR/fuzz-work),
# kept between runs.
set -uo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build-fuzz}"
seconds="${2:-20}"
shift $(($# < 2 ? $# : 2))
bin="$build/tests/fuzz"
if [ ! -f "$bin/targets.txt" ]; then
  echo "run.sh: no $bin/targets.txt: configure $build with -DMRMP_FUZZ=ON first" >&2
  exit 2
fi
if [ $# -gt 0 ]; then targets=("$@"); else mapfile -t targets < "$bin/targets.txt"; fi

export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
failed=()
summary=()
for t in "${targets[@]}"; do
  [ -n "$t" ] || continue
  exe="$bin/fuzz_$t"
  if [ ! -x "$exe" ]; then
    echo "run.sh: $exe is not built (cmake --build $build --target mrmp_fuzzers)" >&2
    failed+=("$t(not built)")
    continue
  fi
  work="${MRMP_FUZZ_WORK:-$build/fuzz-work}/$t"
  mkdir -p "$work/corpus"
  dict=()
  [ -f "tests/fuzz/dict/$t.dict" ] && dict=("-dict=tests/fuzz/dict/$t.dict")
  # The hostile-input suite's files (tests/hostile, issue 32) as extra seeds,
  # copied fresh into $work/hostile-seeds (files of 64 KiB or more are left
  # out, so that they do not raise libFuzzer's max_len): its YAML cases for
  # scenario, its plans for plan_json, and its YAML cases wrapped in the
  # target's input layout for workspace_bundle.
  hostile=()
  seeds="$work/hostile-seeds"
  rm -rf "$seeds"
  mkdir -p "$seeds"
  case "$t" in
    scenario) find tests/hostile/files -type f -name '*.yaml' -size -64k -exec cp -t "$seeds" {} + ;;
    plan_json) find tests/hostile/files -type f -name '*.json' -size -64k -exec cp -t "$seeds" {} + ;;
    workspace_bundle)
      # FuzzedDataProvider: the name from the front (ended by a backslash and
      # another character), then from the back: the file count (0), "honest"
      # (1: the revision is made to match) and 8 bytes of claimed revision;
      # the rest is the document.
      while IFS= read -r f; do
        { printf 'h-%s\\x' "$(basename "$f" .yaml)"; cat "$f"; printf '\0\0\0\0\0\0\0\0\1\0'; } \
          > "$seeds/$(basename "$f" .yaml).bin"
      done < <(find tests/hostile/files -type f -name '*.yaml' -size -64k)
      ;;
  esac
  [ -n "$(ls -A "$seeds")" ] && hostile=("$seeds")

  # Fixed crashes must stay fixed (regressions/<t>/open/ holds reproducers of
  # crashes not fixed yet: not replayed).
  mapfile -t repros < <(find "tests/fuzz/regressions/$t" -maxdepth 1 -type f ! -name '*.md' 2>/dev/null | sort)
  if [ ${#repros[@]} -gt 0 ]; then
    echo "== $t: replaying ${#repros[@]} reproducer(s) of tests/fuzz/regressions/$t"
    if ! "$exe" -timeout=30 "${repros[@]}" > "$work/regressions.log" 2>&1; then
      echo "== $t: a reproducer fails again, see $work/regressions.log"
      tail -n 40 "$work/regressions.log"
      failed+=("$t(regression)")
      continue
    fi
  fi

  echo "== $t: fuzzing for ${seconds}s"
  # shellcheck disable=SC2086
  "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$work/" "${dict[@]}" ${MRMP_FUZZ_FLAGS:-} \
    "$work/corpus" "tests/fuzz/corpus/$t" "${hostile[@]}" > "$work/fuzz.log" 2>&1
  rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/fuzz.log" | tail -n 1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$work/fuzz.log" | tail -n 1)
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$work/fuzz.log" | tail -n 1)
  summary+=("$(printf '%-12s runs %-9s exec/s %-6s %s' "$t" "${runs:-?}" "${rate:-?}" "${cov:-}")")
  if [ $rc -ne 0 ]; then
    echo "== $t: FAILED (exit $rc); input and log in $work/"
    grep -E '^==[0-9]+==ERROR|SUMMARY|runtime error|property failed|Test unit written' "$work/fuzz.log" | head -n 10
    tail -n 60 "$work/fuzz.log"
    failed+=("$t")
  fi
done

echo "== fuzz summary (${seconds}s per target)"
printf '%s\n' "${summary[@]}"
if [ ${#failed[@]} -gt 0 ]; then
  echo "== fuzz FAILED: ${failed[*]}"
  exit 1
fi
echo "== fuzz: no crashes"
