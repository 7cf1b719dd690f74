#!/bin/sh
# ctest's driver of the independent MCAP reader (tests/js/mcap_check.mjs): one `teleop run` in a
# folder of its own, then Foxglove's packages read its run.mcap against its log.csv.
#   tests/js/mcap_check.sh TELEOP NODE WORKDIR SCENARIO COMPRESSION [RUN OPTIONS...]
set -eu
teleop=$1
node=$2
work=$3
scenario=$4
compression=$5
shift 5
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
"$teleop" run "$scenario" --out "$work/run" --no-plots --quiet --mcap-compression "$compression" \
  "$@" >"$work/run.out" 2>&1 || {
  code=$?
  # a run whose expectations fail (exit 1) still wrote its outputs; anything else is an error
  if [ "$code" -ne 1 ]; then
    cat "$work/run.out"
    exit "$code"
  fi
}
test -f "$work/run/run.mcap"
test ! -e "$work/run/run.mcap.partial"
cd "$here"
"$node" mcap_check.mjs "$work/run" --compression "$compression" --cuts 200
