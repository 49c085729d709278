#!/bin/bash
# label-fragments, fit-ellipsoid, size-distribution from the outside (STYLE 8): a hand-built
# impact.h5 with known answers (tests/data/analysis/make_impact.py), the ParaView output read back
# with VTK, and every bad input the readers reject (exit 2, the message, no output left behind).
set -u
BIN=$1
SRC=$2
PY=/usr/bin/python3
GEN="$PY $SRC/tests/data/analysis/make_impact.py"
source "$(dirname "$0")/lib.sh"
W=$WORK

for tool in label-fragments fit-ellipsoid size-distribution; do
  "$BIN/$tool" --help >"$W/help" 2>&1 || fail "$tool --help exit $?"
  grep -q "Usage" "$W/help" || fail "$tool --help prints no Usage"
  grep -q "Exit codes" "$W/help" || fail "$tool --help lists no exit codes"
done

# --- the good case: known answers (see make_impact.py) ---
$GEN "$W/impact.h5" good
"$BIN/label-fragments" "$W/impact.h5" -o "$W/fragments.h5" >"$W/out1" || fail "label-fragments exit $?"
grep -q "8 fragments of 12 particles (5 of 11 bonds intact), largest mass fraction 0.333, 6 singletons" "$W/out1" ||
  fail "label-fragments summary: $(cat "$W/out1")"
"$BIN/fit-ellipsoid" "$W/impact.h5" "$W/fragments.h5" -o "$W/sizes.h5" >"$W/out2" || fail "fit-ellipsoid exit $?"
# l0 = 2√6 r √(0.5·1.81) = 4.66e-3 m
grep -q "8 fragments, method moments, alpha 0.9, l0 0.00466 m" "$W/out2" || fail "fit-ellipsoid summary: $(cat "$W/out2")"
"$BIN/size-distribution" "$W/impact.h5" "$W/fragments.h5" "$W/sizes.h5" -o "$W/psd.json" >"$W/out3" ||
  fail "size-distribution exit $?"
grep -q "breakage ratio 0.667 (debris cut 0.5), damage ratio 0.545, 8 fragments" "$W/out3" ||
  fail "size-distribution summary: $(cat "$W/out3")"
$PY - "$W/psd.json" <<'PYEOF' || fail "psd.json values"
import json, math, sys
j = json.load(open(sys.argv[1]))
assert j["velocity"] == 40.0 and j["angle_deg"] == 60.0 and j["time"] == 0.002, j
assert j["particle_size"] == 0.04 and j["impact_number"] == 2
assert j["bonds"] == {"initial": 11, "broken": 6, "tension": 3, "compression": 1, "shear": 2}, j["bonds"]
assert abs(j["damage_ratio"] - 6 / 11) < 1e-15
assert abs(j["breakage_ratio"] - 8 / 12) < 1e-15
assert abs(j["l0"] - 2 * math.sqrt(6) * 1e-3 * math.sqrt(0.905)) < 1e-15
assert [round(p["size_ratio"], 12) for p in j["distribution"]] == [round(1 / math.sqrt(6), 12), 1.0]
assert j["provenance"]["tool"] == "size-distribution" and j["provenance"]["velocity"] == 40.0
PYEOF
# The surface method: every fragment below 10 particles falls back, and says so.
"$BIN/fit-ellipsoid" "$W/impact.h5" "$W/fragments.h5" -o "$W/sizes_s.h5" --method surface >"$W/out4" || fail "surface exit $?"
grep -q "0 surface fits; moments for 8 below 10 particles" "$W/out4" || fail "surface summary: $(cat "$W/out4")"
$PY -c "import h5py,sys; f=h5py.File(sys.argv[1]); assert list(f['/sizes/method'][:])==[0]*8 and list(f['/sizes/fallback'][:])==[1]*8" \
  "$W/sizes_s.h5" || fail "surface fallback datasets"

# The ParaView file, read back with VTK: 12 particles (vertex cells) + 11 bond lines.
$PY "$SRC/tests/data/analysis/read_vtu.py" "$W/fragments.vtu" >"$W/vtu" || fail "vtk cannot read fragments.vtu"
grep -qx "points 12" "$W/vtu" || fail "vtu points"
grep -qx "cells 23" "$W/vtu" || fail "vtu cells"
grep -qx "lines 11" "$W/vtu" || fail "vtu lines"
grep -qx "line0 0,1" "$W/vtu" || fail "vtu first bond"
grep -qx "fragment 0,0,0,0,1,1,2,3,4,5,6,7" "$W/vtu" || fail "vtu fragment ids"
grep -qx "damage_ratio 0,0.333333,0,0.333333,0.5,0.5,1,1,1,1,1,1" "$W/vtu" || fail "vtu damage ratio"
grep -qx "failure_mode nan,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan,0,0,0,0,0,1,3,3,2,1,1" "$W/vtu" ||
  fail "vtu failure modes"
grep -q "^velocity 0,0,-0,1,0,-2," "$W/vtu" || fail "vtu velocity"
grep -q 'file="fragments.vtu"' "$W/fragments.pvd" || fail "pvd does not name fragments.vtu"

# --- bad input: exit 2, naming file, dataset and value; no output left ---
for v in nan-mass no-bond-state no-failure-mode bad-index no-radius other-mass; do $GEN "$W/$v.h5" $v; done
expect 2 "nan-mass.h5: dataset /particles/mass: entry 7: must be finite and > 0, got nan" "$BIN/label-fragments" "$W/nan-mass.h5" -o "$W/o.h5"
expect 2 "no-bond-state.h5: dataset /bonds/intact: missing" "$BIN/label-fragments" "$W/no-bond-state.h5" -o "$W/o.h5"
expect 2 "bad-index.h5: dataset /bonds/particles: bond 1: must be a particle index in [0, 12), got 12" "$BIN/label-fragments" "$W/bad-index.h5" -o "$W/o.h5"
expect 2 "no-radius.h5: dataset /particles/radius: missing" "$BIN/label-fragments" "$W/no-radius.h5" -o "$W/o.h5"
expect 2 "missing.h5: no such file" "$BIN/label-fragments" "$W/missing.h5" -o "$W/o.h5"
# Fragments of a different impact file: same counts, one mass differs → the digest tells.
expect 2 "fragments.h5: attribute impact_digest: comes from a different impact file" "$BIN/fit-ellipsoid" "$W/other-mass.h5" "$W/fragments.h5" -o "$W/o.h5"
expect 2 "attribute impact_digest: comes from a different impact file" "$BIN/size-distribution" "$W/other-mass.h5" "$W/fragments.h5" "$W/sizes.h5" -o "$W/o.json"
# Fragments of an impact with a different particle count.
cp "$W/fragments.h5" "$W/fragments11.h5"
$PY -c "import h5py,sys
with h5py.File(sys.argv[1],'a') as f:
    x=f['/particles/fragment'][:]; del f['/particles/fragment']; f['/particles/fragment']=x[:11]" "$W/fragments11.h5"
expect 2 "fragments11.h5: dataset /particles/fragment: has 11 entries but $W/impact.h5 has 12 particles" "$BIN/fit-ellipsoid" "$W/impact.h5" "$W/fragments11.h5" -o "$W/o.h5"
expect 2 "--alpha: must be in (0, 1], got 2" "$BIN/fit-ellipsoid" "$W/impact.h5" "$W/fragments.h5" -o "$W/o.h5" --alpha 2
expect 2 "--method: hull not in {moments,surface}" "$BIN/fit-ellipsoid" "$W/impact.h5" "$W/fragments.h5" -o "$W/o.h5" --method hull
# A sizes file from other fragments: relabel one particle into another fragment.
cp "$W/fragments.h5" "$W/fragments2.h5"
$PY -c "import h5py,sys
with h5py.File(sys.argv[1],'a') as f:
    f['/fragments/mass'][0]=3.0; f['/fragments/mass'][1]=3.0" "$W/fragments2.h5"
expect 2 "fragments2.h5: dataset /fragments/mass: fragment 0 has mass 3 but 4 in" "$BIN/size-distribution" "$W/impact.h5" "$W/fragments2.h5" "$W/sizes.h5" -o "$W/o.json"
expect 2 "override numerics.end_time=1: only analysis.* and master_curve.* keys" "$BIN/size-distribution" "$W/impact.h5" "$W/fragments.h5" "$W/sizes.h5" -o "$W/o.json" --set numerics.end_time=1
expect 2 "analysis.debris_cut" "$BIN/size-distribution" "$W/impact.h5" "$W/fragments.h5" "$W/sizes.h5" -o "$W/o.json" --set analysis.debris_cut=-1
expect 2 "--debris-cut: must be > 0, got -1" "$BIN/size-distribution" "$W/impact.h5" "$W/fragments.h5" "$W/sizes.h5" -o "$W/o.json" --debris-cut -1
expect 2 "dataset /bonds/failure_mode: missing" "$BIN/size-distribution" "$W/no-failure-mode.h5" "$W/fragments.h5" "$W/sizes.h5" -o "$W/o.json"

finish "analysis tools"
