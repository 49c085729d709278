#!/usr/bin/python3
"""figures.py NAME FIGDIR INPUT...: draw one of the paper's figures from the DAG's files.

Extracts the data of figure NAME from the inputs (statistics.json of pipelines/ensemble.py for
Figs 13, 18, 19, 20, with master-curve.json beside it when the master curve was fitted; psd.json
files of one body for Fig. 17; impact.h5 files for Figs 5, 6 and 8) into FIGDIR/data/NAME.dat (gnuplot blocks separated by two blank lines, one per curve) and
FIGDIR/data/NAME.vars.gp (the curve labels and panel layout), then runs pipelines/NAME.gp with
gnuplot twice (fmt "png": pngcairo, fmt "svg") into temporary files renamed to FIGDIR/NAME.png
and FIGDIR/NAME.svg only when both succeeded. Figures (Wang, Ge & Chen 2022):
  fig05_failure_modes       cumulative broken bonds by failure mode vs time, normal impacts (Fig. 5)
  fig06_bond_breakage       mid-plane bonds intact/broken at 4 times, slowest and fastest normal impact (Figs 6–7)
  fig08_velocity_stress     mid-plane particle speed and bond stress ratio, fastest impacts (Figs 8–11)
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


def read_impact(path, datasets, attributes):
    """{name: float array or root attribute} of one impact.h5; a missing file, dataset or attribute, or
    inconsistent shapes, fail (exit 2) naming the file and what is wrong."""
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        fail(f"{path}: cannot read the impact: {e}")
    out = {}
    with f:
        for d in datasets:
            if d not in f or not isinstance(f[d], h5py.Dataset):
                fail(f"{path}: /{d}: missing")
            out[d] = np.asarray(f[d], dtype=float)
        for a in attributes:
            if a not in f.attrs:
                fail(f"{path}: root attribute {a}: missing")
            out[a] = float(f.attrs[a])
    n = out["initial/position"].shape[0] if "initial/position" in out else None
    for d, arr in out.items():
        if d in ("initial/position", "particles/position", "particles/velocity") and arr.shape != (n, 3):
            fail(f"{path}: /{d}: shape {arr.shape}, expected ({n}, 3)")
        if d == "particles/radius" and arr.shape != (n,):
            fail(f"{path}: /{d}: shape {arr.shape}, expected ({n},)")
    if "bonds/particles" in out:
        pairs = out["bonds/particles"]
        m = pairs.shape[0]
        if pairs.ndim != 2 or pairs.shape[1] != 2 or m == 0:
            fail(f"{path}: /bonds/particles: shape {pairs.shape}, expected (M, 2) with M > 0")
        if pairs.min() < 0 or pairs.max() >= n:
            fail(f"{path}: /bonds/particles: index outside 0..{n - 1}")
        out["bonds/particles"] = pairs.astype(np.int64)
        for d in ("bonds/intact", "bonds/break_time", "bonds/stress_ratio"):
            if d in out and out[d].shape != (m,):
                fail(f"{path}: /{d}: shape {out[d].shape}, expected ({m},) as /bonds/particles")
    out["path"] = path
    return out


def mid_slice(c):
    """The mid-plane slice of the body (paper Figs 6–11): spheres with |y − y_centre| below the mean
    radius, y_centre the mean y at t = 0; returns the particle mask and the mask of the bonds with both
    ends in it."""
    y = c["initial/position"][:, 1]
    inside = np.abs(y - y.mean()) < c["particles/radius"].mean()
    pairs = c["bonds/particles"]
    bonds = inside[pairs[:, 0]] & inside[pairs[:, 1]]
    if not bonds.any():
        fail(f"{c['path']}: /initial/position: no bond in the mid-plane slice (|y − y_centre| < mean radius)")
    return inside, bonds


def rows_or_nan(rows, columns):
    """A gnuplot block that is never empty (an empty block would shift the indices); the figure
    skips a block whose count (a figure variable) is 0."""
    return rows or [" ".join(["NaN"] * columns)]


def gp_array(name, values):
    """A figure variable line `array name[n] = [...]` as figures.py writes them (key = value)."""
    return f"array {name}[{len(values)}]", "[" + ", ".join(values) + "]"


def bond_breakage(impacts, panels=4):
    """Paper Figs 6–7: the bonds of the mid-plane slice at their t = 0 positions, intact or broken by
    each of `panels` times evenly spaced in (0, end time], one row per impact (by velocity)."""
    keys = ("initial/position", "particles/radius", "bonds/particles", "bonds/break_time")
    cases = sorted((read_impact(p, keys, ("velocity", "angle_deg", "end_time")) for p in impacts),
                   key=lambda c: c["velocity"])
    out, titles, percents, extent = [], [], [], []
    for c in cases:
        inside, bonds = mid_slice(c)
        pos, r = c["initial/position"] * 1e3, c["particles/radius"] * 1e3
        out.append([f"{x:.9g} {z:.9g} {q:.9g}" for (x, _, z), q in zip(pos[inside], r[inside])])
        extent += [pos[inside, 0].min() - r.max(), pos[inside, 0].max() + r.max(),
                   pos[inside, 2].min() - r.max(), pos[inside, 2].max() + r.max()]
        pairs, bt = c["bonds/particles"][bonds], c["bonds/break_time"]
        for k in range(1, panels + 1):
            t = c["end_time"] * k / panels
            percent = 100 * np.count_nonzero(bt <= t) / bt.size  # NaN (intact) compares false
            broken = bt[bonds] <= t
            order = np.argsort(broken, kind="stable")  # broken bonds drawn last, on top
            out.append([f"{pos[i, 0]:.9g} {pos[i, 2]:.9g} {pos[j, 0] - pos[i, 0]:.9g} {pos[j, 2] - pos[i, 2]:.9g} "
                        f"{int(b)}" for (i, j), b in zip(pairs[order], broken[order])] or ["NaN NaN NaN NaN 0"])
            percents.append(percent)
            titles.append(gp_string(f"v = {c['velocity']:g} m/s, t = {t * 1e3:.3g} ms, broken {percent:.1f} %"))
    e = np.array(extent).reshape(-1, 4)
    variables = {"labels": words([c["velocity"] for c in cases]), "angles": words(sorted({c["angle_deg"] for c in cases})),
                 "rows": len(cases), "panels": panels, "broken_percent": gp_string(" ".join(f"{p:.12g}" for p in percents)),
                 "x_min": f"{e[:, 0].min():.9g}", "x_max": f"{e[:, 1].max():.9g}",
                 "z_min": f"{e[:, 2].min():.9g}", "z_max": f"{e[:, 3].max():.9g}"}
    variables.update([gp_array("panel_title", titles)])
    return blocks(out), variables


def velocity_stress(impacts):
    """Paper Figs 8–11: per impact (one angle each, 90° first), the mid-plane slice at the final
    positions coloured by particle speed, and its bonds at their t = 0 midpoints coloured by the
    stress ratio (intact) or drawn grey (broken)."""
    keys = ("initial/position", "particles/position", "particles/velocity", "particles/radius",
            "bonds/particles", "bonds/intact", "bonds/stress_ratio")
    cases = sorted((read_impact(p, keys, ("velocity", "angle_deg")) for p in impacts),
                   key=lambda c: -c["angle_deg"])
    out, n_intact, n_broken, speed_max = [], [], [], 0.0
    for c in cases:
        inside, bonds = mid_slice(c)
        pos, r = c["particles/position"] * 1e3, c["particles/radius"] * 1e3
        speed = np.linalg.norm(c["particles/velocity"], axis=1)
        speed_max = max(speed_max, float(speed[inside].max()))
        out.append([f"{p[0]:.9g} {p[2]:.9g} {q:.9g} {s:.9g}" for p, q, s in zip(pos[inside], r[inside], speed[inside])])
        p0 = c["initial/position"] * 1e3
        pairs = c["bonds/particles"]
        mid = (p0[pairs[:, 0]] + p0[pairs[:, 1]]) / 2
        intact = bonds & (c["bonds/intact"] != 0)
        broken = bonds & (c["bonds/intact"] == 0)
        out.append(rows_or_nan([f"{m[0]:.9g} {m[2]:.9g} {s:.9g}"
                                for m, s in zip(mid[intact], c["bonds/stress_ratio"][intact])], 3))
        out.append(rows_or_nan([f"{m[0]:.9g} {m[2]:.9g}" for m in mid[broken]], 2))
        n_intact.append(int(intact.sum()))
        n_broken.append(int(broken.sum()))
    speeds = {c["velocity"] for c in cases}
    if len(speeds) != 1:
        fail(f"fig08_velocity_stress: the impacts must share one speed, got {sorted(speeds)} m/s")
    variables = {"speed": gp_string(f"{speeds.pop():g}"), "labels": words([c["angle_deg"] for c in cases]), "rows": len(cases),
                 "n_intact": words(n_intact), "n_broken": words(n_broken), "speed_max": f"{max(speed_max, 1e-9):.9g}"}
    return blocks(out), variables


def main(argv):
    if len(argv) < 4:
        fail("usage: figures.py NAME FIGDIR INPUT...")
    name, figdir, inputs = argv[1], argv[2], argv[3:]
    statistics = [p for p in inputs if os.path.basename(p) == "statistics.json"]
    psds = [read_psd(p) for p in inputs if p.endswith(".json") and p not in statistics]
    impacts = [p for p in inputs if p.endswith(".h5")]
    st = read_statistics(statistics[0]) if statistics else None
    makers = {"fig05_failure_modes": (impacts, lambda: failure_modes(impacts)),
              "fig06_bond_breakage": (impacts, lambda: bond_breakage(impacts)),
              "fig08_velocity_stress": (impacts, lambda: velocity_stress(impacts)),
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
                                           "impact.h5" if name[3:5] in ("05", "06", "08") else "psd.json") + ")")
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
