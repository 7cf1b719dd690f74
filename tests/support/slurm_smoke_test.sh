#!/usr/bin/env bash
# Smoke test of the cluster tests/support/slurm_cluster.sh starts (ctest: slurm_cluster_smoke),
# the pattern `teleop sweep --launcher slurm` relies on (sbatch(1), SchedMD's job_array page):
#   - a job array of 3 tasks, at most 2 at once (--array=0-2%2), each writing a file named by its
#     SLURM_ARRAY_TASK_ID; task 1 then exits 3, as a task that failed;
#   - a collect job with --dependency=afterany on the array (it runs once every task ended,
#     whatever their exit; afterok would stay pending forever after task 1), submitted with
#     --wait, which blocks until it ends and returns its exit code;
#   - the array's throttle as slurmctld holds it (ArrayTaskThrottle=2);
#   - every file's exact content: the task id, the array's job id, the submitter's working
#     directory and an environment variable of the submitter (sbatch exports the caller's
#     environment and starts in its directory by default), and the collect job's list of them.
# Usage: SLURM_CONF=... slurm_smoke_test.sh WORKDIR   (WORKDIR is emptied first)
set -euo pipefail

if [ $# -ne 1 ] || [[ $1 != /* ]]; then echo "usage: $0 WORKDIR (absolute)" >&2; exit 2; fi
[ -n "${SLURM_CONF:-}" ] || { echo "SLURM_CONF is not set (start tests/support/slurm_cluster.sh)" >&2; exit 2; }
work=$1
rm -rf "$work"
mkdir -p "$work/out"
cd "$work"

failures=0
expect_file() {  # FILE EXPECTED-CONTENT
  if [ ! -f "$1" ]; then
    echo "FAIL: $1 was not written" >&2
    failures=$((failures + 1))
  elif [ "$(cat "$1")" != "$2" ]; then
    echo "FAIL: $1 holds '$(cat "$1")', expected '$2'" >&2
    failures=$((failures + 1))
  fi
}

export TELEOP_SMOKE_MARK="from-the-submitter-$$"
# single quotes: the variables expand in the task, not here
# shellcheck disable=SC2016
array_id=$(sbatch --parsable --array=0-2%2 --job-name=smoke_array --output="$work/array_%A_%a.log" \
  --wrap 'echo "$SLURM_ARRAY_TASK_ID $SLURM_ARRAY_JOB_ID $PWD $TELEOP_SMOKE_MARK" \
            > "out/$SLURM_ARRAY_TASK_ID"; [ "$SLURM_ARRAY_TASK_ID" != 1 ] || exit 3')
array_id=${array_id%%;*}   # --parsable prints "id" or "id;cluster"
[[ $array_id =~ ^[0-9]+$ ]] || { echo "FAIL: sbatch printed '$array_id', not a job id" >&2; exit 1; }
echo "array job $array_id submitted"
# the %2 reached slurmctld as the array's throttle
throttle=$(scontrol show job "$array_id" | grep -o 'ArrayTaskThrottle=[0-9]*' | head -n1 || true)
[ "$throttle" = ArrayTaskThrottle=2 ] ||
  { echo "FAIL: scontrol shows '$throttle', expected ArrayTaskThrottle=2" >&2; failures=1; }

if ! collect_id=$(timeout 150 sbatch --parsable --wait --dependency="afterany:$array_id" --job-name=smoke_collect \
    --output="$work/collect.log" --wrap 'ls out | tr "\n" " " > collected'); then
  echo "FAIL: the collect job did not end with 0 within 150 s" >&2
  squeue >&2 || true
  exit 1
fi

echo "collect job ${collect_id%%;*} ended"

for i in 0 1 2; do
  expect_file "out/$i" "$i $array_id $work $TELEOP_SMOKE_MARK"
done
expect_file collected "0 1 2 "
echo "MaxArraySize: $(scontrol show config | sed -n 's/^MaxArraySize *= *//p')"
if [ $failures -ne 0 ]; then
  for f in "$work"/*.log; do echo "--- $f"; cat "$f"; done >&2
  exit 1
fi
echo "ok: 3 array tasks and the afterany collect job wrote what they should"
