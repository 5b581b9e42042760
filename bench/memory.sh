#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Peak memory of single cases against their estimate (core/cost.h), one process per case.
# Run: bench/memory.sh [build/bin/koopinv-bench-memory] [threads]
set -eu
BIN=${1:-build/bin/koopinv-bench-memory}
T=${2:-2}
run() { echo "== $*"; "$BIN" "$@" --threads "$T"; echo; }
# 20,002 experiments of 10,001 steps (the whole-matrix inputs alone would be 1.6 GB).
run --N 10000
# O of 4,002 x 2,000 samples and its SVD.
run --N 2000 --samples 50.5,0.02,2000
# Tracking over 5,000,001 grid points.
run --horizon 50000
# M = 100 repetitions with 20% disturbances.
run --study paper-monte-carlo --repetitions 100
# The shifted design with N = 2000 (experiments of 110,001 steps).
run --N 2000 --design shifted --samples 2050.5,0.5,100 --horizon 2100
