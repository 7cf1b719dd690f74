#!/usr/bin/env bash
# A report in a real browser (ctest label `browser`): makes the outputs with `teleop`, then
# tests/js/browser_check.mjs loads the report in headless Chromium from file:// and checks it.
# Each case works in its own new folder DIR.
#   browser_report_test.sh TELEOP SOURCE_DIR DIR CASE
#   CASE  box_press  box_press for 2 s with --render: 11 charts and a video that knows its length
#         seiko      seiko_press for 2 s: 13 charts (SEIKO's force and residual too)
#         study      a 3-run study of 4 s keeping summaries, runs failing: the study report (failures
#                    first, sorting, links, plot) and a run's report without a log
set -euo pipefail
teleop=$(realpath "$1") source=$(realpath "$2") dir=$3 case=$4
check="$source/tests/js/browser_check.mjs"
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
fail() { echo "FAIL: $*" >&2; exit 1; }

case $case in
  box_press)
    # cut to 2 s, box_press's expectations fail (exit 1): the report is what is tested
    "$teleop" run "$source/scenarios/box_press.yaml" --out run --quiet --render \
      --set duration_s=2 >/dev/null || [[ $? -eq 1 ]] || fail "teleop run exited $?"
    [[ -f run/video.mp4 ]] || fail "no video.mp4"
    node "$check" run/report.html --video --charts-min 11 --screenshot screenshot.png
    ;;
  seiko)
    "$teleop" run "$source/scenarios/seiko_press.yaml" --out run --quiet --no-plots \
      --set duration_s=2 >/dev/null || [[ $? -eq 1 ]] || fail "teleop run exited $?"
    node "$check" run/report.html --charts-min 13
    ;;
  study)
    cat > study.yaml <<YAML
name: tiny
scenarios: [$source/scenarios/box_press.yaml]
set: {duration_s: 4}
grid: {haptics.stiffness_n_per_m: [100, 400, 800]}
figures: [feedback.max_force_n, tracking.rmse_m, contact.first_contact_s]
expect: {feedback.max_force_n: {max: 3.0}}
scenario_expect: false
plot: [{figure: feedback.max_force_n, x: haptics.stiffness_n_per_m}]
YAML
    code=0
    "$teleop" sweep study.yaml --out study --quiet --jobs 2 || code=$?
    [[ $code -eq 1 ]] || fail "teleop sweep exited $code, expected 1 (a run fails its expectation)"
    node "$check" study/report.html --kind study
    node "$check" study/runs/0000/report.html --charts-min 0
    grep -q "No log was kept" study/runs/0000/report.html || fail "the run's report has no 'no log' line"
    ;;
  *) fail "unknown case $case" ;;
esac
echo "ok: $case"
