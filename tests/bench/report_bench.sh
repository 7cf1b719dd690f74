#!/usr/bin/env bash
# The run report's bar (README, "Benchmarks"): a report of an 8.5-second run (box_press as
# shipped) loads in headless Chromium in under 2 seconds, from navigation start to every chart
# drawn (and to the load event); each load in a new tab of one browser, the first one cold (a new
# profile). Also: the report's size, and what writing it adds to `teleop run` (the best wall
# time of REPEAT runs with --no-report against as many without; both --no-plots).
#   REPEAT=5 [LONG_S=600] bash tests/bench/report_bench.sh [BUILD_DIR]
# LONG_S > 0 adds a run of that many seconds: its log's and report's sizes, the time and peak
# memory of writing the report (the whole run's maximum RSS with and without it), and its loads.
set -euo pipefail
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
build=$(realpath "${1:-$source_dir/build}")
teleop=$build/app/teleop
repeat=${REPEAT:-5}
long_s=${LONG_S:-0}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

best_wall() {  # best wall time in seconds of REPEAT runs of "$@"
  local best=
  for _ in $(seq "$repeat"); do
    local t0 t1
    t0=$(date +%s.%N)
    "$@" >/dev/null
    t1=$(date +%s.%N)
    best=$(echo "$t0 $t1 ${best:-1e9}" | awk '{d = $2 - $1; print (d < $3 ? d : $3)}')
  done
  echo "$best"
}

loads() {  # "cold X ms, then A–B ms (median M)" of the rendered times; the load events alike
  node "$source_dir/tests/js/browser_check.mjs" "$1" --bench "$repeat" --timeout-ms 60000 |
    node -e '
      const r = JSON.parse(require("fs").readFileSync(0, "utf8"));
      const line = (key) => {
        const v = r.loads.map((l) => l[key]);
        const warm = v.slice(1).sort((a, b) => a - b);
        const median = warm.length ? warm[Math.floor(warm.length / 2)] : NaN;
        return `first (cold) ${v[0]} ms, then ${warm[0]}-${warm[warm.length - 1]} ms (median ${median})`;
      };
      console.log(`  all charts drawn: ${line("renderedMs")}`);
      console.log(`  load event:       ${line("loadEventMs")}`);
      if (r.problems.length) { console.log(`  problems: ${r.problems.join("; ")}`); process.exit(1); }'
}

measure() {  # NAME SCENARIO_ARGS...
  local name=$1
  shift
  local out=$tmp/$name
  "$teleop" run "$@" --out "$out" --quiet --no-plots >/dev/null || [[ $? -eq 1 ]]
  echo "$name: log.csv $(du -k "$out/log.csv" | cut -f1) KB, report.html $(du -k "$out/report.html" | cut -f1) KB"
  local with without
  with=$(best_wall "$teleop" run "$@" --out "$tmp/$name.w" --quiet --no-plots)
  without=$(best_wall "$teleop" run "$@" --out "$tmp/$name.wo" --quiet --no-plots --no-report)
  echo "  teleop run (best of $repeat): $without s with --no-report, $with s with the report:" \
    "$(echo "$with $without" | awk '{printf "%+.0f ms", ($1 - $2) * 1000}')"
  if [[ $name != short ]]; then
    local rss_with rss_without
    rss_with=$( { /usr/bin/time -f %M "$teleop" run "$@" --out "$tmp/$name.w" --quiet --no-plots >/dev/null; } 2>&1 | tail -1)
    rss_without=$( { /usr/bin/time -f %M "$teleop" run "$@" --out "$tmp/$name.wo" --quiet --no-plots --no-report >/dev/null; } 2>&1 | tail -1)
    echo "  peak RSS: $rss_without KB with --no-report, $rss_with KB with the report"
  fi
  loads "$out/report.html"
  rm -rf "$tmp/$name.w" "$tmp/$name.wo"
}

echo "chromium: $(chromium --version 2>/dev/null || echo '?'), node $(node --version), $(nproc) CPUs"
measure short "$source_dir/scenarios/box_press.yaml"
if [[ $long_s != 0 ]]; then
  measure "long_${long_s}s" "$source_dir/scenarios/box_press.yaml" --set "duration_s=$long_s"
fi
