#!/usr/bin/python3
"""report.py SCENE.json RESULTS -o report.md: the sweep's report, from the DAG's files.

Reads RESULTS/statistics.json (pipelines/ensemble.py: the seeds, every run's psd.json, the per-case
statistics over the seeds and the master-curve status with its intervals), RESULTS/master-curve.json
when the master curve was fitted, the root attributes of every body's {packing,assembly}.h5 and of
every run's impact.h5, fragments.h5 and sizes.h5, the figures in RESULTS/figures/ and the cost
sidecars (*.time.json, pipelines/timed.py). Writes, atomically: the scene (name, file, SHA-256),
the packing and bonding figures of each body, one table row per run, with several seeds the
mean ± 95 % interval and sd of each case's damage and breakage ratio and its seed count, the fitted
f_Mat, W_min, ψ with standard errors (and 95 % intervals over the seeds) beside the paper's values
(Wang, Ge & Chen 2022, §5.2) or why there is no master curve, the figures, provenance (commits,
tool versions, scene hash) and the total cost.
"""
import hashlib
import os
import sys

import h5py

from script_io import ScriptError, fail, main_guard, read_json, write_atomic

PAPER = {"f_mat": 0.037, "w_min": 102.5, "psi": 0.27}
# (name, caption[, note below the figure]); captions and notes are formatted with the sweep's slowest and fastest speed and steepest angle ({slow}, {fast},
# {steep}: pipelines/sweep.py --extreme-speeds, --fastest, --steepest).
FIGURES = [("fig05_failure_modes", "Fig. 5: broken bonds by failure mode against time, normal impacts"),
           ("fig06_bond_breakage", "Figs 6–7: bonds of the mid-plane slice intact or broken at four times, "
                                   "θ = {steep}° at v = {slow} and {fast} m/s",
            "The normal impacts at the slowest and the fastest speed of the sweep ({slow} and {fast} m/s). Spheres "
            "and bonds are drawn at their t = 0 positions; a bond is orange from its recorded break time on, so no "
            "snapshots are needed. The percentage is of all bonds of the body."),
           ("fig08_velocity_stress", "Figs 8–11: particle speed and bond stress ratio in the mid-plane slice, "
                                     "v = {fast} m/s, every angle",
            "The fastest speed of the sweep, one row per angle. Left: the slice at the end, coloured by |v|. "
            "Right: its bonds at their t = 0 midpoints, intact ones coloured by stress/strength at the end, broken "
            "ones grey."),
           ("fig13_damage_ratio", "Fig. 13: damage ratio (Eq. 17) against impact velocity"),
           ("fig17_size_distribution", "Fig. 17: cumulative mass fraction against D2/l0"),
           ("fig18_breakage_ratio", "Fig. 18: breakage ratio against impact velocity"),
           ("fig19_damage_vs_breakage", "Fig. 19: damage ratio against breakage ratio"),
           ("fig20_master_curve", "Fig. 20: the breakage master curve over v_eq (Eqs. 25–26)")]
STEPS = ["pack", "bond", "simulate", "label-fragments", "fit-ellipsoid", "size-distribution", "fit-master-curve"]



def attributes(path):
    try:
        with h5py.File(path, "r") as f:
            return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
    except OSError as e:
        fail(f"{path}: cannot read: {e}")


def need(attrs, path, key):
    if key not in attrs:
        fail(f"{path}: root attribute {key}: missing")
    return attrs[key]


def fmt(value, spec=".3g"):
    return "–" if value is None else format(value, spec)


def cost(path):
    """The sidecar of one step (None when the step's output predates cost recording)."""
    sidecar = os.path.splitext(path)[0] + ".time.json"
    return read_json(sidecar) if os.path.exists(sidecar) else None


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def pm(summary, spec=".3f"):
    """mean ± half-width of the 95 % interval (– when there is none)."""
    if summary["mean"] is None:
        return "–", "–"
    if not summary["ci95"]:
        return format(summary["mean"], spec), "–"
    lo, hi = summary["ci95"]
    return format(summary["mean"], spec), format((hi - lo) / 2, spec)


def main(argv):
    if len(argv) != 5 or argv[3] != "-o":
        fail("usage: report.py SCENE.json RESULTS -o report.md")
    scene_path, results, out = argv[1], argv[2], argv[4]
    scene = read_json(scene_path)
    scene_hash = sha256(scene_path)
    st_path = os.path.join(results, "statistics.json")
    st = read_json(st_path, "the statistics of the sweep")
    seeds = st.get("seeds") or []
    several = len(seeds) > 1
    provenance = []

    # One body per seed: the folder holding packing.h5 and assembly.h5 above its case folders.
    bodies = {}
    for r in st["runs"]:
        body = os.path.dirname(os.path.dirname(r["psd"]))
        if bodies.setdefault(r["seed"], body) != body:
            fail(f"{st_path}: runs: seed {r['seed']} has cases in {body} and {bodies[r['seed']]}")
    body_info = {}
    for seed in seeds:
        packing_path = os.path.join(bodies[seed], "packing.h5")
        assembly_path = os.path.join(bodies[seed], "assembly.h5")
        packing, assembly = attributes(packing_path), attributes(assembly_path)
        body_info[seed] = {"dir": bodies[seed], "packing": packing, "assembly": assembly,
                           "n": int(need(packing, packing_path, "count")),
                           "m": int(need(assembly, assembly_path, "bonds")),
                           "packing_path": packing_path, "assembly_path": assembly_path}
        provenance += [(packing_path, packing), (assembly_path, assembly)]

    rows = []
    for r in st["runs"]:
        case_dir = os.path.dirname(r["psd"])
        impact_path = os.path.join(case_dir, "impact.h5")
        impact, psd = attributes(impact_path), read_json(r["psd"])
        provenance.append((impact_path, impact))
        for step in ("fragments.h5", "sizes.h5"):
            p = os.path.join(case_dir, step)
            provenance.append((p, attributes(p)))
        provenance.append((r["psd"], psd.get("provenance", {})))
        body = body_info[r["seed"]]
        if psd["bonds"]["initial"] != body["m"]:
            fail(f"{r['psd']}: bonds.initial: {psd['bonds']['initial']} differs from {body['m']} bonds in "
                 f"{body['assembly_path']}")
        rows.append({"case": r["case"], "seed": r["seed"], "dir": case_dir, "impact": impact, "psd": psd,
                     "cost": cost(impact_path)})
    rows.sort(key=lambda r: (-r["psd"]["angle_deg"], r["psd"]["velocity"], r["seed"]))

    mcs = st.get("master_curve", {})
    mc_path = os.path.join(results, "master-curve.json")
    fitted = mcs.get("status") == "fitted"
    mc = {}
    if fitted:
        if not os.path.exists(mc_path):
            fail(f"{mc_path}: missing although {st_path} says the master curve was fitted: "
                 f"remove {st_path} and rerun make")
        mc = read_json(mc_path)
        provenance.append((mc_path, mc.get("provenance", {})))

    # Figs 5 and 17 show one body: the scene's seed when it ran, else the smallest (pipeline.mk).
    shown = scene["assembly"]["seed"] if scene["assembly"]["seed"] in seeds else min(seeds)
    first = body_info[shown]
    lines = [f"# dembreak report: scene `{scene.get('name', '?')}`", ""]
    if scene.get("description"):
        lines += [f"> {scene['description']}", ""]
    imp, num, ana = scene.get("impact", {}), scene.get("numerics", {}), scene.get("analysis", {})
    ncases = len(st["cases"])
    seed_text = (f"seed {scene['assembly']['seed']}" if not several else
                 f"seeds {', '.join(str(s) for s in seeds)} (one body each; the scene's is {scene['assembly']['seed']})")
    lines += ["## Scene", "",
              "| | |", "|---|---|",
              f"| name | `{scene.get('name')}` |",
              f"| file | `{scene_path}` |",
              f"| SHA-256 | `{scene_hash}` |",
              f"| assembly | sphere R = {scene['assembly']['radius'] * 1e3:g} mm, radii uniform in "
              f"[{scene['assembly']['particle_radius_min'] * 1e3:g}, {scene['assembly']['particle_radius_max'] * 1e3:g}] mm, "
              f"target solid fraction {scene['assembly']['solid_fraction']:g}, {seed_text} |",
              f"| sweep | v ∈ {{{', '.join(f'{v:g}' for v in imp.get('velocities', []))}}} m/s × "
              f"θ ∈ {{{', '.join(f'{a:g}' for a in imp.get('angles_deg', []))}}}° ({ncases} cases"
              f"{f' × {len(seeds)} seeds = {len(rows)} runs' if several else ''}) |",
              f"| numerics | ξ = {num.get('time_step_factor')}, end time {num.get('end_time', 0) * 1e3:g} ms after first contact |",
              f"| analysis | α = {ana.get('alpha', 0.9)}, debris cut D2/l0 < {ana.get('debris_cut', 0.1)}, "
              f"ellipsoid `{ana.get('ellipsoid_method', 'moments')}` |", ""]
    stale = sorted({p for p, a in provenance if a.get("scene_sha256") not in (None, scene_hash)})
    if stale:
        lines += [f"**Warning:** these files descend from another version of the scene: {', '.join(stale)}", ""]

    by_seed = {s: [r for r in rows if r["seed"] == s] for s in seeds}
    lines += ["## Packing and bonding", ""]
    if not several:
        packing, assembly, n, m = first["packing"], first["assembly"], first["n"], first["m"]
        initial_mass = rows[0]["psd"]["initial_mass"] if rows else None
        lines += ["| | |", "|---|---|",
                  f"| spheres N | {n:,} |",
                  f"| solid fraction | {fmt(packing.get('solid_fraction'), '.4f')} (target {scene['assembly']['solid_fraction']:g}) |",
                  f"| largest overlap | {fmt(packing.get('max_overlap_ratio'), '.2g')} r_min |",
                  f"| bonds M | {m:,} (η = {fmt(assembly.get('contact_radius_multiplier'), 'g')}, "
                  f"λ = {fmt(assembly.get('radius_multiplier'), 'g')}) |",
                  f"| bonds per particle M/N | {m / n:.2f} (mean coordination 2M/N = {2 * m / n:.2f}) |",
                  f"| isolated particles | {fmt(assembly.get('isolated_particles'), 'd')} |",
                  f"| initial mass | {fmt(initial_mass, '.4g')} kg |",
                  f"| l0 (D2 of the intact body) | {fmt(rows[0]['psd']['l0'] * 1e3 if rows else None, '.3g')} mm |", ""]
    else:
        a0 = first["assembly"]
        lines += [f"One body per seed (`pack` and `bond` with `assembly.seed` = the seed; η = "
                  f"{fmt(a0.get('contact_radius_multiplier'), 'g')}, λ = {fmt(a0.get('radius_multiplier'), 'g')}, "
                  f"target solid fraction {scene['assembly']['solid_fraction']:g}).", "",
                  "| seed | folder | spheres N | solid fraction | largest overlap (r_min) | bonds M | M/N | "
                  "isolated | initial mass (kg) | l0 (mm) |",
                  "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for s in seeds:
            b = body_info[s]
            p0 = by_seed[s][0]["psd"] if by_seed[s] else {}
            lines.append(f"| {s} | `{b['dir']}` | {b['n']:,} | {fmt(b['packing'].get('solid_fraction'), '.4f')} | "
                         f"{fmt(b['packing'].get('max_overlap_ratio'), '.2g')} | {b['m']:,} | {b['m'] / b['n']:.2f} | "
                         f"{fmt(b['assembly'].get('isolated_particles'), 'd')} | {fmt(p0.get('initial_mass'), '.4g')} | "
                         f"{fmt(p0['l0'] * 1e3 if p0 else None, '.3g')} |")
        lines.append("")

    lines += ["## Cases", "",
              "Damage ratio: broken / initial bonds (Eq. 17); breakage ratio: mass of the fragments with "
              f"D2/l0 < {ana.get('debris_cut', 0.1)} over the initial mass; energy error: largest "
              "|E_total − E_total(0)| relative to the input energy (`max_energy_error` of impact.h5); wall "
              "and CPU time of simulate.", ""]
    if several:
        lines += [f"Every case ran on {len(seeds)} seeds. Mean, half-width of the 95 % confidence interval of "
                  "the mean (mean ± t₀.₉₇₅,ₙ₋₁ · sd/√n, Student's t over the seeds) and sample sd; one row per run "
                  "further down.", "",
                  "| case | v (m/s) | θ (°) | seeds | damage ratio | ± (95 %) | sd | breakage ratio | ± (95 %) | sd |",
                  "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for c in st["cases"]:
            d, b = c["damage_ratio"], c["breakage_ratio"]
            lines.append(f"| `{c['case']}` | {c['velocity']:g} | {c['angle_deg']:g} | {b['n']} | "
                         f"{' | '.join(pm(d))} | {fmt(d['sd'], '.3f')} | {' | '.join(pm(b))} | {fmt(b['sd'], '.3f')} |")
        lines += ["", "### Every run", ""]
    else:
        lines += [f"Every case ran on 1 seed (assembly.seed = {seeds[0]}): no intervals over seeds "
                  "(`make -f Makefile.workflow SEEDS=\"1 2 3\"` adds bodies; docs/workflow.md, \"Seeds\").", ""]
    seed_col = "| seed " if several else ""
    lines += [f"| case {seed_col}| v (m/s) | θ (°) | damage ratio | breakage ratio | fragments | largest fragment | "
              "broken in tension | in compression | in shear | energy error | steps | simulate wall (s) | CPU (s) |",
              f"|---{'|---:' if several else ''}|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        p, b = r["psd"], r["psd"]["bonds"]
        seed_cell = f"| {r['seed']} " if several else ""
        lines.append(f"| `{r['case']}` {seed_cell}| "
                     f"{p['velocity']:g} | {p['angle_deg']:g} | {fmt(p['damage_ratio'], '.3f')} | "
                     f"{fmt(p['breakage_ratio'], '.3f')} | {p['fragments']['count']:,} | "
                     f"{fmt(p['fragments']['largest_mass_fraction'], '.3f')} | {b['tension']:,} | "
                     f"{b['compression']:,} | {b['shear']:,} | {fmt(r['impact'].get('max_energy_error'), '.2g')} | "
                     f"{int(r['impact'].get('steps', 0)):,} | "
                     f"{fmt(r['cost']['wall_seconds'] if r['cost'] else None, '.1f')} | "
                     f"{fmt(r['cost']['cpu_seconds'] if r['cost'] else None, '.1f')} |")
    lines.append("")

    lines += ["## Master curve", ""]
    if not fitted:
        lines += [f"**No master curve:** {mcs.get('reason') or 'not fitted'}", "",
                  f"`fit-master-curve` refused the {mcs.get('runs', len(rows))} runs of this sweep, so there are no "
                  "f_Mat, W_m,min and ψ to compare with the paper's (f_Mat = 0.037 kg/(J·m), W_m,min = 102.5 J/kg, "
                  "|ψ| = 0.27). Fig. 20 shows the breakage ratios against the impact velocity instead. The fit "
                  "needs at least 3 normal impacts (θ = 90°), two of them with breakage and one below full "
                  "breakage, and at least two oblique cases of which one broke (docs/tools/fit-master-curve.md).", ""]
    else:
        lines += ["Vogel–Peukert (Eq. 26) fitted on the normal impacts (f_Mat, W_m,min), then ψ of the equivalent "
                  f"velocity (Eq. 25) on the oblique ones, with x = {mc.get('particle_size')} m, "
                  f"k = {mc.get('impact_number')} (`fit-master-curve`, GSL nonlinear least squares"
                  f"{f', on all {len(rows)} runs of the {len(seeds)} seeds at once' if several else ''}).", ""]
        if several:
            boot = mcs.get("bootstrap", {})
            lines += ["The 95 % interval over the seeds is the fit on all runs ± t₀.₉₇₅,ₙ₋₁ × its standard error "
                      f"over bootstrap resamples of whole seeds ({boot.get('resamples')} resamples, {boot.get('method')}; "
                      "docs/workflow.md, \"Statistics over seeds\"): it includes the packing-to-packing scatter, "
                      "which the fit's standard error (residuals taken as independent) does not. The bootstrap's "
                      "2.5–97.5 % percentile range is given beside it (too narrow with few seeds).", "",
                      "| parameter | fitted (all runs) | standard error (fit) | standard error (seeds) | "
                      "95 % interval over seeds | bootstrap percentiles | one fit per seed | paper |",
                      "|---|---:|---:|---:|---:|---:|---:|---:|"]
            per_seed = mcs.get("per_seed", [])
            for key, label, spec in (("f_mat", "f_Mat (kg/(J·m))", ".4g"), ("w_min", "W_m,min (J/kg)", ".4g"),
                                     ("psi", "\\|ψ\\|", ".3g")):
                s = mcs.get(key, {}).get("seeds")
                ci = f"[{fmt(s['ci95'][0], spec)}, {fmt(s['ci95'][1], spec)}]" if s else "–"
                pct = f"[{fmt(s['percentile95'][0], spec)}, {fmt(s['percentile95'][1], spec)}]" if s else "–"
                each = ", ".join(fmt(e.get(key), spec) if "refused" not in e else "refused" for e in per_seed)
                lines.append(f"| {label} | {fmt(mc.get(key), spec)} | {fmt(mc.get(key + '_stderr'), '.2g')} | "
                             f"{fmt(s['se'] if s else None, '.2g')} | {ci} | {pct} | {each or '–'} | {PAPER[key]} |")
            lines.append("")
        else:
            lines += ["| parameter | fitted | standard error | paper |", "|---|---:|---:|---:|",
                      f"| f_Mat (kg/(J·m)) | {fmt(mc.get('f_mat'), '.4g')} | {fmt(mc.get('f_mat_stderr'), '.2g')} | {PAPER['f_mat']} |",
                      f"| W_m,min (J/kg) | {fmt(mc.get('w_min'), '.4g')} | {fmt(mc.get('w_min_stderr'), '.2g')} | {PAPER['w_min']} |",
                      f"| \\|ψ\\| | {fmt(mc.get('psi'), '.3g')} | {fmt(mc.get('psi_stderr'), '.2g')} | {PAPER['psi']} |", ""]
        lines += [f"Threshold velocity √(2 W_min) = {fmt(mc.get('threshold_velocity'), '.3g')} m/s (paper: 14.3 m/s); "
                  f"R² normal {fmt(mc.get('r_squared_normal'), '.3f')}, oblique {fmt(mc.get('r_squared_oblique'), '.3f')}, "
                  f"all cases on one curve {fmt(mc.get('r_squared_master'), '.3f')}.", ""]
        warnings = list(mc.get("warnings", [])) + list(mcs.get("warnings", []))
        for w in warnings:
            lines.append(f"- warning: {w}")
        if warnings:
            lines.append("")

    lines += ["## Figures", ""]
    if several:
        lines += [f"Figs 13, 18, 19 and 20: each case's mean over the {len(seeds)} seeds with its 95 % interval, "
                  f"every run as a grey point; Figs 5–11 and 17 show the body of seed {shown} (`{body_info[shown]['dir']}`).",
                  ""]
    speeds, angles = imp.get("velocities") or [0], imp.get("angles_deg") or [0]
    for name, caption, *note in FIGURES:
        sweep = {"slow": f"{min(speeds):g}", "fast": f"{max(speeds):g}", "steep": f"{max(angles):g}"}
        caption, note = caption.format(**sweep), [n.format(**sweep) for n in note]
        png = os.path.join(results, "figures", name + ".png")
        if not os.path.exists(png):
            fail(f"{png}: missing")
        svg = f" ([SVG](figures/{name}.svg))" if os.path.exists(os.path.join(results, "figures", name + ".svg")) else ""
        lines += [f"**{caption}**{svg}", "", f"![{caption}](figures/{name}.png)", ""] + [n for x in note for n in (x, "")]

    commits = sorted({a.get("git_commit") for _, a in provenance if a.get("git_commit")})
    versions = {}
    for _, a in provenance:
        if a.get("tool"):
            versions.setdefault(a["tool"], set()).add(str(a.get("version", "?")))
    lines += ["## Provenance", "",
              f"- git commit{'s' if len(commits) > 1 else ''} of the tools: {', '.join(f'`{c}`' for c in commits) or '–'}",
              f"- scene `{scene_path}`, SHA-256 `{scene_hash}`"
              f"{' (every file descends from it)' if not stale else ''}",
              "- tool versions: " + ", ".join(f"{t} {'/'.join(sorted(versions[t]))}"
                                               for t in STEPS if t in versions), ""]

    totals = {}
    sidecars = [p for s in seeds for p in (body_info[s]["packing_path"], body_info[s]["assembly_path"])]
    sidecars += [mc_path] if fitted else []
    sidecars += [os.path.join(r["dir"], f) for r in rows for f in ("impact.h5", "fragments.h5", "sizes.h5", "psd.json")]
    missing = 0
    for path in sidecars:
        c = cost(path)
        if c is None:
            missing += 1
            continue
        tool = next((os.path.basename(w) for w in c["command"] if os.path.basename(w) in STEPS), "other")
        t = totals.setdefault(tool, [0, 0.0, 0.0])
        t[0] += 1
        t[1] += c["wall_seconds"]
        t[2] += c["cpu_seconds"]
    lines += ["## Cost", "",
              "Every step's wall and CPU time (user + system, of the step's processes), summed over the runs "
              "that made the current files; with `make -j2` the elapsed time is about the wall total over 2.", "",
              "| step | runs | wall (s) | CPU (s) |", "|---|---:|---:|---:|"]
    for tool in STEPS + ["other"]:
        if tool in totals:
            k, wall, cpu = totals[tool]
            lines.append(f"| {tool} | {k} | {wall:.1f} | {cpu:.1f} |")
    wall = sum(t[1] for t in totals.values())
    cpu = sum(t[2] for t in totals.values())
    lines += [f"| **total** | {sum(t[0] for t in totals.values())} | **{wall:.1f}** | **{cpu:.1f}** |", ""]
    if missing:
        lines += [f"({missing} outputs have no cost record: made outside the DAG or by an older pipeline.)", ""]

    write_atomic(out, "\n".join(lines))
    print(f"report: {out} ({len(rows)} runs, {ncases} cases × {len(seeds)} seed{'s' if several else ''}, "
          f"total cost {cpu:.0f} CPU s)")


if __name__ == "__main__":
    main_guard(main)
