#!/usr/bin/env bash
# A sharded `wivi sweep` on Slurm: one training job, a job array whose task I runs shard I of
# N once the training is done, and a merge job once every task has succeeded
# (--dependency=afterok). Submit it with bash from the directory the scenario paths are
# relative to (usually the repository), the run directory on storage every node sees:
#
#   bash deploy/slurm/sweep.sbatch N RUN_DIR [wivi sweep flags...]
#   bash deploy/slurm/sweep.sbatch 100 /shared/runs/three-months --remove 0,1,2,4,8 --seeds 20
#
# It submits the three jobs and prints their ids. Each job runs this same file again through
# sbatch, with its step (train, shard or merge) as first argument. Settings, from the
# environment at submission:
#   WIVI              the wivi binary [default: wivi on PATH]
#   WIVI_CPUS         CPUs (and wivi threads) per shard [default: 1]
#   WIVI_CPUS_TRAIN   CPUs (and threads) of the training job [default: 4]
#   WIVI_MEM          memory per task [default: 2G]
#   WIVI_ARRAY        the array indices to submit [default: 1-N]; e.g. 3,17 to resubmit the
#                     failed ones (a finished shard is kept, a failed one resumes)
#   WIVI_SBATCH_ARGS  more sbatch options for every job (partition, account, time limit)
# Logs: RUN_DIR/slurm/. Details: deploy/slurm/README.md.
#SBATCH --job-name=wivi-sweep
set -euo pipefail

if [ -z "${SLURM_JOB_ID:-}" ]; then
  if [ $# -lt 2 ] || ! [[ "$1" =~ ^[1-9][0-9]*$ ]]; then
    echo "usage: bash $0 N RUN_DIR [wivi sweep flags...] (N: the number of shards, at least 1)" >&2
    exit 2
  fi
  n=$1 out=$2
  shift 2
  self=$(readlink -f "$0")
  mkdir -p "$out/slurm"
  logs=$(readlink -f "$out/slurm")
  # shellcheck disable=SC2206 # WIVI_SBATCH_ARGS is a list of options, split on spaces.
  common=(--parsable --export=ALL --mem="${WIVI_MEM:-2G}" ${WIVI_SBATCH_ARGS:-})
  train=$(sbatch "${common[@]}" --job-name=wivi-train --cpus-per-task="${WIVI_CPUS_TRAIN:-4}" \
    --output="$logs/train-%j.out" "$self" train "$n" "$out" "$@")
  array=$(sbatch "${common[@]}" --job-name=wivi-shard --cpus-per-task="${WIVI_CPUS:-1}" \
    --array="${WIVI_ARRAY:-1-$n}" --dependency="afterok:$train" \
    --output="$logs/shard-%a-of-$n-%A.out" "$self" shard "$n" "$out" "$@")
  merge=$(sbatch "${common[@]}" --job-name=wivi-merge --cpus-per-task=1 \
    --dependency="afterok:$array" --output="$logs/merge-%j.out" "$self" merge "$n" "$out")
  echo "train $train shards $array merge $merge"
  exit 0
fi

step=$1 n=$2 out=$3
shift 3
wivi=${WIVI:-wivi}
threads=${SLURM_CPUS_PER_TASK:-1}
case "$step" in
  train) exec "$wivi" --threads "$threads" sweep "$@" --out "$out" --train-only ;;
  shard) exec "$wivi" --threads "$threads" sweep "$@" --out "$out" --shard "$SLURM_ARRAY_TASK_ID/$n" ;;
  merge) exec "$wivi" sweep merge "$out/sweep" ;;
  *) echo "sweep.sbatch: unknown step \"$step\" (train, shard or merge)" >&2; exit 2 ;;
esac
