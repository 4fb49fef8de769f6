#!/usr/bin/env bash
# mrmp's grid CBS side by side with EECBS (Li et al.) on MovingAI instances:
# the same map, scen and K, the same time limit (EECBS counts its CPU time,
# mrmp wall-clock time). EECBS is not part of mrmp: build it from its public
# source outside the checkout and pass its binary.
#
#   tests/bench/compare_eecbs.sh EECBS_BIN MRMP_BIN OUT_DIR
#
# Environment: W (suboptimality, default 1 = optimal; EECBS gets
# --suboptimality=W, mrmp --suboptimality W), TL (seconds per instance,
# default 30), DATA (MovingAI folder, default ../shared/data/mapf beside the
# checkout), MAPS (default "random-32-32-10 room-32-32-4 maze-32-32-2
# empty-32-32"), SCENS (default "1 2 3 4 5"), KS (default 10 20 ... 150),
# ONLY (eecbs or mrmp: run one side only). Per map the sweep stops after the
# first K at which every side that ran solved fewer than half of the scens.
# Results are appended to OUT_DIR/runs.csv (solver,map,scen,k,solved,soc,
# runtime_s; a crash or a kill by the outer timeout counts as unsolved); an
# instance already there is not run again, so a run can be
# resumed or the other side added later. Then a summary per map and K:
# solved counts, and whether every SOC agrees where both solved (in optimal
# mode they must be equal).
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
eecbs="$1"
mrmp="$2"
out="$3"
mkdir -p "$out"
W="${W:-1}"
TL="${TL:-30}"
DATA="${DATA:-$here/../shared/data/mapf}"
MAPS="${MAPS:-random-32-32-10 room-32-32-4 maze-32-32-2 empty-32-32}"
SCENS="${SCENS:-1 2 3 4 5}"
KS="${KS:-10 20 30 40 50 60 70 80 90 100 110 120 130 140 150}"
ONLY="${ONLY:-}"
runs="$out/runs.csv"
[ -f "$runs" ] || echo "solver,map,scen,k,solved,soc,runtime_s" >"$runs"

have() { grep -q "^$1,$2,$3,$4," "$runs"; }
solved_of() { grep -c "^$1,$2,[^,]*,$3,1," "$runs" || true; }

run_eecbs() {  # map scen k
  local tmp="$out/eecbs-tmp.csv"
  rm -f "$tmp"
  timeout $((TL * 5 + 30)) "$eecbs" -m "$DATA/$1.map" -a "$DATA/$1-random-$2.scen" -k "$3" \
    -t "$TL" --suboptimality="$W" -o "$tmp" -s 0 >/dev/null 2>&1 || true
  # runtime is the first column, solution cost the sixth (negative: none).
  local row
  row="$(tail -n +2 "$tmp" 2>/dev/null | tail -1 || true)"
  local rt soc
  rt="$(echo "$row" | cut -d, -f1)"
  soc="$(echo "$row" | cut -d, -f6)"
  if [ -n "$soc" ] && [ "${soc%%.*}" -ge 0 ] 2>/dev/null && awk "BEGIN{exit !($rt < $TL)}"; then
    echo "eecbs,$1,$2,$3,1,${soc%%.*},$rt" >>"$runs"
  else
    echo "eecbs,$1,$2,$3,0,,${rt:-$TL}" >>"$runs"
  fi
}

run_mrmp() {  # map scen k
  local tmp="$out/mrmp-tmp.csv"
  rm -f "$tmp"
  "$mrmp" bench mapf --map "$DATA/$1.map" --scen "$DATA/$1-random-$2.scen" --agents "$3" \
    --time-limit "$TL" --suboptimality "$W" --csv "$tmp" >/dev/null 2>&1 || true
  # map,scen,agents,solved,outcome,soc,lower_bound,runtime_s,...
  local row
  row="$(tail -n +2 "$tmp" 2>/dev/null | tail -1 || true)"
  if [ "$(echo "$row" | cut -d, -f4)" = 1 ]; then
    echo "mrmp,$1,$2,$3,1,$(echo "$row" | cut -d, -f6),$(echo "$row" | cut -d, -f8)" >>"$runs"
  else
    echo "mrmp,$1,$2,$3,0,,$(echo "$row" | cut -d, -f8)" >>"$runs"
  fi
}

nscens=$(echo $SCENS | wc -w)
for map in $MAPS; do
  for k in $KS; do
    for s in $SCENS; do
      if [ "$ONLY" != mrmp ] && ! have eecbs "$map" "$s" "$k"; then run_eecbs "$map" "$s" "$k"; fi
      if [ "$ONLY" != eecbs ] && ! have mrmp "$map" "$s" "$k"; then run_mrmp "$map" "$s" "$k"; fi
    done
    e=$(solved_of eecbs "$map" "$k")
    m=$(solved_of mrmp "$map" "$k")
    echo "$map K=$k: eecbs $e/$nscens, mrmp $m/$nscens"
    if [ $((2 * e)) -lt "$nscens" ] && [ $((2 * m)) -lt "$nscens" ]; then break; fi
  done
done

python3 - "$runs" <<'EOF'
import csv, sys, collections
rows = list(csv.DictReader(open(sys.argv[1])))
res = {}
for r in rows:
    res[(r["solver"], r["map"], r["scen"], int(r["k"]))] = r
cells = collections.defaultdict(lambda: {"eecbs": 0, "mrmp": 0, "both": 0, "equal": 0, "n": 0})
for (solver, m, s, k), r in res.items():
    if solver != "mrmp" or ("eecbs", m, s, k) not in res:
        continue
    e = res[("eecbs", m, s, k)]
    c = cells[(m, k)]
    c["n"] += 1
    c["mrmp"] += r["solved"] == "1"
    c["eecbs"] += e["solved"] == "1"
    if r["solved"] == "1" and e["solved"] == "1":
        c["both"] += 1
        c["equal"] += r["soc"] == e["soc"]
print("map,k,instances,eecbs_solved,mrmp_solved,both,soc_equal")
for (m, k) in sorted(cells):
    c = cells[(m, k)]
    print(f"{m},{k},{c['n']},{c['eecbs']},{c['mrmp']},{c['both']},{c['equal']}")
EOF
