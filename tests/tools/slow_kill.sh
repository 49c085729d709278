#!/bin/bash
# kill -9 of every DAG step at 20 random moments (14 over its run, 6 in the window of its final
# write), on the demo body (1,581 spheres): see tests/tools/kill.sh for what each trial asserts.
# Label slow (about 3 minutes).
set -u
BIN=$(cd "$1" && pwd)
SRC=$(cd "$2" && pwd)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
. "$SRC/tests/tools/faults.bash"

DIR=$WORK/results
make_chain "$DIR" "$SRC/data/scenes/demo.json" 30 60 || fail "making the demo chain"
for step in pack bond simulate label-fragments fit-ellipsoid size-distribution; do
  kill_trials "$DIR" demo 30 60 "$step" 14 6
done
echo "slow_kill: $passed of $trials trials passed"
[ "$fails" = 0 ] && [ "$trials" -ge 120 ]
