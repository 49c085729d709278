#!/usr/bin/python3
"""Writes a hand-built impact.h5 (the contract of docs/file-formats.md) for tests/tools/analysis.sh.

12 spheres of radius 1 mm and mass 1 kg. At t = 0 a 3×2×2 block at spacing 2r; finally a 2×2
square (particles 0–3), a pair (4–5) and six singletons. 11 bonds, 6 broken: 3 tension,
1 compression, 2 shear. Integer datasets use int32/int16 on purpose (readers accept any integer type).

usage: make_impact.py OUT.h5 [good|nan-mass|no-bond-state|no-failure-mode|bad-index|no-radius|other-mass]
"""
import sys

import h5py
import numpy as np

out, variant = sys.argv[1], (sys.argv[2] if len(sys.argv) > 2 else "good")
r = 1e-3
initial = np.array([[2 * r * (i - 1), 2 * r * (j - 0.5), 2 * r * (k - 0.5)]
                    for i in range(3) for j in range(2) for k in range(2)])
final = np.array([[0, 0, 0], [2 * r, 0, 0], [0, 2 * r, 0], [2 * r, 2 * r, 0], [10 * r, 0, 0], [12 * r, 0, 0]]
                 + [[30 * r * (i + 1), 5 * r, 0] for i in range(6)], dtype=float)
mass = np.ones(12)
if variant == "nan-mass":
    mass[7] = np.nan
if variant == "other-mass":
    mass[5] = 1.5
pairs = np.array([[0, 1], [1, 3], [3, 2], [2, 0], [4, 5], [1, 4], [5, 6], [6, 7], [8, 9], [10, 11], [3, 8]],
                 dtype=np.int32)
if variant == "bad-index":
    pairs[1, 1] = 12
intact = np.array([1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0], dtype=np.uint8)
mode = np.array([0, 0, 0, 0, 0, 1, 3, 3, 2, 1, 1], dtype=np.int16)
break_time = np.where(intact == 1, np.nan, 1e-3)
counts = np.bincount(pairs.ravel(), minlength=12)
kept = np.bincount(pairs[intact == 1].ravel(), minlength=12)
with np.errstate(invalid="ignore", divide="ignore"):
    damage = np.where(counts > 0, (counts - kept) / counts, np.nan)  # Eq. 17

with h5py.File(out, "w") as f:
    f["/particles/position"] = final
    f["/initial/position"] = initial
    if variant != "no-radius":
        f["/particles/radius"] = np.full(12, r)
    f["/particles/mass"] = mass
    f["/particles/velocity"] = np.tile([1.0, 0.0, -2.0], (12, 1)) * np.arange(12)[:, None]
    f["/particles/angular_velocity"] = np.zeros((12, 3))
    f["/particles/damage_ratio"] = damage
    f["/bonds/particles"] = pairs
    f["/bonds/radius"] = np.full(11, 0.5 * r)
    f["/bonds/length"] = np.full(11, 2 * r)
    if variant != "no-bond-state":
        f["/bonds/intact"] = intact
        if variant != "no-failure-mode":
            f["/bonds/failure_mode"] = mode
        f["/bonds/break_time"] = break_time
    f.attrs["velocity"] = 40.0
    f.attrs["angle_deg"] = 60.0
    f.attrs["end_time"] = 0.002
    f.attrs["scene"] = '{"analysis": {"debris_cut": 0.5}, "master_curve": {"size": 0.04, "impact_number": 2}}'
