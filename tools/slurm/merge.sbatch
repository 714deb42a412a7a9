#!/usr/bin/env bash
# Gathers the runs of every shard into OUTDIR/summary.jsonl and prints the per-scene table:
#   sbatch --dependency=afterany:ARRAY_JOB_ID tools/slurm/merge.sbatch JOBS.jsonl OUTDIR
#SBATCH --job-name=clamber-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=clamber-merge-%j.out
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: sbatch $0 JOBS.jsonl OUTDIR" >&2; exit 2; }
exec "${CLAMBER:-clamber}" batch "$1" -o "$2" --merge
