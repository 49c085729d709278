#!/bin/bash
# The tiny convergence study (docs/speed-accuracy.md): `make convergence CONVERGENCE=tiny` on the tiny scene runs
# ξ 0.1 and 0.3 and one run past the stability limit, which must fail with exit 1 (recorded as
# abort.json), and tabulates them; a second make does nothing.
set -eu
BIN=$1
SRC=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$SRC"
make -s -f Makefile.workflow convergence SCENE=tiny CONVERGENCE=tiny BIN="$BIN" RESULTS="$WORK/tiny" >"$WORK/log" 2>&1 ||
  { cat "$WORK/log"; exit 1; }
T="$WORK/tiny/convergence/tiny"
test -s "$T/table.md" || { echo "no table.md"; exit 1; }
test -s "$T/table.csv" || { echo "no table.csv"; exit 1; }
ls "$T"/xi*/v*/abort.json >/dev/null 2>&1 || { echo "no abort.json for the run past the limit"; exit 1; }
/usr/bin/python3 - "$T/table.csv" <<'PYEOF'
import csv, sys, math
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) >= 2, rows
for r in rows:
    for k, v in r.items():
        if k and "damage" in k and v not in ("", "abort", "aborted"):
            x = float(v)
            assert 0 <= x <= 1, (k, v)
PYEOF
make -q -f Makefile.workflow dag-convergence SCENE=tiny CONVERGENCE=tiny BIN="$BIN" RESULTS="$WORK/tiny" ||
  { echo "a second make would rerun something"; exit 1; }
echo "convergence.sh: ok"
