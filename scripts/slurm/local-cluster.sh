#!/usr/bin/env bash
# A throwaway single-node Slurm cluster on this machine (munged, slurmctld and slurmd, run as
# root), to try scripts/slurm/drumix.sbatch without a cluster; tests/slurm uses it.
#
#   scripts/slurm/local-cluster.sh up BASE     start it; state, logs and slurm.conf under BASE
#   scripts/slurm/local-cluster.sh down BASE   stop the daemons it started, cancel its jobs
#
# then talk to it with SLURM_CONF=BASE/etc/slurm.conf (sbatch, squeue, scancel, scontrol).
# Needs Debian's slurm-wlm and munge, and root. Outside BASE it writes only a munge key
# (/etc/munge/munge.key) when there is none, munged's pid and log (/run/munge, /var/log/munge)
# when it has to start munged, and the host name in /etc/hosts when it does not resolve. The ports are SLURMCTLD_PORT / SLURMD_PORT (default: two free ones picked at start),
# so it does not clash with a cluster already running here. proctrack/linuxproc and task/none
# need no cgroups or systemd.
set -euo pipefail

usage() { echo "usage: $0 up|down BASE" >&2; exit 2; }
(($# == 2)) || usage
action=$1 base=$2
conf=$base/etc/slurm.conf
export SLURM_CONF=$conf

alive() { [[ -f $1 ]] && kill -0 "$(cat "$1")" 2>/dev/null; }

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

stop_pidfile() {  # NAME PIDFILE: TERM, then KILL after 10 s
  local name=$1 file=$2 pid
  [[ -f $file ]] || return 0
  pid=$(cat "$file")
  if kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid"
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" && echo "local-cluster: $name killed"
  fi
  rm -f "$file"
}

case $action in
  up) ;;
  down)
    if alive "$base/run/slurmctld.pid"; then
      jobs=$(squeue -h -o %i 2>/dev/null || true)
      if [[ -n $jobs ]]; then
        # shellcheck disable=SC2086
        scancel $jobs 2>/dev/null || true
        for _ in $(seq 50); do [[ -z $(squeue -h -o %i 2>/dev/null) ]] && break; sleep 0.2; done
      fi
    fi
    stop_pidfile slurmd "$base/run/slurmd.pid"
    stop_pidfile slurmctld "$base/run/slurmctld.pid"
    stop_pidfile munged "$base/run/munged.pid"  # only when `up` started it
    exit 0
    ;;
  *) usage ;;
esac

for tool in slurmctld slurmd munged sbatch; do
  command -v "$tool" >/dev/null || [[ -x /usr/sbin/$tool ]] ||
    { echo "local-cluster: $tool not found (apt-get install slurm-wlm munge)" >&2; exit 3; }
done
[[ $(id -u) == 0 ]] || { echo "local-cluster: must run as root" >&2; exit 3; }
mkdir -p "$base"/{etc,state,spool,log,run}
node=$(hostname -s)
getent hosts "$node" >/dev/null || echo "127.0.0.1 $node" >>/etc/hosts

# munge: one daemon serves the whole machine; start one only when none answers.
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  if [[ ! -s /etc/munge/munge.key ]]; then
    mkdir -p /etc/munge
    mungekey --create --keyfile=/etc/munge/munge.key --force 2>/dev/null ||
      dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none
  fi
  mkdir -p /run/munge /var/lib/munge /var/log/munge
  chown munge:munge /etc/munge /etc/munge/munge.key /run/munge /var/lib/munge /var/log/munge
  chmod 0700 /etc/munge
  chmod 0400 /etc/munge/munge.key
  chmod 0755 /run/munge
  # Its pid and log files where the munge user may write (BASE may sit in a private folder).
  runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/munged.pid \
    --log-file=/var/log/munge/munged.log
  cp /run/munge/munged.pid "$base/run/munged.pid"  # ours: `down` stops it
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
  munge -n | unmunge >/dev/null || { echo "local-cluster: munged does not answer" >&2; exit 1; }
fi

if ! alive "$base/run/slurmctld.pid"; then
  ctld_port=${SLURMCTLD_PORT:-$(free_port)}
  slurmd_port=${SLURMD_PORT:-$(free_port)}
  while [[ $slurmd_port == "$ctld_port" ]]; do slurmd_port=$(free_port); done
  memory_mib=$(awk '/MemAvailable/ {print int($2 / 1024 * 0.8)}' /proc/meminfo)
  cat >"$conf" <<EOF
ClusterName=drumix-local
SlurmctldHost=$node
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MailProg=/bin/true
ReturnToService=2
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
StateSaveLocation=$base/state
SlurmdSpoolDir=$base/spool
SlurmctldPidFile=$base/run/slurmctld.pid
SlurmdPidFile=$base/run/slurmd.pid
SlurmctldLogFile=$base/log/slurmctld.log
SlurmdLogFile=$base/log/slurmd.log
SlurmdTimeout=30
MinJobAge=600
KillWait=10
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$memory_mib State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  /usr/sbin/slurmctld -f "$conf" -c
fi
alive "$base/run/slurmd.pid" || /usr/sbin/slurmd -f "$conf"

for _ in $(seq 120); do
  state=$(sinfo -h -n "$node" -o %t 2>/dev/null || true)
  case $state in
    idle | mix | alloc)
      echo "local-cluster: node $node is $state; export SLURM_CONF=$conf"
      exit 0
      ;;
    down* | drain*) scontrol update nodename="$node" state=resume 2>/dev/null || true ;;
  esac
  sleep 0.5
done
echo "local-cluster: node $node not up after 60 s (state '$state'); logs in $base/log" >&2
exit 1
