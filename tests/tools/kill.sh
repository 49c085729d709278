#!/bin/bash
# kill -9 of every DAG step at random moments, the fast subset (tests/tools/slow_kill.sh runs 20
# per step on the demo body): a killed tool leaves either no file under the final name, and
# `make -f Makefile.workflow` reruns the step, or a complete, valid file (h5py reads every
# dataset) that make takes as done (docs/workflow.md, "Interrupted runs").
set -u
BIN=$(cd "$1" && pwd)
SRC=$(cd "$2" && pwd)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
. "$SRC/tests/tools/faults.bash"

DIR=$WORK/results
make_chain "$DIR" "$SRC/data/scenes/e2e.json" 12 45 || fail "making the e2e chain"
for step in pack bond simulate label-fragments fit-ellipsoid size-distribution; do
  kill_trials "$DIR" e2e 12 45 "$step" 1 1
done
echo "kill: $passed of $trials trials passed"
[ "$fails" = 0 ] && [ "$trials" -ge 12 ]
