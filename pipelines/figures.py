#!/usr/bin/python3
"""figures.py NAME FIGDIR INPUT...: draw one of the paper's figures from the DAG's files.

Extracts the data of figure NAME from the inputs (psd.json files, or impact.h5 files for Fig. 5)
into FIGDIR/data/NAME.dat (gnuplot blocks separated by two blank lines, one per curve) and
FIGDIR/data/NAME.vars.gp (the curve labels and panel layout), then runs pipelines/NAME.gp with
gnuplot twice (fmt "png": pngcairo, fmt "svg") into temporary files renamed to FIGDIR/NAME.png
and FIGDIR/NAME.svg only when both succeeded. Figures (Wang, Ge & Chen 2022):
  fig05_failure_modes       cumulative broken bonds by failure mode vs time, normal impacts (Fig. 5)
  fig13_damage_ratio        damage ratio (Eq. 17) vs impact velocity, one line per angle (Fig. 13)
  fig17_size_distribution   cumulative mass fraction vs D2/l0, one panel per angle (Fig. 17)
  fig18_breakage_ratio      breakage ratio vs impact velocity, one line per angle (Fig. 18)
  fig19_damage_vs_breakage  damage ratio against breakage ratio of the same case (Fig. 19)
"""
import os
import subprocess
import sys

import h5py
import numpy as np

from script_io import fail, read_json

PIPELINES = os.path.dirname(os.path.abspath(__file__))


def read_psd(path):
    psd = read_json(path)
    for key in ("velocity", "angle_deg", "damage_ratio", "breakage_ratio", "distribution", "debris_cut"):
        if key not in psd:
            fail(f"{path}: {key}: missing")
    return psd


def number(value):
    """A psd.json value for gnuplot: null (an undefined ratio) becomes NaN, which gnuplot skips."""
    return "NaN" if value is None else f"{value:.9g}"


def by_angle(psds):
    """{angle: [psd sorted by velocity]}, angles descending (90° first, as the paper's legends)."""
    groups = {}
    for p in psds:
        groups.setdefault(p["angle_deg"], []).append(p)
    return {a: sorted(groups[a], key=lambda p: p["velocity"]) for a in sorted(groups, reverse=True)}


def blocks(rows_per_block):
    return "\n\n\n".join("\n".join(rows) for rows in rows_per_block) + "\n"


def gp_string(text):
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def words(values):
    return gp_string(" ".join(f"{v:g}" for v in values))


def ratio_vs_velocity(psds, key):
    groups = by_angle(psds)
    rows = [[f"{p['velocity']:.9g} {number(p[key])}" for p in group] for group in groups.values()]
    return blocks(rows), {"labels": words(groups)}


def damage_vs_breakage(psds):
    groups = by_angle(psds)
    rows = [[f"{number(p['breakage_ratio'])} {number(p['damage_ratio'])} {p['velocity']:.9g}" for p in group]
            for group in groups.values()]
    return blocks(rows), {"labels": words(groups)}


def size_distribution(psds):
    groups = by_angle(psds)
    rows, labels, first, count = [], [], [], []
    for group in groups.values():
        first.append(len(rows))
        count.append(len(group))
        for p in group:
            labels.append(p["velocity"])
            rows.append([f"{d['size_ratio']:.9g} {d['cumulative_mass_fraction']:.9g}" for d in p["distribution"]])
    cuts = {p["debris_cut"] for p in psds}
    if len(cuts) != 1:
        fail(f"debris_cut: the cases disagree, got {sorted(cuts)}")
    smallest = min(d["size_ratio"] for p in psds for d in p["distribution"])
    return blocks(rows), {"panels": words(groups), "block_labels": words(labels), "panel_first": words(first),
                          "panel_count": words(count), "debris_cut": f"{cuts.pop():.9g}",
                          "x_min": f"{smallest / 1.5:.9g}"}


def failure_modes(impacts):
    cases = []
    for path in impacts:
        try:
            with h5py.File(path, "r") as f:
                h = {k: np.asarray(f["history"][k], dtype=float)
                     for k in ("time", "broken_tension", "broken_compression", "broken_shear")}
                cases.append((float(f.attrs["velocity"]), float(f.attrs["angle_deg"]), h))
        except (OSError, KeyError) as e:
            fail(f"{path}: /history/time, /history/broken_{{tension,compression,shear}} and attributes "
                 f"velocity, angle_deg needed: {e}")
    cases.sort(key=lambda c: c[0])
    angles = {c[1] for c in cases}
    rows = [[f"{t * 1e3:.9g} {a:.9g} {b:.9g} {c:.9g}"
             for t, a, b, c in zip(h["time"], h["broken_tension"], h["broken_compression"], h["broken_shear"])]
            for _, _, h in cases]
    return blocks(rows), {"labels": words([c[0] for c in cases]), "angles": words(sorted(angles))}


def main(argv):
    if len(argv) < 4:
        fail("usage: figures.py NAME FIGDIR INPUT...")
    name, figdir, inputs = argv[1], argv[2], argv[3:]
    psds = [read_psd(p) for p in inputs if p.endswith(".json")]
    impacts = [p for p in inputs if p.endswith(".h5")]
    makers = {"fig05_failure_modes": lambda: failure_modes(impacts),
              "fig13_damage_ratio": lambda: ratio_vs_velocity(psds, "damage_ratio"),
              "fig17_size_distribution": lambda: size_distribution(psds),
              "fig18_breakage_ratio": lambda: ratio_vs_velocity(psds, "breakage_ratio"),
              "fig19_damage_vs_breakage": lambda: damage_vs_breakage(psds)}
    if name not in makers:
        fail(f"figure: unknown, got {name} (known: {', '.join(makers)})")
    if not (impacts if name == "fig05_failure_modes" else psds):
        fail(f"{name}: no input files")
    data, variables = makers[name]()

    datadir = os.path.join(figdir, "data")
    os.makedirs(datadir, exist_ok=True)
    data_path = os.path.join(datadir, name + ".dat")
    vars_path = os.path.join(datadir, name + ".vars.gp")
    with open(data_path, "w", encoding="utf-8") as f:
        f.write(data)
    with open(vars_path, "w", encoding="utf-8") as f:
        f.write("".join(f"{k} = {v}\n" for k, v in variables.items()))

    finals, temps = [], []
    for fmt in ("png", "svg"):
        final = os.path.join(figdir, f"{name}.{fmt}")
        temp = os.path.join(figdir, f"{name}.tmp.{os.getpid()}.{fmt}")
        setup = (f"fmt = {gp_string(fmt)}; out = {gp_string(temp)}; data = {gp_string(data_path)}; "
                 f"style = {gp_string(os.path.join(PIPELINES, 'figure_style.gp'))}; load {gp_string(vars_path)}")
        proc = subprocess.run(["gnuplot", "-e", setup, os.path.join(PIPELINES, name + ".gp")],
                              stderr=subprocess.PIPE, text=True, check=False)
        sys.stderr.write(proc.stderr)
        temps.append(temp)
        finals.append(final)
        # A curve without points is an empty panel or a missing line: a bug, not a warning.
        if proc.returncode != 0 or "no valid points" in proc.stderr:
            for t in temps:
                if os.path.exists(t):
                    os.remove(t)
            fail(f"{name}: gnuplot failed (exit {proc.returncode}) or drew an empty curve, pipelines/{name}.gp "
                 f"on {data_path}")
    for temp, final in zip(temps, finals):
        os.replace(temp, final)
    print(f"figures: {' '.join(finals)}")


if __name__ == "__main__":
    main(sys.argv)
