#!/usr/bin/env bash
# The plots' bar (README, "Plots"): drawing the four run plots takes at most 25 % of a whole
# `teleop run` (wall time of the whole process). For each scenario, RUNS runs with the plots and
# RUNS without (--no-plots), alternating; the share is 1 − median(without) / median(with).
#   RUNS=9 bash tests/bench/plots_bench.sh [BUILD_DIR] [SCENARIO.yaml ...]
# Without scenarios: every shipped scenario that `teleop run` takes (scenarios/*.yaml).
set -euo pipefail
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
build=$(realpath "${1:-$source_dir/build}")
shift || true
teleop=$build/app/teleop
runs=${RUNS:-9}
scenarios=("$@")
if [[ ${#scenarios[@]} -eq 0 ]]; then scenarios=("$source_dir"/scenarios/*.yaml); fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

wall() {  # wall seconds of "$@" (exit 1, expectations not met, is a finished run too)
  local t0 t1
  t0=$(date +%s.%N)
  "$@" >/dev/null || [[ $? -eq 1 ]]
  t1=$(date +%s.%N)
  echo "$t0 $t1" | awk '{printf "%.4f\n", $2 - $1}'
}

median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2)}'; }

printf '%-18s %8s %8s %8s %6s\n' scenario with_s without_s plots_s share
for scenario in "${scenarios[@]}"; do
  name=$(basename "$scenario" .yaml)
  : >"$tmp/with" && : >"$tmp/without"
  for _ in $(seq "$runs"); do
    wall "$teleop" run "$scenario" --out "$tmp/$name" --quiet >>"$tmp/with"
    wall "$teleop" run "$scenario" --out "$tmp/$name.np" --quiet --no-plots >>"$tmp/without"
  done
  with=$(median <"$tmp/with")
  without=$(median <"$tmp/without")
  echo "$name $with $without" |
    awk '{printf "%-18s %8.3f %8.3f %8.3f %5.1f%%\n", $1, $2, $3, $2 - $3, 100 * (1 - $3 / $2)}'
done
echo "(medians of $runs whole-process runs each, alternating; load average: $(cut -d' ' -f1-3 /proc/loadavg))"
