#!/usr/bin/env bash
# One task of a blankflat job array, submitted by submit.sh: task K flattens shard K of the N
# in the batch saved in OUTDIR/slurm/batch.env, into OUTDIR. Up-to-date parts are skipped, so a
# resubmitted task resumes where it stopped.
# The task fails only when its shard did not run to the end (killed, time limit, bad command
# line): then it is worth resubmitting. Parts that failed are listed in the shard's summary.
#SBATCH --job-name=blankflat
set -euo pipefail
outdir=${1:?usage: sbatch --array=1-N blankflat-array.sbatch OUTDIR (use submit.sh)}
# shellcheck source=/dev/null
source "$outdir/slurm/batch.env"
k=${SLURM_ARRAY_TASK_ID:?this script runs as a Slurm array task: use submit.sh}
jobs=${SLURM_CPUS_PER_TASK:-1}
summary="$outdir/summary.shard-$k-of-$shards"
# A summary left by an earlier run must not pass for this run's.
rm -f "$summary.json" "$summary.csv"
echo "== $(date -Is) job ${SLURM_ARRAY_JOB_ID:-?}_$k on $(hostname): shard $k/$shards, $jobs worker(s)"

# Keep each worker inside the task's memory allocation, so a part too big for it fails alone
# instead of getting the whole task killed; an explicit --max-memory wins.
memory=()
if [[ " ${batch_args[*]} " != *" --max-memory"* ]]; then
  if [ -n "${SLURM_MEM_PER_CPU:-}" ]; then
    memory=(--max-memory "$SLURM_MEM_PER_CPU")
  elif [ -n "${SLURM_MEM_PER_NODE:-}" ] && [ "$SLURM_MEM_PER_NODE" -gt 0 ]; then
    memory=(--max-memory "$((SLURM_MEM_PER_NODE / jobs))")
  fi
fi

status=0
"$blankflat" batch "${batch_args[@]}" -o "$outdir" --shard "$k/$shards" -j "$jobs" "${memory[@]}" ||
  status=$?
if [ -f "$summary.json" ]; then
  echo "== $(date -Is) shard $k/$shards done (blankflat exit $status: 1 means some parts failed; see the summary)"
  exit 0
fi
echo "== $(date -Is) shard $k/$shards did not finish (blankflat exit $status); resubmit it with:" >&2
echo "   $submit -o $outdir --tasks $k" >&2
exit $((status == 0 ? 1 : status))
