#!/usr/bin/env bash
# Runs `mrmp validate` on every plan `mrmp bench paper --save-plans` wrote:
#   tests/bench/validate_plans.sh DIR/plans [path/to/mrmp]
# Prints one line per plan and the count; exits 1 if any plan fails.
set -euo pipefail
dir=${1:?usage: validate_plans.sh PLANS_DIR [MRMP]}
mrmp=${2:-$(dirname "$0")/../../build/client/mrmp}
passed=0
failed=0
shopt -s nullglob
for plan in "$dir"/*.plan.json; do
  scenario=${plan%.plan.json}.scenario.yaml
  if out=$("$mrmp" validate "$scenario" "$plan" 2>&1); then
    passed=$((passed + 1))
    echo "$(basename "$plan"): $out"
  else
    failed=$((failed + 1))
    echo "$(basename "$plan"): FAILED: $out"
  fi
done
echo "mrmp validate: $passed passed, $failed failed, of $((passed + failed)) plans in $dir"
[ "$failed" -eq 0 ] && [ "$passed" -gt 0 ]
