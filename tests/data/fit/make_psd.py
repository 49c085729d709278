#!/usr/bin/python3
"""Writes synthetic psd.json files (docs/file-formats.md) for fit-master-curve: breakage ratios from the
Vogel–Peukert model (Eq. 26) at the equivalent velocity (Eq. 25) of Wang, Ge & Chen (2022), an
independent implementation of the model in the C++ library (stdlib only).

  make_psd.py OUTDIR [--f-mat 0.037] [--w-min 102.5] [--psi 0.27] [--size 0.05] [--k 1]
              [--velocities 10,20,30,40,60] [--angles 90,75,60,45,30]
"""
import argparse
import json
import math
import os


def breakage(f_mat, w_min, size, k, v, angle_deg, psi):
    th = math.radians(angle_deg)
    v_eq2 = v * v * (math.sin(th) ** 2 + psi * psi * math.sin(th) ** 2 * math.cos(th) ** 2)  # Eq. 25
    w = 0.5 * v_eq2
    return 1.0 - math.exp(-f_mat * size * k * (w - w_min)) if w > w_min else 0.0  # Eq. 26


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("outdir")
    ap.add_argument("--f-mat", type=float, default=0.037)
    ap.add_argument("--w-min", type=float, default=102.5)
    ap.add_argument("--psi", type=float, default=0.27)
    ap.add_argument("--size", type=float, default=0.05)
    ap.add_argument("--k", type=int, default=1)
    ap.add_argument("--velocities", default="10,20,30,40,60")
    ap.add_argument("--angles", default="90,75,60,45,30")
    a = ap.parse_args()
    os.makedirs(a.outdir, exist_ok=True)
    for angle in [float(s) for s in a.angles.split(",")]:
        for v in [float(s) for s in a.velocities.split(",")]:
            p = breakage(a.f_mat, a.w_min, a.size, a.k, v, angle, a.psi)
            doc = {"velocity": v, "angle_deg": angle, "particle_size": a.size, "impact_number": a.k,
                   "time": 0.002, "damage_ratio": min(1.0, 0.2 + 0.8 * p), "breakage_ratio": p,
                   "debris_cut": 0.1, "provenance": {"tool": "make_psd.py"}}
            with open(os.path.join(a.outdir, "psd_v%g_a%g.json" % (v, angle)), "w") as f:
                json.dump(doc, f, indent=2)


if __name__ == "__main__":
    main()
