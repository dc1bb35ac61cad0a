#!/usr/bin/env bash
# A one-node SLURM cluster on this machine, for trying the workflow's SLURM profile
# (workflow/profiles/slurm) without a cluster: Debian's slurm-wlm + munge, no accounting
# database, every file in one private folder (nothing under /etc is changed).
#   tools/slurm-local.sh start    install slurm-wlm and munge if missing, start munged,
#                                 slurmctld and slurmd; prints the SLURM_CONF to export
#   tools/slurm-local.sh stop     stop the three daemons (by their pid files) and remove the folder
#   tools/slurm-local.sh status   sinfo of the local cluster
#   tools/slurm-local.sh env      prints "export SLURM_CONF=...; export USER=..." (for eval)
# Needs root (slurmd starts the jobs). Settings (environment):
#   SHEARAGG_SLURM_DIR   the folder (default /tmp/shearagg-slurm)
#   SHEARAGG_SLURM_PORT  slurmctld's port, slurmd uses the next one (default 6817)
#   SHEARAGG_SLURM_CPUS  CPUs of the node (default: all of this machine)
# The clients (sbatch, squeue, scontrol, and snakemake through them) find the cluster
# through SLURM_CONF. docs/workflow.md ("Cluster", "Trying the profile on one machine").
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DIR="${SHEARAGG_SLURM_DIR:-/tmp/shearagg-slurm}"
PORT="${SHEARAGG_SLURM_PORT:-6817}"
CONF="$DIR/slurm.conf"
NODE="$(hostname -s)"

die() { echo "slurm-local: $*" >&2; exit 1; }

env_lines() {
  echo "export SLURM_CONF=$CONF"
  # Snakemake 7.21's SLURM executor reads $USER (KeyError when it is unset).
  echo "export USER=${USER:-$(id -un)}"
}

stop_pid() {  # stop_pid NAME PIDFILE
  local f="$2" pid
  [ -f "$f" ] || return 0
  pid="$(cat "$f")"
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill "$pid"
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2>/dev/null && kill -9 "$pid"
  fi
  rm -f "$f"
}

start() {
  [ "$(id -u)" -eq 0 ] || die "needs root (slurmd launches the jobs)"
  bash "$ROOT/tools/setup-debian.sh" slurm
  if [ -f "$DIR/slurmctld.pid" ] && kill -0 "$(cat "$DIR/slurmctld.pid")" 2>/dev/null; then
    die "already running ($DIR); 'tools/slurm-local.sh stop' first"
  fi
  rm -rf "$DIR"
  mkdir -p "$DIR"/{state,spool,munge,log}
  chmod 0700 "$DIR" "$DIR/munge"
  # munge: own key, socket, pid and seed files (the system's munged, if any, is not used).
  dd if=/dev/urandom of="$DIR/munge/munge.key" bs=1024 count=1 status=none
  chmod 0400 "$DIR/munge/munge.key"
  munged --force --socket="$DIR/munge/socket" --key-file="$DIR/munge/munge.key" \
    --pid-file="$DIR/munge/munged.pid" --log-file="$DIR/log/munged.log" --seed-file="$DIR/munge/seed"
  local cpus mem
  cpus="${SHEARAGG_SLURM_CPUS:-$(nproc)}"
  mem="$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')"
  cat >"$CONF" <<EOF
# Written by tools/slurm-local.sh: one node, no accounting database.
ClusterName=shearagg-local
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$DIR/munge/socket
CredType=cred/munge
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF="$CONF"
  slurmctld -f "$CONF"
  slurmd -f "$CONF" -N "$NODE"
  for _ in $(seq 100); do
    if sinfo -h -o %T 2>/dev/null | grep -qx idle; then
      echo "slurm-local: one-node cluster up ($NODE, $cpus CPUs, partition 'local'); in your shell:"
      env_lines | sed 's/^/  /'
      return 0
    fi
    sleep 0.2
  done
  tail -n 5 "$DIR"/log/*.log >&2 || true
  die "the node did not become idle within 20 s (logs in $DIR/log)"
}

stop() {
  [ -d "$DIR" ] || { echo "slurm-local: not running ($DIR absent)"; return 0; }
  stop_pid slurmd "$DIR/slurmd.pid"
  stop_pid slurmctld "$DIR/slurmctld.pid"
  stop_pid munged "$DIR/munge/munged.pid"
  rm -rf "$DIR"
  echo "slurm-local: stopped"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) SLURM_CONF="$CONF" sinfo ;;
  env) env_lines ;;
  *) sed -n '2,15p' "$0"; exit 2 ;;
esac
