#!/usr/bin/env bash
# Runs the rows of docs/benchmarks.md, each with the settings that row used.
#
#   tests/bench/reproduce.sh [--quick] [--plots] [--out DIR] [--list] [ROW...]
#
# ROW: a row id of docs/benchmarks.md (s1, s2-n8-portfolio, mapf, service, ...);
# none means every row. --list prints the rows and their commands and exits.
# --quick runs a reduced version of each row (1 seed, at most 10 s a request,
# fewer requests, instances and budgets): it checks that every command runs,
# its figures are not the page's. Output goes to DIR/<row> (default
# out/reproduce, ignored by git); paper rows write summary.csv and runs.csv
# there, comparable with docs/bench/paper/<row>/.
#
# Environment: MRMP (default build/client/mrmp), MRMPD (build/server/mrmpd),
# BUILD (build, for the Google Benchmark binaries), MAPF_DATA (the MovingAI
# maps and scens, default ../shared/data/mapf beside the checkout),
# MRMP_DDS_DOMAIN (default 78) and MRMP_DDS_TAG for the service row.
# Never uses the network: the service row runs mrmpd and the bench on
# loopback DDS (deploy/cyclonedds-loopback.xml), as every test does.
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$repo"
build="${BUILD:-build}"
mrmp="${MRMP:-$build/client/mrmp}"
mrmpd="${MRMPD:-$build/server/mrmpd}"
mapf_data="${MAPF_DATA:-$repo/../shared/data/mapf}"
out="out/reproduce"
quick=0
plots=()
list=0
rows=()
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --plots) plots=(--plots) ;;
    --out) out="$2"; shift ;;
    --list) list=1 ;;
    -h|--help) sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "reproduce.sh: unknown option $1" >&2; exit 2 ;;
    *) rows+=("$1") ;;
  esac
  shift
done

# The focal settings of the Scenario II rows.
arms=(--suboptimality 20 --low-level-suboptimality 10 --split-interval 1000)
ecbs=(--suboptimality 1.1 --low-level-suboptimality 1.1)

# One paper row: its id, then the flags of `mrmp bench paper` the row used.
declare -A paper
paper[s1]="--scenario 1 --sizes 2,4,8,16,32,64 --seeds 3 --time-limit 60 ${ecbs[*]} --save-plans"
paper[s1-exact]="--scenario 1 --sizes 16 --seeds 3 --time-limit 60 --algorithms cbs-mp"
paper[s1-anytime]="--scenario 1 --sizes 32,64 --seeds 5 --time-limit 60 --algorithms cbs-mp --mode anytime --save-plans"
paper[s2-n8-portfolio]="--scenario 2 --sizes 8 --seeds 32 --time-limit 30 --algorithms cbs-mp ${arms[*]} --portfolio 2 --save-plans"
paper[s2-n8-portfolio-lazy]="--scenario 2 --sizes 8 --seeds 32 --time-limit 30 --algorithms cbs-mp ${arms[*]} --portfolio 2 --save-plans --lazy-edges"
paper[s2-n8-threads]="--scenario 2 --sizes 8 --seeds 32 --time-limit 30 --algorithms cbs-mp ${arms[*]} --lazy-edges --threads 2"
paper[s2-n6-1000s]="--scenario 2 --sizes 6 --seeds 8 --time-limit 1000 --algorithms cbs-mp,composite-prm ${arms[*]} --save-plans"
paper[s2-n6-1000s-lazy]="--scenario 2 --sizes 6 --seeds 8 --time-limit 1000 --algorithms cbs-mp,composite-prm ${arms[*]} --save-plans --lazy-edges"
paper[s2-n8-1000s]="--scenario 2 --sizes 8 --seeds 2 --time-limit 1000 --algorithms cbs-mp,composite-prm ${arms[*]} --lazy-edges --save-plans"
paper[s2-n24]="--scenario 2 --sizes 2,4 --seeds 48 --time-limit 30 --algorithms cbs-mp,composite-prm ${arms[*]}"
paper[s2-n24-lazy]="--scenario 2 --sizes 2,4 --seeds 48 --time-limit 30 --algorithms cbs-mp,composite-prm ${arms[*]} --lazy-edges"
paper[s2]="--scenario 2 --sizes 2,4,6,8 --seeds 8 --time-limit 30 ${arms[*]} --lazy-edges --save-plans"
paper[s3]="--scenario 3 --seeds 20 --time-limit 60 --save-plans"
paper[s4]="--scenario 4 --sizes 10,20,40,80,160,320 --seeds 3 --time-limit 20 --algorithms cbs-mp,decoupled-prm --team 16 --fixed-ct-limit 1048576 ${ecbs[*]} --no-skip --save-plans"
paper[s4-exact]="--scenario 4 --sizes 10,20,40,80,160,320 --seeds 3 --time-limit 20 --team 16 --fixed-ct-limit 1048576"
order=(s1 s1-exact s1-anytime s2-n8-portfolio s2-n8-portfolio-lazy s2-n8-threads s2-n6-1000s s2-n6-1000s-lazy
       s2-n8-1000s s2-n24 s2-n24-lazy s2 s3 s4 s4-exact mapf prm conflict service warm)

mapf_maps=(random-32-32-10 empty-32-32 room-32-32-4 maze-32-32-2)
describe() {  # the row's command, as docs/benchmarks.md gives it
  case "$1" in
    mapf) local IFS=,; echo "$mrmp bench mapf --map \$MAPF_DATA/{${mapf_maps[*]}}.map --scen \$MAPF_DATA/<map>-random-{1..5}.scen --agents 10,20,...,150 --time-limit 60 --sweep --csv mapf.csv" ;;
    prm) echo "$mrmp bench prm --budgets 1000 5000 20000 --seeds 3" ;;
    conflict) echo "$build/tests/mrmp_conflict_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_min_time=0.1" ;;
    service) echo "$mrmpd --log-level warn --no-plan-reuse --state-dir DIR & $mrmp bench service --requests 100 --pings 1000 (loopback DDS)" ;;
    warm) echo "$mrmp bench warm --scenario examples/crossing-16.yaml --seeds 3" ;;
    *) echo "$mrmp bench paper ${paper[$1]}" ;;
  esac
}

if [ ${#rows[@]} -eq 0 ]; then rows=("${order[@]}"); fi
for r in "${rows[@]}"; do
  case " ${order[*]} " in *" $r "*) ;; *) echo "reproduce.sh: no row '$r' (--list)" >&2; exit 2 ;; esac
done
if [ "$list" = 1 ]; then
  for r in "${rows[@]}"; do printf '%-22s %s\n' "$r" "$(describe "$r")"; done
  exit 0
fi

quicken() {  # the paper flags of a row, reduced for --quick
  local -a a b=()
  read -ra a <<<"$1"
  local i=0
  while [ $i -lt ${#a[@]} ]; do
    case "${a[$i]}" in
      --seeds) b+=(--seeds 1); i=$((i + 1)) ;;
      --time-limit) local t=${a[$((i + 1))]}; [ "${t%.*}" -gt 10 ] && t=10; b+=(--time-limit "$t"); i=$((i + 1)) ;;
      *) b+=("${a[$i]}") ;;
    esac
    i=$((i + 1))
  done
  echo "${b[*]}"
}

run_paper() {  # row
  local flags="${paper[$1]}" dir="$out/$1"
  [ "$quick" = 1 ] && flags="$(quicken "$flags")"
  rm -rf "$dir"
  # shellcheck disable=SC2086  # the flags are words
  "$mrmp" bench paper $flags "${plots[@]}" --out "$dir"
  if [ -d "$dir/plans" ]; then
    tests/bench/validate_plans.sh "$dir/plans" "$mrmp" | tail -1
  fi
}

run_mapf() {
  if [ ! -d "$mapf_data" ]; then
    echo "mapf: skipped, no MovingAI data at $mapf_data (set MAPF_DATA)"; return 0
  fi
  local -a args=() ; local m i scens=5 agents=10,20,30,40,50,60,70,80,90,100,110,120,130,140,150 limit=60
  [ "$quick" = 1 ] && { scens=1; agents=10,20; limit=10; }
  for m in "${mapf_maps[@]}"; do args+=(--map "$mapf_data/$m.map"); done
  for m in "${mapf_maps[@]}"; do for i in $(seq 1 $scens); do args+=(--scen "$mapf_data/$m-random-$i.scen"); done; done
  mkdir -p "$out/mapf"
  "$mrmp" bench mapf "${args[@]}" --agents "$agents" --time-limit "$limit" --sweep --csv "$out/mapf/mapf.csv"
}

run_prm() {
  mkdir -p "$out/prm"
  if [ "$quick" = 1 ]; then
    "$mrmp" bench prm --budgets 1000 --seeds 1 --csv "$out/prm/prm.csv"
  else
    "$mrmp" bench prm --budgets 1000 5000 20000 --seeds 3 --csv "$out/prm/prm.csv"
  fi
}

run_conflict() {
  local reps=5 min=0.1
  [ "$quick" = 1 ] && { reps=1; min=0.01; }
  "$build/tests/mrmp_conflict_bench" --benchmark_repetitions=$reps \
    --benchmark_report_aggregates_only=true --benchmark_min_time=$min
}

run_service() {
  local dir="$out/service" requests=100 pings=1000
  [ "$quick" = 1 ] && { requests=10; pings=100; }
  rm -rf "$dir" && mkdir -p "$dir/state"
  export CYCLONEDDS_URI="file://$repo/deploy/cyclonedds-loopback.xml"
  export MRMP_DDS_DOMAIN="${MRMP_DDS_DOMAIN:-78}"
  export MRMP_DDS_TAG="${MRMP_DDS_TAG:-reproduce-$$}"
  # --no-plan-reuse: the row was measured before the plan memo existed, so
  # every request was searched; with the memo a repeat is answered from it.
  "$mrmpd" --log-level warn --no-plan-reuse --state-dir "$dir/state" &
  local daemon=$!
  "$mrmp" health --timeout 20 >/dev/null
  local rc=0
  "$mrmp" bench service --requests $requests --pings $pings --csv "$dir/service.csv" || rc=$?
  kill -TERM $daemon 2>/dev/null || true
  wait $daemon 2>/dev/null || true
  return $rc
}

run_warm() {
  local seeds=3
  [ "$quick" = 1 ] && seeds=1
  mkdir -p "$out/warm"
  "$mrmp" bench warm --scenario examples/crossing-16.yaml --seeds $seeds --csv "$out/warm/warm.csv"
}

mkdir -p "$out"
failed=()
for r in "${rows[@]}"; do
  echo "=== $r: $(describe "$r")$([ "$quick" = 1 ] && echo ' (quick)')"
  case "$r" in
    mapf|prm|conflict|service|warm) fn="run_$r"; set +e; ("$fn"); rc=$?; set -e ;;
    *) set +e; (run_paper "$r"); rc=$?; set -e ;;
  esac
  [ $rc -eq 0 ] || failed+=("$r (exit $rc)")
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "reproduce.sh: failed: ${failed[*]}" >&2
  exit 1
fi
echo "reproduce.sh: ${#rows[@]} rows done, output in $out"
