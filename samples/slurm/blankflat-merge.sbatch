#!/usr/bin/env bash
# Runs after every task of a blankflat job array, submitted by submit.sh: merges the N shard
# summaries into OUTDIR/summary.json, summary.csv and summary.txt. Fails, naming the tasks to
# resubmit, when a shard did not finish; otherwise its exit code is blankflat's (1: some parts
# failed).
#SBATCH --job-name=blankflat-merge
set -euo pipefail
outdir=${1:?usage: sbatch blankflat-merge.sbatch OUTDIR (use submit.sh)}
# shellcheck source=/dev/null
source "$outdir/slurm/batch.env"
echo "== $(date -Is) merge job ${SLURM_JOB_ID:-?}: $shards shard(s)"

# Only this batch's N shards are merged: a run with another N may have left its own.
view=$(mktemp -d "$outdir/slurm/merge.XXXXXX")
trap 'rm -rf "$view"' EXIT
missing=()
for ((k = 1; k <= shards; k++)); do
  shard="$outdir/summary.shard-$k-of-$shards.json"
  if [ -f "$shard" ]; then ln -s "$shard" "$view/"; else missing+=("$k"); fi
done

status=0
if [ ${#missing[@]} -lt "$shards" ]; then
  "$blankflat" summary "$view" -o "$outdir" || status=$?
  echo "== merged into $outdir/summary.{json,csv,txt} (blankflat exit $status)"
fi
if [ ${#missing[@]} -gt 0 ]; then
  list=$(IFS=,; echo "${missing[*]}")
  echo "== shard(s) $list of $shards did not finish: their parts are missing from the summary; resubmit with:" >&2
  echo "   $submit -o $outdir --tasks $list" >&2
  exit 3
fi
exit "$status"
