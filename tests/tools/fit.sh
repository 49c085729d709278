#!/bin/bash
# fit-master-curve from the outside: synthetic psd.json files made from the paper's parameters
# (tests/data/fit/make_psd.py, an independent implementation of Eqs. 25–26) are recovered, and
# every bad input fails with its exit code and message and leaves no output behind.
set -u
BIN=$1
SRC=$2
PY=/usr/bin/python3
TOOL=$BIN/fit-master-curve
source "$(dirname "$0")/lib.sh"

# Usage and version
"$TOOL" --help >"$WORK/help" || fail "--help exit code"
for word in Usage --joint --size --impact-number --fix-psi --plot --max-iterations "Exit codes"; do
  grep -qF -- "$word" "$WORK/help" || fail "--help lacks $word"
done
"$TOOL" --version | grep -q dembreak || fail "--version"

# Synthetic recovery: f_Mat = 0.037, W_min = 102.5, psi = 0.27, x = 0.05, k = 1 on the paper's sweep.
$PY "$SRC/tests/data/fit/make_psd.py" "$WORK/syn" || fail "make_psd.py"
"$TOOL" "$WORK"/syn/*.json -o "$WORK/mc.json" --joint --plot "$WORK/mc.png" >"$WORK/stdout" 2>"$WORK/stderr" ||
  fail "synthetic fit: $(cat "$WORK/stderr")"
grep -q '^fit-master-curve: 25 cases, f_Mat 0.037 ' "$WORK/stdout" || fail "summary line: $(cat "$WORK/stdout")"
$PY - "$WORK/mc.json" "$WORK/mc.png" <<'PYEOF' || fail "synthetic master-curve.json"
import json, math, sys
d = json.load(open(sys.argv[1]))
def near(name, got, want, rel):
    if not abs(got - want) <= rel * abs(want):
        sys.exit("%s = %r, expected %r (rel %g)" % (name, got, want, rel))
near("f_mat", d["f_mat"], 0.037, 1e-4)
near("w_min", d["w_min"], 102.5, 1e-4)
near("psi", d["psi"], 0.27, 1e-4)
near("threshold_velocity", d["threshold_velocity"], math.sqrt(2 * 102.5), 1e-4)
for k in ("f_mat", "w_min", "psi"):
    near("joint " + k, d["joint"][k], {"f_mat": 0.037, "w_min": 102.5, "psi": 0.27}[k], 1e-4)
assert d["model"] == "vogel-peukert" and d["particle_size"] == 0.05 and d["impact_number"] == 1
assert d["psi_fixed"] is False and d["stages"]["normal"]["cases"] == 5 and d["stages"]["oblique"]["cases"] == 20
assert len(d["cases"]) == 25, len(d["cases"])
for c in d["cases"]:   # Eq. 25 and Eq. 26 recomputed here from the reported parameters
    th = math.radians(c["angle_deg"])
    veq = c["velocity"] * math.sqrt(math.sin(th) ** 2 + d["psi"] ** 2 * math.sin(th) ** 2 * math.cos(th) ** 2)
    near("v_eq " + c["file"], c["equivalent_velocity"], veq, 1e-12)
    w = 0.5 * veq * veq
    p = 1 - math.exp(-d["f_mat"] * 0.05 * (w - d["w_min"])) if w > d["w_min"] else 0.0
    assert abs(c["predicted"] - p) < 1e-12, (c, p)
    assert abs(c["predicted"] - c["breakage_ratio"]) < 1e-6, c
for k in ("r_squared_normal", "r_squared_oblique", "r_squared_master"):
    assert d[k] > 1 - 1e-9, (k, d[k])
prov = d["provenance"]
assert prov["tool"] == "fit-master-curve" and len(prov["inputs"]) == 25 and "command_line" in prov
png = open(sys.argv[2], "rb").read()
assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20000, len(png)
PYEOF

# --fix-psi, and normal impacts alone with a fixed psi
"$TOOL" "$WORK"/syn/*.json -o "$WORK/fixed.json" --fix-psi 0.27 >/dev/null 2>&1 || fail "--fix-psi"
$PY -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['psi']==0.27 and d['psi_fixed'] and d['psi_stderr']==0" "$WORK/fixed.json" ||
  fail "--fix-psi output"
"$TOOL" "$WORK"/syn/*_a90.json -o "$WORK/normal.json" --fix-psi 0 >/dev/null 2>&1 || fail "normal impacts with --fix-psi"

# Bad input
mkdir -p "$WORK/bad"
edit() {  # edit SRC DST PYTHON-STATEMENT-ON-d
  $PY -c "import json,sys; d=json.load(open(sys.argv[1])); $3; json.dump(d, open(sys.argv[2],'w'))" "$1" "$2"
}
edit_all() {  # edit_all PYTHON-STATEMENT-ON-d FILE... (in place)
  local stmt=$1
  shift
  $PY -c "
import json, sys
for f in sys.argv[1:]:
    d = json.load(open(f)); $stmt; json.dump(d, open(f, 'w'))" "$@"
}
expect 2 "no psd.json files given" "$TOOL" -o "$WORK/out.json"
expect 2 "cannot open" "$TOOL" "$WORK/none.json" -o "$WORK/out.json"
expect 2 "output folder" "$TOOL" "$WORK"/syn/*.json -o "$WORK/nofolder/out.json"

cp -r "$WORK/syn" "$WORK/zero"; edit_all "d['breakage_ratio']=0" "$WORK"/zero/*.json
expect 2 "all 25 breakage ratios are 0" "$TOOL" "$WORK"/zero/*.json -o "$WORK/out.json"
cp -r "$WORK/syn" "$WORK/one"; edit_all "d['breakage_ratio']=1" "$WORK"/one/*.json
expect 2 "all 25 breakage ratios are 1" "$TOOL" "$WORK"/one/*.json -o "$WORK/out.json"

cp -r "$WORK/syn" "$WORK/few"; edit_all "d['breakage_ratio']=0" "$WORK"/few/psd_v{20,30,40}_a90.json
expect 2 "fewer than two normal-impact cases (angle_deg = 90) with breakage_ratio > 0: got 1" "$TOOL" "$WORK"/few/*.json -o "$WORK/out.json"

cp -r "$WORK/syn" "$WORK/nan"; edit "$WORK/syn/psd_v30_a60.json" "$WORK/nan/psd_v30_a60.json" "d['breakage_ratio']=None"
expect 2 "psd_v30_a60.json: breakage_ratio: must be a number, got null" "$TOOL" "$WORK"/nan/*.json -o "$WORK/out.json"
sed 's/"breakage_ratio": [0-9.e-]*/"breakage_ratio": NaN/' "$WORK/syn/psd_v30_a60.json" >"$WORK/nan/psd_v30_a60.json"
expect 2 "psd_v30_a60.json: not valid JSON" "$TOOL" "$WORK"/nan/*.json -o "$WORK/out.json"

cp -r "$WORK/syn" "$WORK/miss"; edit "$WORK/syn/psd_v40_a45.json" "$WORK/miss/psd_v40_a45.json" "del d['velocity']"
expect 2 "psd_v40_a45.json: velocity: missing" "$TOOL" "$WORK"/miss/*.json -o "$WORK/out.json"
edit "$WORK/syn/psd_v40_a45.json" "$WORK/miss/psd_v40_a45.json" "d['angle_deg']=120"
expect 2 "psd_v40_a45.json: angle_deg: must be in (0, 90], got 120" "$TOOL" "$WORK"/miss/*.json -o "$WORK/out.json"
edit "$WORK/syn/psd_v40_a45.json" "$WORK/miss/psd_v40_a45.json" "d['breakage_ratio']=1.5"
expect 2 "psd_v40_a45.json: breakage_ratio: must be in [0, 1], got 1.5" "$TOOL" "$WORK"/miss/*.json -o "$WORK/out.json"

cp -r "$WORK/syn" "$WORK/mixed"; edit "$WORK/syn/psd_v60_a30.json" "$WORK/mixed/psd_v60_a30.json" "d['particle_size']=0.04"
expect 2 "particle_size: 0.04 m differs from 0.05 m" "$TOOL" "$WORK"/mixed/*.json -o "$WORK/out.json"
grep -qF -- "give one size for all cases" "$EXPECT_STDERR" || fail "mixed sizes: no hint to one size"
"$TOOL" "$WORK"/mixed/*.json -o "$WORK/sized.json" --size 0.05 >/dev/null 2>&1 || fail "mixed sizes with --size"
edit "$WORK/syn/psd_v60_a30.json" "$WORK/mixed/psd_v60_a30.json" "d['impact_number']=2"
expect 2 "impact_number: 2 differs from 1" "$TOOL" "$WORK"/mixed/*.json -o "$WORK/out.json"
expect 2 "--size: x: must be > 0 (m), got -1" "$TOOL" "$WORK"/syn/*.json -o "$WORK/out.json" --size -1

cp -r "$WORK/syn" "$WORK/flat"; edit_all "d['breakage_ratio']=0" "$WORK"/flat/*_a[3-7]*.json
expect 2 "fix psi instead of fitting it" "$TOOL" "$WORK"/flat/*.json -o "$WORK/out.json"

# A fit that does not converge: exit 1
expect 1 "did not converge" "$TOOL" "$WORK"/syn/*.json -o "$WORK/out.json" --max-iterations 1
grep -qF -- "raise the solver's iteration limit" "$EXPECT_STDERR" || fail "no hint to the iteration limit"

# gnuplot missing: a clear error, neither the JSON nor the PNG written
mkdir -p "$WORK/emptybin"
RUN_WITH="env PATH=$WORK/emptybin" expect 1 "cannot run gnuplot" "$TOOL" "$WORK"/syn/*.json -o "$WORK/out.json" --plot "$WORK/out.png"

finish fit.sh
