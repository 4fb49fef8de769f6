#!/usr/bin/env bash
# Compares what two builds of mrmp compute for the same explicit settings:
# plans (every waypoint), costs, lower bounds and statuses of the bundled
# examples planned in-process; the roadmaps the daemon stores for them; and
# `mrmp bench paper --scenario 1..4 --seeds 3` (saved plans and result rows).
# Timing fields (`*_s`, `time_s`, ...) are left out; everything else must be
# equal. Used to show that a restructuring changed no output.
#
#   tests/bench/compare_outputs.sh OLD_DIR NEW_DIR [WORK_DIR]
#
# OLD_DIR and NEW_DIR each hold `mrmp`, `mrmpd` (and `mrmp-bench`, which
# `mrmp bench` runs, once it exists) binaries (copy them out
# of a build before the change). Exit 0 when every output is equal.
# QUICK=1 runs only the examples (a minute instead of about fifteen).
# OLD_EXAMPLES=DIR gives the old side its own examples folder, for a change
# of the scenario format (git archive OLD_COMMIT examples | tar -x -C DIR/..):
# each side then reads the same explicit settings in its own format.
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
old="$(cd "$1" && pwd)"
new="$(cd "$2" && pwd)"
work="${3:-$(mktemp -d)}"
mkdir -p "$work"
export CYCLONEDDS_URI="file://$here/deploy/cyclonedds-loopback.xml"
examples=(demo crossing-8 heterogeneous two-arms four-arms)
old_examples="$(cd "${OLD_EXAMPLES:-$here/examples}" && pwd)"
new_examples="$here/examples"

strip_json() {  # a plan JSON without wall-clock fields, keys sorted
  python3 - "$1" <<'EOF'
import json, sys
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in sorted(v.items())
                if not (k.endswith("_s") or k.endswith("_ms") or k in ("seconds",))}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v
print(json.dumps(strip(json.load(open(sys.argv[1]))), indent=1, sort_keys=True))
EOF
}

strip_csv() {  # a results CSV without its time columns
  python3 - "$1" <<'EOF'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
keep = [i for i, h in enumerate(rows[0])
        if not (h.endswith("_s") or "time" in h or h.endswith("_ms") or "speedup" in h)]
for r in rows:
    print(",".join(r[i] for i in keep if i < len(r)))
EOF
}

failures=0
same() {  # label, file a, file b
  if cmp -s "$2" "$3"; then
    echo "same       $1"
  else
    echo "DIFFERENT  $1"
    diff "$2" "$3" | head -20 || true
    failures=$((failures + 1))
  fi
}

run_examples() {  # side (old|new)
  local bin="${!1}" out="$work/$1/examples" dir
  dir="$([ "$1" = old ] && echo "$old_examples" || echo "$new_examples")"
  mkdir -p "$out"
  for e in "${examples[@]}"; do
    "$bin/mrmp" plan "$dir/$e.yaml" --local --no-progress --out "$out/$e.json" \
      >/dev/null 2>&1 || true  # an unsolved plan is compared like any other
    strip_json "$out/$e.json" >"$out/$e.stripped"
  done
}

run_daemon_roadmaps() {  # side: plans the demo through mrmpd, exports its roadmaps
  local bin="${!1}" out="$work/$1/daemon" dir
  dir="$([ "$1" = old ] && echo "$old_examples" || echo "$new_examples")"
  rm -rf "$out" && mkdir -p "$out/state"
  export MRMP_DDS_DOMAIN=$((150 + RANDOM % 50)) MRMP_DDS_TAG="compare-$1-$$"
  "$bin/mrmpd" --workspace "$dir/demo.yaml" --state-dir "$out/state" \
    --log-level warn --workers 1 &
  local pid=$!
  "$bin/mrmp" health --timeout 20 >/dev/null
  "$bin/mrmp" plan "$dir/demo.yaml" --no-progress --out "$out/demo.json" >/dev/null
  kill -TERM "$pid" && wait "$pid" || true
  strip_json "$out/demo.json" >"$out/demo.stripped"
  "$bin/mrmp" roadmap stats --state-dir "$out/state" | awk 'NR > 1 {print $1 "." $2}' >"$out/keys" || true
  while read -r key; do
    [ -n "$key" ] || continue
    "$bin/mrmp" roadmap export --state-dir "$out/state" --key "$key" --out "$out/$key.json"
    strip_json "$out/$key.json" >"$out/$key.stripped"
  done <"$out/keys"
}

# Runs that end well within their time limit on a busy 2-core machine, so
# that no outcome depends on the clock: Scenario II N = 4 in the focal mode
# (the exact mode times out there), CompositePRM only up to N = 4 in
# Scenario I (it times out at 8).
paper_cases=(
  "s1|--scenario 1 --sizes 2 4 8 --algorithms cbs-mp decoupled-prm"
  "s1-composite|--scenario 1 --sizes 2 4 --algorithms composite-prm"
  "s2|--scenario 2 --sizes 2 4 --algorithms decoupled-prm composite-prm"
  "s2-cbs-mp|--scenario 2 --sizes 2 --algorithms cbs-mp"
  "s2-focal|--scenario 2 --sizes 4 --algorithms cbs-mp --suboptimality 1.1 --low-level-suboptimality 1.1"
  "s3|--scenario 3"
  "s4|--scenario 4 --sizes 25 50 100"
)

run_paper() {  # side; the old side's cases are kept once computed
  local bin="${!1}" out="$work/$1/paper"
  mkdir -p "$out"
  for c in "${paper_cases[@]}"; do
    local name="${c%%|*}" args="${c#*|}"
    [ "$1" = old ] && [ -f "$out/$name/.done" ] && continue
    rm -rf "${out:?}/$name"
    # shellcheck disable=SC2086
    "$bin/mrmp" bench paper $args --seeds 3 --time-limit 60 --save-plans --out "$out/$name" \
      >"$out/$name.log" 2>&1 || true
    touch "$out/$name/.done"
  done
}

for side in old new; do
  # The old side is computed once per work dir: run it before the change,
  # then again after with the same WORK_DIR.
  echo "== $side: ${!side}"
  if [ "$side" = old ] && [ -f "$work/old/.done" ]; then
    echo "   (examples and daemon: reusing $work/old)"
  else
    run_examples "$side"
    run_daemon_roadmaps "$side"
    [ "$side" = new ] || touch "$work/old/.done"
  fi
  [ "${QUICK:-0}" = "1" ] || run_paper "$side"
done

for e in "${examples[@]}"; do
  same "plan --local examples/$e.yaml" "$work/old/examples/$e.stripped" "$work/new/examples/$e.stripped"
done
same "daemon plan examples/demo.yaml" "$work/old/daemon/demo.stripped" "$work/new/daemon/demo.stripped"
same "daemon roadmap keys" "$work/old/daemon/keys" "$work/new/daemon/keys"
while read -r key; do
  [ -n "$key" ] || continue
  same "daemon roadmap $key" "$work/old/daemon/$key.stripped" "$work/new/daemon/$key.stripped"
done <"$work/old/daemon/keys"
if [ "${QUICK:-0}" != "1" ]; then
  for c in "${paper_cases[@]}"; do
    s="${c%%|*}"
    o="$work/old/paper/$s" n_="$work/new/paper/$s"
    for f in $(cd "$o" && find . -name '*.csv' | sort); do
      strip_csv "$o/$f" >"$o/$f.stripped"
      strip_csv "$n_/$f" >"$n_/$f.stripped" 2>/dev/null || true
      same "bench paper $s $f" "$o/$f.stripped" "$n_/$f.stripped"
    done
    n=0
    for f in $(cd "$o" && find . -path '*plans*' -name '*.json' | sort); do
      strip_json "$o/$f" >"$o/$f.stripped"
      strip_json "$n_/$f" >"$n_/$f.stripped" 2>/dev/null || true
      if cmp -s "$o/$f.stripped" "$n_/$f.stripped"; then
        n=$((n + 1))
      else
        same "bench paper $s $f" "$o/$f.stripped" "$n_/$f.stripped"
      fi
    done
    echo "same       bench paper $s (${c#*|}): $n saved plans equal"
  done
fi
echo "work dir: $work"
if [ "$failures" -ne 0 ]; then
  echo "$failures outputs differ"
  exit 1
fi
echo "every output equal"
