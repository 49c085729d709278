#!/bin/bash
# kill -9 of every DAG step at random moments, the fast subset (tests/tools/slow_kill.sh runs 20
# per step on the demo body): a killed tool leaves either no file under the final name, and
# `make -f Makefile.workflow` reruns the step, or a complete, valid file (h5py reads every
# dataset) that make takes as done (docs/workflow.md, "Interrupted runs").
set -u
source "$(dirname "$0")/faults.bash"

kill_every_step kill e2e 12 45 1 1
[ "$trials" -ge 12 ] || fail "$trials trials, fewer than 12"
[ "$failures" = 0 ]
