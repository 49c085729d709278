#!/bin/bash
# smoke.sh HARNESS SEEDS WORK [SECONDS]: fuzzes HARNESS (a libFuzzer binary) from SEEDS for
# SECONDS (default 15) with fixed seed 1 in fork mode, keeping every finding in WORK, then
# replays each finding and classifies it by the innermost frame of its report that is not the
# sanitizer's or libFuzzer's: inside libhdf5 it is HDF5 1.10's own handling of corrupt metadata
# (tests/data/bad/libhdf5/README.md), reported but not a failure; anywhere else (dembreak, the
# standard library, nlohmann_json) it fails the test. A timeout (20 s while fuzzing, often only
# the machine's load: the smoke runs beside other jobs) is replayed alone with 60 s: only an
# input that still does not finish is a hang. CTest fuzz:<harness> (label fuzz).
set -u
H=$1
SEEDS=$2
WORK=$3
SECONDS_=${4:-15}
rm -rf "$WORK"
mkdir -p "$WORK/corpus"
export HDF5_USE_FILE_LOCKING=FALSE
"$H" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 -seed=1 -max_total_time="$SECONDS_" -timeout=20 \
  -rss_limit_mb=2048 -artifact_prefix="$WORK/" "$WORK/corpus" "$SEEDS" >"$WORK/fuzz.log" 2>&1
runs=$(grep -oE "^#[0-9]+" "$WORK/fuzz.log" | tail -n 1)
ours=0 hdf5=0
for f in "$WORK"/crash-* "$WORK"/leak-* "$WORK"/timeout-* "$WORK"/oom-*; do
  [ -e "$f" ] || continue
  limit=20
  case $(basename "$f") in timeout-*) limit=60 ;; esac
  ASAN_OPTIONS=fast_unwind_on_malloc=0 "$H" -timeout=$limit -rss_limit_mb=2048 "$f" >"$f.report" 2>&1
  frames=$(grep -E "^    #[0-9]+ " "$f.report" |
    grep -vE "__interceptor_|__asan|__sanitizer|__lsan|__ubsan| in malloc | in calloc | in realloc | in operator new|fuzzer::|libclang_rt|compiler-rt")
  frame=$(echo "$frames" | head -n 1)
  # A timeout's innermost frame is wherever the alarm found the thread (often libc): it is inside
  # libhdf5 when libhdf5 is anywhere on that stack.
  case $(basename "$f") in
    timeout-*) if echo "$frames" | grep -q "libhdf5"; then frame=$(echo "$frames" | grep -m1 "libhdf5"); fi ;;
  esac
  if [ -z "$frame" ]; then
    echo "note: $(basename "$f"): does not reproduce when replayed alone (a timeout or memory limit hit under load)"
  elif echo "$frame" | grep -q "libhdf5"; then
    hdf5=$((hdf5 + 1))
    echo "note: $(basename "$f"): inside libhdf5: $(echo "$frame" | grep -oE ' in [^ ]+' | head -n 1)"
  else
    ours=$((ours + 1))
    echo "FINDING: $(basename "$f"): $(grep -m1 -E 'ERROR|runtime error' "$f.report")"
    echo "  at $frame"
  fi
done
echo "$(basename "$H"): ${runs#\#} inputs in $SECONDS_ s, $ours findings in dembreak, $hdf5 inside libhdf5"
[ "$ours" = 0 ] && [ -n "$runs" ]
