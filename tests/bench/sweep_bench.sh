#!/usr/bin/env bash
# The study launcher's three speed bars (README, "Studies: speed"), measured on this machine:
#   1. 16 box_press runs: --jobs 2 against --jobs 1 (bar: at least 1.8x faster on 2 cores)
#   2. the sweep's own overhead against the same 16 runs as separate `teleop run` processes one
#      after another, both writing log.csv and summary.json, no plots (bar: at most 5 %)
#   3. 1,000 runs of 2 s on 2 cores against 1,000 x one run's time / 2 (bar: within 1.25x); one
#      run's time is the per-run wall time of a 50-run sweep with --jobs 1 (the sweep's own
#      per-run cost, the stricter reference) and, for comparison, of a separate `teleop run`
# Usage: tests/bench/sweep_bench.sh [BUILD_DIR]   (default: build). Needs an idle machine: every
# number is a wall time, each the best of REPEAT (default 3) tries.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$root/build}"
teleop="$build/app/teleop"
scenario="$root/scenarios/box_press.yaml"
repeat="${REPEAT:-3}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
[ -x "$teleop" ] || { echo "sweep_bench: no $teleop; build first" >&2; exit 2; }

# arithmetic with awk (Debian's mawk is always there; bc is not)
calc() { awk "BEGIN { printf \"%.6f\", $1 }"; }

# best wall time in seconds of "$@" over $repeat tries (exit codes 0 and 1 are both a finished run)
best() {
  local best_s="" t0 t1 s
  for _ in $(seq "$repeat"); do
    t0=$(date +%s.%N)
    "$@" >/dev/null 2>&1 || [ $? -eq 1 ]
    t1=$(date +%s.%N)
    s=$(calc "$t1 - $t0")
    if [ -z "$best_s" ] || [ "$(calc "$s < $best_s")" != "0.000000" ]; then best_s=$s; fi
  done
  printf '%.3f' "$best_s"
}

sixteen_runs() {
  for seed in $(seq 0 15); do
    "$teleop" run "$scenario" --set "seed=$seed" --out "$work/single" --no-plots --quiet || true
  done
}

echo "machine: $(nproc) CPUs, $(uname -r)"
j1=$(best "$teleop" sweep "$scenario" --seeds 16 --jobs 1 --quiet --out "$work/j1")
j2=$(best "$teleop" sweep "$scenario" --seeds 16 --jobs 2 --quiet --out "$work/j2")
printf '1. 16 box_press runs: --jobs 1 %s s, --jobs 2 %s s: %.2fx faster (bar >= 1.8x)\n' \
  "$j1" "$j2" "$(calc "$j1 / $j2")"

logs=$(best "$teleop" sweep "$scenario" --seeds 16 --jobs 1 --keep logs --quiet --out "$work/logs")
separate=$(best sixteen_runs)
printf '2. the same 16 runs, log.csv and summary.json each: sweep --jobs 1 %s s, 16 teleop run %s s: ' \
  "$logs" "$separate"
printf 'overhead %+.1f %% (bar <= +5 %%)\n' "$(calc "($logs / $separate - 1) * 100")"

fifty=$(best "$teleop" sweep "$scenario" --seeds 50 --set duration_s=2 --jobs 1 --quiet \
  --out "$work/fifty")
one=$(calc "$fifty / 50")
one_process=$(best "$teleop" run "$scenario" --set duration_s=2 --out "$work/one" --no-plots --quiet)
thousand=$(REPEAT=1 best "$teleop" sweep "$scenario" --seeds 1000 --set duration_s=2 --jobs 2 \
  --quiet --out "$work/thousand")
ideal=$(calc "1000 * $one / 2")
ideal_process=$(calc "1000 * $one_process / 2")
printf '3. 1000 runs of 2 s, --jobs 2: %s s; one run %.4f s in a sweep (ideal %.1f s): %.2fx ' \
  "$thousand" "$one" "$ideal" "$(calc "$thousand / $ideal")"
printf '(bar <= 1.25x); one run %.3f s as teleop run (ideal %.1f s): %.2fx\n' \
  "$one_process" "$ideal_process" "$(calc "$thousand / $ideal_process")"
