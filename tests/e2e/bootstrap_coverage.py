#!/usr/bin/python3
"""bootstrap_coverage.py FIT-MASTER-CURVE SEEDS SWEEPS: how often the seed intervals of
pipelines/ensemble.py contain the true parameters (docs/workflow.md, "Statistics over seeds").

A study, not a test (it takes minutes). Synthetic sweeps of the demo's 25 cases: every seed's body
has its own f_Mat = 0.16 · exp(0.08 z) and W_m,min = 10 + 3 z' J/kg (the packing scatter; z, z'
standard normal), every run adds N(0, 0.01) to the breakage ratio of Eq. 26 (ψ = 0.5, x k = 0.05 m),
clipped to [0, 1]. For each sweep the script runs ensemble.py's bootstrap with the real
fit-master-curve and counts whether the t interval (ci95) and the bootstrap percentile interval
(percentile95) contain 0.16, 10 and 0.5. Prints the two coverages of each parameter.
"""
import json
import math
import os
import random
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "pipelines"))
import ensemble  # noqa: E402

F, W, PSI, XK = 0.16, 10.0, 0.5, 0.05
VELOCITIES, ANGLES = [2, 4, 7, 12, 20], [90, 75, 60, 45, 30]


def breakage(v, a, f, w):
    th = math.radians(a)
    veq = v * math.sqrt(math.sin(th) ** 2 + (PSI * math.sin(th) * math.cos(th)) ** 2)  # Eq. 25
    e = veq * veq / 2
    return 1 - math.exp(-f * XK * (e - w)) if e > w else 0.0  # Eq. 26


def one_sweep(tool, n, rng, work):
    seeds = []
    for s in range(n):
        fs, ws = F * math.exp(0.08 * rng.gauss(0, 1)), W + 3 * rng.gauss(0, 1)
        paths = []
        for v in VELOCITIES:
            for a in ANGLES:
                b = min(max(breakage(v, a, fs, ws) + 0.01 * rng.gauss(0, 1), 0.0), 1.0)
                path = os.path.join(work, f"s{s}_v{v}_a{a}.json")
                with open(path, "w", encoding="utf-8") as f:
                    json.dump({"velocity": v, "angle_deg": a, "breakage_ratio": b, "damage_ratio": b,
                               "particle_size": 0.05, "impact_number": 1}, f)
                paths.append(path)
        seeds.append((s + 1, paths))
    entries, _ = ensemble.bootstrap(tool, seeds, work)
    pooled_path = os.path.join(work, "all.json")
    ensemble.run_fit(tool, [p for _, ps in seeds for p in ps], pooled_path)
    pooled = ensemble.parameters(pooled_path)
    out = {}
    for key, true in (("f_mat", F), ("w_min", W), ("psi", PSI)):
        iv = ensemble.interval(entries, key, pooled[key], n)
        out[f"{key} t"] = iv is not None and iv["ci95"][0] <= true <= iv["ci95"][1]
        out[f"{key} percentile"] = iv is not None and iv["percentile95"][0] <= true <= iv["percentile95"][1]
    return out


def main(argv):
    tool, n, sweeps = argv[1], int(argv[2]), int(argv[3])
    rng = random.Random(5)
    hits = {}
    for _ in range(sweeps):
        with tempfile.TemporaryDirectory() as work:
            for k, v in one_sweep(tool, n, rng, work).items():
                hits[k] = hits.get(k, 0) + v
    print(f"{n} seeds, {sweeps} synthetic sweeps: coverage of the 95 % intervals: "
          + ", ".join(f"{k} {v / sweeps:.2f}" for k, v in hits.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
