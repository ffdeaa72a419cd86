#!/usr/bin/env bash
# A real one-node Slurm on this machine, for the sharded sweep's test and its timings:
# munged, slurmctld and slurmd on localhost from a slurm.conf generated in a temporary
# directory; then the unsharded sweep, timed, and the same sweep through
# deploy/slurm/sweep.sbatch (training job, array of N shards of 1 CPU, merge job), timed
# from submission to the merge's end; the merge must equal the unsharded sweep byte for
# byte. Every daemon it started is stopped by its PID, on success or failure.
#
#   bash deploy/slurm/test-local.sh [--shards N] [--reuse-model] -- [wivi sweep flags...]
#   bash deploy/slurm/test-local.sh --shards 2 -- --scenario scenarios/quick.toml --ap-change 0,0.5,1 --seeds 4
#
# --reuse-model: the sharded run starts from the unsharded run's survey and model (copied),
# so the training job only finds them; the default records and trains again.
# Needs root (the daemons run as root) and Debian's slurm-wlm and munge
# (scripts/setup-system.sh installs them). WIVI: the wivi binary [default:
# target/release/wivi]; WIVI_THREADS: threads of the unsharded run and the training job
# [default: 2]. Keeps its directory (printed) when WIVI_SLURM_KEEP=1.
set -euo pipefail
cd "$(dirname "$0")/../.."
shards=2 reuse=0
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards=$2; shift 2 ;;
    --reuse-model) reuse=1; shift ;;
    --) shift; break ;;
    *) echo "test-local.sh: unknown argument \"$1\" (--shards N, --reuse-model, then -- and the sweep's flags)" >&2; exit 2 ;;
  esac
done
[ $# -gt 0 ] || set -- --scenario scenarios/quick.toml --ap-change 0,1 --seeds 2
for cmd in munged slurmctld slurmd sbatch squeue scontrol sinfo python3; do
  command -v "$cmd" >/dev/null || { echo "test-local.sh: $cmd is missing; install slurm-wlm and munge (bash scripts/setup-system.sh)" >&2; exit 1; }
done
[ "$(id -u)" -eq 0 ] || { echo "test-local.sh: the daemons run as root; run it as root" >&2; exit 1; }
WIVI=$(readlink -f "${WIVI:-target/release/wivi}")
threads=${WIVI_THREADS:-2}
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"

tmp=$(mktemp -d /tmp/wivi-slurm.XXXXXX)
chmod 755 "$tmp"
pids=()
jobs_submitted=""
cleanup() {
  local rc=$? p
  if [ -n "$jobs_submitted" ]; then
    # Jobs still running (a failure): cancelled before their slurmd goes.
    scancel $jobs_submitted 2>/dev/null || true
    for _ in $(seq 100); do [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break; sleep 0.1; done
  fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    p=${pids[i]}
    kill "$p" 2>/dev/null || true
  done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
  if [ "$rc" -ne 0 ]; then
    for f in "$tmp"/*.log "$tmp"/sharded/slurm/*.out; do
      [ -f "$f" ] && { echo "== $f"; tail -n 20 "$f"; } >&2
    done
  fi
  [ "${WIVI_SLURM_KEEP:-0}" = 1 ] || rm -rf "$tmp"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
echo "test-local.sh: in $tmp" >&2

read -r port_ctld port_d < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
host=$(hostname -s)
cpus=$(nproc)
mem=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2))
cat > "$tmp/slurm.conf" <<CONF
ClusterName=wivitest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port_ctld
SlurmdPort=$port_d
AuthType=auth/munge
AuthInfo=socket=$tmp/munge.sock
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
MpiDefault=none
ReturnToService=2
MinJobAge=3600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=wivi Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
mkdir -p "$tmp/state" "$tmp/spool"
install -m 600 /etc/munge/munge.key "$tmp/munge.key" 2>/dev/null || dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 status=none
chmod 600 "$tmp/munge.key"
export SLURM_CONF=$tmp/slurm.conf

munged -F -f --socket="$tmp/munge.sock" --key-file="$tmp/munge.key" --pid-file="$tmp/munged.pid" \
  --log-file="$tmp/munged.log" --seed-file="$tmp/munged.seed" > "$tmp/munged.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$tmp/munge.sock" ] && break; sleep 0.1; done
slurmctld -D -f "$tmp/slurm.conf" > "$tmp/slurmctld.out.log" 2>&1 &
pids+=($!)
slurmd -D -f "$tmp/slurm.conf" -N "$host" > "$tmp/slurmd.out.log" 2>&1 &
pids+=($!)
for i in $(seq 120); do
  sinfo -h -o %t 2>/dev/null | grep -qx idle && break
  [ "$i" -lt 120 ] || { echo "test-local.sh: the node did not come up in 60 s" >&2; exit 1; }
  sleep 0.5
done

now() { date +%s.%N; }
t0=$(now)
"$WIVI" --threads "$threads" sweep "$@" --out "$tmp/unsharded" --quiet > "$tmp/unsharded.log" 2>&1
t1=$(now)
mkdir -p "$tmp/sharded"
if [ "$reuse" = 1 ]; then cp -r "$tmp/unsharded/survey" "$tmp/unsharded/model" "$tmp/sharded/"; fi
t2=$(now)
ids=$(WIVI="$WIVI" WIVI_CPUS=1 WIVI_CPUS_TRAIN="$threads" WIVI_MEM=1G \
  bash deploy/slurm/sweep.sbatch "$shards" "$tmp/sharded" "$@")
echo "test-local.sh: submitted $ids" >&2
read -r _ train _ array _ merge <<< "$ids"
jobs_submitted="$train $array $merge"
while [ -n "$(squeue -h -o %i 2>/dev/null)" ]; do
  if squeue -h -o %r | grep -q DependencyNeverSatisfied; then
    echo "test-local.sh: a job failed, the merge can never run" >&2
    exit 1
  fi
  sleep 0.5
done
t3=$(now)
state=$(scontrol show job "$merge" | grep -o 'JobState=[A-Z_]*' || true)
[ "$state" = JobState=COMPLETED ] || { echo "test-local.sh: the merge job ended in $state" >&2; exit 1; }
for f in sweep.json sweep.png sweep-kinds.png; do
  a="$tmp/unsharded/sweep/$f" b="$tmp/sharded/sweep/$f"
  [ -e "$a" ] || [ -e "$b" ] || continue
  cmp "$a" "$b" || { echo "test-local.sh: the merged $f differs from the unsharded one" >&2; exit 1; }
done
for id in $train $array $merge; do
  scontrol -o show job "$id" | awk '{ for (i = 1; i <= NF; i++) { split($i, kv, "="); f[kv[1]] = kv[2] }
    printf "job %s%s: %s, %s\n", f["JobName"], (f["ArrayTaskId"] == "" ? "" : " " f["ArrayTaskId"]), f["JobState"], f["RunTime"] }'
done
points=$(python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); print(len(s["points"]) + sum(len(k["points"]) for k in s.get("kinds", [])))' "$tmp/unsharded/sweep/sweep.json")
python3 - "$t0" "$t1" "$t2" "$t3" "$points" "$shards" "$threads" <<'PY'
import sys
t0, t1, t2, t3 = map(float, sys.argv[1:5])
points, shards, threads = sys.argv[5:]
print(f"unsharded ({threads} threads): {t1 - t0:.1f} s for {points} points")
print(f"slurm (training job on {threads} CPUs, {shards} shards of 1 CPU, merge): {t3 - t2:.1f} s, "
      f"{100 * ((t3 - t2) / (t1 - t0) - 1):+.1f} %")
PY
echo "test-local.sh: the merge of $shards shards equals the unsharded sweep byte for byte"
