#!/usr/bin/env bash
# One task of a blankflat job array: flattens its shard of the batch into the shared OUTDIR.
# Submitted by submit.sh, which sets OUTDIR, BLANKFLAT and the batch arguments.
#SBATCH --job-name=blankflat
#SBATCH --cpus-per-task=2
set -euo pipefail
: "${OUTDIR:?OUTDIR must name the shared output folder}"
: "${BLANKFLAT:=blankflat}"
# Task ids may start anywhere (--array=0-3 or 1-4); shards are 1-based.
shard=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0} + 1))
exec "$BLANKFLAT" batch --shard "$shard/$SLURM_ARRAY_TASK_COUNT" -j "${SLURM_CPUS_PER_TASK:-1}" \
  -o "$OUTDIR" "$@"
