# Shared by the fault tests (kill.sh, slow_kill.sh, full_disk.sh): sourced, not a test itself.
# make_chain DIR SCENE V A: the DAG's files for one case, laid out as Makefile.workflow lays them
# out (DIR/packing.h5, DIR/assembly.h5, DIR/vV_aA/{impact,fragments,sizes}.h5 and psd.json).
PY=/usr/bin/python3

make_chain() {
  local dir=$1 scene=$2 v=$3 a=$4 c="$1/v$3_a$4"
  mkdir -p "$c"
  "$BIN/pack" "$scene" -o "$dir/packing.h5" >/dev/null 2>&1 &&
    "$BIN/bond" "$scene" "$dir/packing.h5" -o "$dir/assembly.h5" >/dev/null &&
    "$BIN/simulate" "$scene" "$dir/assembly.h5" --velocity "$v" --angle "$a" --threads 1 -o "$c/impact.h5" >/dev/null 2>&1 &&
    "$BIN/label-fragments" "$c/impact.h5" -o "$c/fragments.h5" >/dev/null &&
    "$BIN/fit-ellipsoid" "$c/impact.h5" "$c/fragments.h5" -o "$c/sizes.h5" >/dev/null &&
    "$BIN/size-distribution" "$c/impact.h5" "$c/fragments.h5" "$c/sizes.h5" -o "$c/psd.json" >/dev/null
}

# step_command DIR SCENE V A STEP: the command line of one DAG step (as pipelines/pipeline.mk runs it).
step_command() {
  local dir=$1 scene=$2 c="$1/v$3_a$4"
  case $5 in
    pack) echo "$BIN/pack $scene -o $dir/packing.h5" ;;
    bond) echo "$BIN/bond $scene $dir/packing.h5 -o $dir/assembly.h5" ;;
    simulate) echo "$BIN/simulate $scene $dir/assembly.h5 --velocity $3 --angle $4 --threads 1 -o $c/impact.h5" ;;
    label-fragments) echo "$BIN/label-fragments $c/impact.h5 -o $c/fragments.h5" ;;
    fit-ellipsoid) echo "$BIN/fit-ellipsoid $c/impact.h5 $c/fragments.h5 -o $c/sizes.h5" ;;
    size-distribution) echo "$BIN/size-distribution $c/impact.h5 $c/fragments.h5 $c/sizes.h5 -o $c/psd.json" ;;
  esac
}

# step_output DIR V A STEP: the file the step writes.
step_output() {
  local c="$1/v$2_a$3"
  case $4 in
    pack) echo "$1/packing.h5" ;;
    bond) echo "$1/assembly.h5" ;;
    simulate) echo "$c/impact.h5" ;;
    label-fragments) echo "$c/fragments.h5" ;;
    fit-ellipsoid) echo "$c/sizes.h5" ;;
    size-distribution) echo "$c/psd.json" ;;
  esac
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
  local cmd out
  cmd=$(step_command "$dir" "data/scenes/$name.json" "$v" "$a" "$step")
  out=$(step_output "$dir" "$v" "$a" "$step")
  local timing total last
  rm -f "$out"
  timing=$(cd "$SRC" && time_run $cmd)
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
    (cd "$SRC" && exec $cmd >/dev/null 2>&1) &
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
