#!/usr/bin/python3
"""figures.py NAME FIGDIR INPUT...: draw one of the paper's figures from the DAG's files.

Extracts the data of figure NAME from the inputs (statistics.json of pipelines/ensemble.py for
Figs 13, 18, 19, 20, with master-curve.json beside it when the master curve was fitted; psd.json
files of one body for Fig. 17; impact.h5 files for Fig. 5) into FIGDIR/data/NAME.dat (gnuplot blocks separated by two blank lines, one per curve) and
FIGDIR/data/NAME.vars.gp (the curve labels and panel layout), then runs pipelines/NAME.gp with
gnuplot twice (fmt "png": pngcairo, fmt "svg") into temporary files renamed to FIGDIR/NAME.png
and FIGDIR/NAME.svg only when both succeeded. Figures (Wang, Ge & Chen 2022):
  fig05_failure_modes       cumulative broken bonds by failure mode vs time, normal impacts (Fig. 5)
  fig13_damage_ratio        damage ratio (Eq. 17) vs impact velocity, one line per angle (Fig. 13)
  fig17_size_distribution   cumulative mass fraction vs D2/l0, one panel per angle (Fig. 17)
  fig18_breakage_ratio      breakage ratio vs impact velocity, one line per angle (Fig. 18)
  fig19_damage_vs_breakage  damage ratio against breakage ratio of the same case (Fig. 19)
  fig20_master_curve        breakage ratio vs v_eq (Eq. 25) with the fitted Eq. 26 (Fig. 20)
With several seeds, Figs 13, 18, 19 and 20 show each case's mean over the seeds with its 95 %
confidence interval as error bars and every seed's run as a small grey point; Fig. 20 adds the
2.5–97.5 % band of the curve over the seed bootstrap. With one seed they show the runs as they are.
A sweep without a master curve gets a Fig. 20 of its breakage ratios that says why.
"""
import math
import os
import sys

import h5py
import numpy as np

import stats
from script_io import ScriptError, fail, main_guard, read_json, run, write_atomic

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
    """A gnuplot double-quoted string; a newline in text becomes gnuplot's \\n."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def words(values):
    return gp_string(" ".join(f"{v:g}" for v in values))


def read_statistics(path):
    st = read_json(path, "the statistics of the sweep")
    if not isinstance(st, dict) or not isinstance(st.get("cases"), list) or not st["cases"]:
        fail(f"{path}: cases: missing or empty")
    return st


def spread(summary):
    """mean, low, high of a stats.summary (low = high = mean without an interval)."""
    m = summary["mean"]
    lo, hi = summary["ci95"] or (m, m)
    return m, lo, hi


def case_groups(st):
    """{angle: [case sorted by velocity]}, angles descending (90° first, as the paper's legends)."""
    groups = {}
    for c in st["cases"]:
        groups.setdefault(c["angle_deg"], []).append(c)
    return {a: sorted(groups[a], key=lambda c: c["velocity"]) for a in sorted(groups, reverse=True)}


def several(st):
    return int(len(st.get("seeds", [])) > 1)


def seed_note(st):
    n = len(st.get("seeds", []))
    return gp_string(f"mean of {n} seeds, bars: 95 % CI; grey: each seed" if n > 1 else "")


def ratio_vs_velocity(st, key):
    groups = case_groups(st)
    means = [[f"{c['velocity']:.9g} " + " ".join(number(x) for x in spread(c[key])) for c in group]
             for group in groups.values()]
    each = [[f"{c['velocity']:.9g} {number(v)}" for c in group for v in c[key]["values"]] for group in groups.values()]
    return blocks(means + each), {"labels": words(groups), "errorbars": several(st), "note": seed_note(st)}


def damage_vs_breakage(st):
    groups = case_groups(st)
    rows = [[" ".join(number(x) for x in (*spread(c["breakage_ratio"])[:1], *spread(c["damage_ratio"])[:1]))
             + f" {c['velocity']:.9g} "
             + " ".join(number(x) for x in (*spread(c["breakage_ratio"])[1:], *spread(c["damage_ratio"])[1:]))
             for c in group] for group in groups.values()]
    each = [[f"{number(b)} {number(d)}" for c in group
             for b, d in zip(c["breakage_ratio"]["values"], c["damage_ratio"]["values"])] for group in groups.values()]
    return blocks(rows + each), {"labels": words(groups), "errorbars": several(st), "note": seed_note(st)}


def equivalent_velocity(v, angle_deg, psi):
    """Eq. 25: v_eq = v √(sin²θ + ψ² sin²θ cos²θ)."""
    th = math.radians(angle_deg)
    return v * math.sqrt(math.sin(th) ** 2 + (psi * math.sin(th) * math.cos(th)) ** 2)


def breakage_model(w, f_mat, w_min, xk):
    """Eq. 26 at specific kinetic energy w = v_eq²/2."""
    return 1 - math.exp(-f_mat * xk * (w - w_min)) if w > w_min else 0.0


def master_curve(st, stats_path):
    mcs = st.get("master_curve", {})
    groups = case_groups(st)
    vmax = max(c["velocity"] for c in st["cases"])
    variables = {"angles": words(groups), "errorbars": several(st), "note": seed_note(st)}
    if mcs.get("status") != "fitted":
        means = [[f"{c['velocity']:.9g} " + " ".join(number(x) for x in spread(c["breakage_ratio"])) for c in g]
                 for g in groups.values()]
        each = [[f"{c['velocity']:.9g} {number(v)}" for c in g for v in c["breakage_ratio"]["values"]]
                for g in groups.values()]
        curve = [["0 NaN NaN NaN"]]
        variables.update(fitted=0, fit_text=gp_string(""), v_threshold="0", x_max=f"{vmax * 1.08:.9g}",
                         reason=gp_string(wrap(f"No master curve: {mcs.get('reason') or 'not fitted'}", 70)))
        return blocks(means + curve + each), variables
    mc_path = os.path.join(os.path.dirname(stats_path), os.path.basename(mcs.get("file", "master-curve.json")))
    mc = read_json(mc_path, "the master curve")
    for key in ("f_mat", "w_min", "psi", "particle_size", "impact_number"):
        if not isinstance(mc.get(key), (int, float)):
            fail(f"{mc_path}: {key}: must be a number, got {mc.get(key)!r}")
    psi, xk = mc["psi"], mc["particle_size"] * mc["impact_number"]
    means = [[f"{equivalent_velocity(c['velocity'], c['angle_deg'], psi):.9g} "
              + " ".join(number(x) for x in spread(c["breakage_ratio"])) for c in g] for g in groups.values()]
    each = [[f"{equivalent_velocity(c['velocity'], c['angle_deg'], psi):.9g} {number(v)}"
             for c in g for v in c["breakage_ratio"]["values"]] for g in groups.values()]
    entries = [e for e in mcs.get("bootstrap", {}).get("entries", []) if "refused" not in e]
    x_max = vmax * 1.08
    nseeds = len(st["seeds"])
    curve = []
    for k in range(241):
        v = x_max * k / 240
        p = breakage_model(v * v / 2, mc["f_mat"], mc["w_min"], xk)
        if entries:
            # The band as the parameters' intervals (pipelines/ensemble.py): P ± t_{0.975, n−1} ×
            # the bootstrap standard error of P at this v_eq (weighted sd × √(n/(n−1))).
            ps = [breakage_model(v * v / 2, e["f_mat"], e["w_min"], xk) for e in entries]
            ws = [e["weight"] for e in entries]
            mean = math.fsum(q * w for q, w in zip(ps, ws)) / math.fsum(ws)
            sd = math.sqrt(math.fsum(w * (q - mean) ** 2 for q, w in zip(ps, ws)) / math.fsum(ws))
            half = stats.t_quantile(0.975, nseeds - 1) * sd * math.sqrt(nseeds / (nseeds - 1))
            lo, hi = p - half, p + half
        else:
            lo = hi = p
        curve.append(f"{v:.9g} {p:.9g} {lo:.9g} {hi:.9g}")
    text = []
    for key, label, unit, spec in (("f_mat", "f_{Mat}", " kg/(J·m)", ".3g"), ("w_min", "W_{m,min}", " J/kg", ".3g"),
                                   ("psi", "|ψ|", "", ".3g")):
        s = mcs.get(key, {})
        seeds = s.get("seeds") if isinstance(s, dict) else None
        if seeds:
            text.append(f"{label} = {format(mc[key], spec)} [{format(seeds['ci95'][0], spec)}, "
                        f"{format(seeds['ci95'][1], spec)}]{unit}")
        else:
            err = mc.get(f"{key}_stderr")
            text.append(f"{label} = {format(mc[key], spec)}{' ± ' + format(err, '.2g') if err is not None else ''}{unit}")
    text.append(f"95 % over {len(st['seeds'])} seeds (bootstrap)" if entries else "± standard error of the fit")
    variables.update(fitted=1, fit_text=gp_string("\n".join(text)), reason=gp_string(""),
                     v_threshold=f"{math.sqrt(max(2 * mc['w_min'], 0)):.9g}", x_max=f"{x_max:.9g}",
                     band=int(bool(entries)))
    return blocks(means + [curve] + each), variables


def wrap(text, width):
    """Break text into lines of at most about `width` characters."""
    lines, line = [], ""
    for word in text.split():
        if line and len(line) + 1 + len(word) > width:
            lines.append(line)
            line = word
        else:
            line = f"{line} {word}" if line else word
    return "\n".join(lines + [line])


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
    statistics = [p for p in inputs if os.path.basename(p) == "statistics.json"]
    psds = [read_psd(p) for p in inputs if p.endswith(".json") and p not in statistics]
    impacts = [p for p in inputs if p.endswith(".h5")]
    st = read_statistics(statistics[0]) if statistics else None
    makers = {"fig05_failure_modes": (impacts, lambda: failure_modes(impacts)),
              "fig13_damage_ratio": (st, lambda: ratio_vs_velocity(st, "damage_ratio")),
              "fig17_size_distribution": (psds, lambda: size_distribution(psds)),
              "fig18_breakage_ratio": (st, lambda: ratio_vs_velocity(st, "breakage_ratio")),
              "fig19_damage_vs_breakage": (st, lambda: damage_vs_breakage(st)),
              "fig20_master_curve": (st, lambda: master_curve(st, statistics[0]))}
    if name not in makers:
        fail(f"figure: unknown, got {name} (known: {', '.join(makers)})")
    needed, make = makers[name]
    if not needed:
        fail(f"{name}: no input files (" + ("statistics.json" if name[3:5] in ("13", "18", "19", "20") else
                                           "impact.h5" if name.startswith("fig05") else "psd.json") + ")")
    data, variables = make()

    datadir = os.path.join(figdir, "data")
    os.makedirs(datadir, exist_ok=True)
    data_path = os.path.join(datadir, name + ".dat")
    vars_path = os.path.join(datadir, name + ".vars.gp")
    write_atomic(data_path, data)
    write_atomic(vars_path, "".join(f"{k} = {v}\n" for k, v in variables.items()))

    finals, temps = [], []
    try:
        for fmt in ("png", "svg"):
            final = os.path.join(figdir, f"{name}.{fmt}")
            temp = os.path.join(figdir, f"{name}.tmp.{os.getpid()}.{fmt}")
            temps.append(temp)
            finals.append(final)
            setup = (f"fmt = {gp_string(fmt)}; out = {gp_string(temp)}; data = {gp_string(data_path)}; "
                     f"style = {gp_string(os.path.join(PIPELINES, 'figure_style.gp'))}; load {gp_string(vars_path)}")
            proc = run(["gnuplot", "-e", setup, os.path.join(PIPELINES, name + ".gp")],
                       what=f"gnuplot on pipelines/{name}.gp ({data_path})")
            sys.stderr.write(proc.stderr)
            # A curve without points is an empty panel or a missing line: a bug, not a warning.
            if "no valid points" in proc.stderr:
                raise ScriptError(f"{name}: gnuplot drew an empty curve, pipelines/{name}.gp on {data_path}")
    except BaseException:
        for t in temps:
            if os.path.exists(t):
                os.remove(t)
        raise
    for temp, final in zip(temps, finals):
        os.replace(temp, final)
    print(f"figures: {' '.join(finals)}")


if __name__ == "__main__":
    main_guard(main)
