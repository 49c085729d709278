#!/usr/bin/env bash
# Regenerates the seed corpora of the fuzz harnesses (tests/fuzz/<harness>/) and the fixed
# companion files of the fragments and sizes harnesses, from tools in BIN (a build's bin folder):
#   tests/fuzz/make_seeds.sh build/bin
# Small inputs on purpose: libFuzzer mutates faster the shorter its inputs are.
set -euo pipefail
BIN=$(cd "$1" && pwd)
HERE=$(cd "$(dirname "$0")" && pwd)
SRC=$(cd "$HERE/../.." && pwd)
PY=/usr/bin/python3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$HERE"
rm -rf scene packing assembly impact fragments sizes psd master_curve
mkdir -p scene packing assembly impact fragments sizes psd master_curve

# scene: the shipped scenes, and tiny.json with overrides (NUL-separated after the scene text).
for s in tiny e2e demo; do cp "$SRC/data/scenes/$s.json" scene/$s.json; done
{ cat "$SRC/data/scenes/tiny.json"; printf '\0numerics.time_step_factor=0.1\0assembly.seed=3'; } > scene/tiny_set.json
{ cat "$SRC/data/scenes/tiny.json"; printf '\0analysis.ellipsoid_method=surface\0impact.gravity=[0,0,-9.81]'; } > scene/tiny_set2.json

# packing and assembly: 4 spheres (and their 5 bonds) written by h5py, plus pack's own output
# of the tiny scene.
"$PY" - "$T" <<'PY'
import sys, h5py, numpy as np
t = sys.argv[1]
x = np.array([[0, 0, 0], [2e-3, 0, 0], [0, 2e-3, 0], [0, 0, 2e-3]], float)
r = np.full(4, 1e-3)
with h5py.File(f"{t}/packing.h5", "w") as f:
    f.attrs["format_version"] = 1
    f["/particles/position"] = x
    f["/particles/radius"] = r
    f["/particles/mass"] = np.full(4, 1.1e-5)
    f.attrs["seed"] = 7
with h5py.File(f"{t}/assembly.h5", "w") as f:
    f.attrs["format_version"] = 1
    f["/particles/position"] = x
    f["/particles/radius"] = r
    f["/particles/velocity"] = np.zeros((4, 3))
    f["/bonds/particles"] = np.array([[0, 1], [0, 2], [0, 3], [1, 2], [2, 3]], np.int64)
    f["/bonds/radius"] = np.full(5, 5e-4)
    f["/bonds/length"] = np.array([2e-3, 2e-3, 2e-3, 2.83e-3, 2.83e-3])
PY
cp "$T/packing.h5" packing/small.h5
cp "$T/assembly.h5" assembly/small.h5
"$BIN/pack" "$SRC/data/scenes/tiny.json" -o "$T/p.h5" >/dev/null 2>&1
"$BIN/bond" "$SRC/data/scenes/tiny.json" "$T/p.h5" -o "$T/a.h5" >/dev/null
cp "$T/p.h5" packing/pack.h5
cp "$T/a.h5" assembly/bond.h5

# impact, fragments, sizes: the hand-built impact of the analysis tests and the tools' outputs.
"$PY" "$SRC/tests/data/analysis/make_impact.py" "$T/impact.h5" good
"$BIN/label-fragments" "$T/impact.h5" -o "$T/fragments.h5" >/dev/null
"$BIN/fit-ellipsoid" "$T/impact.h5" "$T/fragments.h5" -o "$T/sizes.h5" >/dev/null
"$BIN/size-distribution" "$T/impact.h5" "$T/fragments.h5" "$T/sizes.h5" -o "$T/psd.json" >/dev/null
cp "$T/impact.h5" impact/hand.h5
"$BIN/simulate" "$SRC/data/scenes/tiny.json" "$T/a.h5" --velocity 20 --angle 60 --end-time 2e-5 -o "$T/sim.h5" \
  --threads 1 >/dev/null 2>&1
cp "$T/sim.h5" impact/simulate.h5
cp "$T/fragments.h5" fragments/label.h5
cp "$T/impact.h5" fragments.impact.h5
cp "$T/sizes.h5" sizes/fit.h5
cp "$T/impact.h5" sizes.impact.h5
cp "$T/fragments.h5" sizes.fragments.h5

# psd and master_curve: size-distribution's output and the synthetic sweep of the fit tests.
cp "$T/psd.json" psd/size_distribution.json
"$PY" "$SRC/tests/data/fit/make_psd.py" "$T/psds" >/dev/null
cp "$T/psds/psd_v40_a45.json" psd/synthetic.json
files=("$T"/psds/psd_v*_a90.json "$T"/psds/psd_v*_a45.json)
for ((k = 0; k < ${#files[@]}; k++)); do
  [ "$k" -gt 0 ] && printf '\0'
  cat "${files[$k]}"
done > master_curve/sweep.json
{ cat "$T/psd.json"; printf '\0'; cat "$T/psds/psd_v20_a90.json"; } > master_curve/mixed.json
ls -l scene packing assembly impact fragments sizes psd master_curve | awk '{print $5, $9}' >&2
