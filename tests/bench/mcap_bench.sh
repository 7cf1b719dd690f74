#!/bin/sh
# What writing run.mcap costs a run, and its size against log.csv (README, "Bars"):
#   tests/bench/mcap_bench.sh [TELEOP] [SCENARIO] [REPETITIONS] [-- extra run options]
# runs `teleop run SCENARIO --no-plots --quiet` REPETITIONS times with run.mcap and as many with
# --no-mcap, alternating, and prints the median wall time of each (whole process) and its CPU
# time (user + system, all threads: what a loaded machine pays), the overheads and the two files'
# sizes. Bars: overhead at most 10 %, run.mcap at most half of log.csv. The wall time counts only
# on an idle machine (run.mcap's compression runs on a thread of its own).
set -eu
teleop=${1:-build/app/teleop}
scenario=${2:-scenarios/box_press.yaml}
repetitions=${3:-7}
[ $# -ge 3 ] && shift 3 || shift $#
[ "${1:-}" = "--" ] && shift
dir=$(mktemp -d "${TMPDIR:-/tmp}/mcap_bench.XXXXXX")
trap 'rm -rf "$dir"' EXIT

# "wall cpu" of one run, in seconds (CPU time to the 10 ms that time(1) reports)
run() {
  out=$dir/$1
  shift
  start=$(date +%s.%N)
  /usr/bin/time -f "%U %S" -o "$dir/time" "$teleop" run "$scenario" --no-plots --quiet \
    --out "$out" "$@" >/dev/null 2>&1 || true
  end=$(date +%s.%N)
  awk -v start="$start" -v end="$end" '{printf "%.4f %.2f\n", end - start, $1 + $2}' "$dir/time"
}
# 100 (a - b) / b to one decimal; the arithmetic is awk's (Debian's mawk is always there; bc is not)
percent() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.1f", 100 * (a - b) / b}'; }
median() { sort -n | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }

: >"$dir/with.times"
: >"$dir/without.times"
i=0
while [ "$i" -lt "$repetitions" ]; do
  run with "$@" >>"$dir/with.times"
  run without --no-mcap "$@" >>"$dir/without.times"
  i=$((i + 1))
done
with=$(cut -d' ' -f1 "$dir/with.times" | median)
without=$(cut -d' ' -f1 "$dir/without.times" | median)
with_cpu=$(cut -d' ' -f2 "$dir/with.times" | median)
without_cpu=$(cut -d' ' -f2 "$dir/without.times" | median)
mcap_bytes=$(stat -c %s "$dir/with/run.mcap")
csv_bytes=$(stat -c %s "$dir/with/log.csv")
echo "$scenario, median of $repetitions runs (--no-plots):"
echo "  wall  with run.mcap $with s, --no-mcap $without s:" \
  "$(percent "$with" "$without") %  (bar: 10 %)"
echo "  CPU   with run.mcap $with_cpu s, --no-mcap $without_cpu s:" \
  "$(percent "$with_cpu" "$without_cpu") %"
echo "  load  $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
echo "  run.mcap         $mcap_bytes bytes"
echo "  log.csv          $csv_bytes bytes"
echo "  run.mcap/log.csv $(awk -v a="$mcap_bytes" -v b="$csv_bytes" 'BEGIN {printf "%.3f", a / b}')  (bar: 0.5)"
