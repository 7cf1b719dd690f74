#!/usr/bin/env bash
# The soak on the hardware path, as long as asked: `teleop run --backend hardware` against the
# emulated Dynamixel bus (tests/support/dynamixel_emulator.h) with 1 % of the replies corrupted or
# lost and the elbow's servo restarting halfway through; tests/soak/dynamixel_soak_test.cc asserts
# the properties (no lost tick, the arm holds and recovers, RSS growth < 1 MB after the first
# minute) and prints the figures, which this script shows.
#
#   tests/soak/soak.sh [DURATION_S [SEED]]   # default 600 s (10 minutes), seed 1
#
# Environment: BUILD (default build), TELEOP_SOAK_ARGS (more `teleop run` arguments, e.g.
# "--no-mcap"). Build first: cmake --build build --target teleop soak_tests. The ctest `soak`
# label runs the same test for 60 s. Exit status: the test's (0 = every property held).
set -euo pipefail
cd "$(dirname "$0")/../.."
duration_s="${1:-600}"
seed="${2:-1}"
build="${BUILD:-build}"
binary="$build/tests/soak_tests"
if [[ ! -x "$binary" || ! -x "$build/app/teleop" ]]; then
  echo "soak.sh: build first: cmake --build $build --target teleop soak_tests" >&2
  exit 2
fi
log="$(mktemp -t teleop-soak.XXXXXX.log)"
echo "soak.sh: ${duration_s} s, seed ${seed}; full output in ${log}"
status=0
TELEOP_SOAK_S="$duration_s" TELEOP_SOAK_SEED="$seed" "$binary" >"$log" 2>&1 || status=$?
grep '^soak: ' "$log" || true
grep -E 'Failure|Expected|actual|Which is' "$log" || true
if [[ $status -eq 0 ]]; then echo "soak.sh: every property held"; else echo "soak.sh: FAILED ($status)"; fi
exit "$status"
