#!/usr/bin/env bash
# A real single-node Slurm cluster for `chargenav sweep --slurm` (docs/cluster.md), run by
# CTest (test `slurm.single_node`, label `slurm`):
#   1. starts munged (a key generated here, its own socket), slurmctld and slurmd with a
#      slurm.conf in a temporary folder, on free localhost ports, no cgroups;
#   2. submits a 4-task array sweep with its merge job and waits for the merge
#      (sbatch --wait through `--slurm-wait`), and compares the merged CSVs and summary
#      with the single-process run of the same sweep, value for value apart from the
#      wall-clock columns;
#   3. resubmits after deleting one shard's manifest: only that shard runs again, and
#      the result is the same;
#   4. makes one shard fail: the merge job is cancelled, chargenav names the shard and
#      its log, and the report job (afternotok) names them too;
#   5. stops everything it started (also on failure: trap).
# It FAILS, never skips, when Slurm is missing or cannot start (scripts/setup.sh installs
# slurm-wlm and munge).
#   usage: slurm_test.sh CHARGENAV_BINARY SOURCE_DIR
set -euo pipefail
CLI=$(readlink -f "$1")
SRC=$(readlink -f "$2")
T=$(mktemp -d "${TMPDIR:-/tmp}/chargenav_slurm.XXXXXX")
chmod 700 "$T"
PIDS=()

say() { echo "slurm_test: [${SECONDS} s] $*"; }
dump_logs() {
  for f in "$T"/log/* "$T"/munge/munged.log; do
    [[ -f $f ]] && { echo "----- $f (last 30 lines)"; tail -n 30 "$f"; }
  done
  return 0
}
fail() {
  say "FAIL: $*"
  dump_logs
  exit 1
}

# Every process of this test has SLURM_CONF=$T/slurm.conf in its environment (the
# daemons, slurmstepd, the job scripts, chargenav): that, not a process name, finds them.
our_pids() {
  grep -lzxF "SLURM_CONF=$T/slurm.conf" /proc/[0-9]*/environ 2>/dev/null | sed 's|^/proc/\([0-9]*\)/environ$|\1|' |
    grep -vx -e "$$" -e "$BASHPID" || true
}
stop_all() {
  local rc=$? p i alive
  set +e
  if [[ -n ${SLURM_CONF:-} ]]; then
    scancel --quiet --full $(squeue -h -o %A 2>/dev/null) >/dev/null 2>&1
  fi
  local pids=("${PIDS[@]}" $(our_pids))
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for i in $(seq 100); do
    alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    ((alive)) || break
    sleep 0.1
  done
  for p in "${pids[@]}" $(our_pids); do kill -KILL "$p" 2>/dev/null; done
  if ((rc == 0)); then rm -rf "$T"; else say "kept $T for inspection"; fi
  exit "$rc"
}
trap stop_all EXIT
trap 'exit 130' INT TERM

(($(id -u) == 0)) || fail "needs root (SlurmUser=root: slurmd runs the jobs and switches to their user)"
for tool in munged munge slurmctld slurmd sbatch squeue scontrol sinfo python3; do
  command -v "$tool" >/dev/null || fail "$tool is not installed (scripts/setup.sh installs slurm-wlm and munge)"
done

# 1. The cluster. --------------------------------------------------------------------
mkdir -p "$T/munge" "$T/state" "$T/spool" "$T/log"
chmod 700 "$T/munge"
head -c 1024 /dev/urandom >"$T/munge/munge.key"
chmod 400 "$T/munge/munge.key"
munged -F -f --socket="$T/munge/munge.sock" --key-file="$T/munge/munge.key" --log-file="$T/munge/munged.log" \
  --pid-file="$T/munge/munged.pid" --seed-file="$T/munge/munged.seed" &
PIDS+=($!)
for i in $(seq 50); do [[ -S $T/munge/munge.sock ]] && break; sleep 0.1; done
munge -n -S "$T/munge/munge.sock" | unmunge -S "$T/munge/munge.sock" >/dev/null || fail "munged did not start"

read -r CTLD_PORT SLURMD_PORT < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
HOST=$(hostname -s)
CPUS=$(slurmd -C | sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' | head -n1)
[[ -n $CPUS ]] || fail "slurmd -C did not report the CPUs"
cat >"$T/slurm.conf" <<EOF
ClusterName=chargenavtest
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge/munge.sock
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
PlugStackConfig=$T/plugstack.conf
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
MinJobAge=600
NodeName=cnnode NodeAddr=127.0.0.1 NodeHostname=$HOST CPUs=$CPUS State=UNKNOWN
PartitionName=cntest Nodes=cnnode Default=YES MaxTime=INFINITE State=UP
EOF
: >"$T/plugstack.conf"
export SLURM_CONF=$T/slurm.conf
slurmctld -D -c -f "$SLURM_CONF" >"$T/log/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D -N cnnode -f "$SLURM_CONF" >"$T/log/slurmd.out" 2>&1 &
PIDS+=($!)
up=0
for i in $(seq 150); do
  if [[ $(sinfo -h -n cnnode -o %T 2>/dev/null) == idle ]]; then up=1; break; fi
  sleep 0.2
done
((up)) || fail "the node did not come up within 30 s (slurmctld on port $CTLD_PORT, slurmd on $SLURMD_PORT)"
say "cluster up: $HOST, $CPUS CPUs, ports $CTLD_PORT/$SLURMD_PORT, in $T"

# 2. A 4-task array sweep against the single-process run. ---------------------------
SWEEP=(sweep --sizes 10,16 --densities 0.1,0.3 --maps 3 --seed 11 --scenario "$SRC/data/scenarios/paper_moving.yaml"
  --episodes 1 --charts min_clearance --no-svg --quiet)
compare() {
  python3 - "$1" "$2" <<'EOF' || fail "$1 and $2 differ"
import csv, sys
TIME = ("search_time_s", "smooth_time_s", "wall_time_s")
def rows(path):
    table = list(csv.reader(open(path, newline="")))
    keep = [i for i, h in enumerate(table[0]) if not any(t in h for t in TIME)]
    return [[r[i] for i in keep] for r in table]
def md(path):  # without the wall-clock line and the search-time column
    out, col = [], None
    for line in open(path):
        if " s wall time" in line: continue
        cells = line.split("|")
        if line.startswith("| density |"): col = next(i for i, c in enumerate(cells) if "search time" in c)
        elif not line.strip(): col = None
        if col is not None and len(cells) > col: cells[col] = "T"
        out.append("|".join(cells))
    return out
bad = 0
for f in ["sweep_maps.csv", "sweep_summary.csv", "sweep_paired.csv", "sweep_episodes.csv", "sweep_episode_summary.csv"]:
    a, b = rows(sys.argv[1] + "/" + f), rows(sys.argv[2] + "/" + f)
    if a != b or len(a) < 2: print("differs or empty:", f); bad += 1
if md(sys.argv[1] + "/sweep_summary.md") != md(sys.argv[2] + "/sweep_summary.md"): print("differs: sweep_summary.md"); bad += 1
sys.exit(bad)
EOF
}
cd "$T"
timeout 60 "$CLI" "${SWEEP[@]}" --threads 2 --out "$T/single" >"$T/log/single.out" 2>&1 || fail "the single-process sweep failed"
t0=$SECONDS
timeout 120 "$CLI" "${SWEEP[@]}" --slurm 4 --slurm-wait --out "$T/study" >"$T/log/submit1.out" 2>&1 ||
  { cat "$T/log/submit1.out"; fail "the Slurm sweep failed"; }
say "4-task array + merge job: $((SECONDS - t0)) s"
[[ -f $T/study/merge.json && -f $T/study/sweep_min_clearance_vs_density.png ]] || fail "no merged outputs"
ls "$T"/study/shards/{0,1,2,3}/slurm-*_*.log >/dev/null || fail "a shard has no Slurm log of its own"
compare "$T/single" "$T/study"
say "merged = single-process run"

# 3. Resubmitting runs only the unfinished shard. -----------------------------------
rm "$T/study/shards/1/manifest.json"
timeout 120 "$CLI" "${SWEEP[@]}" --slurm 4 --slurm-wait --out "$T/study" >"$T/log/submit2.out" 2>&1 ||
  { cat "$T/log/submit2.out"; fail "the resubmission failed"; }
grep -q "3 of 4 shards finished before; 1 to run" "$T/log/submit2.out" || fail "the resubmission did not skip 3 shards"
grep -q "#SBATCH --array=1$" "$T/study/slurm/sweep.sbatch" || fail "the resubmitted array is not just shard 1"
[[ $(ls "$T"/study/shards/1/slurm-*_1.log | wc -l) == 2 && $(ls "$T"/study/shards/0/slurm-*_0.log | wc -l) == 1 ]] ||
  fail "shard 1 should have run twice and shard 0 once"
compare "$T/single" "$T/study"
say "resubmission ran shard 1 only; merged = single-process run"

# 4. A failing shard is named with its log. -----------------------------------------
rm "$T/study/shards/3/manifest.json" "$T/study/shards/3/sweep_maps.csv"
mkdir "$T/study/shards/3/sweep_maps.csv"  # the shard's atomic write fails on it
set +e
timeout 120 "$CLI" "${SWEEP[@]}" --slurm 4 --slurm-wait --out "$T/study" >"$T/log/submit3.out" 2>&1
rc=$?
set -e
((rc == 3)) || { cat "$T/log/submit3.out"; fail "a failed shard should exit 3, got $rc"; }
grep -q "unfinished shards: 3" "$T/log/submit3.out" || fail "chargenav did not name shard 3"
grep -q "shards/3/slurm-.*_3.log" "$T/log/submit3.out" || fail "chargenav did not name shard 3's log"
for i in $(seq 150); do [[ -z $(squeue -h 2>/dev/null) ]] && break; sleep 0.2; done
report=$(ls "$T"/study/slurm/report-*.log 2>/dev/null | head -n1)
[[ -n $report ]] || fail "the report job (afternotok) did not run"
grep -q "shard 3 of 4 did not finish.*shards/3/slurm-.*_3.log" "$report" || { cat "$report"; fail "the report does not name shard 3 and its log"; }
say "a failed shard is named with its log by chargenav and by the report job"
say "PASS"
