#!/usr/bin/env bash
# Builds the project instrumented with a sanitizer in a folder of its own and runs its tests there:
#
#   run_sanitized_suite.sh asan|tsan SOURCE_DIR BUILD_DIR CLANGXX GENERATOR TARGETS [CMAKE_ARG...]
#
# TARGETS: what to build, comma-separated ("all" for everything); CMAKE_ARG: more -D options for the
# sanitized build (the main build's TELEOP_WITH_* choices).
#
#   asan  AddressSanitizer + UndefinedBehaviorSanitizer (with LeakSanitizer) over the whole suite
#   tsan  ThreadSanitizer over the tests that run threads, listed in tests/sanitize/thread_tests.txt
#
# The build is clang++ (the sanitizers' reference implementation, and about twice as fast as g++
# at compiling this code instrumented) at -O1 with line tables, so reports name file and line. A
# finding makes the process exit non-zero (-fno-sanitize-recover=all, halt_on_error), which fails
# the test that ran it, and this script exits non-zero. Suppressions are in this folder, each with
# the reason it is there (lsan.supp, tsan.supp).
#
# This is what the ctests sanitize_asan and sanitize_tsan of the main build run (labels asan and
# tsan: `ctest --test-dir build -L asan`). The sanitized build keeps its folder, so a second run
# only rebuilds what changed; its own tests can then be run alone:
#   ctest --test-dir build/sanitize/asan -R Name --output-on-failure
# (with the environment this script exports).
set -euo pipefail

if [ $# -lt 6 ]; then
  echo "usage: $0 asan|tsan SOURCE_DIR BUILD_DIR CLANGXX GENERATOR TARGETS [CMAKE_ARG...]" >&2
  exit 2
fi
kind=$1 src=$2 dir=$3 clangxx=$4 generator=$5
IFS=',' read -r -a targets <<<"$6"
shift 6
here=$src/tests/sanitize
jobs=${TELEOP_SANITIZE_JOBS:-2}

case $kind in
  asan)
    sanitize=address,undefined
    ;;
  tsan)
    sanitize=thread
    # a suite or Suite.Test per line, '#' starts a comment: the regex ^(A|B\.C|...)(\.|/|$)
    suites=$(sed -e 's/#.*//' -e 's/[[:space:]]//g' -e 's/\./\\./g' "$here/thread_tests.txt" |
      grep -v '^$' | paste -sd'|')
    select=(-R "^(${suites})(\.|/|\$)")
    ;;
  *)
    echo "$0: unknown sanitizer '$kind' (expected asan or tsan)" >&2
    exit 2
    ;;
esac

configure=(-S "$src" -B "$dir" -DCMAKE_BUILD_TYPE=None "-DCMAKE_CXX_FLAGS=-O1 -gline-tables-only"
  -DCMAKE_CXX_COMPILER="$clangxx" -DTELEOP_SANITIZE=$sanitize "$@")
[ -n "$generator" ] && [ ! -f "$dir/CMakeCache.txt" ] && configure+=(-G "$generator")
mkdir -p "$dir"
cmake "${configure[@]}" >"$dir/configure.log" 2>&1 || { cat "$dir/configure.log"; exit 1; }
echo "== building $kind ($sanitize) in $dir"
cmake --build "$dir" -j"$jobs" --target "${targets[@]}"

# every finding is fatal; reports are symbolized (llvm-symbolizer next to clang)
symbolizer=$(command -v llvm-symbolizer || ls /usr/lib/llvm-*/bin/llvm-symbolizer 2>/dev/null |
  head -n1 || true)
[ -n "$symbolizer" ] && export ASAN_SYMBOLIZER_PATH=$symbolizer TSAN_SYMBOLIZER_PATH=$symbolizer
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:detect_invalid_pointer_pairs=0
export LSAN_OPTIONS=suppressions=$here/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$here/tsan.supp
# the two big seeded property checks draw fewer cases: instrumented, one Ipopt cross-check takes
# 20 times as long and a random scenario 5 times; the release suite draws them all, and the
# sanitizers look for memory and undefined-behaviour errors on code paths a few draws cover
export TELEOP_IPOPT_PROBLEMS_PER_SHARD=${TELEOP_IPOPT_PROBLEMS_PER_SHARD:-25}
export TELEOP_RANDOM_SCENARIOS=${TELEOP_RANDOM_SCENARIOS:-100}
# and the crash-safety test kills 10 runs instead of 50 (each kill is a whole instrumented run)
export TELEOP_CRASH_KILLS=${TELEOP_CRASH_KILLS:-10}
echo "== testing $kind"
if [ "$kind" = asan ]; then
  # the viewer's tests without LeakSanitizer (ASan and UBSan still on): the software GLX driver
  # Mesa dlopens (swrast_dri.so) keeps allocations of its context and is unloaded before the leak
  # check runs, so their stacks name no module a suppression could match (lsan.supp). Its two
  # tests that need speed stay in the release build (instrumented, the first frame comes after
  # the capture and the run falls behind real time), as under TSan (thread_tests.txt).
  status=0
  ctest --test-dir "$dir" --output-on-failure -j"$jobs" -E '^ViewerTest\.' || status=$?
  ASAN_OPTIONS=$ASAN_OPTIONS:detect_leaks=0 \
    ctest --test-dir "$dir" --output-on-failure -j"$jobs" -R '^ViewerTest\.' \
    -E 'TheWindowOpensAndShowsTheArmAndTheBox|AViewedRunKeepsRealTimeWithFewOverruns' ||
    status=$?
  exit $status
fi
ctest --test-dir "$dir" --output-on-failure -j"$jobs" "${select[@]}"
