#!/bin/bash
# Submits a sharded koopinv run to Slurm: a job array of N shards, then the merge, which
# starts only when every shard has succeeded.
#
#   submit.sh STUDY OUTDIR N [run options...]
#
# STUDY is a built-in study name or a study file (read in the directory submit.sh is run
# from, which is the jobs' working directory); the run options (e.g. --seeds 1-4) go to every
# shard. Prints the two job ids, the array's first. Environment:
#   KOOPINV         the koopinv binary on the compute nodes (default: koopinv on PATH)
#   CPUS_PER_TASK   CPUs (and koopinv threads) of each shard (default: 1)
#   SBATCH_OPTIONS  more sbatch options for both jobs, e.g. "--partition=short --time=1:00:00"
#   SBATCH_ARRAY_LIMIT  at most this many shards at once (the array's %limit; default: none)
# SPDX-License-Identifier: GPL-3.0-or-later
set -euo pipefail

if [ "$#" -lt 3 ]; then
  echo "usage: submit.sh STUDY OUTDIR N [run options...]" >&2
  exit 2
fi
study=$1
outdir=$2
shards=$3
shift 3
case $shards in
  '' | *[!0-9]* | 0*)
    echo "submit.sh: N: expected a positive number of shards, got '$shards'" >&2
    exit 2 ;;
esac

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mkdir -p "$outdir/logs"
outdir=$(cd "$outdir" && pwd)
export KOOPINV=${KOOPINV:-koopinv}

array=1-$shards
if [ -n "${SBATCH_ARRAY_LIMIT:-}" ]; then
  array=$array%$SBATCH_ARRAY_LIMIT
fi
# shellcheck disable=SC2206 # SBATCH_OPTIONS is a list of options, split on purpose
extra=(${SBATCH_OPTIONS:-})

array_job=$(sbatch --parsable --export=ALL "${extra[@]}" \
  --array="$array" --cpus-per-task="${CPUS_PER_TASK:-1}" \
  --output="$outdir/logs/shard-%a.out" \
  "$here/koopinv-shards.sbatch" "$study" "$outdir" "$shards" "$@")
array_job=${array_job%%;*}

merge_job=$(sbatch --parsable --export=ALL "${extra[@]}" \
  --dependency=afterok:"$array_job" --kill-on-invalid-dep=yes \
  --output="$outdir/logs/merge.out" \
  "$here/koopinv-merge.sbatch" "$outdir" "$shards")
merge_job=${merge_job%%;*}

echo "shards: job $array_job (array $array)"
echo "merge:  job $merge_job (after every shard succeeded)"
echo "output: $outdir/merged.sqlite, logs in $outdir/logs/"
