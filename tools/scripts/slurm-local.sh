#!/usr/bin/env bash
# A real one-node Slurm cluster on this machine, for the tests of
# rsc-bench --slurm: Debian's slurm-wlm and munge, a minimal slurm.conf for
# this host (CPUs from nproc, controller and node on 127.0.0.1), munged,
# slurmctld and slurmd, ready when sinfo shows the node idle.
#
#   tools/scripts/slurm-local.sh start            install if needed, start, wait for an idle node
#   tools/scripts/slurm-local.sh stop             stop the daemons this script started
#   tools/scripts/slurm-local.sh status           sinfo and squeue
#   tools/scripts/slurm-local.sh run -- CMD...    start, run CMD with SLURM_CONF set, stop; CMD's exit code
#   tools/scripts/slurm-local.sh env              prints the export line for SLURM_CONF
#
# Needs root (it installs packages and runs the daemons as root). Its files
# live in $RSC_SLURM_DIR (default /var/tmp/rsc-slurm); a Slurm already
# configured in /etc/slurm is left alone. Exit codes: 0 ok, 2 cannot run here
# (no root, packages missing and not installable), 1 the cluster did not come up.
set -euo pipefail

dir=${RSC_SLURM_DIR:-/var/tmp/rsc-slurm}
conf=$dir/slurm.conf
host=$(hostname -s)
say() { echo "slurm-local: $*" >&2; }

need_root() {
  if [ "$(id -u)" != 0 ]; then
    say "needs root: it installs slurm-wlm and munge and runs munged, slurmctld and slurmd (run as root, or with sudo)"
    exit 2
  fi
}

install_packages() {
  local missing=()
  for p in slurm-wlm munge; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  say "installing ${missing[*]} (Debian packages)"
  if ! { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
           "${missing[@]}"; } >"$dir/apt.log" 2>&1; then
    say "could not install ${missing[*]}: see $dir/apt.log"
    tail -5 "$dir/apt.log" >&2 || true
    exit 2
  fi
  for exe in munged slurmctld slurmd sinfo sbatch; do
    command -v "$exe" >/dev/null || { say "$exe is missing after installing ${missing[*]}"; exit 2; }
  done
}

write_conf() {
  local cpus mem_mb
  cpus=$(nproc)
  mem_mb=$(( $(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 1024 * 9 / 10 ))
  mkdir -p "$dir/state" "$dir/spool" "$dir/log"
  cat >"$conf.tmp" <<EOF
# One-node test cluster written by tools/scripts/slurm-local.sh.
ClusterName=rsc-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=${RSC_SLURMCTLD_PORT:-6817}
SlurmdPort=${RSC_SLURMD_PORT:-6818}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
MinJobAge=600
KillWait=5
SlurmdTimeout=60
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=rsc Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$conf.tmp" "$conf"
}

start_munge() {
  if [ -S /run/munge/munge.socket.2 ] && munge -n </dev/null >/dev/null 2>&1; then return 0; fi
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge 2>/dev/null || true
  if [ ! -s /etc/munge/munge.key ]; then
    mungekey --create --keyfile=/etc/munge/munge.key >/dev/null
    chown munge:munge /etc/munge/munge.key
    chmod 0400 /etc/munge/munge.key
  fi
  if id munge >/dev/null 2>&1; then
    runuser -u munge -- /usr/sbin/munged
  else
    /usr/sbin/munged --force
  fi
  touch "$dir/started-munged"
  for _ in $(seq 50); do munge -n </dev/null >/dev/null 2>&1 && return 0; sleep 0.1; done
  say "munged did not answer (see /var/log/munge/munged.log)"
  exit 1
}

# running PIDFILE NAME: the pid file names a live process called NAME (a pid
# file left by a killed daemon may name some other process by now).
running() {
  local pid
  [ -f "$1" ] || return 1
  pid=$(cat "$1" 2>/dev/null) || return 1
  [ -n "$pid" ] && [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$2" ]
}

start() {
  need_root
  mkdir -p "$dir"
  install_packages
  write_conf
  start_munge
  export SLURM_CONF=$conf
  running "$dir/slurmctld.pid" slurmctld || /usr/sbin/slurmctld -f "$conf"
  running "$dir/slurmd.pid" slurmd || /usr/sbin/slurmd -f "$conf"
  local state=
  for _ in $(seq 120); do
    state=$(sinfo -h -n "$host" -o %t 2>/dev/null | head -1 || true)
    case "$state" in
      idle|mix|alloc) say "node $host is $state (SLURM_CONF=$conf)"; return 0 ;;
      drain*|down*) scontrol update nodename="$host" state=resume >/dev/null 2>&1 || true ;;
    esac
    sleep 0.5
  done
  say "the node did not become idle within 60 s (state '${state:-none}'); logs in $dir/log/"
  tail -5 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 2>/dev/null || true
  exit 1
}

stop_pid() {
  local f=$1
  running "$f" "$2" || return 0
  local pid
  pid=$(cat "$f")
  kill "$pid" 2>/dev/null || true
  for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
  kill -9 "$pid" 2>/dev/null || true
}

stop() {
  [ -f "$conf" ] && SLURM_CONF=$conf scancel --full --quiet --user=root 2>/dev/null || true
  stop_pid "$dir/slurmd.pid" slurmd
  stop_pid "$dir/slurmctld.pid" slurmctld
  if [ -f "$dir/started-munged" ]; then
    pkill -x munged 2>/dev/null || true
    rm -f "$dir/started-munged"
  fi
  say "stopped"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) SLURM_CONF=$conf sinfo; SLURM_CONF=$conf squeue ;;
  env) echo "export SLURM_CONF=$conf" ;;
  run)
    shift
    [ "${1:-}" = "--" ] && shift
    [ $# -gt 0 ] || { say "run: no command given"; exit 2; }
    start
    trap stop EXIT
    status=0
    SLURM_CONF=$conf RSC_SLURM_TEST=1 "$@" || status=$?
    exit $status
    ;;
  -h|--help) sed -n '2,17p' "$0" ;;
  *) say "usage: tools/scripts/slurm-local.sh start|stop|status|env|run -- CMD..."; exit 2 ;;
esac
