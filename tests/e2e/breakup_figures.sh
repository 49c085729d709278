#!/bin/bash
# The break-up figures (paper Figs 6–11: pipelines/fig06_bond_breakage.gp, fig08_velocity_stress.gp)
# made by the DAG on data/scenes/e2e.json for exactly the impact cases they read, checked against
# numbers recomputed here from impact.h5 with h5py: the broken-bond percentage of each row's last
# panel (t = end time) is 100 (1 − mean /bonds/intact); fig08's intact/broken bond counts are those
# of the mid-plane slice (|y − mean y(t=0)| < mean radius); the PNGs and SVGs are valid; a middle
# speed's impact.h5 does not remake them, the fastest one does; a missing dataset is an input
# error (exit 2) naming the file and the dataset. Usage: bash tests/e2e/breakup_figures.sh BIN_DIR SOURCE_DIR
set -u
export LC_ALL=C
source "$(dirname "$0")/../tools/lib.sh"
R=$WORK/results
F=$R/figures
cp "$SRC/data/scenes/e2e.json" "$WORK/e2e.json"
dag() {
  make --no-print-directory -C "$SRC" -f Makefile.workflow SCENE=e2e SCENE_FILE="$WORK/e2e.json" BIN="$BIN" \
    RESULTS="$R" THREADS=1 "$@"
}
slow=$($PY "$SRC/pipelines/sweep.py" "$WORK/e2e.json" --steepest --extreme-speeds)
fast=$($PY "$SRC/pipelines/sweep.py" "$WORK/e2e.json" --fastest)
[ "$slow" = "v3_a90 v12_a90" ] && [ "$fast" = "v12_a90 v12_a45" ] || fail "sweep.py: extreme normal cases '$slow', fastest '$fast'"

dag "$F/fig06_bond_breakage.png" "$F/fig08_velocity_stress.png" >"$WORK/run.log" 2>&1 ||
  { fail "making the break-up figures failed:"; tail -20 "$WORK/run.log"; finish breakup_figures; }
sims=$(grep -o 'bin/simulate .* -o [^ ]*' "$WORK/run.log" | awk '{ print $NF }' | xargs -n1 dirname | xargs -n1 basename | sort | tr '\n' ' ')
[ "$sims" = "v12_a45 v12_a90 v3_a90 " ] || fail "the figures ran simulate for '$sims', expected v12_a45 v12_a90 v3_a90"
for f in fig06_bond_breakage fig08_velocity_stress; do
  [ "$(head -c 8 "$F/$f.png" | od -An -tx1 | tr -d ' ')" = 89504e470d0a1a0a ] || fail "$f.png: missing or not a PNG"
  grep -q "<svg" "$F/$f.svg" 2>/dev/null || fail "$f.svg: missing or not SVG"
done

$PY - "$F/data" "$R" <<'PYEOF' || fail "figure numbers disagree with impact.h5"
import re, sys
import h5py, numpy as np
data, results = sys.argv[1], sys.argv[2]
def variables(name):
    return dict(re.findall(r'^(\w+) = "?([^"\n]*)"?$', open(f"{data}/{name}.vars.gp").read(), re.M))
bad = 0
v6 = variables("fig06_bond_breakage")
percents = [float(x) for x in v6["broken_percent"].split()]
panels = int(v6["panels"])
for row, case in enumerate(["v3_a90", "v12_a90"]):
    with h5py.File(f"{results}/{case}/impact.h5", "r") as f:
        want = 100 * (1 - np.mean(f["bonds/intact"][()]))
        bt = f["bonds/break_time"][()]
        half = 100 * np.count_nonzero(bt <= f.attrs["end_time"] / 2) / bt.size
    got = percents[(row + 1) * panels - 1]
    if abs(got - want) > 1e-9 * max(want, 1):
        print(f"FAIL: fig06 {case}: last panel broken {got} %, 1 - mean(intact) = {want} %"); bad += 1
    if abs(percents[row * panels + panels // 2 - 1] - half) > 1e-9 * max(half, 1):
        print(f"FAIL: fig06 {case}: panel at end/2 broken {percents[row * panels + panels // 2 - 1]} %, recomputed {half} %"); bad += 1
    if want <= 0:
        print(f"FAIL: fig06 {case}: nothing broken, the test would not test anything"); bad += 1
v8 = variables("fig08_velocity_stress")
for row, case in enumerate(["v12_a90", "v12_a45"]):
    with h5py.File(f"{results}/{case}/impact.h5", "r") as f:
        y, r = f["initial/position"][:, 1], f["particles/radius"][()]
        pairs, intact = f["bonds/particles"][()], f["bonds/intact"][()]
    inside = np.abs(y - y.mean()) < r.mean()
    both = inside[pairs[:, 0]] & inside[pairs[:, 1]]
    want = (int(np.sum(both & (intact == 1))), int(np.sum(both & (intact == 0))))
    got = (int(v8["n_intact"].split()[row]), int(v8["n_broken"].split()[row]))
    if got != want:
        print(f"FAIL: fig08 {case}: slice bonds intact/broken {got}, recomputed {want}"); bad += 1
sys.exit(1 if bad else 0)
PYEOF

# Prerequisites: a middle speed's normal impact is no input of either figure, the fastest normal one
# of both.
sleep 0.01
dag -q "$F/fig06_bond_breakage.png" "$F/fig08_velocity_stress.png" || fail "make -q: the figures not up to date after making them"
mkdir -p "$R/v6_a90" && cp "$R/v3_a90/impact.h5" "$R/v6_a90/impact.h5"
dag -q "$F/fig06_bond_breakage.png" "$F/fig08_velocity_stress.png" || fail "a new v6_a90/impact.h5 makes the figures out of date"
touch "$R/v12_a90/impact.h5"
for f in fig06_bond_breakage fig08_velocity_stress; do
  dag -q "$F/$f.png" && fail "touching v12_a90/impact.h5 leaves $f up to date"
done

# Bad input: an impact.h5 without /bonds/break_time.
$PY -c 'import h5py, shutil, sys; shutil.copy(sys.argv[1], sys.argv[2]); f = h5py.File(sys.argv[2], "r+"); del f["bonds/break_time"]' \
  "$R/v3_a90/impact.h5" "$WORK/no-break-time.h5"
(cd "$SRC/pipelines" && $PY figures.py fig06_bond_breakage "$WORK/bad" "$WORK/no-break-time.h5" "$R/v12_a90/impact.h5") \
  >"$WORK/bad.out" 2>"$WORK/bad.err"
rc=$?
[ "$rc" = 2 ] || fail "figures.py on an impact.h5 without /bonds/break_time: exit $rc, expected 2"
grep -qF "figures.py: error: $WORK/no-break-time.h5: /bonds/break_time: missing" "$WORK/bad.err" ||
  fail "no clear message for a missing /bonds/break_time: $(cat "$WORK/bad.err")"
[ ! -e "$WORK/bad/fig06_bond_breakage.png" ] || fail "a bad input left a figure"

finish breakup_figures
