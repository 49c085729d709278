#!/bin/bash
# The breakage calibration end to end on the tiny body (pipelines/calibrate_breakage.py): the
# bond tensile strength at which one impact has a target breakage ratio, here 0.7 × the ratio
# the scene's own strengths give at 10 m/s normal (measured first, so the test follows the model).
# Checks: it converges within its tolerance (3 %, relative on 1/B_r); the last trial's psd.json
# holds that breakage ratio; each trial's impact.h5 records S_S = S_T and S_C = S_T × the scene's
# S_C/S_T; stronger bonds broke less (B_r falls as S_T rises over the trials); a rerun reuses every
# trial (no simulate run: same search.json); bad input exits 2 and writes nothing.
set -eu
source "$(dirname "$0")/../tools/lib.sh"  # BIN, SRC, PY, WORK (removed on exit)
cd "$SRC"
SCENE=data/scenes/tiny.json
"$BIN/pack" $SCENE -o "$WORK/packing.h5" >/dev/null
"$BIN/bond" $SCENE "$WORK/packing.h5" -o "$WORK/assembly.h5" >/dev/null
B=$WORK/base
mkdir -p "$B"
"$BIN/simulate" $SCENE "$WORK/assembly.h5" --velocity 10 --angle 90 --threads 1 -o "$B/impact.h5" >/dev/null 2>&1
"$BIN/label-fragments" "$B/impact.h5" -o "$B/fragments.h5" >/dev/null
"$BIN/fit-ellipsoid" "$B/impact.h5" "$B/fragments.h5" -o "$B/sizes.h5" >/dev/null
"$BIN/size-distribution" "$B/impact.h5" "$B/fragments.h5" "$B/sizes.h5" -o "$B/psd.json" >/dev/null
TARGET=$($PY -c "import json, sys; print(f'{0.7 * json.load(open(sys.argv[1]))[\"breakage_ratio\"]:.4g}')" "$B/psd.json")
echo "target: breakage ratio $TARGET (0.7 x the scene's)"
OUT=$WORK/search
run() {
  $PY pipelines/calibrate_breakage.py --bin "$BIN" --scene $SCENE --assembly "$WORK/assembly.h5" --velocity 10 \
    --angle 90 --target "$TARGET" --out "$OUT" >"$WORK/log" 2>&1 || { cat "$WORK/log"; echo "FAIL: the search"; exit 1; }
}
run
$PY - "$OUT" "$TARGET" "$SCENE" <<'PYEOF'
import json, os, sys
import h5py
d, target, scene_file = sys.argv[1], float(sys.argv[2]), sys.argv[3]
s = json.load(open(os.path.join(d, "search.json")))
assert s["converged"], s["message"]
r = s["result"]
assert abs(target / r["breakage_ratio"] - 1) <= 0.03, (r, target)
ratio = json.load(open(scene_file))["bond"]["compressive_strength"] / json.load(open(scene_file))["bond"]["tensile_strength"]
trials = s["trials"]
assert len(trials) >= 2
for t in trials:
    tr = os.path.join(d, f"trial_{t['k']}")
    assert json.load(open(os.path.join(tr, "psd.json")))["breakage_ratio"] == t["breakage_ratio"], t
    with h5py.File(os.path.join(tr, "impact.h5"), "r") as h:
        b = json.loads(h.attrs["scene"])["bond"]
    assert b["tensile_strength"] == t["tensile_strength"] == b["shear_strength"], b
    assert abs(b["compressive_strength"] / (ratio * t["tensile_strength"]) - 1) < 1e-12, b
by_strength = sorted(trials, key=lambda t: t["tensile_strength"])
assert all(a["breakage_ratio"] >= b["breakage_ratio"] for a, b in zip(by_strength, by_strength[1:])), by_strength
print(f"converged in {len(trials)} trials: S_T {r['tensile_strength'] / 1e6:.4g} MPa, B_r {r['breakage_ratio']:.4g}")
PYEOF
cp "$OUT/search.json" "$WORK/first.json"
run
grep -q "reused" "$WORK/log" || { echo "FAIL: the rerun reused no trial"; cat "$WORK/log"; exit 1; }
! grep -q "CPU-s" "$WORK/log" || { echo "FAIL: the rerun ran a trial again"; cat "$WORK/log"; exit 1; }
$PY -c "import json, sys; a, b = (json.load(open(p)) for p in sys.argv[1:]); assert a['trials'] == b['trials']" \
  "$WORK/first.json" "$OUT/search.json" || { echo "FAIL: the rerun changed the trials"; exit 1; }
# Bad input: exit 2, the option and value named, nothing written.
set +e
$PY pipelines/calibrate_breakage.py --bin "$BIN" --scene $SCENE --assembly "$WORK/assembly.h5" --velocity 10 \
  --angle 90 --target 1.5 --out "$WORK/bad" 2>"$WORK/err"
rc=$?
set -e
[ "$rc" = 2 ] || { echo "FAIL: --target 1.5 exit $rc"; exit 1; }
grep -q -- "--target: must be a breakage ratio in (0, 1), got 1.5" "$WORK/err" || { cat "$WORK/err"; exit 1; }
[ ! -e "$WORK/bad" ] || { echo "FAIL: bad input wrote $WORK/bad"; exit 1; }
echo "calibrate_breakage: passed"
