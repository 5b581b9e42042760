#!/bin/bash
# A sharded run on a real Slurm cluster gives the runs of one process, bit for bit.
#
#   slurm_shards_test.sh KOOPINV_BINARY SOURCE_DIR
#
# Brings up a private single-node cluster in a temporary folder: munged on its own socket with
# a fresh key, slurmctld and slurmd on free ports with their own slurm.conf, state and logs (no
# system service is used or touched). Submits examples/slurm/submit.sh with 4 shards of
# tests/slurm/shard-study.json, waits for the merge job, and compares the merged database with
# the same study run in one process (tests/slurm/compare_runs.py). Every daemon it started is
# stopped by its process id when it exits.
#
# Exit codes: 0 passed, 1 failed, 77 skipped (not root, or slurm-wlm/munge not installed).
# SPDX-License-Identifier: GPL-3.0-or-later
set -uo pipefail

if [ "$#" -ne 2 ]; then
  echo "usage: slurm_shards_test.sh KOOPINV_BINARY SOURCE_DIR" >&2
  exit 2
fi
koopinv=$(realpath "$1")
source_dir=$(realpath "$2")
shards=4
wait_seconds=${KOOPINV_SLURM_TEST_TIMEOUT:-300}
study=$source_dir/tests/slurm/shard-study.json

skip() {
  echo "SKIP: $*"
  exit 77
}
fail() {
  echo "FAIL: $*" >&2
  exit 1
}

[ "$(id -u)" -eq 0 ] || skip "the private Slurm cluster needs root (slurmd runs jobs as their user)"
for tool in munged munge unmunge slurmctld slurmd sbatch squeue scontrol sinfo scancel; do
  command -v "$tool" >/dev/null 2>&1 || PATH=$PATH:/usr/sbin:/sbin
  command -v "$tool" >/dev/null 2>&1 ||
    skip "$tool not found: install slurm-wlm and munge (make test does, as root)"
done
command -v python3 >/dev/null 2>&1 || fail "python3 is needed to compare the databases"
[ -x "$koopinv" ] || fail "$koopinv: not an executable"

# Nothing of a surrounding cluster (a CI job that itself runs under Slurm) may leak in.
for name in $(compgen -e); do
  case $name in SLURM_* | SBATCH_* | SRUN_* | SQUEUE_*) unset "$name" ;; esac
done

dir=$(mktemp -d /tmp/koopinv-slurm.XXXXXX) || fail "cannot create a temporary folder"
# munged wants every folder above its socket searchable by all.
chmod 755 "$dir"
pids=()

show_logs() {
  for log in "$dir"/munged.log "$dir"/slurmctld.log "$dir"/slurmd.log "$dir"/out/logs/*.out; do
    [ -f "$log" ] || continue
    echo "----- $log (last 60 lines)"
    tail -n 60 "$log"
  done
}

stop_all() {
  status=$?
  trap - EXIT
  if [ -n "${SLURM_CONF:-}" ] && [ "${#pids[@]}" -ge 2 ]; then
    # Cancel what is still queued or running so that no job step outlives its slurmd.
    scancel --quiet --user=root >/dev/null 2>&1
    for _ in $(seq 1 50); do
      [ -z "$(squeue --noheader --format=%i --states=PENDING,CONFIGURING,RUNNING,COMPLETING,SUSPENDED 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  # Stop the daemons in reverse order of their start: slurmd, slurmctld, munged.
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    kill -TERM "${pids[i]}" 2>/dev/null
  done
  for pid in "${pids[@]}"; do
    for _ in $(seq 1 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.2
    done
    kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  [ "$status" -ne 0 ] && [ "$status" -ne 77 ] && show_logs
  rm -rf "$dir"
  exit "$status"
}
trap stop_all EXIT
trap 'exit 1' INT TERM

started=$(date +%s.%N)
elapsed() { python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f} s')" "$started" "$(date +%s.%N)"; }

# --- munge: a fresh key and a private socket --------------------------------------------------
dd if=/dev/urandom of="$dir/munge.key" bs=1 count=1024 status=none || fail "cannot write the munge key"
chmod 400 "$dir/munge.key"
socket=$dir/munge.socket
munged --foreground --socket="$socket" --key-file="$dir/munge.key" --pid-file="$dir/munged.pid" \
  --log-file="$dir/munged.log" --seed-file="$dir/munged.seed" 2>"$dir/munged.stderr" &
pids+=($!)
for _ in $(seq 1 50); do
  [ -S "$socket" ] && break
  kill -0 "${pids[0]}" 2>/dev/null || fail "munged did not start"
  sleep 0.1
done
munge --socket="$socket" --no-input | unmunge --socket="$socket" >/dev/null ||
  fail "munge cannot encode and decode a credential on $socket"

# --- slurm.conf: this host as the controller and the only node, on two free ports ------------
free_ports=$(python3 - <<'EOF'
import random, socket
ports = []
for port in random.sample(range(20000, 40000), 200):
    with socket.socket() as s:
        try:
            s.bind(("", port))
        except OSError:
            continue
    ports.append(port)
    if len(ports) == 2:
        break
print(*ports)
EOF
)
read -r ctld_port slurmd_port <<<"$free_ports"
[ -n "${slurmd_port:-}" ] || fail "no free ports found between 20000 and 40000"
host=$(hostname -s)
node=$(slurmd -C | head -n 1)
case $node in NodeName=*) ;; *) fail "slurmd -C did not describe this node: $node" ;; esac
mkdir -p "$dir/state" "$dir/spool" "$dir/out"
cat >"$dir/slurm.conf" <<EOF
ClusterName=koopinv-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
NodeName=$host NodeAddr=127.0.0.1 ${node#NodeName=* } State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$dir/slurm.conf

slurmctld -D -c -f "$SLURM_CONF" >"$dir/slurmctld.stderr" 2>&1 &
pids+=($!)
slurmd -D -c -N "$host" -f "$SLURM_CONF" >"$dir/slurmd.stderr" 2>&1 &
pids+=($!)
idle=""
for _ in $(seq 1 150); do
  kill -0 "${pids[1]}" 2>/dev/null || { cat "$dir/slurmctld.stderr"; fail "slurmctld exited"; }
  kill -0 "${pids[2]}" 2>/dev/null || { cat "$dir/slurmd.stderr"; fail "slurmd exited"; }
  state=$(sinfo --noheader --nodes="$host" --format=%t 2>/dev/null)
  case $state in idle | mix | alloc) idle=yes; break ;; esac
  sleep 0.2
done
[ -n "$idle" ] || fail "the node did not become idle within 30 s (state '${state:-none}')"
echo "cluster up after $(elapsed): node $host ($(sinfo --noheader --format='%c CPUs')), ports $ctld_port/$slurmd_port"

# --- the sharded run, through the example scripts ---------------------------------------------
submitted=$(cd "$dir" && KOOPINV="$koopinv" CPUS_PER_TASK=1 \
  "$source_dir/examples/slurm/submit.sh" "$study" "$dir/out" "$shards") ||
  fail "submit.sh failed: $submitted"
echo "$submitted"
array_job=$(sed -n 's/^shards: job \([0-9]*\).*/\1/p' <<<"$submitted")
merge_job=$(sed -n 's/^merge: *job \([0-9]*\).*/\1/p' <<<"$submitted")
[ -n "$array_job" ] && [ -n "$merge_job" ] || fail "submit.sh printed no job ids"

job_state() { scontrol --oneliner show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p'; }
# One line per task of the array: its index, state and exit code.
task_states() {
  scontrol --oneliner show job "$array_job" 2>/dev/null |
    sed -n 's/.*ArrayTaskId=\([0-9]*\) .*JobState=\([A-Z_]*\) .*ExitCode=\([0-9:]*\).*/shard \1: \2, exit code \3/p' | sort -n -k2
}
deadline=$(($(date +%s) + wait_seconds))
while :; do
  state=$(job_state "$merge_job")
  case $state in
    COMPLETED) break ;;
    FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | BOOT_FAIL | DEADLINE | PREEMPTED)
      task_states
      fail "the merge job $merge_job ended $state" ;;
  esac
  [ "$(date +%s)" -lt "$deadline" ] || {
    squeue
    fail "the merge job $merge_job did not complete within $wait_seconds s (state ${state:-unknown})"
  }
  sleep 0.5
done
# Every shard task, one line each, must have completed with exit code 0.
tasks=$(task_states)
[ "$(grep -c 'COMPLETED, exit code 0:0$' <<<"$tasks")" -eq "$shards" ] ||
  { echo "$tasks"; fail "not all $shards shard tasks completed with exit code 0"; }
echo "merge job $merge_job completed after $(elapsed)"
cat "$dir/out/logs/merge.out"

# --- the same study in one process, and the comparison ----------------------------------------
(cd "$dir" && "$koopinv" run "$study" --db "$dir/single.sqlite" --no-report >"$dir/single.log" 2>&1) ||
  { cat "$dir/single.log"; fail "the single-process run failed"; }
python3 "$source_dir/tests/slurm/compare_runs.py" "$dir/single.sqlite" "$dir/out/merged.sqlite" ||
  fail "the merged database differs from the single-process one"

# The comparison sees one changed bit: the last bit of one stored sample of one series.
cp "$dir/out/merged.sqlite" "$dir/changed.sqlite"
python3 - "$dir/changed.sqlite" <<'EOF' || fail "cannot change a series in a copy of the merged database"
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
row_id, data = db.execute("SELECT rowid, data FROM series WHERE count > 0 ORDER BY rowid LIMIT 1").fetchone()
db.execute("UPDATE series SET data = ? WHERE rowid = ?", (bytes([data[0] ^ 1]) + data[1:], row_id))
db.commit()
EOF
python3 "$source_dir/tests/slurm/compare_runs.py" "$dir/single.sqlite" "$dir/changed.sqlite" >"$dir/changed.log"
code=$?
[ "$code" -eq 1 ] || { cat "$dir/changed.log"; fail "compare_runs.py did not find a changed bit (exit $code)"; }
echo "a changed bit in a copy: $(head -n 1 "$dir/changed.log")"

# The merge refuses while the parts of a shard are missing.
partial=()
for ((i = 1; i < shards; i++)); do partial+=("$dir/out/shard-$i.sqlite"); done
"$koopinv" db merge "$dir/partial.sqlite" "${partial[@]}" >"$dir/partial.log" 2>&1
code=$?
[ "$code" -eq 2 ] || { cat "$dir/partial.log"; fail "db merge without shard $shards exited $code, expected 2"; }
echo "db merge without shard $shards: $(tail -n 1 "$dir/partial.log")"

echo "PASS after $(elapsed)"
