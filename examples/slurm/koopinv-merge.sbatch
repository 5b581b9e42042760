#!/bin/bash
# The merge after a sharded koopinv run: the shards' parts assembled into complete runs.
#
#   sbatch --dependency=afterok:ARRAYJOB koopinv-merge.sbatch OUTDIR N
#
# Reads OUTDIR/shard-1.sqlite ... OUTDIR/shard-N.sqlite and writes OUTDIR/merged.sqlite in
# one transaction. koopinv refuses (exit 2, naming the part) when a part is missing or
# stored twice, and then writes nothing. The koopinv binary is $KOOPINV (default: koopinv on
# PATH).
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

echo "koopinv-merge: $shards shards into $outdir/merged.sqlite on $(hostname)"
"$koopinv" db merge "$outdir/merged.sqlite" "${inputs[@]}"
"$koopinv" runs list --db "$outdir/merged.sqlite"
