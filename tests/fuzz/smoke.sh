#!/bin/bash
# smoke.sh HARNESS SEEDS WORK [RUNS]: runs HARNESS (a libFuzzer binary) in-process on RUNS inputs
# (default 2000) mutated from SEEDS, with fixed seeds and one thread. Nothing in it depends on the
# clock (no -max_total_time, no fork mode, no corpus reload) and the harnesses' temporary names
# have a fixed length. Within one checkout the JSON readers' harnesses then fuzz the same inputs
# every time; the HDF5 ones need not (the companion files' names hold the source folder, and a slow
# input may or may not reach the 5-s hang limit), so the test fails only on a finding in dembreak.
# Finding new bugs is the campaign's job (scripts/fuzz-run).
#
# In-process libFuzzer stops at its first finding. HDF5 1.10 crashes, leaks or hangs on some
# corrupt metadata (tests/data/bad/libhdf5/README.md), so after a finding the run goes on from the
# corpus it has grown so far with the next seed (1, 2, …; at most 40 rounds) until RUNS inputs have
# run. Each finding is classified from its report in that round's log by the innermost frame that
# is not the sanitizer's or libFuzzer's: inside libhdf5 (for a hang: libhdf5 anywhere on the
# stack) it is reported, not failed; anywhere else (dembreak, the standard library, nlohmann_json)
# it fails the test. The last line gives the inputs run and the final coverage, which two runs of
# the same build repeat. CTest fuzz:<harness> (label fuzz).
set -u
H=$1
SEEDS=$2
WORK=$3
RUNS=${4:-2000}
rm -rf "$WORK"
mkdir -p "$WORK/corpus"
export HDF5_USE_FILE_LOCKING=FALSE OMP_NUM_THREADS=1 TMPDIR=/tmp
# A huge allocation asked for by corrupt metadata returns NULL, as malloc does outside ASan (HDF5
# then reports an error), instead of ending the round as an "allocation-size-too-big" report.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}allocator_may_return_null=1"

done_runs=0 round=0 features="" ours=0 hdf5=0
while [ "$done_runs" -lt "$RUNS" ] && [ "$round" -lt 40 ]; do
  round=$((round + 1))
  log=$WORK/fuzz.$round.log
  # -timeout: a valid input takes milliseconds; only a hang reaches 5 s.
  "$H" -seed=$round -runs=$((RUNS - done_runs)) -reload=0 -timeout=5 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$WORK/" "$WORK/corpus" "$SEEDS" >"$log" 2>&1
  n=$(grep -oE "stat::number_of_executed_units: *[0-9]+" "$log" | grep -oE "[0-9]+$" | tail -n 1)
  done_runs=$((done_runs + ${n:-1}))
  if grep -qE "^Done [0-9]+ runs" "$log"; then  # ran to the end
    features=$(grep -E "^#[0-9]+[[:space:]]+DONE" "$log" | tail -n 1 | grep -oE "cov: [0-9]+ ft: [0-9]+ corp: [0-9]+")
    break
  fi
  artifact=$(grep -oE "Test unit written to [^ ]+" "$log" | tail -n 1 | sed 's/Test unit written to //')
  if [ -z "$artifact" ]; then
    ours=$((ours + 1))
    echo "FINDING: round $round ended without a result or an artifact: $(grep -m1 -E 'ERROR|error' "$log")"
    break
  fi
  # The first frame that is libhdf5's or dembreak's decides (libc, the C++ runtime and the
  # sanitizer's interceptors, e.g. strdup, come before either and say nothing); a hang is
  # libhdf5's when libhdf5 is anywhere on its stack (the alarm stops the thread wherever it is).
  frames=$(grep -E "^    #[0-9]+ " "$log" | grep -vE "fuzzer::|libclang_rt|compiler-rt|LLVMFuzzerTestOneInput")
  frame=$(echo "$frames" | grep -m1 -E "libhdf5|dembreak|/tests/fuzz/|/lib/(core|io|cli|geometry|physics|pack|bond|sim|analysis|fit)/")
  case $(basename "$artifact") in
    timeout-*) if echo "$frames" | grep -q "libhdf5"; then frame=$(echo "$frames" | grep -m1 "libhdf5"); fi ;;
  esac
  if [ -n "$frame" ] && echo "$frame" | grep -q "libhdf5"; then
    hdf5=$((hdf5 + 1))
    echo "note: $(basename "$artifact"): inside libhdf5: $(echo "$frame" | grep -oE ' in [^ ]+' | head -n 1)"
  else
    ours=$((ours + 1))
    echo "FINDING: $(basename "$artifact"): $(grep -m1 -E 'ERROR|runtime error' "$log")"
    echo "  at ${frame:-(no frame outside the sanitizer)}"
  fi
done
cat "$WORK"/fuzz.*.log >"$WORK/fuzz.log"
echo "$(basename "$H"): $done_runs inputs (of $RUNS; $round rounds, seeds 1-$round), ${features:-no final coverage line}, $ours findings in dembreak, $hdf5 inside libhdf5"
[ "$ours" = 0 ] && [ "$done_runs" -gt 0 ]
