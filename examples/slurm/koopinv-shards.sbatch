#!/bin/bash
# One shard of a sharded koopinv run, as one task of a Slurm job array.
#
#   sbatch --array=1-N koopinv-shards.sbatch STUDY OUTDIR N [run options...]
#
# Task I computes shard I of N of every run (study, seed) of STUDY and stores it as parts in
# OUTDIR/shard-I.sqlite. N is given explicitly, not taken from the array's size, so that a
# single failed shard can be computed again with `sbatch --array=I ... N`. The koopinv
# binary is $KOOPINV (default: koopinv on PATH); koopinv uses the task's CPUs as threads.
# SPDX-License-Identifier: GPL-3.0-or-later
#SBATCH --job-name=koopinv-shards
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=koopinv-shard-%A_%a.out
set -euo pipefail

if [ "$#" -lt 3 ]; then
  echo "usage: sbatch --array=1-N koopinv-shards.sbatch STUDY OUTDIR N [run options...]" >&2
  exit 2
fi
study=$1
outdir=$2
shards=$3
shift 3

if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "koopinv-shards.sbatch: not an array task (submit it with sbatch --array=1-$shards)" >&2
  exit 2
fi
shard=$SLURM_ARRAY_TASK_ID
if ! [ "$shard" -ge 1 ] 2>/dev/null || [ "$shard" -gt "$shards" ]; then
  echo "koopinv-shards.sbatch: array index $shard is not a shard from 1 to $shards" >&2
  exit 2
fi

koopinv=${KOOPINV:-koopinv}
db=$outdir/shard-$shard.sqlite
mkdir -p "$outdir"
# A shard computed again starts from an empty file: no part is stored twice.
rm -f "$db" "$db-wal" "$db-shm"

echo "koopinv-shards: shard $shard/$shards of $study on $(hostname) into $db"
exec "$koopinv" run "$study" --shard "$shard/$shards" --db "$db" --no-report \
  --threads "${SLURM_CPUS_PER_TASK:-1}" "$@"
