#!/usr/bin/env bash
# The whole-process time of every shipped scenario (README, "Speed"): for each scenarios/*.yaml,
# the median wall time of REPEAT runs of `teleop run` as shipped (log, run.mcap, plots, report),
# of the same with --no-plots, and the loop's own share (summary.json's wall_s: the ticks alone),
# the runs alternating. Prints a Markdown table.
#   REPEAT=5 bash tests/bench/scenario_times.sh [BUILD_DIR]
# Extra options for every run go in OPTIONS (e.g. OPTIONS="--render").
set -euo pipefail
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
build=$(realpath "${1:-$source_dir/build}")
teleop=$build/app/teleop
repeat=${REPEAT:-5}
read -r -a options <<<"${OPTIONS:-}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# wall seconds of one `teleop run`; an unmet expectation (exit 1) is still a whole run
wall() {
  local t0 t1 code=0
  t0=$(date +%s.%N)
  "$teleop" run "$@" --quiet >/dev/null 2>"$tmp/stderr" || code=$?
  t1=$(date +%s.%N)
  if [ "$code" -gt 1 ]; then
    echo "teleop run $* failed (exit $code):" >&2
    cat "$tmp/stderr" >&2
    exit 1
  fi
  awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.3f\n", b - a}'
}
median() { sort -n | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }
# the value of "key": in a summary.json
figure() { sed -n "s/.*\"$1\": \\([0-9.e+-]*\\).*/\\1/p" "$2" | head -1; }

echo "| scenario | simulated | ticks | whole run | without plots | plots' share | the loop (wall_s) |"
echo "|---|---|---|---|---|---|---|"
for scenario in "$source_dir"/scenarios/*.yaml; do
  name=$(basename "$scenario" .yaml)
  : >"$tmp/full" && : >"$tmp/bare" && : >"$tmp/loop"
  for _ in $(seq "$repeat"); do
    wall "$scenario" --out "$tmp/out" "${options[@]}" >>"$tmp/full"
    figure wall_s "$tmp/out/summary.json" >>"$tmp/loop"
    wall "$scenario" --out "$tmp/out" --no-plots "${options[@]}" >>"$tmp/bare"
  done
  full=$(median <"$tmp/full")
  bare=$(median <"$tmp/bare")
  loop=$(median <"$tmp/loop")
  simulated=$(figure duration_s "$tmp/out/summary.json")
  ticks=$(figure ticks "$tmp/out/summary.json")
  share=$(awk -v f="$full" -v b="$bare" 'BEGIN {printf "%.0f %%", 100 * (f - b) / f}')
  printf '| %s | %s s | %s | %s s | %s s | %s | %.3f s |\n' "$name" "$simulated" "$ticks" \
    "$full" "$bare" "$share" "$loop"
done
