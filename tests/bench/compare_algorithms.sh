#!/usr/bin/env bash
# Plans every given example with the three algorithms over several seeds with
# `mrmp plan --local`, validates each solved plan with `mrmp validate`, and
# prints a Markdown table of medians (time, cost) and the solved count.
# Usage: tests/bench/compare_algorithms.sh [-s SEEDS] [-t TIME_LIMIT] [-a ALGORITHMS] EXAMPLE.yaml...
# ALGORITHMS: comma-separated (default cbs-mp,decoupled-prm,composite-prm).
set -euo pipefail
seeds=5
limit=60
algorithms=cbs-mp,decoupled-prm,composite-prm
while getopts "s:t:a:" opt; do
  case $opt in
    s) seeds=$OPTARG ;;
    t) limit=$OPTARG ;;
    a) algorithms=$OPTARG ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
mrmp="${MRMP:-$(dirname "$0")/../../build/client/mrmp}"
out=$(mktemp -d)
median() { sort -g | awk '{a[NR]=$1} END {if (NR==0) print "-"; else if (NR%2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}'; }
echo "| example | algorithm | solved | validated | median time [s] | median cost [s] | median lower bound [s] |"
echo "|---|---|---|---|---|---|---|"
for scenario in "$@"; do
  name=$(basename "$scenario" .yaml)
  for alg in ${algorithms//,/ }; do
    : > "$out/times"; : > "$out/costs"; : > "$out/bounds"
    solved=0; valid=0
    for seed in $(seq 1 "$seeds"); do
      plan="$out/$name.$alg.$seed.json"
      if "$mrmp" plan "$scenario" --local --algorithm "$alg" --seed "$seed" --time-limit "$limit" --out "$plan" > "$out/log" 2>&1; then
        solved=$((solved + 1))
        line=$(grep '^cost:' "$out/log")
        echo "$line" | awk '{print $2}' >> "$out/costs"
        echo "$line" | awk '{print $5}' >> "$out/bounds"
        echo "$line" | awk '{print $8}' >> "$out/times"
        if "$mrmp" validate "$scenario" "$plan" > /dev/null 2>&1; then valid=$((valid + 1)); fi
      fi
    done
    echo "| $name | $alg | $solved/$seeds | $valid/$solved | $(median < "$out/times") | $(median < "$out/costs") | $(median < "$out/bounds") |"
  done
done
rm -rf "$out"
