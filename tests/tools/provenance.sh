#!/bin/bash
# The seed a packing was made with travels with it (docs/file-formats.md, "Provenance"): with
# `pack --seed 11` on a scene whose assembly.seed is 7, packing.h5, assembly.h5, impact.h5 and
# psd.json all record seed 11; and the packing really is seed 11's (it differs from seed 7's and
# equals a second seed-11 packing bitwise in its datasets).
set -u
source "$(dirname "$0")/lib.sh"
SCENE=$SRC/data/scenes/tiny.json
grep -q '"seed": 7' "$SCENE" || fail "tiny.json no longer has seed 7; adjust this test"

D=$WORK/r/v12_a45
mkdir -p "$D"
"$BIN/pack" "$SCENE" --seed 11 -o "$WORK/r/packing.h5" >/dev/null 2>&1 || fail "pack --seed 11"
"$BIN/pack" "$SCENE" --seed 11 -o "$WORK/again.h5" >/dev/null 2>&1 || fail "pack --seed 11 again"
"$BIN/pack" "$SCENE" -o "$WORK/seed7.h5" >/dev/null 2>&1 || fail "pack"
"$BIN/bond" "$SCENE" "$WORK/r/packing.h5" -o "$WORK/r/assembly.h5" >/dev/null || fail "bond"
"$BIN/simulate" "$SCENE" "$WORK/r/assembly.h5" --velocity 12 --angle 45 --end-time 2e-5 --threads 1 -o "$D/impact.h5" \
  >/dev/null 2>&1 || fail "simulate"
"$BIN/label-fragments" "$D/impact.h5" -o "$D/fragments.h5" >/dev/null || fail "label-fragments"
"$BIN/fit-ellipsoid" "$D/impact.h5" "$D/fragments.h5" -o "$D/sizes.h5" >/dev/null || fail "fit-ellipsoid"
"$BIN/size-distribution" "$D/impact.h5" "$D/fragments.h5" "$D/sizes.h5" -o "$D/psd.json" >/dev/null || fail "size-distribution"

$PY - "$WORK" <<'PYEOF' || fail "seeds"
import json, sys
import h5py, numpy as np
w = sys.argv[1]
ok = True
for f in ["r/packing.h5", "r/assembly.h5", "r/v12_a45/impact.h5"]:
    seed = h5py.File(f"{w}/{f}", "r").attrs.get("seed")
    if seed != 11:
        print(f"FAIL: {f} records seed {seed}, not 11"); ok = False
seed = json.load(open(f"{w}/r/v12_a45/psd.json"))["provenance"].get("seed")
if seed != 11:
    print(f"FAIL: psd.json records seed {seed}, not 11"); ok = False
a, b, c = (h5py.File(f"{w}/{f}", "r")["/particles/position"][...] for f in ["r/packing.h5", "again.h5", "seed7.h5"])
if not np.array_equal(a, b):
    print("FAIL: two seed-11 packings differ"); ok = False
if a.shape == c.shape and np.array_equal(a, c):
    print("FAIL: the seed-11 packing equals the seed-7 one"); ok = False
sys.exit(0 if ok else 1)
PYEOF
[ "$failures" = 0 ]
