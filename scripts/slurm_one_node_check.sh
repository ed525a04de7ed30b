#!/usr/bin/env bash
# Checks the Slurm path of irslam's sweeps on a private one-node Slurm cluster on this
# machine: starts munged, slurmctld and slurmd from a temporary directory (own slurm.conf,
# own munge key and socket, loopback ports 16817/16818; nothing of the system's own
# configuration is touched), submits a 20-run sweep in 4 shards with scripts/slurm_sweep.sh
# (a job array plus a merge job with --dependency=afterok), waits, and compares the merged
# result with the same sweep run unsharded, file by file (every file but timing.json).
# Stops its daemons on exit and removes the directory when the check passed (KEEP=1 keeps it).
#
#   apt-get install slurm-wlm munge      # Debian 12: Slurm 22.05, MUNGE 0.5.15
#   scripts/slurm_one_node_check.sh [BUILD_DIR]      # as root (slurmd runs the jobs as root)
#
# Not part of `make test` (it starts daemons); the GNU parallel path is (McShardTest).
set -euo pipefail

build=$(cd "${1:-build}" && pwd)
irslam="$build/apps/irslam"
repo=$(cd "$(dirname "$0")/.." && pwd)
for tool in munged mungekey slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$tool" >/dev/null || { echo "missing $tool: apt-get install slurm-wlm munge" >&2; exit 2; }
done
[ "$(id -u)" -eq 0 ] || { echo "run as root (slurmd starts the jobs)" >&2; exit 2; }

dir=$(mktemp -d /tmp/irslam_slurm.XXXXXX)
chmod 755 "$dir"
host=$(hostname -s)
status=1
cleanup() {
  for pid in "$dir"/slurmd.pid "$dir"/slurmctld.pid "$dir"/munged.pid; do
    [ -f "$pid" ] && kill "$(cat "$pid")" 2>/dev/null || true
  done
  sleep 1
  if [ $status -eq 0 ] && [ -z "${KEEP:-}" ]; then rm -rf "$dir"; else echo "logs kept in $dir"; fi
}
trap cleanup EXIT

echo "== munge (key and socket in $dir)"
mkdir -p "$dir/munge"
chmod 700 "$dir/munge"
mungekey --create --keyfile="$dir/munge/munge.key" --force
munged --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed"

echo "== slurm.conf (one node: $host, $(nproc) CPUs)"
mkdir -p "$dir/state" "$dir/spool"
cat > "$dir/slurm.conf" <<CONF
ClusterName=irslamcheck
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=check Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
slurmctld -c
slurmd -c
for _ in $(seq 60); do
  sinfo -h -o %T 2>/dev/null | grep -q idle && break
  sleep 1
done
sinfo

echo "== the sweep: 20 runs in 4 shards through Slurm, and the same sweep unsharded"
args=("$repo/worlds/rectangle.json" 20 "$dir/sweep" --duration 15 --seed 40 --estimators fej,none)
IRSLAM="$irslam" bash "$repo/scripts/slurm_sweep.sh" 4 "${args[@]}"
"$irslam" mc "$repo/worlds/rectangle.json" --runs 20 --duration 15 --seed 40 --estimators fej,none \
  -q --out "$dir/whole"
for _ in $(seq 600); do
  [ -z "$(squeue -h 2>/dev/null)" ] && break
  sleep 1
done
scontrol show job 2>/dev/null | grep -E "JobId|JobState|ExitCode" | paste - - - || true
cat "$dir/sweep/logs/"*.out

echo "== compare"
[ -f "$dir/sweep/all/summary.json" ] || { echo "FAIL: no merged summary (logs above)"; exit 1; }
status=0
slurmctld -V
while IFS= read -r f; do
  if ! cmp -s "$dir/whole/$f" "$dir/sweep/all/$f"; then
    echo "DIFFERS: $f"
    status=1
  fi
done < <(cd "$dir/whole" && find . -type f ! -name timing.json | sort)
[ "$(cd "$dir/whole" && find . -type f ! -name timing.json | sort)" = \
  "$(cd "$dir/sweep/all" && find . -type f ! -name timing.json | sort)" ] || { echo "DIFFERS: file lists"; status=1; }
if [ $status -eq 0 ]; then
  echo "OK: the Slurm sweep (4 array tasks + merge job) equals the unsharded sweep in all" \
    "$(cd "$dir/whole" && find . -type f ! -name timing.json | wc -l) files"
fi
exit $status
