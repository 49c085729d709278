#!/bin/bash
# measure-strength from the outside (STYLE 8): a hand-written test.h5 (h5py) with a known
# piecewise-linear force record, the strength.json read back and checked against the formulas
# worked out here in Python; --help, --version, and bad input (exit 2, file and dataset named,
# nothing written).
set -u
BIN=$1
SRC=$2
PY=/usr/bin/python3
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

expect_fail() {  # expect_fail MESSAGE -- command...
  local msg=$1
  shift 2
  rm -f "$W/s.json"
  "$@" >"$W/stdout" 2>"$W/stderr"
  local rc=$?
  [ $rc -eq 2 ] || fail "$* : exit $rc, expected 2 ($(cat "$W/stderr"))"
  grep -q "^measure-strength: error: " "$W/stderr" || fail "$* : stderr does not start with the tool's error prefix"
  grep -qF -- "$msg" "$W/stderr" || fail "$* : stderr lacks '$msg': $(cat "$W/stderr")"
  [ ! -s "$W/stdout" ] || fail "$* : printed on stdout"
  ls "$W"/s.json* >/dev/null 2>&1 && fail "$* : left an output behind"
  return 0
}

"$BIN/measure-strength" --help >"$W/help" 2>&1 || fail "--help exit $?"
grep -q "^Usage:" "$W/help" || fail "--help prints no Usage"
"$BIN/measure-strength" --version >/dev/null 2>&1 || fail "--version exit $?"

# A uniaxial record: 0.5 m/s approach sampled every 2e-7 m, slope 4e8 N/m to 8 kN, 2e8 N/m to the
# 12 kN peak, then down to 5 kN; top 2 % above and bottom 2 % below the mean. Variants break it.
cat >"$W/make.py" <<'PY'
import sys, h5py, numpy as np
path, variant = sys.argv[1], sys.argv[2]
d = np.arange(0, 60e-6 + 1e-12, 2e-7)
f = np.where(d <= 20e-6, 4e8 * d, 8e3 + 2e8 * (d - 20e-6))
f = np.where(d <= 40e-6, f, 12e3 - 7e3 * (d - 40e-6) / 20e-6)
with h5py.File(path, "w") as h:
    h["/loading/time"] = d / 0.5
    if variant != "no-displacement":
        h["/loading/displacement"] = d
    top = f * 1.02
    if variant == "nan":
        top[7] = np.nan
    h["/loading/force_top"] = top if variant != "short" else top[:-1]
    h["/loading/force_bottom"] = f * 0.98
    h["/particles/position"] = np.zeros((3, 3))
    h["/particles/radius"] = np.full(3, 1e-3)
    h["/particles/mass"] = np.full(3, 1e-5)
    h["/bonds/particles"] = np.array([[0, 1], [1, 2]], dtype=np.int64)
    h["/bonds/intact"] = np.array([1, 0], dtype=np.uint8)
    h["/bonds/failure_mode"] = np.array([0, 1], dtype=np.int8)
    h.attrs["loading_type"] = "brazilian" if variant == "brazilian" else "uniaxial"
    h.attrs["specimen_diameter"] = 0.025
    h.attrs["specimen_length"] = 0.05
    if variant != "no-gap":
        h.attrs["platen_gap"] = 0.049
    if variant == "max-strain":
        h.attrs["stop_reason"] = "max_strain"
    if variant == "good":
        h.attrs["stop_reason"] = "force_drop"
PY
for v in good brazilian max-strain no-displacement nan short no-gap; do $PY "$W/make.py" "$W/$v.h5" $v || fail "make $v"; done

"$BIN/measure-strength" "$W/good.h5" -o "$W/good.json" >"$W/out" 2>"$W/err" || fail "good: exit $? ($(cat "$W/err"))"
grep -Eq "^measure-strength: UCS 24\.4 MPa \(peak force 1\.2e\+04 N" "$W/out" || fail "summary: $(cat "$W/out")"
"$BIN/measure-strength" "$W/brazilian.h5" -o "$W/bts.json" >/dev/null 2>&1 || fail "brazilian: exit $?"
$PY - "$W/good.json" "$W/bts.json" <<'PY' || fail "strength.json values"
import json, math, sys
g, b = (json.load(open(p)) for p in sys.argv[1:3])
A = math.pi * 0.025 ** 2 / 4
# δ_50: 6 kN is on the first slope, 6e3 / 4e8 = 15e-6 m; E_50 = (F/2/A) / (δ_50/g).
want = {"strength": 12e3 / A, "peak_force": 12e3, "peak_displacement": 40e-6, "strain_at_peak": 40e-6 / 0.049,
        "displacement_at_half_peak": 15e-6, "secant_stiffness": 6e3 / 15e-6,
        "secant_modulus": (6e3 / A) / (15e-6 / 0.049), "force_imbalance_at_peak": 0.04,
        "force_top_at_peak": 12240, "force_bottom_at_peak": 11760, "final_force_fraction": 5 / 12}
bad = [k for k, v in want.items() if abs(g[k] - v) > 1e-9 * abs(v)]
assert not bad, [(k, g[k], want[k]) for k in bad]
assert g["strength_name"] == "UCS" and g["type"] == "uniaxial", g
assert g["bonds"] == {"initial": 2, "broken": 1, "tension": 1, "compression": 0, "shear": 0}, g["bonds"]
assert g["samples"] == 301 and g["specimen"]["particles"] == 3, g
assert g["stop_reason"] == "force_drop" and g["peak_reached"] is True, g
assert b["stop_reason"] is None and b["peak_reached"] is None, b
# BTS = 2F / (π D t).
assert abs(b["strength"] - 2 * 12e3 / (math.pi * 0.025 * 0.05)) < 1e-6 * b["strength"], b["strength"]
assert b["strength_name"] == "BTS" and b["secant_modulus"] is None, b
PY
# A test that ended at max_strain: its strength is flagged as a lower bound.
"$BIN/measure-strength" "$W/max-strain.h5" -o "$W/m.json" >"$W/out" 2>&1 || fail "max-strain: exit $?"
grep -q "stopped by max_strain before the force dropped: a lower bound" "$W/out" || fail "max-strain summary: $(cat "$W/out")"
$PY -c "import json,sys; j=json.load(open(sys.argv[1])); assert j['peak_reached'] is False, j" "$W/m.json" || fail "max-strain: peak_reached"
# Every key the schema requires is there, and no other.
$PY - "$W/good.json" "$SRC/docs/strength.schema.json" <<'PY' || fail "strength.json against its schema's keys"
import json, sys
j, s = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert set(j) == set(s["required"]) == set(s["properties"]), set(j) ^ set(s["required"])
PY

expect_fail "no-displacement.h5: dataset /loading/displacement: missing" -- "$BIN/measure-strength" "$W/no-displacement.h5" -o "$W/s.json"
expect_fail "nan.h5: /loading/force_top: must be finite, got nan at index 7" -- "$BIN/measure-strength" "$W/nan.h5" -o "$W/s.json"
expect_fail "short.h5: /loading/force_top: must have 301 entries (as /loading/time), has 300" -- "$BIN/measure-strength" "$W/short.h5" -o "$W/s.json"
expect_fail "no-gap.h5: attribute platen_gap: missing" -- "$BIN/measure-strength" "$W/no-gap.h5" -o "$W/s.json"
expect_fail "$W/missing.h5" -- "$BIN/measure-strength" "$W/missing.h5" -o "$W/s.json"
expect_fail "output folder" -- "$BIN/measure-strength" "$W/good.h5" -o "$W/no/such/s.json"

[ $fails -eq 0 ] && echo "strength: all checks passed"
exit $((fails > 0))
