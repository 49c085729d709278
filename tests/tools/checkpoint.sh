#!/bin/bash
# simulate --checkpoint from the outside: a run killed (-9) after a checkpoint resumes from it and
# ends bit for bit where the uninterrupted run ends (every dataset; provenance attributes aside),
# with one thread or two; the finished run removes its checkpoint; a checkpoint of another run is
# refused with exit 2 and nothing written.
set -u
BIN=$1
SRC=$2
SCENE=$SRC/data/scenes/tiny.json
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
cd "$WORK" || exit 1
"$BIN/pack" "$SCENE" -o p.h5 >/dev/null && "$BIN/bond" "$SCENE" p.h5 -o a.h5 >/dev/null || { echo "FAIL: pack/bond"; exit 1; }
RUN=("$BIN/simulate" "$SCENE" a.h5 --velocity 20 --angle 60 --end-time 6e-4)
"${RUN[@]}" --threads 1 -o whole.h5 >/dev/null 2>&1 || fail "uninterrupted run"

for threads in 1 2; do
  rm -f part.h5 c.h5
  "${RUN[@]}" --threads 1 -o part.h5 --checkpoint c.h5 --checkpoint-interval 5e-5 >/dev/null 2>&1 &
  pid=$!
  for _ in $(seq 1 2000); do [ -e c.h5 ] && break; kill -0 $pid 2>/dev/null || break; sleep 0.01; done
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
  [ -e c.h5 ] || { fail "no checkpoint before the run ended (threads $threads)"; continue; }
  [ ! -e part.h5 ] || fail "killed run left part.h5"
  "${RUN[@]}" --threads "$threads" -o part.h5 --checkpoint c.h5 --checkpoint-interval 5e-5 >out 2>err ||
    fail "resumed run failed: $(cat err)"
  grep -q "resumed from a checkpoint at step [1-9]" err || fail "did not resume (threads $threads): $(cat err)"
  [ ! -e c.h5 ] || fail "finished run left its checkpoint"
  /usr/bin/python3 "$SRC/scripts/compare-results" whole.h5 part.h5 >cmp 2>&1 ||
    fail "resumed run differs from the uninterrupted one (threads $threads): $(cat cmp)"
done

# A checkpoint of another run (another velocity) is refused, and nothing is written.
rm -f part.h5 c.h5
"$BIN/simulate" "$SCENE" a.h5 --velocity 10 --angle 60 --end-time 6e-4 --threads 1 -o x.h5 --checkpoint c.h5 \
  --checkpoint-interval 5e-5 >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 2000); do [ -e c.h5 ] && break; kill -0 $pid 2>/dev/null || break; sleep 0.01; done
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
if [ -e c.h5 ]; then
  "${RUN[@]}" --threads 1 -o part.h5 --restart c.h5 >out 2>err
  rc=$?
  [ $rc = 2 ] || fail "another run's checkpoint: exit $rc, expected 2"
  grep -q "simulate: error: .*c.h5: attribute velocity" err || fail "message does not name the attribute: $(cat err)"
  [ ! -e part.h5 ] || fail "output written from another run's checkpoint"
  # Found rather than asked for (the workflow's --checkpoint): the run warns, starts at t = 0 and
  # ends as the uninterrupted one.
  "${RUN[@]}" --threads 1 -o part.h5 --checkpoint c.h5 --checkpoint-interval 5e-5 >out 2>err ||
    fail "a stale --checkpoint stopped the run: $(cat err)"
  grep -q "simulate: warning: started at t = 0: .*attribute velocity" err || fail "no warning for a stale checkpoint: $(cat err)"
  /usr/bin/python3 "$SRC/scripts/compare-results" whole.h5 part.h5 >cmp 2>&1 || fail "fresh run after a stale checkpoint differs"
  [ ! -e c.h5 ] || fail "the stale checkpoint was left behind"
else
  fail "no checkpoint of the other run"
fi
"${RUN[@]}" -o y.h5 --checkpoint-interval 0 >/dev/null 2>err
[ $? = 2 ] && grep -q -- "--checkpoint-interval: must be > 0" err || fail "--checkpoint-interval 0 accepted: $(cat err)"
"${RUN[@]}" -o y.h5 --restart missing.h5 >/dev/null 2>err
[ $? = 2 ] && grep -q -- "--restart: missing.h5: no such file" err || fail "--restart of a missing file: $(cat err)"

[ $fails = 0 ] && echo "checkpoint.sh: all passed" || { echo "checkpoint.sh: $fails failures"; exit 1; }
