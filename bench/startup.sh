#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Whole-process times of the commands a user waits for, koopinv against an older koopinv (the
# baseline) in one run: hyperfine alternates nothing itself, so each command is timed for both
# binaries back to back, and the medians and their ratio are printed.
#
#   bench/startup.sh NEW_KOOPINV [BASELINE_KOOPINV] [RUNS]
#
# The database of 100 runs for `runs list` is made once by each binary (paper-nominal, seeds
# 1-100, stored without reports), so each reads a file of its own schema.
# Needs hyperfine and python3. The figures of docs/performance.md come from this script.
set -eu
new=$(readlink -f "$1")
base=${2:+$(readlink -f "$2")}
runs=${3:-30}
command -v hyperfine >/dev/null || { echo "bench/startup.sh: needs hyperfine (apt-get install hyperfine)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
export QT_QPA_PLATFORM=offscreen KOOPINV_DB="$work/default.sqlite"
"$new" run paper-nominal --seeds 1-100 --no-report --db "$work/runs100.sqlite" >/dev/null 2>&1
# The baseline reads a database of its own schema: the same 100 runs, stored by it.
[ -z "$base" ] || "$base" run paper-nominal --seeds 1-100 --no-report --db "$work/base100.sqlite" >/dev/null 2>&1

# median of a hyperfine JSON export, in ms
median() { python3 -c 'import json,sys; r=json.load(open(sys.argv[1]))["results"][0]; print("%.1f" % (1000*r["median"]))' "$1"; }

printf '%-48s %10s %10s %7s\n' "command (median of $runs, whole process)" "koopinv" "baseline" "ratio"
measure() {
  label=$1; shift
  args=$*
  hyperfine -N -w 3 -r "$runs" --export-json "$work/new.json" --prepare "rm -rf $work/out $work/x.sqlite" \
    "$new $args" >/dev/null 2>&1
  n=$(median "$work/new.json")
  if [ -n "$base" ]; then
    bargs=$(echo "$args" | sed "s#$work/runs100.sqlite#$work/base100.sqlite#")
    hyperfine -N -w 3 -r "$runs" --export-json "$work/base.json" --prepare "rm -rf $work/out $work/x.sqlite" \
      "$base $bargs" >/dev/null 2>&1
    b=$(median "$work/base.json")
    printf '%-48s %8s ms %8s ms %7s\n' "$label" "$n" "$b" "$(python3 -c "print('%.2f' % ($n/$b))")"
  else
    printf '%-48s %8s ms\n' "$label" "$n"
  fi
}
measure "koopinv --version" --version
measure "koopinv runs list (100 runs)" runs list --db "$work/runs100.sqlite"
measure "koopinv run paper --no-store --no-report" run paper --no-store --no-report
measure "koopinv run paper (store + report)" run paper --db "$work/x.sqlite" --out "$work/out"
