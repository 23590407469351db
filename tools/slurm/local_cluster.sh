#!/usr/bin/env bash
# A one-node Slurm cluster on this machine (munge + slurmctld + slurmd), everything under one state
# directory so that it can be started, stopped and started again without touching /etc.
#   tools/slurm/local_cluster.sh start|stop|status|env
# Needs root and Debian's slurm-wlm and munge packages. Clients find the cluster through
#   export SLURM_CONF=$STATE/slurm.conf      (printed by `env`)
# Settings: IMD_SLURM_STATE (default /tmp/imd-slurm), IMD_SLURM_CPUS (default: nproc),
# IMD_SLURM_PORT (slurmctld port, default 16817; slurmd uses the next one).
set -euo pipefail

STATE=${IMD_SLURM_STATE:-/tmp/imd-slurm}
CPUS=${IMD_SLURM_CPUS:-$(nproc)}
PORT=${IMD_SLURM_PORT:-16817}
NODE=$(hostname -s)
CONF=$STATE/slurm.conf
SOCKET=$STATE/munge/munge.socket
export SLURM_CONF=$CONF

die() { echo "local_cluster: $*" >&2; exit 1; }

need_tools() {
  [ "$(id -u)" = 0 ] || die "needs root (munged, slurmctld and slurmd run as root here)"
  for t in munged slurmctld slurmd sinfo; do
    command -v $t > /dev/null || die "$t not found: apt-get install -y slurm-wlm munge"
  done
}

pid_alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2> /dev/null; }

write_config() {
  mkdir -p "$STATE"/{munge,ctld,spool,log}
  chmod 0700 "$STATE/munge"
  if [ ! -f "$STATE/munge/munge.key" ]; then
    # munge wants a private key of at least 32 bytes, readable by its user only.
    dd if=/dev/urandom of="$STATE/munge/munge.key" bs=1024 count=1 status=none
    chmod 0400 "$STATE/munge/munge.key"
  fi
  local mem
  mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.8)}' /proc/meminfo)
  cat > "$CONF" <<CONF
# Written by tools/slurm/local_cluster.sh: one node ($NODE, $CPUS CPUs), one partition.
ClusterName=imd-local
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
# cred_expire also sets how long a requeued job waits before it may start again (default 120 s).
AuthInfo=socket=$SOCKET,cred_expire=30
CredType=cred/munge
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/spool
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/log/slurmctld.log
SlurmdLogFile=$STATE/log/slurmd.log
# No cgroups in a container: track processes by parent id, no task binding.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
# Jobs may be requeued (by themselves after a checkpoint, or by preemption).
JobRequeue=1
# SIGTERM at a time limit or cancellation, SIGKILL this many seconds later: the time a
# checkpoint has to reach the disk.
KillWait=30
# A requeued job may start again at once (the default waits).
MinJobAge=300
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=60
InactiveLimit=0
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
CONF
}

start() {
  need_tools
  if pid_alive "$STATE/slurmctld.pid" && pid_alive "$STATE/slurmd.pid"; then
    echo "local_cluster: already running (SLURM_CONF=$CONF)"
    return 0
  fi
  write_config
  if ! pid_alive "$STATE/munged.pid"; then
    # --force: munged refuses a key or socket under a world-writable /tmp otherwise.
    munged --force --key-file="$STATE/munge/munge.key" --socket="$SOCKET" \
      --pid-file="$STATE/munged.pid" --log-file="$STATE/log/munged.log" \
      --seed-file="$STATE/munge/munge.seed"
  fi
  munge --socket="$SOCKET" -n | unmunge --socket="$SOCKET" > /dev/null || die "munge does not round-trip (see $STATE/log/munged.log)"
  pid_alive "$STATE/slurmctld.pid" || slurmctld -f "$CONF" -c -i
  pid_alive "$STATE/slurmd.pid" || slurmd -f "$CONF" -N "$NODE"
  for _ in $(seq 60); do
    if sinfo -h -N -o '%T' 2> /dev/null | grep -q '^idle'; then
      echo "local_cluster: node $NODE idle, partition local, $CPUS CPUs"
      echo "export SLURM_CONF=$CONF"
      return 0
    fi
    sleep 1
  done
  sinfo -N || true
  die "the node did not become idle in 60 s (logs in $STATE/log)"
}

stop() {
  # Only the daemons this script started, by their pid files.
  for d in slurmd slurmctld munged; do
    if pid_alive "$STATE/$d.pid"; then
      kill "$(cat "$STATE/$d.pid")"
      for _ in $(seq 20); do pid_alive "$STATE/$d.pid" || break; sleep 0.5; done
    fi
    rm -f "$STATE/$d.pid"
  done
  echo "local_cluster: stopped"
}

status() {
  for d in munged slurmctld slurmd; do
    if pid_alive "$STATE/$d.pid"; then echo "$d: running (pid $(cat "$STATE/$d.pid"))"; else echo "$d: not running"; fi
  done
  pid_alive "$STATE/slurmctld.pid" && sinfo -N
  return 0
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  env) echo "export SLURM_CONF=$CONF" ;;
  *) echo "usage: $0 start|stop|status|env" >&2; exit 2 ;;
esac
