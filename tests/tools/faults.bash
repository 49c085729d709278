# Shared by the fault tests (kill.sh, slow_kill.sh, full_disk.sh, outputs.sh): sourced, not a test
# itself. Sources lib.sh (BIN, SRC, PY, WORK, fail; the scripts run as `bash SCRIPT BIN_DIR SOURCE_DIR`).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# The DAG's steps in the order they run.
STEPS="pack bond simulate label-fragments fit-ellipsoid size-distribution"

# step DIR SCENE V A STEP: sets STEP_ARGS (an array), the arguments of one DAG step before its
# `-o`, and STEP_OUTPUT, the file it writes (as pipelines/pipeline.mk runs it and Makefile.workflow
# lays the files out: DIR/packing.h5, DIR/assembly.h5, DIR/vV_aA/{impact,fragments,sizes}.h5 and
# DIR/vV_aA/psd.json).
step() {
  local dir=$1 scene=$2 c="$1/v$3_a$4"
  case $5 in
    pack) STEP_OUTPUT=$dir/packing.h5 STEP_ARGS=("$scene") ;;
    bond) STEP_OUTPUT=$dir/assembly.h5 STEP_ARGS=("$scene" "$dir/packing.h5") ;;
    simulate) STEP_OUTPUT=$c/impact.h5 STEP_ARGS=("$scene" "$dir/assembly.h5" --velocity "$3" --angle "$4" --threads 1) ;;
    label-fragments) STEP_OUTPUT=$c/fragments.h5 STEP_ARGS=("$c/impact.h5") ;;
    fit-ellipsoid) STEP_OUTPUT=$c/sizes.h5 STEP_ARGS=("$c/impact.h5" "$c/fragments.h5") ;;
    size-distribution) STEP_OUTPUT=$c/psd.json STEP_ARGS=("$c/impact.h5" "$c/fragments.h5" "$c/sizes.h5") ;;
    *) echo "faults.bash: no step $5" >&2; return 1 ;;
  esac
}

# make_chain DIR SCENE V A: runs every step for one case, making the DAG's files under DIR; on a
# failure prints the step's stderr and returns 1.
make_chain() {
  local s
  mkdir -p "$1/v$3_a$4"
  for s in $STEPS; do
    step "$@" "$s"
    "$BIN/$s" "${STEP_ARGS[@]}" -o "$STEP_OUTPUT" >/dev/null 2>"$WORK/chain.log" ||
      { echo "make_chain: $s failed:"; tail -n 20 "$WORK/chain.log"; return 1; }
  done
}

# every_input: the inputs of every tool: the e2e scene's chain for 12 m/s, 45 deg (SCENE the scene,
# DIR=$WORK/in, C=$DIR/v12_a45 the case) and psd.json files for fit-master-curve ($WORK/psd/).
every_input() {
  SCENE=$SRC/data/scenes/e2e.json DIR=$WORK/in C=$WORK/in/v12_a45
  make_chain "$DIR" "$SCENE" 12 45 || fail "making the e2e chain"
  $PY "$SRC/tests/data/fit/make_psd.py" "$WORK/psd" >/dev/null || fail "making psd files"
}

# now_s: seconds since the epoch with nanoseconds.
now_s() { date +%s.%N; }

# time_run CMD...: runs a command to completion; prints "TOTAL LAST" in seconds, TOTAL the wall time
# and LAST when its last progress line (stderr) appeared (0 when it printed none).
time_run() {
  local start
  start=$(now_s)
  "$@" 2>&1 >/dev/null | while IFS= read -r -d $'\r' line || [ -n "$line" ]; do now_s; line=; done >"$WORK/progress_times"
  local end
  end=$(now_s)
  local last
  last=$(tail -n 1 "$WORK/progress_times" 2>/dev/null)
  $PY -c "import sys; s, e, l = map(float, sys.argv[1:]); print(e - s, max(0.0, l - s) if l > 0 else 0.0)" \
    "$start" "$end" "${last:-0}"
}

# make_says DIR SCENE_NAME TARGET: "done" when `make -f Makefile.workflow` takes TARGET as made,
# "rerun" when it would run its step again.
make_says() {
  if (cd "$SRC" && make -s -q -f Makefile.workflow BIN="$BIN" SCENE="$2" RESULTS="$1" THREADS=1 "$3" >/dev/null 2>&1); then
    echo done
  else
    echo rerun
  fi
}

# kill_trials DIR SCENE_NAME V A STEP UNIFORM END: kill -9 STEP at UNIFORM moments drawn uniformly
# over its measured run time and END moments in the window of its final write (after its last
# progress line, or the last tenth of the run and at least 30 ms before its end). After each kill
# the output is either absent (and make would rerun the step) or complete and valid (and make
# takes it as done). Then make reruns the step for real (THREADS=1: two OpenMP threads on a loaded
# 2-core machine can be 50 times slower). Adds to trials/passed.
trials=0 passed=0
kill_trials() {
  local dir=$1 name=$2 v=$3 a=$4 step=$5 uniform=$6 end=$7
  local scene="$SRC/data/scenes/$name.json"
  step "$dir" "data/scenes/$name.json" "$v" "$a" "$step"
  local cmd=("$BIN/$step" "${STEP_ARGS[@]}" -o "$STEP_OUTPUT") out=$STEP_OUTPUT
  local timing total last
  rm -f "$out"
  timing=$(cd "$SRC" && time_run "${cmd[@]}")
  read -r total last <<<"$timing"
  [ -s "$out" ] || { fail "$step: the timing run wrote no $out"; return; }
  local delays
  delays=$($PY -c "
import random, sys
total, last, u, e, seed = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
random.seed(seed)
lo = max(last, total - max(0.1 * total, 0.03), 0.0)
print(' '.join(f'{random.uniform(0, total):.4f}' for _ in range(u)), ' '.join(f'{random.uniform(lo, total):.4f}' for _ in range(e)))
" "$total" "$last" "$uniform" "$end" "${KILL_SEED:-$step}")
  local d pid state n_absent=0 n_complete=0
  for d in $delays; do
    trials=$((trials + 1))
    rm -f "$out" "$out".tmp.*
    (cd "$SRC" && exec "${cmd[@]}" >/dev/null 2>&1) &
    pid=$!
    sleep "$d"
    kill -9 "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    state=$(make_says "$dir" "$name" "$out")
    if [ -e "$out" ]; then
      n_complete=$((n_complete + 1))
      if ! $PY "$SRC/tests/tools/check_output.py" "$out"; then
        fail "$step killed at $d s: $out is incomplete"
      elif [ "$state" != done ]; then
        fail "$step killed at $d s: $out is complete but make would rerun it"
      else
        passed=$((passed + 1))
      fi
    elif [ "$state" != rerun ]; then
      fail "$step killed at $d s: no $out and make would not rerun the step"
    else
      n_absent=$((n_absent + 1))
      passed=$((passed + 1))
    fi
  done
  rm -f "$out".tmp.*  # a killed tool cannot remove its temporary file; make ignores it
  (cd "$SRC" && make -s -f Makefile.workflow BIN="$BIN" SCENE="$name" RESULTS="$dir" THREADS=1 "$out" >/dev/null 2>&1) ||
    fail "$step: make did not rerun the step"
  $PY "$SRC/tests/tools/check_output.py" "$out" || fail "$step: make's rerun left an invalid $out"
  [ "$(make_says "$dir" "$name" "$out")" = done ] || fail "$step: make still takes $out as not made"
  printf 'kill: %s runs %.3f s (last progress line at %.3f s): %d kills, %d before the rename, %d after\n' \
    "$step" "$total" "$last" $((n_absent + n_complete)) "$n_absent" "$n_complete"
}

# kill_every_step TEST SCENE_NAME V A UNIFORM END: makes the chain of data/scenes/SCENE_NAME.json
# for one case and runs kill_trials on each step; prints "TEST: P of N trials passed".
kill_every_step() {
  local dir=$WORK/results s
  make_chain "$dir" "$SRC/data/scenes/$2.json" "$3" "$4" || fail "making the $2 chain"
  for s in $STEPS; do
    kill_trials "$dir" "$2" "$3" "$4" "$s" "$5" "$6"
  done
  echo "$1: $passed of $trials trials passed"
}
