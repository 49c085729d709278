#!/usr/bin/env bash
# pack and bond from the outside (STYLE 8): exit codes, stderr text, Usage, no output left behind
# on failure, and the files and summaries of successful runs checked against independent numbers.
# Usage: bash pack_bond.sh BIN_DIR SOURCE_DIR
set -u
BIN=$1
SRC=$2
PY=/usr/bin/python3
BAD=$SRC/tests/data/bad
TINY=$SRC/data/scenes/tiny.json
source "$(dirname "$0")/lib.sh"
T=$WORK

# --- usage ---------------------------------------------------------------------------------------
for tool in pack bond; do
  "$BIN/$tool" --help >"$T/help" 2>&1 || fail "$tool --help exits non-zero"
  grep -q "^Usage:" "$T/help" || fail "$tool --help prints no Usage: line"
  grep -q "Exit codes" "$T/help" || fail "$tool --help does not list the exit codes"
  "$BIN/$tool" --version >/dev/null 2>&1 || fail "$tool --version exits non-zero"
  expect 2 "required" "$BIN/$tool"  # no arguments
done
grep -q -- "--seed" <("$BIN/pack" --help) || fail "pack --help does not mention --seed"

# --- the corpus of bad scenes (tests/data/bad/scene_*.json, message in scene_*.expect) -----------
# Known bugs of shared code, each expected to fail until fixed (then remove it from this list):
#   (none at present)
KNOWN_BROKEN=""
for scene in "$BAD"/scene_*.json; do
  name=$(basename "$scene" .json)
  message=$(cat "$BAD/$name.expect")
  if [[ " $KNOWN_BROKEN " == *" $name "* ]]; then
    before=$failures
    expect 2 "$scene: $message" "$BIN/pack" "$scene" -o "$T/out.h5" >/dev/null
    if [ "$failures" -eq "$before" ]; then fail "$name now passes: remove it from KNOWN_BROKEN"; else failures=$before; echo "known broken: $name"; fi
    continue
  fi
  expect 2 "$scene: $message" "$BIN/pack" "$scene" -o "$T/out.h5"
done
# bond reads the scene through the same reader.
expect 2 "$BAD/scene_unknown_key.json: assembly.colour: unknown key" "$BIN/bond" "$BAD/scene_unknown_key.json" "$BAD/packing_no_radius.h5" -o "$T/out.h5"

# --- files that are missing or unreadable, overrides, output folder --------------------------------
expect 2 "$T/missing.json: cannot open scene file" "$BIN/pack" "$T/missing.json" -o "$T/out.h5"
mkdir -p "$T/a_folder"
expect 2 "$T/a_folder" "$BIN/pack" "$T/a_folder" -o "$T/out.h5"  # a folder is not a readable scene
expect 2 "assembly.radius: must be a number, got a string \"NaN\"" "$BIN/pack" "$TINY" --set assembly.radius=NaN -o "$T/out.h5"
expect 2 "(with overrides): assembly.solid_fraction: must be in (0, 0.7405], got 0.9" "$BIN/pack" "$TINY" --set assembly.solid_fraction=0.9 -o "$T/out.h5"
expect 2 "assembly.colour: unknown key" "$BIN/pack" "$TINY" --set assembly.colour=1 -o "$T/out.h5"
expect 2 "assembly.particle_radius_min: must be > 0, got -0.001" "$BIN/pack" "$TINY" --set assembly.particle_radius_min=-1e-3 -o "$T/out.h5"
expect 2 "output folder" "$BIN/pack" "$TINY" -o "$T/no/such/folder/out.h5"
expect 2 "--seed" "$BIN/pack" "$TINY" --seed -3 -o "$T/out.h5"

# --- the corpus of bad packings (inputs of bond) ----------------------------------------------------
for packing in "$BAD"/packing_*.h5; do
  name=$(basename "$packing" .h5)
  expect 2 "$packing: $(cat "$BAD/$name.expect")" "$BIN/bond" "$TINY" "$packing" -o "$T/out.h5"
done
expect 2 "$T/missing.h5: no such file" "$BIN/bond" "$TINY" "$T/missing.h5" -o "$T/out.h5"

# --- successful runs ------------------------------------------------------------------------------
"$BIN/pack" "$TINY" --seed 5 -o "$T/p5.h5" >"$T/pack.out" 2>"$T/pack.err" || fail "pack tiny: exit $? ($(cat "$T/pack.err"))"
grep -Eq '^pack: [0-9,]+ spheres, solid fraction 0\.[0-9]{3}, mean coordination [0-9]+\.[0-9], max overlap [0-9.e+-]+ r_min, [0-9.e+-]+ s$' "$T/pack.out" ||
  fail "pack summary: $(cat "$T/pack.out")"
"$BIN/pack" "$TINY" --seed 5 -o "$T/p5b.h5" >/dev/null 2>&1 || fail "pack tiny again"
"$BIN/pack" "$TINY" --seed 6 -o "$T/p6.h5" >/dev/null 2>&1 || fail "pack tiny seed 6"
"$BIN/bond" "$TINY" "$T/p5.h5" -o "$T/a5.h5" >"$T/bond.out" 2>"$T/bond.err" || fail "bond tiny: exit $? ($(cat "$T/bond.err"))"
grep -Eq '^bond: [0-9,]+ bonds, [0-9]+\.[0-9]{2} bonds per particle, mean coordination [0-9]+\.[0-9]{2}, [0-9,]+ isolated particles, [0-9.e+-]+ s$' "$T/bond.out" ||
  fail "bond summary: $(cat "$T/bond.out")"

# A hand-written packing without /particles/mass: three spheres in a row, 2 bonds, mass from density.
$PY - "$T/hand.h5" <<'PYEOF' || fail "writing hand.h5"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "w") as f:
    f["/particles/position"] = np.array([[0, 0, 0], [2.6e-3, 0, 0], [5.2e-3, 0, 0]], float)
    f["/particles/radius"] = np.full(3, 1.3e-3)
PYEOF
"$BIN/bond" "$TINY" "$T/hand.h5" -o "$T/hand_a.h5" >"$T/hand.out" 2>&1 || fail "bond hand.h5: $(cat "$T/hand.out")"
grep -q "^bond: 2 bonds, 0.67 bonds per particle, mean coordination 1.33, 0 isolated particles" "$T/hand.out" ||
  fail "bond hand.h5 summary: $(cat "$T/hand.out")"

$PY - "$T" "$TINY" "$(cat "$T/pack.out")" "$(cat "$T/bond.out")" <<'PYEOF' || fail "file checks (above)"
import json, math, re, sys
import h5py, numpy as np
T, scene_path, pack_out, bond_out = sys.argv[1:5]
scene = json.load(open(scene_path))
a = scene["assembly"]
bad = []
def check(cond, what):
    if not cond:
        bad.append(what)
with h5py.File(f"{T}/p5.h5") as f, h5py.File(f"{T}/p5b.h5") as g, h5py.File(f"{T}/p6.h5") as h:
    x, r, m = f["/particles/position"][()], f["/particles/radius"][()], f["/particles/mass"][()]
    n = len(r)
    check(x.shape == (n, 3) and x.dtype == np.float64, f"position shape {x.shape}")
    # N from N E[r³] = φ R³ (uniform radii), computed here independently.
    lo, hi = a["particle_radius_min"], a["particle_radius_max"]
    m3 = (hi**4 - lo**4) / (4 * (hi - lo))
    check(n == max(1, round(a["solid_fraction"] * a["radius"]**3 / m3)), f"count {n}")
    check(np.all(np.linalg.norm(x, axis=1) + r <= a["radius"]), "a sphere outside the assembly")
    check(np.all((r >= lo) & (r <= hi)), "radius outside [r_min, r_max]")
    check(np.allclose(m, 4 / 3 * math.pi * r**3 * scene["particle"]["density"], rtol=1e-14, atol=0), "mass")
    d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)
    iu = np.triu_indices(n, 1)
    overlap = max(0.0, float(np.max((r[:, None] + r[None, :] - d)[iu])))
    check(overlap <= 1e-4 * lo, f"overlap {overlap / lo} r_min")
    check(abs(f.attrs["max_overlap"] - overlap) <= 1e-15, f"max_overlap attribute {f.attrs['max_overlap']} vs {overlap}")
    check(f.attrs["seed"] == 5 and f.attrs["count"] == n and f.attrs["tool"] == "pack", "pack attributes")
    check("--seed 5" in f.attrs["command_line"], "command line")
    check(json.loads(f.attrs["scene"])["assembly"]["seed"] == 5, "resolved scene records the seed")
    phi = float(np.sum(r**3)) / a["radius"]**3
    check(abs(f.attrs["solid_fraction"] - phi) < 1e-12, "solid_fraction attribute")
    check(f"solid fraction {phi:.3f}" in pack_out, f"summary φ {phi:.3f}: {pack_out}")
    bonds = int(np.sum(d[iu] <= scene["bond"]["contact_radius_multiplier"] * (r[:, None] + r[None, :])[iu]))
    check(f"mean coordination {2 * bonds / n:.1f}" in pack_out, f"summary coordination {2 * bonds / n}: {pack_out}")
    check(re.search(r"^pack: %s spheres" % f"{n:,}", pack_out) is not None, "summary count")
    for k in ("/particles/position", "/particles/radius", "/particles/mass"):
        check(f[k][()].tobytes() == g[k][()].tobytes(), f"same seed, different {k}")
    check(not np.array_equal(h["/particles/position"][()][: min(n, len(h["/particles/radius"]))], x[: len(h["/particles/radius"])]), "seed 6 gives the same packing")
    check(h.attrs["seed"] == 6, "seed 6 attribute")
with h5py.File(f"{T}/a5.h5") as f:
    p = f["/bonds/particles"][()]
    check(p.dtype == np.int64 and p.ndim == 2 and p.shape[1] == 2, f"bonds shape {p.shape} {p.dtype}")
    eta, lam = scene["bond"]["contact_radius_multiplier"], scene["bond"]["radius_multiplier"]
    pairs = {(int(i), int(j)) for i, j in zip(*iu) if d[i, j] <= eta * (r[i] + r[j])}
    check({(int(i), int(j)) for i, j in p} == pairs and len(p) == len(pairs), "bond set vs brute force")
    check(bool(np.all(p[:, 0] < p[:, 1])) and [tuple(q) for q in p] == sorted(tuple(q) for q in p), "bonds sorted, i < j")
    check(np.array_equal(f["/bonds/radius"][()], lam * np.minimum(r[p[:, 0]], r[p[:, 1]])), "bond radius")
    check(np.allclose(f["/bonds/length"][()], d[p[:, 0], p[:, 1]], rtol=1e-15, atol=0), "bond length")
    for k in ("/particles/position", "/particles/radius", "/particles/mass"):
        check(np.array_equal(f[k][()], h5py.File(f"{T}/p5.h5")[k][()]), f"{k} copied")
    check(f.attrs["tool"] == "bond" and f.attrs["seed"] == 5, "bond attributes (seed of the packing)")
    isolated = n - len(set(p.ravel()))
    check(f"{len(p):,} bonds, {len(p) / n:.2f} bonds per particle, mean coordination {2 * len(p) / n:.2f}, {isolated:,} isolated" in bond_out, f"bond summary: {bond_out}")
with h5py.File(f"{T}/hand_a.h5") as f:
    check(np.allclose(f["/particles/mass"][()], 4 / 3 * math.pi * 1.3e-3**3 * scene["particle"]["density"], rtol=1e-14), "mass from density")
for b in bad:
    print("  " + b)
sys.exit(1 if bad else 0)
PYEOF

finish pack_bond
