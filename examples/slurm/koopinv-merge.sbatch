#!/bin/bash
# The merge after a sharded koopinv run: the shards' parts assembled into complete runs.
#
#   sbatch --dependency=afterok:ARRAYJOB koopinv-merge.sbatch OUTDIR N
#
# Reads OUTDIR/shard-1.sqlite ... OUTDIR/shard-N.sqlite and writes OUTDIR/merged.sqlite in
# one transaction. koopinv refuses (exit 2, naming the part) when a part is missing or
# stored twice. The runs are merged into a new file that replaces merged.sqlite only when
# the merge succeeded, so the merge can be run again. The koopinv binary is $KOOPINV
# (default: koopinv on PATH).
# SPDX-License-Identifier: GPL-3.0-or-later
#SBATCH --job-name=koopinv-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=koopinv-merge-%j.out
set -euo pipefail

if [ "$#" -ne 2 ]; then
  echo "usage: sbatch koopinv-merge.sbatch OUTDIR N" >&2
  exit 2
fi
outdir=$1
shards=$2
koopinv=${KOOPINV:-koopinv}

inputs=()
for ((i = 1; i <= shards; i++)); do
  inputs+=("$outdir/shard-$i.sqlite")
done

merged=$outdir/merged.sqlite
partial=$outdir/merged.partial.sqlite
rm -f "$partial" "$partial-wal" "$partial-shm"
trap 'rm -f "$partial" "$partial-wal" "$partial-shm"' EXIT

echo "koopinv-merge: $shards shards into $merged on $(hostname)"
"$koopinv" db merge "$partial" "${inputs[@]}"
# A stale write-ahead log of an older merged.sqlite must not be read with the new file.
rm -f "$merged-wal" "$merged-shm"
mv -f "$partial" "$merged"
for suffix in -wal -shm; do
  [ ! -e "$partial$suffix" ] || mv -f "$partial$suffix" "$merged$suffix"
done
"$koopinv" runs list --db "$merged"
