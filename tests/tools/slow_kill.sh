#!/bin/bash
# kill -9 of every DAG step at 20 random moments (14 over its run, 6 in the window of its final
# write), on the demo body (1,581 spheres): see tests/tools/kill.sh for what each trial asserts.
# Label slow (about 3 minutes).
set -u
source "$(dirname "$0")/faults.bash"

kill_every_step slow_kill demo 30 60 14 6
[ "$trials" -ge 120 ] || fail "$trials trials, fewer than 120"
[ "$failures" = 0 ]
