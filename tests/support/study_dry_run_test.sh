#!/usr/bin/env bash
# A shipped study (scenarios/studies/) loads, expands and checks: `teleop sweep STUDY --dry-run`
# exits 0, names the study and its number of runs, lists exactly that many runs and writes
# nothing (it runs in its own empty folder DIR).
#   study_dry_run_test.sh TELEOP STUDY NAME RUNS DIR
set -euo pipefail
teleop=$1 study=$2 name=$3 runs=$4 dir=$5
fail() { echo "FAIL: $*" >&2; exit 1; }

teleop=$(realpath "$teleop") study=$(realpath "$study")
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
out=$("$teleop" sweep "$study" --dry-run) || fail "teleop sweep $study --dry-run exited $?"
echo "$out" | head -3

[[ $runs -gt 0 ]] || fail "expected a positive number of runs, got '$runs'"
first=$(echo "$out" | head -1)
[[ $first == "study $name: $runs runs of "* ]] ||
  fail "first line '$first', expected 'study $name: $runs runs of ...'"
listed=$(echo "$out" | grep -cE '^[0-9]{4,} ' || true)
[[ $listed -eq $runs ]] || fail "$listed runs listed, expected $runs"
[[ -z $(ls -A .) ]] || fail "--dry-run wrote into $dir: $(ls -A .)"
echo "ok: $name, $runs runs"
