#!/bin/bash
# The sweep on a real single-node SLURM cluster (docs/cluster.md), against a local run.
# Starts munged, slurmctld and slurmd from Debian's slurm-wlm and munge with a configuration
# written here (a temporary folder, localhost only, free ports), then runs the tiny scene's sweep
# at 10, 20 and 40 m/s with two seeds (7, the scene's own, and 8: 2 bodies × 6 cases) three ways:
#   local:  make -f Makefile.workflow -j2
#   array:  make -f Makefile.workflow slurm SLURM_WAIT=1 (job arrays + afterok analysis job)
#   srun:   make -f Makefile.workflow -j2 LAUNCH="srun -n1 -c1 --quiet"
# and requires the three results/ trees to be identical apart from provenance
# (compare_results.py: every HDF5 dataset bitwise, attributes, JSON, figure data, report tables).
# Then the failure path: one run's simulate is killed inside its array task; the analysis job must
# be cancelled, nothing of that run may be left that make takes as done, and resubmitting must
# submit exactly that one run and reproduce the local results. Needs root (slurmd), slurm-wlm and
# munge (scripts/install-deps). Usage: bash tests/e2e/slurm/cluster.sh BIN_DIR SOURCE_DIR
set -u
export LC_ALL=C
BIN=$(cd "$1" && pwd)
SRC=$(cd "$2" && pwd)
PY=/usr/bin/python3
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
for p in munged mungekey slurmctld slurmd sbatch srun scontrol; do
  command -v "$p" >/dev/null || { echo "FAIL: $p not installed (scripts/install-deps installs slurm-wlm and munge)"; exit 1; }
done
[ "$(id -u)" = 0 ] || { echo "FAIL: the SLURM test starts slurmd, which needs root"; exit 1; }

start=$(date +%s)
WORK=$(mktemp -d /tmp/dembreak-slurm.XXXXXX)
chmod 711 "$WORK"
C=$WORK/cluster
mkdir -p "$C/munge" "$C/state" "$C/spool"
chmod 711 "$C/munge"  # munged: the socket folder must be searchable by all
stop_cluster() {
  for pid in "$C/slurmd.pid" "$C/slurmctld.pid" "$C/munge/munged.pid"; do
    [ -f "$pid" ] && kill "$(cat "$pid")" 2>/dev/null
  done
  sleep 1
  rm -rf "$WORK"
}
trap stop_cluster EXIT

mungekey --create --keyfile="$C/munge/munge.key" || { echo "FAIL: mungekey"; exit 1; }
chmod 400 "$C/munge/munge.key"
munged --key-file="$C/munge/munge.key" --socket="$C/munge/munge.socket" --log-file="$C/munge/munged.log" \
  --pid-file="$C/munge/munged.pid" --seed-file="$C/munge/munged.seed" || { echo "FAIL: munged did not start"; exit 1; }
host=$(hostname -s)
mem=$(awk '/MemTotal/ { print int($2 / 1024 * 0.8) }' /proc/meminfo)
read -r port_ctld port_d < <($PY -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
cat >"$C/slurm.conf" <<EOF
ClusterName=dembreak-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port_ctld
SlurmdPort=$port_d
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$C/munge/munge.socket
StateSaveLocation=$C/state
SlurmdSpoolDir=$C/spool
SlurmctldPidFile=$C/slurmctld.pid
SlurmdPidFile=$C/slurmd.pid
SlurmctldLogFile=$C/slurmctld.log
SlurmdLogFile=$C/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
ReturnToService=2
MinJobAge=3600
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$mem State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$C/slurm.conf
slurmctld -f "$SLURM_CONF" || { echo "FAIL: slurmctld did not start"; cat "$C/slurmctld.log"; exit 1; }
slurmd -f "$SLURM_CONF" -N "$host" || { echo "FAIL: slurmd did not start"; cat "$C/slurmd.log"; exit 1; }
for _ in $(seq 60); do
  sinfo -h -o %t 2>/dev/null | grep -qx idle && break
  sleep 1
done
sinfo -h -o %t | grep -qx idle || { echo "FAIL: the node never became idle"; sinfo; tail "$C/slurmctld.log"; exit 1; }
echo "slurm: cluster up in $(($(date +%s) - start)) s ($host, $(nproc) CPUs, ${mem} MB)"

# The tiny scene at 10, 20 and 40 m/s: at its own 20–60 m/s every normal impact turns to debris
# (B_r exactly 1), which leaves Eq. 26's f_Mat and W_min undetermined and the fit unconverged.
$PY -c "import json, sys; s = json.load(open(sys.argv[1])); s['impact']['velocities'] = [10, 20, 40]
json.dump(s, open(sys.argv[2], 'w'), indent=1)" "$SRC/data/scenes/tiny.json" "$WORK/tiny.json"
dag() { make --no-print-directory -C "$SRC" -f Makefile.workflow SCENE=tiny SCENE_FILE="$WORK/tiny.json" BIN="$BIN" \
  SEEDS="7 8" "$@"; }

# 1. The reference: a local run.
t=$(date +%s)
dag -j2 RESULTS="$WORK/local" >"$WORK/local.log" 2>&1 || { fail "local run failed"; tail -20 "$WORK/local.log"; exit 1; }
echo "slurm: local run $(($(date +%s) - t)) s"

# 2. The job arrays: bodies, cases, analysis afterok.
t=$(date +%s)
dag slurm SLURM_WAIT=1 RESULTS="$WORK/array" >"$WORK/array.log" 2>&1 || { fail "make slurm failed:"; tail -20 "$WORK/array.log"; }
echo "slurm: job-array run $(($(date +%s) - t)) s"
grep -q "2 bodies (2 to make), 12 runs (12 to make)" "$WORK/array.log" || fail "make slurm did not submit 2 bodies and 12 runs: $(grep '^slurm:' "$WORK/array.log" | head -1)"
grep -q -- "--array=0-11" "$WORK/array.log" || fail "the 12 runs were not one job array"
grep -q -- "--dependency=afterok:" "$WORK/array.log" || fail "no afterok dependency"
ls "$WORK/array/slurm/"cases-*_11.out >/dev/null 2>&1 || fail "no log of array task 11"
$PY "$SRC/tests/e2e/slurm/compare_results.py" "$WORK/local" "$WORK/array" >"$WORK/cmp-array.log" ||
  { fail "job-array results differ from the local run:"; tail -20 "$WORK/cmp-array.log"; }
dag -q RESULTS="$WORK/array" || fail "after the job arrays, make -q would still run something"

# 3. LAUNCH=srun: every tool step is its own SLURM job step.
t=$(date +%s)
dag -j2 RESULTS="$WORK/srun" LAUNCH="srun -n1 -c1 --quiet" </dev/null >"$WORK/srun.log" 2>&1 ||
  { fail "make LAUNCH=srun failed:"; tail -20 "$WORK/srun.log"; }
echo "slurm: LAUNCH=srun run $(($(date +%s) - t)) s"
[ "$(grep -c '^+ srun -n1 -c1 --quiet .*/simulate ' "$WORK/srun.log")" = 12 ] || fail "LAUNCH=srun did not run 12 simulate steps through srun"
$PY "$SRC/tests/e2e/slurm/compare_results.py" "$WORK/local" "$WORK/srun" >"$WORK/cmp-srun.log" ||
  { fail "LAUNCH=srun results differ from the local run:"; tail -20 "$WORK/cmp-srun.log"; }

# 4. A task that dies: simulate of one run is killed inside its array task (a launcher, handed to
# the task's make, that gives it an end time it cannot reach and sends SIGKILL after 0.5 s). The analysis job must be cancelled, the run must leave no
# file make takes as done, and resubmitting submits only that run.
victim=seed8/v40_a45
rm -f "$WORK/array/$victim/"*
cat >"$WORK/die.sh" <<'EOF'
#!/bin/bash
case $(basename "$1") in simulate) timeout -s KILL 0.5 "$@" --end-time 1; exit $? ;; *) exec "$@" ;; esac
EOF
chmod +x "$WORK/die.sh"
(cd "$SRC" && $PY pipelines/slurm.py --wait -- SCENE=tiny SCENE_FILE="$WORK/tiny.json" RESULTS="$WORK/array" BIN="$BIN" \
  "SEEDS=7 8" THREADS=1 LAUNCH="$WORK/die.sh") >"$WORK/die.log" 2>&1 && fail "a killed task did not fail the submission"
grep -q "2 bodies (0 to make), 12 runs (1 to make)" "$WORK/die.log" || fail "after deleting one run, not exactly 1 run submitted: $(grep '^slurm:' "$WORK/die.log" | head -1)"
grep -q "slurm.py: error: jobs did not complete" "$WORK/die.log" || fail "no clear message for the failed job: $(tail -2 "$WORK/die.log")"
grep -q "CANCELLED" "$WORK/die.log" || fail "the analysis job was not cancelled after the failed task"
# Nothing make would take as done: at most the killed simulate's checkpoint (of another end time,
# so the resubmitted task sets it aside with a warning and starts at t = 0).
left=$(ls -A "$WORK/array/$victim" 2>/dev/null | grep -vx "impact.checkpoint.h5")
[ -z "$left" ] || fail "the killed run left files: $left"
[ -z "$(find "$WORK/array" -name '*.tmp.*')" ] || fail "temporary files left: $(find "$WORK/array" -name '*.tmp.*')"
dag -q RESULTS="$WORK/array" && fail "make -q says up to date with a run missing"
dag slurm SLURM_WAIT=1 RESULTS="$WORK/array" >"$WORK/resubmit.log" 2>&1 || { fail "resubmission failed:"; tail -20 "$WORK/resubmit.log"; }
grep -q "12 runs (1 to make)" "$WORK/resubmit.log" || fail "resubmission did not submit exactly the missing run"
$PY "$SRC/tests/e2e/slurm/compare_results.py" "$WORK/local" "$WORK/array" >"$WORK/cmp-resubmit.log" ||
  { fail "resubmitted results differ from the local run:"; tail -20 "$WORK/cmp-resubmit.log"; }

# 5. A LAUNCH that fails: a clear message, and no target.
rm -f "$WORK/srun/seed8/v20_a90/"*
dag RESULTS="$WORK/srun" LAUNCH="srun --partition=no-such-partition -n1" >"$WORK/badlaunch.log" 2>&1 &&
  fail "make with a failing LAUNCH succeeded"
grep -q "not made" "$WORK/badlaunch.log" || fail "no clear message for the failing LAUNCH: $(tail -3 "$WORK/badlaunch.log")"
[ ! -e "$WORK/srun/seed8/v20_a90/impact.h5" ] || fail "a failing LAUNCH left impact.h5"

echo "slurm: $fails failures, $(($(date +%s) - start)) s"
[ "$fails" = 0 ]
