#!/usr/bin/env bash
# A real single-node Slurm cluster (munged, slurmctld, slurmd) living entirely in one directory,
# for the tests of `teleop sweep --launcher slurm` and for trying that launcher by hand.
#
#   slurm_cluster.sh start DIR   # (re)creates DIR, starts the daemons, waits until the node is
#                                # idle, prints `export SLURM_CONF=DIR/slurm.conf` (also in DIR/env)
#   slurm_cluster.sh stop DIR    # cancels the jobs, stops the daemons by their pid files
#
# Written for CI containers: no systemd, no running services, root. Nothing outside DIR is read
# or written except a lock file in ${TMPDIR:-/tmp} held while ports are chosen, and nothing of the
# machine's own Slurm or munge (/etc/slurm, /etc/munge, /run/munge) is used. Every client finds
# this cluster through SLURM_CONF (slurm.conf(5): "The location of this file can be overridden by
# the SLURM_CONF environment variable").
#
# DIR (absolute) holds:
#   slurm.conf          this host's cluster, written below (every key is explained there)
#   env                 `export SLURM_CONF=DIR/slurm.conf`
#   munge/              munge.key (1024 random bytes, 0400), munge.socket, munged.pid, .log, .seed
#   state/, spool/      StateSaveLocation (slurmctld) and SlurmdSpoolDir (slurmd)
#   log/                slurmctld.log, slurmd.log; slurmctld.pid, slurmd.pid
#   .slurm_cluster      marks DIR as ours: `start` only ever deletes a DIR that has it (or is empty)
#
# `start` first stops whatever an earlier run left in DIR (daemons found by its pid files, even
# when that run was killed without `stop`), then deletes DIR. On any failure it says what failed
# with the end of that daemon's log, stops what it started and exits 1. `stop` is idempotent.
#
# Two builds on one machine each get their own cluster: the ports are chosen free (under a lock,
# held until the daemons listen on them), and NodeName is the same short hostname in both, which
# is fine because each slurmctld only talks to its own slurmd's port.
set -euo pipefail

readonly kStartTimeoutS=60   # until the node is idle (it takes a few seconds)
readonly kStopTimeoutS=5     # per daemon: TERM, then KILL after this long

log() { echo "slurm_cluster: $*" >&2; }

usage() {
  echo "usage: $0 start DIR | stop DIR   (DIR an absolute path)" >&2
  exit 2
}

# The pid recorded in pid file $1 if that process is alive (not a zombie) and its name starts
# with $2 (so a pid reused by another program is never signalled); prints nothing otherwise.
live_pid() {
  local file=$1 name=$2 pid comm state
  [ -s "$file" ] || return 0
  pid=$(head -n1 "$file" 2>/dev/null || true)
  [[ $pid =~ ^[0-9]+$ ]] || return 0
  comm=$(cat "/proc/$pid/comm" 2>/dev/null || true)
  [[ $comm == "$name"* ]] || return 0
  # field 3 of /proc/PID/stat (after the parenthesised name) is the state; Z = exited, unreaped
  state=$(sed -e 's/^.*) //' "/proc/$pid/stat" 2>/dev/null | cut -d' ' -f1 || true)
  [ -n "$state" ] && [ "$state" != Z ] || return 0
  echo "$pid"
}

# TERM the daemon of pid file $1 (named $2), KILL it after kStopTimeoutS, remove the pid file.
stop_daemon() {
  local file=$1 name=$2 pid i
  pid=$(live_pid "$file" "$name")
  if [ -n "$pid" ]; then
    kill -TERM "$pid" 2>/dev/null || true
    for ((i = 0; i < kStopTimeoutS * 10; i++)); do
      [ -n "$(live_pid "$file" "$name")" ] || break
      sleep 0.1
    done
    if [ -n "$(live_pid "$file" "$name")" ]; then
      log "$name (pid $pid) ignored TERM for ${kStopTimeoutS} s; killing it"
      kill -KILL "$pid" 2>/dev/null || true
      sleep 0.2
    fi
  fi
  rm -f "$file"
}

# Job steps that outlive their slurmd (it was killed before it could end them): each slurmstepd
# keeps DIR/log/slurmd.log open (its environment is empty, so that is what names its cluster).
# Kills those and every process below them (the job's own processes, tracked by parentage as
# proctrack/linuxproc does).
kill_leftover_steps() {
  local dir=$1 p fd pid ppid stat comm
  local -a doomed=()
  for p in /proc/[0-9]*; do
    comm=""
    { read -r comm < "$p/comm"; } 2>/dev/null || true
    [[ $comm == slurmstepd* ]] || continue
    for fd in "$p"/fd/*; do
      if [[ $(readlink "$fd" 2>/dev/null || true) == "$dir/log/slurmd.log" ]]; then
        doomed+=("${p#/proc/}")
        break
      fi
    done
  done
  [ ${#doomed[@]} -gt 0 ] || return 0
  # descendants: repeat over every (pid, ppid) until no new child of a doomed process turns up
  local -A parent=() is_doomed=()
  for p in /proc/[0-9]*; do
    stat=""
    { read -r stat < "$p/stat"; } 2>/dev/null || true
    [ -n "$stat" ] || continue
    stat=${stat##*) }   # after the parenthesised name: state ppid ...
    read -r _ ppid _ <<<"$stat"
    parent[${p#/proc/}]=$ppid
  done
  for pid in "${doomed[@]}"; do is_doomed[$pid]=1; done
  local grew=1
  while [ $grew -eq 1 ]; do
    grew=0
    for pid in "${!parent[@]}"; do
      if [ -z "${is_doomed[$pid]:-}" ] && [ -n "${is_doomed[${parent[$pid]}]:-}" ]; then
        is_doomed[$pid]=1
        grew=1
      fi
    done
  done
  log "killing ${#is_doomed[@]} leftover job processes of $dir (slurmstepd ${doomed[*]})"
  kill -KILL "${!is_doomed[@]}" 2>/dev/null || true
}

stop_cluster() {
  local dir=$1
  if [ -n "$(live_pid "$dir/log/slurmctld.pid" slurmctld)" ] && [ -f "$dir/slurm.conf" ]; then
    # cancel every job so no step outlives slurmd (clients give up after their timeout)
    local jobs
    jobs=$(SLURM_CONF=$dir/slurm.conf timeout 10 squeue -h -o %A 2>/dev/null | sort -u || true)
    if [ -n "$jobs" ]; then
      # shellcheck disable=SC2086  # one job id per word
      SLURM_CONF=$dir/slurm.conf timeout 10 scancel $jobs 2>/dev/null || true
    fi
  fi
  stop_daemon "$dir/log/slurmd.pid" slurmd
  stop_daemon "$dir/log/slurmctld.pid" slurmctld
  kill_leftover_steps "$dir"
  stop_daemon "$dir/munge/munged.pid" munged
}

# Every local TCP port in use, in any state (column 2 of /proc/net/tcp is ADDR:PORT in hex).
used_ports() {
  local local_address
  cat /proc/net/tcp /proc/net/tcp6 2>/dev/null | while read -r _ local_address _; do
    [[ $local_address == *:* ]] || continue
    printf '%d ' "0x${local_address##*:}"
  done
}

# "PORT PORT+1", both free: no socket in any state uses them (/proc/net/tcp, tcp6). The search
# starts at a point derived from DIR, in 20000-32767, below Linux's ephemeral range (32768-60999
# by default) so no outgoing connection takes them later.
free_port_pair() {
  local dir=$1 used start p i
  used=" $(used_ports) "
  start=$(( $(cksum <<<"$dir" | cut -d' ' -f1) % 6000 * 2 + 20000 ))
  for ((i = 0; i < 6000; i++)); do
    p=$(( (start - 20000 + 2 * i) % 12000 + 20000 ))
    if [[ $used != *" $p "* && $used != *" $((p + 1)) "* ]]; then
      echo "$p $((p + 1))"
      return 0
    fi
  done
  return 1
}

# True when the daemon of pid file $1 (named $2, started at SECONDS $3) has died: its pid file
# names no live process, or it wrote none within 5 s.
daemon_gone() {
  local file=$1 name=$2 t0=$3
  if [ -s "$file" ]; then
    [ -z "$(live_pid "$file" "$name")" ]
  else
    [ $((SECONDS - t0)) -gt 5 ]
  fi
}

# True when something listens on TCP port $1 (state 0A in /proc/net/tcp).
port_listening() {
  local hex
  hex=$(printf '%04X' "$1")
  awk -v h="$hex" 'NR > 1 && $4 == "0A" { split($2, a, ":"); if (a[2] == h) f = 1 } END { exit !f }' \
    /proc/net/tcp /proc/net/tcp6 2>/dev/null
}

# Called on any failure of `start`: what failed, the end of the log that says why, then stop.
fail() {
  local what=$1 logfile=${2:-}
  log "FAILED: $what"
  if [ -n "$logfile" ] && [ -s "$logfile" ]; then
    log "last lines of $logfile:"
    tail -n 25 "$logfile" | sed 's/^/    /' >&2
  fi
  stop_cluster "$DIR"
  exit 1
}

write_conf() {
  local node=$1 cpus=$2 mem_mib=$3 ctld_port=$4 slurmd_port=$5 user=$6
  cat > "$DIR/slurm.conf" <<EOF
# Written by tests/support/slurm_cluster.sh for $DIR; see slurm.conf(5) for every key.
ClusterName=teleop-test
# the controller runs here; the address in parentheses spares a name lookup in containers
SlurmctldHost=$node(127.0.0.1)
# no slurm user needed in CI: the daemons run as the invoking user (root)
SlurmUser=$user
SlurmdUser=$user
# our own munged, through its socket in DIR (AuthInfo socket=: "Used by auth/munge and cred/munge")
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$DIR/munge/munge.socket
# ports chosen free by the script, so two builds on one machine never collide
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
# every file the daemons write stays inside DIR
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/log/slurmctld.pid
SlurmdPidFile=$DIR/log/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
# no cgroups (unprivileged containers cannot use proctrack/cgroup or task/cgroup), so no
# cgroup.conf: linuxproc "uses linux process tree using parent process IDs" (slurm.conf(5) warns it
# misses processes that leave the tree), and tasks are not confined
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
# no slurmdbd: no accounting (sacct says so), like many small clusters
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
# CPUs are the consumable resource: a 2-CPU node runs two 1-CPU tasks at once
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
# slurm.conf(5): "A DOWN node will become available for use upon registration with a valid
# configuration", i.e. its memory, CPU count etc. at least what is configured here
ReturnToService=2
# finished jobs stay visible to squeue/scontrol (and to sbatch --wait) for MinJobAge seconds;
# 300 is the default, said here because sbatch --wait needs the finished job still known.
# MaxArraySize is left at its default (1001) so the launcher meets the limit real clusters have.
MinJobAge=300
SlurmctldDebug=info
SlurmdDebug=info
# this machine as slurmd -C reports it; RealMemory (MiB) 5 % below, as more than the node has
# is an invalid registration (the node drains); memory is no consumable here (CR_CPU)
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mib State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
}

start_cluster() {
  local tool
  for tool in munged munge unmunge slurmctld slurmd sinfo squeue scancel; do
    command -v "$tool" > /dev/null ||
      { log "$tool not found: install slurm-wlm and munge (scripts/setup.sh)"; exit 1; }
  done
  if [ "$(id -u)" -ne 0 ]; then
    # slurmd starts each job as its submitting user (setuid), so it must be root; a cluster of
    # one unprivileged user is not something Debian's slurmd supports without root
    log "must run as root (slurmd runs each job as its user, which needs root); CI runs as root"
    exit 1
  fi
  # munged and slurmd listen on Unix sockets in DIR; sun_path holds 107 characters
  if [ ${#DIR} -gt 80 ]; then
    log "DIR is too long (${#DIR} > 80 characters) for the Unix sockets inside it: $DIR"
    exit 1
  fi

  # whatever an earlier run left: stop its daemons, then delete the directory, but only ours
  if [ -d "$DIR" ]; then
    if [ ! -e "$DIR/.slurm_cluster" ] && [ -n "$(ls -A "$DIR")" ]; then
      log "$DIR exists and is not a cluster directory of this script; not touching it"
      exit 1
    fi
    stop_cluster "$DIR"
    rm -rf "$DIR"
  fi
  mkdir -p "$DIR"/{munge,state,spool,log}
  chmod 0700 "$DIR/munge"
  touch "$DIR/.slurm_cluster"
  cd "$DIR"
  export SLURM_CONF=$DIR/slurm.conf

  # munge (munged(8)): a key of our own, then the daemon with every file in DIR/munge; --force
  # because the build tree's parent directories may be group-writable
  local m=$DIR/munge
  head -c 1024 /dev/urandom > "$m/munge.key"
  chmod 0400 "$m/munge.key"
  munged --key-file="$m/munge.key" --socket="$m/munge.socket" --pid-file="$m/munged.pid" \
    --log-file="$m/munged.log" --seed-file="$m/munged.seed" --force 2> "$m/munged.stderr" ||
    { cat "$m/munged.stderr" >> "$m/munged.log"; fail "munged did not start" "$m/munged.log"; }
  munge -n -S "$m/munge.socket" 2>> "$m/munged.log" |
    unmunge -S "$m/munge.socket" > /dev/null 2>> "$m/munged.log" ||
    fail "munge -n | unmunge failed through $m/munge.socket" "$m/munged.log"

  # this host, as slurmd sees it: through sysfs (hwloc's CPU topology) and, even with
  # proctrack/linuxproc and task/none, the cgroup filesystem, which every machine and container
  # mounts but a bare chroot does not
  [ -d /sys/devices/system/cpu ] && [ -n "$(ls -A /sys/fs/cgroup 2>/dev/null)" ] ||
    fail "slurmd needs /sys and /sys/fs/cgroup mounted (in a chroot: mount --rbind /sys <root>/sys)"
  local hw node cpus mem
  hw=$(slurmd -C 2>&1 | head -n1) || fail "slurmd -C failed: $hw"
  node=$(sed -n 's/.*NodeName=\([^ ]*\).*/\1/p' <<<"$hw")
  cpus=$(sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' <<<"$hw")
  mem=$(sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' <<<"$hw")
  if [ -z "$node" ] || [ -z "$cpus" ] || [ -z "$mem" ]; then fail "cannot read slurmd -C: $hw"; fi
  mem=$((mem * 95 / 100))

  # ports: chosen and bound under one lock, so two builds starting together never pick the same
  exec 9> "${TMPDIR:-/tmp}/teleop_slurm_cluster.lock"
  flock -w 120 9 || fail "waited 120 s for ${TMPDIR:-/tmp}/teleop_slurm_cluster.lock"
  local ports ctld_port slurmd_port
  ports=$(free_port_pair "$DIR") || fail "no two free TCP ports in 20000-32767"
  read -r ctld_port slurmd_port <<<"$ports"
  write_conf "$node" "$cpus" "$mem" "$ctld_port" "$slurmd_port" "$(id -un)"

  slurmctld -f "$DIR/slurm.conf" 2>> "$DIR/log/slurmctld.log" ||
    fail "slurmctld did not start" "$DIR/log/slurmctld.log"
  slurmd -f "$DIR/slurm.conf" 2>> "$DIR/log/slurmd.log" ||
    fail "slurmd did not start" "$DIR/log/slurmd.log"

  # wait until both listen (then the lock can go) and the node is idle
  local t0=$SECONDS deadline=$((SECONDS + kStartTimeoutS)) state="" locked=1
  while :; do
    ! daemon_gone "$DIR/log/slurmctld.pid" slurmctld "$t0" ||
      fail "slurmctld exited" "$DIR/log/slurmctld.log"
    ! daemon_gone "$DIR/log/slurmd.pid" slurmd "$t0" || fail "slurmd exited" "$DIR/log/slurmd.log"
    if [ $locked -eq 1 ] && port_listening "$ctld_port" && port_listening "$slurmd_port"; then
      flock -u 9
      locked=0
    fi
    state=$(timeout 10 sinfo -h -o %T 2>/dev/null | head -n1 || true)
    [ "$state" != idle ] || break
    if [ $SECONDS -ge $deadline ]; then
      log "node state after ${kStartTimeoutS} s: '${state:-no answer from slurmctld}'"
      log "last lines of $DIR/log/slurmd.log:"
      tail -n 15 "$DIR/log/slurmd.log" 2>/dev/null | sed 's/^/    /' >&2 || true
      fail "the node did not become idle" "$DIR/log/slurmctld.log"
    fi
    sleep 0.2
  done
  exec 9>&-

  echo "export SLURM_CONF=$DIR/slurm.conf" > "$DIR/env"
  log "cluster up in $DIR: node $node, $cpus CPUs, $mem MiB, ports $ctld_port/$slurmd_port"
  cat "$DIR/env"
}

[ $# -eq 2 ] || usage
DIR=$2
[[ $DIR == /* ]] || { log "DIR must be an absolute path: $DIR"; exit 2; }
# it goes into slurm.conf values, which end at white space and '#'
[[ $DIR =~ ^[A-Za-z0-9_./+-]+$ ]] ||
  { log "DIR may hold only letters, digits and _ . / + -: $DIR"; exit 2; }
DIR=${DIR%/}
[ -n "$DIR" ] || usage
case $1 in
  start) start_cluster ;;
  stop)
    if [ -e "$DIR/.slurm_cluster" ]; then
      stop_cluster "$DIR"
      log "stopped $DIR"
    else
      log "no cluster in $DIR: nothing to stop"
    fi
    ;;
  *) usage ;;
esac
