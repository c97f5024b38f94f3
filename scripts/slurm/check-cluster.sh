#!/usr/bin/env bash
# Proves the Slurm path on this machine: starts a one-node Slurm cluster from Debian's slurm-wlm
# and munge (as root, no systemd), runs a generated batch as a 4-task job array with
# batch.sbatch, merges it, and checks that the result equals a local --jobs 2 run byte for byte.
# Stops the daemons afterwards. Usage: bash scripts/slurm/check-cluster.sh [BUILD_DIR] [N_PROBLEMS]
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
build=${1:-build}
nprob=${2:-400}
[ "$(id -u)" = 0 ] || { echo "check-cluster: needs root (it starts munged, slurmctld, slurmd)" >&2; exit 2; }
bash scripts/setup.sh
need=()
for p in slurm-wlm munge; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p"); done
if [ ${#need[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq && apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
cmake -S . -B "$build" >/dev/null && cmake --build "$build" -j2 --target fivebar-plan >/dev/null
bin=$root/$build/apps/fivebar-plan

work=$(mktemp -d /tmp/fivebar-slurm.XXXXXX)
chmod 755 "$work"
conf=$work/slurm.conf
host=$(hostname -s)
ok=0
cleanup() {  # stop exactly the daemons this script started (matched by their config paths)
  SLURM_CONF=$conf scontrol shutdown >/dev/null 2>&1 || true
  for _ in $(seq 1 20); do pgrep -f -- "-f $conf" >/dev/null || break; sleep 0.25; done
  pkill -f -- "-f $conf" 2>/dev/null || true
  pkill -f -- "--pid-file=$work/munged.pid" 2>/dev/null || true
  [ "$ok" = 1 ] && rm -rf "$work"
  return 0
}
trap cleanup EXIT

# munge: a key if none, the daemon as the munge user with its socket and pid in known places.
[ -s /etc/munge/munge.key ] || { mungekey --create --force 2>/dev/null || create-munge-key -f; }
chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
mkdir -p /run/munge && chown munge:munge /run/munge
runuser -u munge -- /usr/sbin/munged --pid-file="$work/munged.pid" --force
sleep 0.5
cpus=$(nproc)
mkdir -p "$work/state" "$work/spool"
cat > "$conf" <<CONF
ClusterName=fivebar
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$conf
slurmctld -f "$conf"
slurmd -f "$conf"
for _ in $(seq 1 30); do sinfo -h -o %T 2>/dev/null | grep -qE "idle|mix|alloc" && break; sleep 1; done
sinfo

cd "$work"
"$bin" --generate "$nprob" --seed 11 -o problems.yaml -q
"$bin" --batch problems.yaml --out-dir local --jobs 2 -q || [ $? = 1 ]
PROBLEMS=$work/problems.yaml OUT=$work/cluster FIVEBAR_PLAN=$bin \
  sbatch --wait --array=1-4 --chdir="$work" "$root/scripts/slurm/batch.sbatch"
FIVEBAR_PLAN=$bin bash "$root/scripts/slurm/merge.sh" cluster
rm cluster/summary-*-of-4.csv
# Everything but the run records (summary.csv.run vs summary-K-of-4.csv.run) must be equal.
if diff -r -x '*.run' local cluster >/dev/null; then
  echo "check-cluster: OK: the 4-task Slurm array's merged outputs equal the local --jobs 2 run byte for byte ($nprob problems)"
  ok=1
else
  echo "check-cluster: FAILED: outputs differ (kept in $work)"; diff -rq -x '*.run' local cluster | head; exit 1
fi
