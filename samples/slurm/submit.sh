#!/usr/bin/env bash
# Submits a blankflat batch as a Slurm job array of N tasks plus a merge job that waits for it.
#   samples/slurm/submit.sh -n TASKS -o OUTDIR [-b BLANKFLAT] [BATCH OPTIONS] INPUT...
# Everything after -n/-o/-b is passed to every task's `blankflat batch`.
# Outputs: OUTDIR/<part>/..., OUTDIR/summary.shard-K-of-N.{json,csv} per task, then
# OUTDIR/summary.{json,csv,txt}; logs in OUTDIR/logs/. Resubmit one failed task with
#   sbatch --array=K ... (see the README); finished parts are skipped.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
tasks=4
outdir=""
blankflat=$(command -v blankflat || true)
while [ $# -gt 0 ]; do
  case "$1" in
    -n) tasks=$2; shift 2 ;;
    -o) outdir=$2; shift 2 ;;
    -b) blankflat=$2; shift 2 ;;
    *) break ;;
  esac
done
[ -n "$outdir" ] || { echo "submit.sh: -o OUTDIR is required" >&2; exit 2; }
[ -n "$blankflat" ] || { echo "submit.sh: blankflat not on PATH; pass -b path/to/blankflat" >&2; exit 2; }
[ $# -gt 0 ] || { echo "submit.sh: name at least one INPUT (file, folder or @list)" >&2; exit 2; }
mkdir -p "$outdir/logs"
outdir=$(cd "$outdir" && pwd)
export OUTDIR="$outdir" BLANKFLAT="$blankflat"
array=$(sbatch --parsable --array="1-$tasks" --output="$outdir/logs/task-%a.log" \
  --export=ALL "$here/blankflat-array.sbatch" "$@")
merge=$(sbatch --parsable --dependency="afterany:$array" --output="$outdir/logs/merge.log" \
  --export=ALL "$here/blankflat-merge.sbatch")
echo "array job $array ($tasks tasks), merge job $merge; outputs in $outdir"
