#!/usr/bin/env bash
# One task of a Slurm job array that plans a share of a batch (docs/batch.md):
#   sbatch --array=1-N tools/slurm/plan_array.sbatch JOBS.jsonl OUTDIR
# Task K of N runs `clamber batch JOBS.jsonl -o OUTDIR --shard K/N`, with as many runs at once
# as the task has CPUs; OUTDIR must be on a filesystem every node sees. Each task writes
# OUTDIR/summary-K-of-N.jsonl; tools/slurm/merge.sbatch (or `clamber batch JOBS -o OUTDIR
# --merge`) then gathers every run into OUTDIR/summary.jsonl. tools/slurm/submit does both.
# A task killed or preempted loses only its unfinished runs: resubmitting skips finished ones.
# CLAMBER names the clamber executable (default: clamber on PATH).
#SBATCH --job-name=clamber-plan
#SBATCH --cpus-per-task=2
#SBATCH --output=clamber-plan-%A_%a.out
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: sbatch --array=1-N $0 JOBS.jsonl OUTDIR" >&2; exit 2; }
: "${SLURM_ARRAY_TASK_ID:?run this as a job array: sbatch --array=1-N}"
count=${SLURM_ARRAY_TASK_COUNT:-1}
first=${SLURM_ARRAY_TASK_MIN:-1}
shard=$((SLURM_ARRAY_TASK_ID - first + 1))
exec "${CLAMBER:-clamber}" batch "$1" -o "$2" --shard "$shard/$count" --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet
