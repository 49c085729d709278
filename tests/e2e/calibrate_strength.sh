#!/bin/bash
# The strength calibration end to end on the tiny cylinder (docs/workflow.md "Calibration of the
# bond strengths"): `make calibrate-strength CAL_SIZE=tiny CAL_TARGET=ucs` with a target 1.5 × the
# UCS the scene's own strengths give (measured here first, so the test follows the bond model).
# Checks: the search converges within 2 %; search.json's strength of the last trial equals the UCS
# recomputed here from its test.h5 (F = max ½ (F_top + F_bottom), UCS = F / (π D² / 4); the same
# float64 arithmetic, so to 1e-9); the resolved scene in test.h5 has S_S = S_T and S_C = 5 S_T;
# every trial is in search.json and report.md; a rerun reuses every trial, and one whose run.json
# is gone (an interrupted trial) is run again and gives the same strength (runs are deterministic).
set -eu
source "$(dirname "$0")/../tools/lib.sh"  # BIN, SRC, PY, WORK (removed on exit)
cd "$SRC"
CAL=$WORK/cal
mkdir -p "$CAL/seed1"
"$BIN/pack" data/scenes/ucs-tiny.json --seed 1 -o "$CAL/seed1/packing.h5" >/dev/null
"$BIN/bond" data/scenes/ucs-tiny.json "$CAL/seed1/packing.h5" -o "$CAL/seed1/assembly.h5" >/dev/null
"$BIN/simulate" data/scenes/ucs-tiny.json "$CAL/seed1/assembly.h5" -o "$WORK/base.h5" --threads 1 2>/dev/null >/dev/null
"$BIN/measure-strength" "$WORK/base.h5" -o "$WORK/base.json" >/dev/null
TARGET=$($PY -c "import json, sys; print(f'{1.5 * json.load(open(sys.argv[1]))[\"strength\"] / 1e6:.4g}')" "$WORK/base.json")
echo "target: UCS $TARGET MPa (1.5 x the scene's)"

search() {
  make -s -f Makefile.workflow calibrate-strength BIN="$BIN" CAL="$CAL" CAL_SIZE=tiny CAL_TARGET=ucs \
    CAL_TARGET_MPA="$TARGET" CAL_SEEDS=1 >"$WORK/log" 2>&1 || { cat "$WORK/log"; echo "calibrate-strength failed"; exit 1; }
}
search
S=$CAL/search-ucs
test -s "$S/report.md" || { echo "no report.md"; exit 1; }
$PY - "$S" "$TARGET" <<'PYEOF'
import json, math, os, sys
import h5py, numpy as np
d, target = sys.argv[1], float(sys.argv[2]) * 1e6
s = json.load(open(os.path.join(d, "search.json")))
assert s["status"] == "converged", s["message"]
r = s["result"]
assert abs(r["mean"] / target - 1) <= 0.02, (r, target)
assert len(s["trials"]) >= 2 and s["trials"][-1]["k"] == r["k"], s["trials"]
assert [t["k"] for t in s["trials"]] == list(range(1, len(s["trials"]) + 1))
report = open(os.path.join(d, "report.md")).read()
for t in s["trials"]:
    assert f"| {t['k']} | {t['tensile_strength'] / 1e6:.4g} |" in report, t
    with h5py.File(os.path.join(d, f"trial_{t['k']}", "s1", "test.h5"), "r") as h:
        scene = json.loads(h.attrs["scene"])
        f = 0.5 * (h["/loading/force_top"][()] + h["/loading/force_bottom"][()])
        ucs = f.max() / (math.pi * scene["assembly"]["diameter"] ** 2 / 4)
    b = scene["bond"]
    assert b["tensile_strength"] == t["tensile_strength"] and b["shear_strength"] == t["tensile_strength"], b
    assert abs(b["compressive_strength"] / (5 * t["tensile_strength"]) - 1) < 1e-12, b
    assert abs(t["strength_per_seed"]["1"] / ucs - 1) < 1e-9, (t, ucs)
    assert abs(t["rel_error"] - (t["mean"] / target - 1)) < 1e-12
assert s["provenance"]["platen_speed"] == 0.025 and s["provenance"]["seeds"] == [1], s["provenance"]
print(f"converged in {len(s['trials'])} trials: S_T {r['tensile_strength'] / 1e6:.4g} MPa, UCS {r['mean'] / 1e6:.4g} MPa")
PYEOF
N=$($PY -c "import json, sys; print(len(json.load(open(sys.argv[1]))['trials']))" "$S/search.json")
cp "$S/search.json" "$WORK/first.json"
search
[ "$(grep -c 'reused' "$WORK/log")" -eq "$N" ] || { cat "$WORK/log"; echo "the rerun did not reuse all $N trials"; exit 1; }
rm "$S/trial_$N/s1/run.json"
search
[ "$(grep -c 'reused' "$WORK/log")" -eq $((N - 1)) ] || { cat "$WORK/log"; echo "the interrupted trial was not rerun alone"; exit 1; }
$PY - "$WORK/first.json" "$S/search.json" <<'PYEOF'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert [t["strength_per_seed"] for t in a["trials"]] == [t["strength_per_seed"] for t in b["trials"]], (a, b)
PYEOF
echo "calibrate_strength.sh: ok"
