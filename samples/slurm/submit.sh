#!/usr/bin/env bash
# Submits a blankflat batch to Slurm as a job array of N tasks (task K runs shard K/N of the
# sorted part list) plus a merge job that runs once every task has ended, whatever its outcome.
#
#   submit.sh -o OUTDIR [-n TASKS] [-c CPUS] [-b BLANKFLAT] [BATCH OPTIONS] INPUT...
#       A new batch. The settings are saved in OUTDIR/slurm/batch.env.
#   submit.sh -o OUTDIR [--tasks LIST]
#       The saved batch again: every task, or only the tasks in LIST (e.g. 3 or 2,4 or 1-3).
#       Parts whose outputs are up to date are skipped, so this resumes where a task stopped.
#
#   -n TASKS   array tasks (shards), default 4
#   -c CPUS    CPUs per task, default 1; each task runs that many worker processes
#   -b PATH    the blankflat program (default: the one on PATH); it, the inputs and OUTDIR
#              must be on a file system every node sees
# BATCH OPTIONS are any of `blankflat batch`'s options except -o, -j and --shard, which this
# script sets. Relative INPUTs are taken from the current folder. Other sbatch settings come
# from sbatch's environment variables, e.g. SBATCH_PARTITION, SBATCH_ACCOUNT,
# SBATCH_TIMELIMIT, SBATCH_MEM_PER_CPU.
#
# Layout: OUTDIR/<folder>/<part path>/... (the part outputs), OUTDIR/summary.shard-K-of-N.*
# (one per task), OUTDIR/summary.{json,csv,txt} (merged), OUTDIR/slurm/task-K.log,
# OUTDIR/slurm/merge.log and OUTDIR/slurm/jobs.txt (one line per submission).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
usage() {
  echo "usage: $0 -o OUTDIR [-n TASKS] [-c CPUS] [-b BLANKFLAT] [BATCH OPTIONS] INPUT..." >&2
  echo "       $0 -o OUTDIR [--tasks LIST]   (the saved batch again)" >&2
  exit 2
}

outdir="" new_tasks="" new_cpus="" new_blankflat="" only=""
while [ $# -gt 0 ]; do
  case "$1" in
    -o) outdir=${2:?}; shift 2 ;;
    -n) new_tasks=${2:?}; shift 2 ;;
    -c) new_cpus=${2:?}; shift 2 ;;
    -b) new_blankflat=${2:?}; shift 2 ;;
    --tasks) only=${2:?}; shift 2 ;;
    -h|--help) usage ;;
    *) break ;;
  esac
done
[ -n "$outdir" ] || usage
mkdir -p "$outdir/slurm"
outdir=$(cd "$outdir" && pwd)
settings="$outdir/slurm/batch.env"

if [ $# -gt 0 ]; then
  [ -z "$only" ] || { echo "submit.sh: --tasks resubmits a saved batch: give it no INPUT" >&2; exit 2; }
  for arg in "$@"; do
    case "$arg" in
      -o|--output|--output=*|-j|-j*|--jobs|--jobs=*|--shard|--shard=*)
        echo "submit.sh: '$arg' is set by submit.sh: leave it out" >&2; exit 2 ;;
    esac
  done
  shards=${new_tasks:-4}
  cpus=${new_cpus:-1}
  blankflat=${new_blankflat:-$(command -v blankflat || true)}
  [ -n "$blankflat" ] || { echo "submit.sh: blankflat is not on PATH: pass -b path/to/blankflat" >&2; exit 2; }
  blankflat=$(cd "$(dirname "$blankflat")" && pwd)/$(basename "$blankflat")
  workdir=$PWD
  submit="$here/submit.sh"
  batch_args=("$@")
  declare -p shards cpus blankflat workdir submit batch_args > "$settings.tmp"
  mv "$settings.tmp" "$settings"
else
  [ -f "$settings" ] || { echo "submit.sh: $settings does not exist: name the INPUTs of a new batch" >&2; exit 2; }
  [ -z "$new_tasks$new_cpus$new_blankflat" ] ||
    { echo "submit.sh: -n, -c and -b start a new batch: give its INPUTs and options too" >&2; exit 2; }
  # shellcheck source=/dev/null
  source "$settings"
fi
[[ "$shards" =~ ^[1-9][0-9]*$ && "$cpus" =~ ^[1-9][0-9]*$ ]] ||
  { echo "submit.sh: -n and -c take positive whole numbers" >&2; exit 2; }
[ -x "$blankflat" ] || { echo "submit.sh: $blankflat is not an executable program" >&2; exit 2; }

# Task ids are the shard numbers, 1..N; --tasks must name some of them.
array=${only:-1-$shards}
IFS=, read -ra items <<< "$array"
for item in "${items[@]}"; do
  [[ "$item" =~ ^([0-9]+)(-([0-9]+))?$ ]] ||
    { echo "submit.sh: --tasks '$array' is not a list like 2,4 or 1-3" >&2; exit 2; }
  first=${BASH_REMATCH[1]} last=${BASH_REMATCH[3]:-${BASH_REMATCH[1]}}
  ((first >= 1 && first <= last && last <= shards)) ||
    { echo "submit.sh: --tasks '$array' names tasks outside 1-$shards" >&2; exit 2; }
done

array_job=$(sbatch --parsable --job-name=blankflat --array="$array" --cpus-per-task="$cpus" \
  --chdir="$workdir" --output="$outdir/slurm/task-%a.log" --open-mode=append \
  "$here/blankflat-array.sbatch" "$outdir")
array_job=${array_job%%;*}
merge_job=$(sbatch --parsable --job-name=blankflat-merge --dependency="afterany:$array_job" \
  --cpus-per-task=1 --chdir="$workdir" --output="$outdir/slurm/merge.log" --open-mode=append \
  "$here/blankflat-merge.sbatch" "$outdir")
merge_job=${merge_job%%;*}
echo "$(date -Is) array $array_job tasks $array of $shards merge $merge_job" >> "$outdir/slurm/jobs.txt"
echo "submitted array job $array_job (tasks $array of $shards) and merge job $merge_job; outputs in $outdir"
