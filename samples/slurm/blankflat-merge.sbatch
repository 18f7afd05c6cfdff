#!/usr/bin/env bash
# Runs after every task of the array: merges the shards' summaries into OUTDIR/summary.*.
#SBATCH --job-name=blankflat-merge
#SBATCH --cpus-per-task=1
set -euo pipefail
: "${OUTDIR:?OUTDIR must name the shared output folder}"
: "${BLANKFLAT:=blankflat}"
exec "$BLANKFLAT" summary "$OUTDIR" -o "$OUTDIR"
