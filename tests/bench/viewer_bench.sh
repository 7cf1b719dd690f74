#!/usr/bin/env bash
# The viewer's bar (README, "Live sessions: speed"), measured on this machine: under Xvfb with
# Mesa's llvmpipe, `teleop run scenarios/box_press.yaml --view` for DURATION_S (default 20) of
# simulated time at 1x, at 960x540 and at 1280x720, each with the default 60 frames/s cap and
# uncapped (--view-fps 1000). Prints, per case, the window's frames per second (viewer.fps), the
# haptic loop's overruns (pacer.overruns, ticks more than 1 ms late) as a share of its ticks, the
# real-time factor and whether the loop ran under SCHED_FIFO (pacer.realtime).
# Bar: at least 30 frames/s at 960x540 while the loop holds 1 kHz with under 0.1 % overruns.
# Usage: tests/bench/viewer_bench.sh [BUILD_DIR]   (default: build). Needs xvfb-run (Debian's
# xvfb and xauth, scripts/setup.sh) and an otherwise idle machine.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$root/build}"
teleop="$build/app/teleop"
duration="${DURATION_S:-20}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
[ -x "$teleop" ] || { echo "viewer_bench: no $teleop; build first" >&2; exit 2; }
command -v xvfb-run >/dev/null || { echo "viewer_bench: no xvfb-run (scripts/setup.sh)" >&2; exit 2; }

# a figure of summary.json: "name": value (the first match)
figure() { grep -o "\"$2\": [-0-9.e+]*" "$1" | head -1 | awk '{print $2}'; }

printf '%-10s %-8s %10s %12s %10s %9s\n' size cap "frames/s" "overruns" "rtf" realtime
for size in 960x540 1280x720; do
  for cap in 60 1000; do
    out="$work/$size-$cap"
    xvfb-run -a -s "-screen 0 1920x1080x24" "$teleop" run "$root/scenarios/box_press.yaml" \
      --view --view-size "$size" --view-fps "$cap" --set "duration_s=$duration" \
      --out "$out" --no-plots --quiet >/dev/null 2>&1 || [ $? -eq 1 ]
    s="$out/summary.json"
    ticks=$(figure "$s" ticks)
    overruns=$(figure "$s" overruns)
    share=$(awk "BEGIN { printf \"%.3f %%\", 100 * $overruns / $ticks }")
    printf '%-10s %-8s %10.1f %5s %6s %10.4f %9s\n' "$size" "$cap" "$(figure "$s" fps)" \
      "$overruns" "($share)" "$(figure "$s" real_time_factor)" "$(figure "$s" realtime)"
  done
done
