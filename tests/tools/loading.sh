#!/bin/bash
# A platen test from the outside (docs/scene.md `loading`): pack, bond and simulate data/scenes/
# ucs-tiny.json (about 200 spheres, ~1 s), then measure-strength. Checked against independent
# numbers: the platen approach against the ramp-then-constant kinematics, the sampling interval,
# the strength recomputed from the series, the force balance of the two platens at the peak
# (quasi-static: within 5 %), the energy balance, the snapshots; the Brazilian set-up's platen gap
# against the packing turned onto x; and the CLI errors of a loading scene.
set -u
BIN=$1
SRC=$2
PY=/usr/bin/python3
SCENE=$SRC/data/scenes/ucs-tiny.json
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

"$BIN/pack" "$SCENE" -o "$W/p.h5" >/dev/null 2>&1 || fail "pack ucs-tiny: exit $?"
"$BIN/bond" "$SCENE" "$W/p.h5" -o "$W/a.h5" >/dev/null 2>&1 || fail "bond ucs-tiny: exit $?"
"$BIN/simulate" "$SCENE" "$W/a.h5" -o "$W/t.h5" --threads 1 --snapshots 3 >"$W/out" 2>"$W/err" ||
  fail "simulate ucs-tiny: exit $? ($(tail -c 300 "$W/err"))"
grep -Eq "^simulate: peak platen force [0-9.e+]+ N at strain [0-9.e-]+ \(stopped: force_drop\)" "$W/out" ||
  fail "simulate summary: $(cat "$W/out")"
"$BIN/measure-strength" "$W/t.h5" -o "$W/s.json" >/dev/null 2>"$W/err" || fail "measure-strength: exit $? ($(cat "$W/err"))"
"$BIN/simulate" "$SCENE" "$W/a.h5" -o "$W/b.h5" --threads 1 --set loading.type=brazilian >/dev/null 2>"$W/err" ||
  fail "simulate brazilian: exit $? ($(tail -c 300 "$W/err"))"

$PY - "$W" <<'PY' || fail "test.h5 / strength.json checks"
import json, math, sys, os
import h5py, numpy as np
w = sys.argv[1]
h = h5py.File(w + "/t.h5")
s = json.load(open(w + "/s.json"))
sc = json.loads(h.attrs["scene"])
L = sc["loading"]
t, d = h["/loading/time"][()], h["/loading/displacement"][()]
ft, fb = h["/loading/force_top"][()], h["/loading/force_bottom"][()]
assert len(t) == len(d) == len(ft) == len(fb) > 50, len(t)
# Samples every output_interval from 0, each at the step nearest k * interval (the last one at the
# stopping step).
k_t = np.arange(len(t) - 1) * L["output_interval"]
assert np.all(np.abs(t[:-1] - k_t) <= 0.5 * h.attrs["time_step"] * (1 + 1e-9)), np.max(np.abs(t[:-1] - k_t))
# Both platens: v t^2 / (2 t_r) in the ramp, v (t - t_r / 2) after it; the approach is twice that.
v, tr = L["platen_speed"], L["ramp_time"]
want = np.where(t < tr, v * t**2 / tr, 2 * v * (t - tr / 2))
assert np.max(np.abs(d - want)) < 1e-12 * d.max(), np.max(np.abs(d - want))
# The platens touch the packing's outermost spheres at t = 0: the gap is the packing's z extent.
x0, r = h["/initial/position"][()], h["/particles/radius"][()]
gap = (x0[:, 2] + r).max() - (x0[:, 2] - r).min()
assert abs(h.attrs["platen_gap"] - gap) < 1e-15, (h.attrs["platen_gap"], gap)
assert ft[0] < 1e-9 and fb[0] < 1e-9, (ft[0], fb[0])  # touching, not pressing (rounding of the contact point)
# strength.json from the series: F = max (F_top + F_bottom) / 2, UCS = F / (pi D^2 / 4).
f = 0.5 * (ft + fb)
k = int(np.argmax(f))
D = sc["assembly"]["diameter"]
assert abs(s["peak_force"] - f[k]) < 1e-9 * f[k]
assert abs(s["strength"] - f[k] / (math.pi * D * D / 4)) < 1e-9 * s["strength"]
assert abs(s["strain_at_peak"] - d[k] / gap) < 1e-12
# Quasi-static: the platens carry the same force at the peak within 5 % (acceptance bound).
assert abs(ft[k] - fb[k]) / f[k] < 0.05, (ft[k], fb[k])
# Stopped on the drop: the last force is below half the peak, and bonds broke (tension mostly).
assert h.attrs["stop_reason"] == "force_drop" and f[-1] < 0.5 * f[k], (h.attrs["stop_reason"], f[-1], f[k])
assert s["bonds"]["broken"] > 0
# The energy balance holds with the platens' work booked (tolerance of the scene: 0.05).
assert h.attrs["max_energy_error"] < 0.01, h.attrs["max_energy_error"]
assert h["/energy/work"][-1] > 0
# Snapshots: 3 evenly in time up to max strain (the ones reached) and the final state.
pvd = open(w + "/t.pvd").read()
n = pvd.count("<DataSet")
assert 2 <= n <= 4 and os.path.isdir(w + "/t_snapshots"), n
# Brazilian: the cylinder's axis turned onto x, so the platen gap is the packing's x extent (<= D)
# and the initial positions are (z, y, -x) of the uniaxial test's.
b = h5py.File(w + "/b.h5")
xb = b["/initial/position"][()]
assert np.allclose(xb[:, 0], x0[:, 2], rtol=0, atol=1e-15) and np.allclose(xb[:, 2], -x0[:, 0], rtol=0, atol=1e-15)
gb = (x0[:, 0] + r).max() - (x0[:, 0] - r).min()
assert abs(b.attrs["platen_gap"] - gb) < 1e-15 and gb <= D, (b.attrs["platen_gap"], gb)
assert b.attrs["loading_type"] == "brazilian"
PY

# CLI: a loading scene takes no impact; an impact scene needs one.
"$BIN/simulate" "$SCENE" "$W/a.h5" -o "$W/x.h5" --velocity 10 --angle 90 >/dev/null 2>"$W/err"
[ $? -eq 2 ] || fail "loading scene with --velocity: exit not 2"
grep -q "a loading scene" "$W/err" || fail "loading scene with --velocity: $(cat "$W/err")"
[ ! -e "$W/x.h5" ] || fail "loading scene with --velocity left x.h5"
"$BIN/simulate" "$SRC/data/scenes/tiny.json" "$W/a.h5" -o "$W/x.h5" >/dev/null 2>"$W/err"
[ $? -eq 2 ] || fail "impact scene without --velocity: exit not 2"
grep -q -- "--velocity" "$W/err" || fail "impact scene without --velocity: $(cat "$W/err")"

[ $fails -eq 0 ] && echo "loading: all checks passed"
exit $((fails > 0))
