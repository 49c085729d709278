#!/usr/bin/python3
"""check_artefacts.py SCENE.json RESULTS CASE...: every artefact of the DAG exists and agrees.

Called by tests/e2e/pipeline.sh after a full run. Each check recomputes a number from the upstream
files with numpy (independently of the C++ tools) and compares it with what the downstream tool
wrote. Tolerances: integer counts exactly; sums of masses to 1e-12 relative (a few ulps of a sum of
a few hundred doubles, in any order); Eq. 26 to 1e-9 (the JSON holds ~17 digits). Prints every
failure and exits 1 when there is one.
"""
import hashlib
import json
import math
import os
import sys

import h5py
import numpy as np

failures = []


def check(condition, message):
    """Counts and prints a failure when `condition` is false; returns it."""
    if not condition:
        failures.append(message)
        print(f"FAIL: {message}")
    return condition


def close(a, b, rel):
    return abs(a - b) <= rel * max(abs(a), abs(b), 1e-300)


def main(argv):
    scene_path, results, cases = argv[1], argv[2], argv[3:]
    scene = json.load(open(scene_path, encoding="utf-8"))
    scene_hash = hashlib.sha256(open(scene_path, "rb").read()).hexdigest()
    cut = scene["analysis"]["debris_cut"]

    expected_cases = {f"v{v:g}_a{a:g}" for v in scene["impact"]["velocities"] for a in scene["impact"]["angles_deg"]}
    check(set(cases) == expected_cases, f"sweep: DAG cases {sorted(cases)} != scene's {sorted(expected_cases)}")

    with h5py.File(os.path.join(results, "packing.h5"), "r") as f:
        n = f["particles/radius"].shape[0]
        check(int(f.attrs["count"]) == n, f"packing.h5: attribute count {f.attrs['count']} != {n} radii")
        check(f.attrs["scene_sha256"] == scene_hash, "packing.h5: scene_sha256 is not the scene's")
    with h5py.File(os.path.join(results, "assembly.h5"), "r") as f:
        check(f["particles/radius"].shape[0] == n, "assembly.h5: particle count differs from packing.h5")
        m = f["bonds/particles"].shape[0]
        check(int(f.attrs["bonds"]) == m, f"assembly.h5: attribute bonds {f.attrs['bonds']} != {m} bond rows")

    for case in cases:
        d = os.path.join(results, case)
        with h5py.File(os.path.join(d, "impact.h5"), "r") as f:
            mass = np.asarray(f["particles/mass"], dtype=float)
            intact = np.asarray(f["bonds/intact"])
            modes = np.asarray(f["bonds/failure_mode"])
            v, a = float(f.attrs["velocity"]), float(f.attrs["angle_deg"])
        check(f"v{v:g}_a{a:g}" == case, f"{case}/impact.h5: velocity {v}, angle {a} do not name the case")
        check(mass.size == n and intact.size == m, f"{case}/impact.h5: {mass.size} particles, {intact.size} bonds "
              f"!= {n}, {m} of the assembly")
        with h5py.File(os.path.join(d, "fragments.h5"), "r") as f:
            frag_mass = np.asarray(f["fragments/mass"], dtype=float)
            frag_count = np.asarray(f["fragments/particle_count"])
            frag_id = np.asarray(f["particles/fragment"])
        with h5py.File(os.path.join(d, "sizes.h5"), "r") as f:
            size_mass = np.asarray(f["sizes/mass"], dtype=float)
            d2 = np.asarray(f["sizes/D2"], dtype=float)
            l0 = float(f.attrs["l0"])
        psd = json.load(open(os.path.join(d, "psd.json"), encoding="utf-8"))

        total = math.fsum(mass)
        check(close(math.fsum(frag_mass), total, 1e-12), f"{case}: fragment masses sum to {math.fsum(frag_mass)}, "
              f"particles to {total}")
        check(int(frag_count.sum()) == n, f"{case}: fragments hold {frag_count.sum()} particles, not {n}")
        check(np.array_equal(np.bincount(frag_id, minlength=frag_mass.size), frag_count),
              f"{case}: /fragments/particle_count disagrees with /particles/fragment")
        check(np.all(np.diff(frag_mass) <= 0), f"{case}: fragments not numbered by decreasing mass")
        check(size_mass.size == frag_mass.size and np.allclose(size_mass, frag_mass, rtol=1e-12, atol=0),
              f"{case}: sizes.h5 masses differ from fragments.h5")
        check(close(psd["initial_mass"], total, 1e-12), f"{case}: psd initial_mass {psd['initial_mass']} != {total}")

        broken = int((intact == 0).sum())
        b = psd["bonds"]
        check(b["initial"] == m and b["broken"] == broken, f"{case}: psd bonds {b} != initial {m}, broken {broken}")
        check([b["tension"], b["compression"], b["shear"]] == [int((modes == k).sum()) for k in (1, 2, 3)],
              f"{case}: psd failure modes {b} disagree with /bonds/failure_mode")
        check(close(psd["damage_ratio"], broken / m, 1e-12), f"{case}: damage ratio {psd['damage_ratio']} != {broken}/{m}")
        check(psd["fragments"]["count"] == frag_mass.size, f"{case}: psd fragment count != fragments.h5")
        debris = math.fsum(size_mass[d2 / l0 < cut]) / total  # breakage ratio, §4.2.2
        check(close(psd["breakage_ratio"], debris, 1e-12) or abs(psd["breakage_ratio"] - debris) < 1e-15,
              f"{case}: breakage ratio {psd['breakage_ratio']} != debris mass fraction {debris} recomputed at cut {cut}")

        dist = psd["distribution"]
        x = [p["size_ratio"] for p in dist]
        y = [p["cumulative_mass_fraction"] for p in dist]
        check(len(dist) > 0 and all(x2 > x1 for x1, x2 in zip(x, x[1:])), f"{case}: psd size ratios not increasing")
        check(all(y2 >= y1 for y1, y2 in zip(y, y[1:])) and y[0] > 0, f"{case}: psd cumulative fraction not monotone")
        check(abs(y[-1] - 1) < 1e-12, f"{case}: psd cumulative fraction ends at {y[-1]}, not 1")
        check(close(x[-1], d2.max() / l0, 1e-12), f"{case}: largest size ratio {x[-1]} != max D2/l0 {d2.max() / l0}")

    mc = json.load(open(os.path.join(results, "master-curve.json"), encoding="utf-8"))
    complete = True
    for key in ("f_mat", "f_mat_stderr", "w_min", "w_min_stderr", "psi", "psi_stderr", "particle_size",
                "impact_number", "r_squared_normal", "r_squared_master", "cases"):
        complete &= check(key in mc and mc[key] is not None, f"master-curve.json: {key} missing or null")
    if complete:
        check(len(mc["cases"]) == len(cases), f"master-curve.json: {len(mc['cases'])} cases, not {len(cases)}")
        fxk = mc["f_mat"] * mc["particle_size"] * mc["impact_number"]
        for c in mc["cases"]:
            th = math.radians(c["angle_deg"])
            veq = c["velocity"] * math.sqrt(math.sin(th) ** 2 + (mc["psi"] * math.sin(th) * math.cos(th)) ** 2)  # Eq. 25
            w = veq ** 2 / 2
            p = 1 - math.exp(-fxk * (w - mc["w_min"])) if w > mc["w_min"] else 0.0  # Eq. 26
            check(close(c["equivalent_velocity"], veq, 1e-9), f"master-curve.json: v_eq {c['equivalent_velocity']} "
                  f"!= Eq. 25 {veq}")
            check(abs(c["predicted"] - p) < 1e-9, f"master-curve.json: predicted {c['predicted']} != Eq. 26 {p}")

    report = open(os.path.join(results, "report.md"), encoding="utf-8").read()
    for needle in [scene_hash, f"{mc.get('f_mat', 0):.4g}", f"{n:,}", f"{m:,}"] + [f"`{c}`" for c in cases]:
        check(needle in report, f"report.md: lacks {needle}")
    figures = os.path.join(results, "figures")
    for name in ("fig05_failure_modes", "fig06_bond_breakage", "fig08_velocity_stress", "fig13_damage_ratio",
                 "fig17_size_distribution", "fig18_breakage_ratio", "fig19_damage_vs_breakage", "fig20_master_curve"):
        png = os.path.join(figures, name + ".png")
        check(os.path.exists(png) and open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n", f"{png}: missing or not a PNG")
        check(f"figures/{name}.png" in report, f"report.md: does not show {name}.png")
        svg = os.path.join(figures, name + ".svg")
        if name != "fig20_master_curve":
            check(os.path.exists(svg) and "<svg" in open(svg, encoding="utf-8").read(), f"{svg}: missing or not SVG")

    print(f"check_artefacts: {len(cases)} cases, {n} particles, {m} bonds, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
