#!/usr/bin/env bash
# The Slurm sweep on a real single-node cluster: starts munged, slurmctld and slurmd on this
# machine (private config, ports, sockets and state in a temporary folder; nothing of the
# system's is touched), submits a sharded sweep and its merge with scripts/sweep_slurm.sh from
# another folder with FTLAB *not* exported (sbatch runs a spooled copy of the script), waits,
# compares the merged sweep.csv byte for byte with the unsharded `ftlab sweep`, and stops the
# daemons it started.
#
#   tests/slurm/slurm_sweep_test.sh [FTLAB_BINARY]
#
# Needs root (the daemons run as root) and Debian's slurm-wlm and munge. As root it always runs
# (a missing daemon is a failure); as another user it says why it skips and exits 77 (ctest's
# skip). Exit 0: identical tables; 1: a difference or a failed job; 2: set-up failed.
case "${1:-}" in -h | --help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;; esac
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
ftlab=$(realpath "${1:-$repo/build/ftlab}")
say() { echo "slurm_sweep_test: $*"; }

if [ "$(id -u)" -ne 0 ]; then
  say "SKIP: needs root to start munged, slurmctld and slurmd (run it as root, as CI does)"
  exit 77
fi
for p in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$p" >/dev/null || { say "FAIL: $p not found (scripts/setup.sh installs slurm-wlm and munge)"; exit 2; }
done
[ -x "$ftlab" ] || { say "FAIL: no ftlab binary at $ftlab"; exit 2; }

tmp=$(mktemp -d /tmp/ftlab-slurm.XXXXXX)
chmod 700 "$tmp"
pids=()
cleanup() {
  for pidfile in "$tmp/slurmd.pid" "$tmp/slurmctld.pid" "$tmp/munged.pid"; do
    [ -s "$pidfile" ] && kill "$(cat "$pidfile")" 2>/dev/null || true
  done
  sleep 1
  for pidfile in "$tmp/slurmd.pid" "$tmp/slurmctld.pid" "$tmp/munged.pid"; do
    [ -s "$pidfile" ] && kill -9 "$(cat "$pidfile")" 2>/dev/null || true
  done
  if [ "${keep:-0}" = 1 ]; then say "logs kept in $tmp"; else rm -rf "$tmp"; fi
}
trap cleanup EXIT
keep=1  # until the test passes

# munge: a private key, socket and daemon.
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/work"
chmod 700 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1 count=1024 status=none
chmod 400 "$tmp/munge/munge.key"
munged --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.socket" \
       --pid-file="$tmp/munged.pid" --log-file="$tmp/munged.log" \
       --seed-file="$tmp/munge/munged.seed" 2>"$tmp/munged.err" ||
  { say "FAIL: munged did not start: $(tr '\n' ' ' <"$tmp/munged.err")"; exit 2; }

# Slurm: one node (this machine), one partition, ports beside the default ones.
host=$(hostname -s)
cpus=$(nproc)
mem=$(awk '/MemTotal/ { printf "%d", $2 / 1024 * 0.8 }' /proc/meminfo)
cat >"$tmp/slurm.conf" <<EOF
ClusterName=ftlabtest
SlurmctldHost=$host
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool/%n
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=ftlab Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -i 2>"$tmp/slurmctld.err" || { say "FAIL: slurmctld did not start: $(tr '\n' ' ' <"$tmp/slurmctld.err")"; exit 2; }
slurmd 2>"$tmp/slurmd.err" || { say "FAIL: slurmd did not start: $(tr '\n' ' ' <"$tmp/slurmd.err")"; exit 2; }
for _ in $(seq 60); do
  state=$(sinfo -h -n "$host" -o %t 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 1
done
[ "$state" = idle ] || { say "FAIL: node $host not idle after 60 s (state '$state'); logs in $tmp"; exit 2; }
say "cluster up: node $host, $cpus CPUs"

# The sweep: 2 axes x 2 values = 4 variants of a short hold, in 3 shards (one shard gets two).
scenario=$repo/scenarios/hold.yaml
args=(--vary "phases.0.kp=[3000, 3000, 3000, 300, 300, 300],[1500, 1500, 1500, 150, 150, 150]"
      --vary "loads.0.force=[0, 20, 0],[0, 40, 0]" --set duration=0.8)
"$ftlab" sweep "$scenario" "${args[@]}" --jobs 2 --out "$tmp/ref" >"$tmp/ref.log"

# Submitted from another folder, with a relative output folder, FTLAB not in the environment.
(
  cd "$tmp/work"
  unset FTLAB
  CPUS=1 "$repo/scripts/sweep_slurm.sh" submit 3 out "$scenario" "${args[@]}" >"$tmp/submit.log"
)
say "$(cat "$tmp/submit.log")"
merge=$(grep -o 'merge job [0-9]*' "$tmp/submit.log" | awk '{ print $3 }')
out=$tmp/work/out
for _ in $(seq 600); do
  queue=$(squeue -h -o "%i %j %T %r" 2>/dev/null || true)
  [ -z "$queue" ] && break
  if grep -q DependencyNeverSatisfied <<<"$queue"; then
    say "FAIL: an array task failed, so the merge job can never run; task logs:"
    cat "$out"/slurm-*.log 2>/dev/null | head -20
    scancel "$merge" 2>/dev/null || true
    exit 1
  fi
  sleep 1
done
[ -z "$queue" ] || { say "FAIL: jobs still queued after 600 s: $(tr '\n' ' ' <<<"$queue")"; exit 1; }
if [ ! -f "$out/sweep.csv" ]; then
  say "FAIL: no merged sweep.csv (merge job $merge); task logs:"
  cat "$out"/slurm-*.log 2>/dev/null | head -40
  exit 1
fi
if ! cmp "$out/sweep.csv" "$tmp/ref/sweep.csv"; then
  say "FAIL: the merged table differs from the unsharded sweep"
  diff "$out/sweep.csv" "$tmp/ref/sweep.csv" | head -20
  exit 1
fi
parts=$(ls "$out"/part-*-of-3.json | wc -l)
say "PASS: 3 array tasks ($parts parts) merged by job $merge into a table byte-identical to the unsharded sweep ($(($(wc -l <"$out/sweep.csv") - 1)) variants)"
keep=0
