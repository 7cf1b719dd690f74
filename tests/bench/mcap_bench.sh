#!/bin/sh
# What writing run.mcap costs a run, and its size against log.csv (README, "Bars"):
#   tests/bench/mcap_bench.sh [TELEOP] [SCENARIO] [REPETITIONS] [-- extra run options]
# runs `teleop run SCENARIO --no-plots --quiet` REPETITIONS times with run.mcap and as many with
# --no-mcap, alternating, and prints the median wall time of each (whole process), the overhead
# and the two files' sizes. Bars: overhead at most 10 %, run.mcap at most half of log.csv.
set -eu
teleop=${1:-build/app/teleop}
scenario=${2:-scenarios/box_press.yaml}
repetitions=${3:-7}
[ $# -ge 3 ] && shift 3 || shift $#
[ "${1:-}" = "--" ] && shift
dir=$(mktemp -d "${TMPDIR:-/tmp}/mcap_bench.XXXXXX")
trap 'rm -rf "$dir"' EXIT

# the wall time of one run, in seconds
run() {
  out=$dir/$1
  shift
  start=$(date +%s.%N)
  "$teleop" run "$scenario" --no-plots --quiet --out "$out" "$@" >/dev/null 2>&1 || true
  end=$(date +%s.%N)
  echo "$end - $start" | bc
}
median() { sort -n | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }

: >"$dir/with.times"
: >"$dir/without.times"
i=0
while [ "$i" -lt "$repetitions" ]; do
  run with "$@" >>"$dir/with.times"
  run without --no-mcap "$@" >>"$dir/without.times"
  i=$((i + 1))
done
with=$(median <"$dir/with.times")
without=$(median <"$dir/without.times")
mcap_bytes=$(stat -c %s "$dir/with/run.mcap")
csv_bytes=$(stat -c %s "$dir/with/log.csv")
echo "$scenario, median of $repetitions runs (--no-plots):"
echo "  with run.mcap    $with s"
echo "  with --no-mcap   $without s"
echo "  overhead         $(echo "scale=1; 100 * ($with - $without) / $without" | bc) %  (bar: 10 %)"
echo "  run.mcap         $mcap_bytes bytes"
echo "  log.csv          $csv_bytes bytes"
echo "  run.mcap/log.csv $(echo "scale=3; $mcap_bytes / $csv_bytes" | bc)  (bar: 0.5)"
