#!/usr/bin/env bash
# A single-node Slurm on this machine (Debian's slurm-wlm and munge), to run `sweep --emit-slurm`'s job
# arrays as a cluster would: `tools/slurm-local.sh start` writes a configuration under DIR, starts munged,
# slurmctld and slurmd as the current user and waits until the node takes jobs; `stop` ends them.
set -euo pipefail

usage() {
  cat <<'EOF'
Usage: tools/slurm-local.sh start|stop|status [--dir DIR]

start   writes DIR/slurm.conf (one node, this machine's cores and memory, one partition "local"),
        a munge key, and starts munged, slurmctld and slurmd with their state and logs in DIR;
        prints the line to export (SLURM_CONF=DIR/slurm.conf) and exits 0 once `sinfo` shows the node
        idle. Exits 77 with the reason when the daemons are missing or cannot start (what the ctest
        labelled slurm skips on).
stop    stops the daemons started from DIR (and leaves DIR).
status  sinfo and squeue against DIR's configuration.

DIR defaults to /tmp/tudp-slurm. Needs Debian's slurm-wlm and munge
(apt-get install --no-install-recommends slurm-wlm munge). The daemons run as the current user
(written for any user; checked as root only).
EOF
}

skip() { echo "slurm-local: $*" >&2; exit 77; }
die() { echo "slurm-local: $*" >&2; exit 1; }

cmd=${1:-}
[ -n "$cmd" ] || { usage >&2; exit 2; }
shift
dir=/tmp/tudp-slurm
while [ $# -gt 0 ]; do
  case $1 in
    --dir) [ $# -ge 2 ] || die "--dir needs a directory"; dir=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown argument '$1'" ;;
  esac
done
case $cmd in
  -h|--help) usage; exit 0 ;;
  start|stop|status) ;;
  *) usage >&2; die "unknown command '$cmd': expected start, stop or status" ;;
esac
dir=$(mkdir -p "$dir" && cd "$dir" && pwd)
export SLURM_CONF=$dir/slurm.conf

stop_daemons() {
  for d in slurmd slurmctld munged; do
    if [ -f "$dir/$d.pid" ]; then
      kill "$(cat "$dir/$d.pid")" 2>/dev/null || true
      rm -f "$dir/$d.pid"
    fi
  done
}

case $cmd in
  stop) stop_daemons; echo "slurm-local: stopped the daemons of $dir"; exit 0 ;;
  status) sinfo; squeue; exit 0 ;;
  start) ;;
esac

for b in munged mungekey slurmctld slurmd sinfo sbatch; do
  command -v "$b" >/dev/null || [ -x "/usr/sbin/$b" ] ||
    skip "$b is not installed: apt-get install --no-install-recommends slurm-wlm munge"
done
PATH=$PATH:/usr/sbin
stop_daemons  # a previous start from the same DIR
user=$(id -un)
host=$(hostname -s)
cpus=$(nproc)
mem_mb=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 * 9 / 10))
mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
chmod 700 "$dir/munge"
[ -f "$dir/munge/munge.key" ] || mungekey --create --keyfile="$dir/munge/munge.key" 2>/dev/null ||
  skip "mungekey could not create a key"
chmod 600 "$dir/munge/munge.key"
cat >"$dir/slurm.conf" <<EOF
# a single-node Slurm written by tools/slurm-local.sh: everything runs as $user, state and logs in $dir
ClusterName=tudp-local
SlurmctldHost=$host
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket.2
CredType=cred/munge
SlurmctldPort=${TUDP_SLURM_PORT:-6917}
SlurmdPort=$((${TUDP_SLURM_PORT:-6917} + 1))
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
NodeName=$host CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=YES
EOF
munged --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket.2" \
  --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed" \
  --force 2>"$dir/log/munged.err" || skip "munged did not start: $(tail -1 "$dir/log/munged.err")"
slurmctld -f "$dir/slurm.conf" 2>"$dir/log/slurmctld.err" ||
  { stop_daemons; skip "slurmctld did not start: $(tail -1 "$dir/log/slurmctld.err")"; }
slurmd -f "$dir/slurm.conf" 2>"$dir/log/slurmd.err" ||
  { stop_daemons; skip "slurmd did not start: $(tail -1 "$dir/log/slurmd.err")"; }
for _ in $(seq 1 60); do
  state=$(sinfo -h -o %T 2>/dev/null | head -1 || true)
  case $state in
    idle*|mixed*|allocated*)
      echo "slurm-local: node $host ($cpus CPUs, $mem_mb MB) $state in partition local; export SLURM_CONF=$dir/slurm.conf"
      exit 0 ;;
  esac
  sleep 1
done
log=$(tail -3 "$dir/log/slurmd.log" 2>/dev/null | tr '\n' ' ')
stop_daemons
skip "the node did not come up in 60 s (state '${state:-none}'): $log"
