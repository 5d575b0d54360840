#!/usr/bin/env bash
# A real one-node Slurm cluster on loopback, for trying the scripts beside
# this one and for their CTest test: no systemd, everything (munge key and
# socket, slurm.conf, state, logs, pids) under one directory.
#
#   local_cluster.sh start DIR   bring it up; then: export SLURM_CONF=DIR/slurm.conf
#   local_cluster.sh stop DIR    stop its daemons (by their own pids) and leave DIR
#
# Needs root and Debian's slurmctld, slurmd, slurm-client and munge
# (setup.sh installs them). Ports: SLURMCTLD_PORT (6817), SLURMD_PORT (6818).
set -euo pipefail

usage() { echo "usage: local_cluster.sh start|stop DIR" >&2; exit 2; }
(($# == 2)) || usage
action=$1
dir=$2

stop() {
  # slurmd first (it reports to slurmctld), munged last (both use it).
  for daemon in slurmd slurmctld munged; do
    local pidfile="$dir/$daemon.pid"
    [ -s "$pidfile" ] || continue
    local pid
    pid=$(cat "$pidfile")
    if kill "$pid" 2>/dev/null; then
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
    fi
    rm -f "$pidfile"
  done
}

start() {
  for tool in munged mungekey slurmctld slurmd sinfo; do
    command -v "$tool" >/dev/null || { echo "local_cluster.sh: $tool not found (setup.sh installs Slurm and munge)" >&2; exit 1; }
  done
  [ "$(id -u)" -eq 0 ] || { echo "local_cluster.sh: needs root (munged runs as the munge user, slurmd as root)" >&2; exit 1; }
  mkdir -p "$dir"
  dir=$(cd "$dir" && pwd)
  mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
  chmod 755 "$dir"
  chown munge: "$dir/munge"
  chmod 755 "$dir/munge"  # munged wants its socket reachable by all; the key itself is 0600
  runuser -u munge -- mungekey --create --force --keyfile "$dir/munge/munge.key"
  runuser -u munge -- munged --key-file "$dir/munge/munge.key" --socket "$dir/munge/munge.socket" \
    --pid-file "$dir/munge/munged.pid" --log-file "$dir/munge/munged.log" --seed-file "$dir/munge/munged.seed"
  cp "$dir/munge/munged.pid" "$dir/munged.pid"

  local host node
  host=$(hostname -s)
  node=$(slurmd -C | head -n 1)  # NodeName=... CPUs=... RealMemory=... as this machine has them
  cat >"$dir/slurm.conf" <<CONF
ClusterName=stepbench
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=${SLURMCTLD_PORT:-6817}
SlurmdPort=${SLURMD_PORT:-6818}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pidfile
SlurmdPidFile=$dir/slurmd.pidfile
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  # -D: in the foreground, so $! is the daemon's own pid; setsid: its own
  # session, outside the caller's terminal and process group.
  setsid slurmctld -D -c -f "$dir/slurm.conf" </dev/null >"$dir/log/slurmctld.out" 2>&1 &
  echo $! >"$dir/slurmctld.pid"
  setsid slurmd -D -f "$dir/slurm.conf" </dev/null >"$dir/log/slurmd.out" 2>&1 &
  echo $! >"$dir/slurmd.pid"
  export SLURM_CONF=$dir/slurm.conf
  for _ in $(seq 100); do
    if [ "$(sinfo -h -o %T 2>/dev/null)" = idle ]; then
      echo "local_cluster.sh: up ($(sinfo -h -o '%N, %c CPUs')); export SLURM_CONF=$dir/slurm.conf" >&2
      return 0
    fi
    sleep 0.2
  done
  echo "local_cluster.sh: the node did not come up in 20 s; logs in $dir/log" >&2
  tail -n 5 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 || true
  stop
  exit 1
}

case "$action" in
  start) start ;;
  stop) stop ;;
  *) usage ;;
esac
