#!/usr/bin/python3
"""report.py SCENE.json RESULTS CASE... -o report.md: the sweep's report, from the DAG's files.

Reads RESULTS/{packing,assembly}.h5 (root attributes), every RESULTS/CASE/{impact.h5,psd.json}
(CASE as pipelines/sweep.py names it: v40_a60), RESULTS/master-curve.json, the figures in
RESULTS/figures/ and the cost sidecars (*.time.json, pipelines/timed.py). Writes, atomically:
the scene (name, file, SHA-256), the packing and bonding figures, one table row per case, the
fitted f_Mat, W_min, ψ with standard errors beside the paper's values (Wang, Ge & Chen 2022,
§5.2), the figures, provenance (commits, tool versions, scene hash) and the total cost.
"""
import hashlib
import os
import sys

import h5py

from script_io import fail, read_json

PAPER = {"f_mat": 0.037, "w_min": 102.5, "psi": 0.27}
FIGURES = [("fig05_failure_modes", "Fig. 5: broken bonds by failure mode against time, normal impacts"),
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


def main(argv):
    if "-o" not in argv or argv.index("-o") + 1 >= len(argv) or argv.index("-o") < 3:
        fail("usage: report.py SCENE.json RESULTS CASE... -o report.md")
    out = argv[argv.index("-o") + 1]
    scene_path, results = argv[1], argv[2]
    cases = argv[3:argv.index("-o")]
    scene = read_json(scene_path)
    scene_hash = sha256(scene_path)

    packing_path = os.path.join(results, "packing.h5")
    assembly_path = os.path.join(results, "assembly.h5")
    packing, assembly = attributes(packing_path), attributes(assembly_path)
    n = int(need(packing, packing_path, "count"))
    m = int(need(assembly, assembly_path, "bonds"))
    provenance = [(packing_path, packing), (assembly_path, assembly)]

    rows = []
    for case in cases:
        impact_path = os.path.join(results, case, "impact.h5")
        psd_path = os.path.join(results, case, "psd.json")
        impact, psd = attributes(impact_path), read_json(psd_path)
        provenance.append((impact_path, impact))
        for step in ("fragments.h5", "sizes.h5"):
            p = os.path.join(results, case, step)
            provenance.append((p, attributes(p)))
        provenance.append((psd_path, psd.get("provenance", {})))
        if psd["bonds"]["initial"] != m:
            fail(f"{psd_path}: bonds.initial: {psd['bonds']['initial']} differs from {m} bonds in {assembly_path}")
        rows.append({"case": case, "impact": impact, "psd": psd, "cost": cost(impact_path)})
    rows.sort(key=lambda r: (-r["psd"]["angle_deg"], r["psd"]["velocity"]))

    mc_path = os.path.join(results, "master-curve.json")
    mc = read_json(mc_path)
    provenance.append((mc_path, mc.get("provenance", {})))

    lines = [f"# dembreak report: scene `{scene.get('name', '?')}`", ""]
    if scene.get("description"):
        lines += [f"> {scene['description']}", ""]
    imp, num, ana = scene.get("impact", {}), scene.get("numerics", {}), scene.get("analysis", {})
    lines += ["## Scene", "",
              "| | |", "|---|---|",
              f"| name | `{scene.get('name')}` |",
              f"| file | `{scene_path}` |",
              f"| SHA-256 | `{scene_hash}` |",
              f"| assembly | sphere R = {scene['assembly']['radius'] * 1e3:g} mm, radii uniform in "
              f"[{scene['assembly']['particle_radius_min'] * 1e3:g}, {scene['assembly']['particle_radius_max'] * 1e3:g}] mm, "
              f"target solid fraction {scene['assembly']['solid_fraction']:g}, seed {scene['assembly']['seed']} |",
              f"| sweep | v ∈ {{{', '.join(f'{v:g}' for v in imp.get('velocities', []))}}} m/s × "
              f"θ ∈ {{{', '.join(f'{a:g}' for a in imp.get('angles_deg', []))}}}° ({len(cases)} cases) |",
              f"| numerics | ξ = {num.get('time_step_factor')}, end time {num.get('end_time', 0) * 1e3:g} ms after first contact |",
              f"| analysis | α = {ana.get('alpha', 0.9)}, debris cut D2/l0 < {ana.get('debris_cut', 0.1)}, "
              f"ellipsoid `{ana.get('ellipsoid_method', 'moments')}` |", ""]
    stale = sorted({p for p, a in provenance if a.get("scene_sha256") not in (None, scene_hash)})
    if stale:
        lines += [f"**Warning:** these files descend from another version of the scene: {', '.join(stale)}", ""]

    initial_mass = rows[0]["psd"]["initial_mass"] if rows else None
    lines += ["## Packing and bonding", "",
              "| | |", "|---|---|",
              f"| spheres N | {n:,} |",
              f"| solid fraction | {fmt(packing.get('solid_fraction'), '.4f')} (target {scene['assembly']['solid_fraction']:g}) |",
              f"| largest overlap | {fmt(packing.get('max_overlap_ratio'), '.2g')} r_min |",
              f"| bonds M | {m:,} (η = {fmt(assembly.get('contact_radius_multiplier'), 'g')}, "
              f"λ = {fmt(assembly.get('radius_multiplier'), 'g')}) |",
              f"| bonds per particle M/N | {m / n:.2f} (mean coordination 2M/N = {2 * m / n:.2f}) |",
              f"| isolated particles | {fmt(assembly.get('isolated_particles'), 'd')} |",
              f"| initial mass | {fmt(initial_mass, '.4g')} kg |",
              f"| l0 (D2 of the intact body) | {fmt(rows[0]['psd']['l0'] * 1e3 if rows else None, '.3g')} mm |", ""]

    lines += ["## Cases", "",
              "Damage ratio: broken / initial bonds (Eq. 17); breakage ratio: mass of the fragments with "
              f"D2/l0 < {ana.get('debris_cut', 0.1)} over the initial mass; energy error: largest "
              "|E_total − E_total(0)| relative to the input energy (`max_energy_error` of impact.h5); wall "
              "and CPU time of simulate.", "",
              "| case | v (m/s) | θ (°) | damage ratio | breakage ratio | fragments | largest fragment | "
              "broken in tension | in compression | in shear | energy error | steps | simulate wall (s) | CPU (s) |",
              "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        p, b = r["psd"], r["psd"]["bonds"]
        lines.append(f"| `{r['case']}` | {p['velocity']:g} | {p['angle_deg']:g} | {fmt(p['damage_ratio'], '.3f')} | "
                     f"{fmt(p['breakage_ratio'], '.3f')} | {p['fragments']['count']:,} | "
                     f"{fmt(p['fragments']['largest_mass_fraction'], '.3f')} | {b['tension']:,} | "
                     f"{b['compression']:,} | {b['shear']:,} | {fmt(r['impact'].get('max_energy_error'), '.2g')} | "
                     f"{int(r['impact'].get('steps', 0)):,} | "
                     f"{fmt(r['cost']['wall_seconds'] if r['cost'] else None, '.1f')} | "
                     f"{fmt(r['cost']['cpu_seconds'] if r['cost'] else None, '.1f')} |")
    lines.append("")

    lines += ["## Master curve", "",
              "Vogel–Peukert (Eq. 26) fitted on the normal impacts (f_Mat, W_m,min), then ψ of the equivalent "
              f"velocity (Eq. 25) on the oblique ones, with x = {mc.get('particle_size')} m, "
              f"k = {mc.get('impact_number')} (`fit-master-curve`, GSL nonlinear least squares).", "",
              "| parameter | fitted | standard error | paper |", "|---|---:|---:|---:|",
              f"| f_Mat (kg/(J·m)) | {fmt(mc.get('f_mat'), '.4g')} | {fmt(mc.get('f_mat_stderr'), '.2g')} | {PAPER['f_mat']} |",
              f"| W_m,min (J/kg) | {fmt(mc.get('w_min'), '.4g')} | {fmt(mc.get('w_min_stderr'), '.2g')} | {PAPER['w_min']} |",
              f"| \\|ψ\\| | {fmt(mc.get('psi'), '.3g')} | {fmt(mc.get('psi_stderr'), '.2g')} | {PAPER['psi']} |", "",
              f"Threshold velocity √(2 W_min) = {fmt(mc.get('threshold_velocity'), '.3g')} m/s (paper: 14.3 m/s); "
              f"R² normal {fmt(mc.get('r_squared_normal'), '.3f')}, oblique {fmt(mc.get('r_squared_oblique'), '.3f')}, "
              f"all cases on one curve {fmt(mc.get('r_squared_master'), '.3f')}.", ""]
    for w in mc.get("warnings", []):
        lines.append(f"- warning: {w}")
    if mc.get("warnings"):
        lines.append("")

    lines += ["## Figures", ""]
    for name, caption in FIGURES:
        png = os.path.join(results, "figures", name + ".png")
        if not os.path.exists(png):
            fail(f"{png}: missing")
        svg = f" ([SVG](figures/{name}.svg))" if os.path.exists(os.path.join(results, "figures", name + ".svg")) else ""
        lines += [f"**{caption}**{svg}", "", f"![{caption}](figures/{name}.png)", ""]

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
    sidecars = [packing_path, assembly_path, mc_path]
    sidecars += [os.path.join(results, c, f) for c in cases for f in
                 ("impact.h5", "fragments.h5", "sizes.h5", "psd.json")]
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

    temp = f"{out}.tmp.{os.getpid()}.md"
    with open(temp, "w", encoding="utf-8") as f:
        f.write("\n".join(lines))
    os.replace(temp, out)
    print(f"report: {out} ({len(rows)} cases, total cost {cpu:.0f} CPU s)")


if __name__ == "__main__":
    main(sys.argv)
