#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# `koopinv compare` and `koopinv identify`: a baseline binary against a new one, on the same
# inputs, in one run. Checks first that both print the same bytes, exit with the same code and
# write the same files (diff images, index.html; for identify the stored run: K, the measurement
# and its files' hashes); then times them alternately (base, new, new, base, ...) and prints the
# median, the quartiles and the ratio of the medians, of wall-clock time and of CPU time (user +
# system: what the machine spent, whatever else ran on it).
#
#   compare-runs      the report folders of two `koopinv run paper` into two databases: the 21
#                     figures (10 PNG, 10 PDF, report.pdf) pixel-identical but two pages of
#                     report.pdf (the runs' times); the PDFs differ in their creation date
#   compare-redrawn   one of them against the same runs drawn again by `koopinv report`: the
#                     same bytes (the regression check that finds nothing)
#   compare-aliased   the same, drawn again with the antialiasing of text switched off by
#                     fontconfig: every PNG differs
#   identify          a plan of bench/identify-410.json (82 experiments x 5 repetitions = 410
#                     measured files of 10,001 samples) made by design and simulate-rig
#
# The inputs are made once, with the baseline binary, in WORK/inputs (kept for the next run).
# Run: bench/compare-identify.sh BASELINE_BIN NEW_BIN [RUNS (default 11)] [WORK (default a new
# temporary folder)] [SCENARIO...]
set -eu
if [ $# -lt 2 ]; then
  echo "usage: $0 BASELINE_BIN NEW_BIN [RUNS] [WORK]" >&2
  exit 2
fi
BASE=$(realpath "$1")
NEW=$(realpath "$2")
RUNS=${3:-11}
WORK=${4:-$(mktemp -d /tmp/koopinv-compare-identify.XXXXXX)}
HERE=$(dirname "$(realpath "$0")")
mkdir -p "$WORK"
WORK=$(realpath "$WORK")
unset KOOPINV_DB DISPLAY WAYLAND_DISPLAY QT_QPA_PLATFORM || true

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "baseline: $BASE"
echo "new:      $NEW"
echo "work:     $WORK"

# --- inputs -------------------------------------------------------------------------------------
IN=$WORK/inputs
mkdir -p "$IN"
(
  cd "$IN"
  [ -d a ] || "$BASE" run paper --db a.sqlite --out a > /dev/null
  [ -d b ] || "$BASE" run paper --db b.sqlite --out b > /dev/null
  [ -d d ] || "$BASE" report 1 2 3 --db a.sqlite --out d > /dev/null
  if [ ! -d c ]; then
    cat > no-antialiasing.conf <<'EOF'
<?xml version="1.0"?>
<!DOCTYPE fontconfig SYSTEM "fonts.dtd">
<fontconfig>
  <include ignore_missing="yes">/etc/fonts/fonts.conf</include>
  <match target="font"><edit name="antialias" mode="assign"><bool>false</bool></edit></match>
</fontconfig>
EOF
    FONTCONFIG_FILE=$IN/no-antialiasing.conf "$BASE" report 1 2 3 --db a.sqlite --out c > /dev/null
  fi
  [ -d plan ] || "$BASE" design "$HERE/identify-410.json" --out plan > /dev/null
  [ -d measured ] || "$BASE" simulate-rig "$HERE/identify-410.json" plan --out measured > /dev/null
)
echo "inputs: $(find "$IN/a/paper-1" -name '*.png' -o -name '*.pdf' | wc -l) figures per report folder," \
  "$(find "$IN/measured" -name '*.csv' | wc -l) measured files ($(du -sh "$IN/measured" | cut -f1))"

# Each case runs in WORK/run, so that paths printed are the same for both binaries.
RUN=$WORK/run
SCENARIOS=${*:5}
SCENARIOS=${SCENARIOS:-compare-runs compare-redrawn compare-aliased identify}
args() {
  case $1 in
    compare-runs) echo "compare $IN/a/paper-1 $IN/b/paper-1 --out out" ;;
    compare-redrawn) echo "compare $IN/a/paper-1 $IN/d/paper-1 --out out" ;;
    compare-aliased) echo "compare $IN/a/paper-1 $IN/c/paper-1 --out out" ;;
    identify) echo "identify $IN/plan --measured $IN/measured --db id.sqlite" ;;
  esac
}
# Runs BIN on scenario S with extra arguments; leaves stdout, stderr, the exit code and what it
# wrote in WORK/run.
invoke() {
  local bin=$1 s=$2
  shift 2
  rm -rf "$RUN"
  mkdir -p "$RUN"
  # shellcheck disable=SC2046
  local rc=0
  (cd "$RUN" && "$bin" $(args "$s") "$@" > "$RUN.stdout" 2> "$RUN.stderr") || rc=$?
  echo $rc > "$RUN.rc"
}

# --- the same output ----------------------------------------------------------------------------
CHECK=$WORK/check
rm -rf "$CHECK"
mkdir -p "$CHECK"
same=1
for s in $SCENARIOS; do
  for json in "" --json; do
    for who in base new; do
      bin=$BASE
      [ $who = new ] && bin=$NEW
      invoke "$bin" "$s" $json
      d=$CHECK/$s$json/$who
      mkdir -p "$d"
      mv "$RUN.stdout" "$RUN.stderr" "$RUN.rc" "$d/"
      if [ "$s" = identify ] && [ -n "$json" ]; then  # identify --json prints the entry: less its warnings, as below
        jq 'del(.warnings)' "$d/run.stdout" > "$d/run.stdout.cut" && mv "$d/run.stdout.cut" "$d/run.stdout"
      fi
      if [ "$s" = identify ]; then
        # The stored run (K, the measurement and its files' hashes), less what differs from run
        # to run: the times, and the code version of each binary; and the entries' warnings,
        # which a koopinv older than schema 4 does not compute (docs/diagnostics.md).
        (cd "$RUN" && "$bin" runs show 1 --db id.sqlite --json) |
          jq 'del(.run.started_at, .run.finished_at, .run.compute_seconds, .run.wall_seconds, .run.code_version, .run.code_dirty,
                  .run.cases[].warnings)' \
            > "$d/stored.json"
      else
        mv "$RUN/out" "$d/out"
      fi
    done
    if [ "$s" != identify ]; then
      # The PNGs both write (diff images, and the images inside index.html) are encoded by
      # different PNG writers: they are compared by their pixels, with the new binary's compare,
      # and set aside; index.html is compared with its images' data cut out. The images of
      # index.html are compared but for the thumbnails: of two PNG files of the same bytes the
      # new binary shows the file itself, not a copy made smaller.
      for who in base new; do
        o=$CHECK/$s$json/$who/out
        mkdir -p "$CHECK/$s$json/$who.png"
        if [ -d "$o" ]; then
          find "$o" -name '*.png' -exec mv {} "$CHECK/$s$json/$who.png/" \;
          python3 - "$o/index.html" "$CHECK/$s$json/$who.png" <<'PY'
import base64, pathlib, re, sys
page, images = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
if page.exists():
    text, n = page.read_text(), 0
    def cut(m):
        global n
        n += 1
        tag_end = text.index(">", m.end())
        thumbnail = text[max(0, m.start() - 60):m.start()].endswith('identical</figcaption><img src="') or \
            'style="width:100%' in text[m.end():tag_end]
        if not thumbnail:
            (images / f"index-{n}.png").write_bytes(base64.b64decode(m.group(1)))
        return "data:image/png;base64,(image)"
    page.write_text(re.sub(r"data:image/png;base64,([A-Za-z0-9+/=]+)", cut, text))
PY
        fi
      done
      if ! (cd "$RUN/.." && "$NEW" compare "$CHECK/$s$json/base.png" "$CHECK/$s$json/new.png" --tolerance 0 --out "$WORK/png-check" --json) |
        jq -e '([.figures[] | select(.status != "identical")] | length) == 0 and (.missing | length) == 0 and (.extra | length) == 0' > /dev/null; then
        same=0
        echo "DIFFERENT PIXELS: $s $json (images in $CHECK/$s$json/base.png and new.png)"
      fi
      rm -rf "$WORK/png-check"
    fi
    if diff -r "$CHECK/$s$json/base" "$CHECK/$s$json/new" > "$CHECK/$s$json.diff"; then
      echo "same output: $s $json (exit code $(cat "$CHECK/$s$json/base/run.rc"))"
    else
      same=0
      echo "DIFFERENT OUTPUT: $s $json (see $CHECK/$s$json.diff)"
    fi
  done
done

# --- timing -------------------------------------------------------------------------------------
# "wall cpu": the seconds of one invocation, by the clock and of CPU (user + system, GNU time),
# the folder prepared outside the timed region.
timed() {
  local bin=$1 s=$2
  rm -rf "$RUN"
  mkdir -p "$RUN"
  local start=$EPOCHREALTIME
  # shellcheck disable=SC2046
  (cd "$RUN" && /usr/bin/time -f "%U %S" -o "$WORK/time.out" "$bin" $(args "$s") > /dev/null 2>&1) || true
  local end=$EPOCHREALTIME
  # (GNU time puts "Command exited with non-zero status N" first when the exit code is not 0.)
  tail -n 1 "$WORK/time.out" | awk -v a="$start" -v b="$end" '{ printf "%.4f %.2f\n", b - a, $1 + $2 }'
}
# min, first quartile, median, third quartile, max of the numbers on stdin
quartiles() {
  sort -n | awk '{ v[NR] = $1 } END {
    n = NR
    printf "%.3f %.3f %.3f %.3f %.3f\n", v[1], v[int((n + 3) / 4)], (n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2), v[n - int((n - 1) / 4)], v[n] }'
}
row() {
  local label=$1 who=$2 file=$3 column=$4
  read -r min q1 med q3 max < <(cut -d' ' -f"$column" "$file" | quartiles)
  printf "%-17s %-5s %-9s %8s %8s %8s %8s %8s\n" "$label" "$who" "$(basename "$file" | sed 's/.*\.//')" "$min" "$q1" "$med" "$q3" "$max"
  echo "$med" > "$file.median$column"
}
echo
echo "seconds, $RUNS runs each, alternating; wall = by the clock, cpu = user + system"
printf "%-17s %-5s %-9s %8s %8s %8s %8s %8s\n" scenario time binary min q1 median q3 max
for s in $SCENARIOS; do
  : > "$WORK/$s.baseline"
  : > "$WORK/$s.new"
  timed "$BASE" "$s" > /dev/null  # warm the page cache
  timed "$NEW" "$s" > /dev/null
  for ((i = 0; i < RUNS; i++)); do
    if ((i % 2 == 0)); then
      timed "$BASE" "$s" >> "$WORK/$s.baseline"
      timed "$NEW" "$s" >> "$WORK/$s.new"
    else
      timed "$NEW" "$s" >> "$WORK/$s.new"
      timed "$BASE" "$s" >> "$WORK/$s.baseline"
    fi
  done
  for column in 1 2; do
    what=wall
    [ $column = 2 ] && what=cpu
    row "$s" $what "$WORK/$s.baseline" $column
    row "" $what "$WORK/$s.new" $column
    awk -v a="$(cat "$WORK/$s.baseline.median$column")" -v b="$(cat "$WORK/$s.new.median$column")" -v w=$what \
      'BEGIN { printf "%-17s %-5s median ratio %.2f\n", "", w, a / b }'
  done
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
[ $same = 1 ] || { echo "the outputs differ: see above" >&2; exit 1; }
