#!/usr/bin/python3
"""Speed versus accuracy tables (pipelines/convergence.mk, docs/speed-accuracy.md).

  convergence.py DIR OUTPUT...            tabulate the runs into DIR/table.{md,csv}, DIR/convergence.png
  convergence.py --expect-abort OUT -- COMMAND...
                                          run a simulate that must stop (ξ past the limit) and
                                          record its exit code and message in OUT (JSON)
  convergence.py --plot TABLE.csv OUT.png TITLE
                                          redraw the plot from a table.csv (columns as written
                                          here; a `damage_sd` column, as in
                                          docs/figures/speed_accuracy_demo.csv, gives the
                                          resolution rows error bars instead of one point a seed)

Each OUTPUT is DIR/<knob>/v<V>_a<A>/psd.json (a finished run) or .../abort.json. A run's row
joins psd.json (damage and breakage ratio, fragments, initial bonds), the root attributes of
impact.h5 (max_energy_error, steps, time_step) and impact.time.json (wall and CPU seconds of
simulate, from timed.py). Resolution rows add the particle count and the solid fraction of the
packing (Σ r³ / R³, from packing.h5). Relative differences are against the finest setting of
each knob: the smallest ξ, the largest R/r̄ (mean over seeds), the scene as it is (switches).
"""
import csv
import io
import json
import math
import os
import re
import statistics
import sys

from script_io import ScriptError, error_line, main_guard, run, run_measured, write_atomic, write_json_atomic

COLUMNS = ["knob", "setting", "seed", "angle_deg", "velocity", "status", "particles", "solid_fraction",
           "bonds", "time_step", "steps", "damage_ratio", "breakage_ratio", "fragments", "max_energy_error",
           "wall_s", "cpu_s", "bond_steps_per_s", "message"]


def expect_abort(out, command):
    """Run COMMAND; record exit code and last stderr line. A run that does not abort is recorded too."""
    proc, wall, _ = run_measured(command)
    record = {"command": command, "exit_code": proc.returncode, "wall_seconds": round(wall, 3),
              "aborted": proc.returncode == 1, "message": error_line(proc.stderr),
              "summary": proc.stdout.strip()}
    output = command[command.index("-o") + 1] if "-o" in command else None
    if output and os.path.exists(output):
        os.remove(output)  # the study wants the abort, not a result past the limit
    print(f"convergence: {out}: exit {proc.returncode}: {record['message']}")
    write_json_atomic(out, record)
    return 0 if proc.returncode in (0, 1) else proc.returncode


def h5_attrs(path):
    import h5py
    with h5py.File(path, "r") as f:
        return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}


def packing_info(path):
    import h5py
    import numpy as np
    scene = json.loads(h5_attrs(path).get("scene", "{}") or "{}")
    with h5py.File(path, "r") as f:
        r = np.asarray(f["/particles/radius"])
    radius = scene.get("assembly", {}).get("radius")
    phi = float(np.sum(r ** 3) / radius ** 3) if radius else float("nan")
    return len(r), phi


def parse_knob(name):
    if m := re.fullmatch(r"xi([0-9.eE+-]+)", name):
        return "time-step factor", m.group(1), ""
    if m := re.fullmatch(r"res([0-9.]+)_s([0-9]+)", name):
        return "resolution R/r", m.group(1), m.group(2)
    if m := re.fullmatch(r"sw-(.+)", name):
        return "switch", m.group(1), ""
    return name, "", ""


def row_of(root, path):
    case_dir = os.path.dirname(path)
    knob_dir = os.path.basename(os.path.dirname(case_dir))
    knob, setting, seed = parse_knob(knob_dir)
    m = re.fullmatch(r"v([0-9.]+)_a([0-9.]+)", os.path.basename(case_dir))
    row = dict.fromkeys(COLUMNS, "")
    row.update(knob=knob, setting=setting, seed=seed, velocity=float(m.group(1)), angle_deg=float(m.group(2)))
    if path.endswith("abort.json"):
        with open(path, encoding="utf-8") as f:
            a = json.load(f)
        row.update(status="aborted (exit 1)" if a["aborted"] else f"ran (exit {a['exit_code']})",
                   wall_s=a["wall_seconds"], message=a["message"].replace("|", "/").replace(",", ";"))
        return row
    with open(path, encoding="utf-8") as f:
        psd = json.load(f)
    attrs = h5_attrs(os.path.join(case_dir, "impact.h5"))
    timing_path = os.path.join(case_dir, "impact.time.json")
    timing = json.load(open(timing_path, encoding="utf-8")) if os.path.exists(timing_path) else {}
    bonds = psd["bonds"]["initial"]
    steps = int(attrs["steps"])
    # Cost: the CPU seconds of the simulate process (timed.py: user + system), which a loaded,
    # shared machine inflates far less than the wall time; bond-steps/s is per CPU second.
    wall = timing.get("wall_seconds", float("nan"))
    cpu = timing.get("cpu_seconds", float("nan"))
    row.update(status="ok", scene_name=str(attrs.get("scene_name", "")), bonds=bonds, time_step=float(attrs["time_step"]), steps=steps,
               damage_ratio=psd["damage_ratio"], breakage_ratio=psd["breakage_ratio"],
               fragments=psd["fragments"]["count"], max_energy_error=float(attrs["max_energy_error"]),
               wall_s=wall, cpu_s=cpu, bond_steps_per_s=bonds * steps / cpu if cpu and cpu > 0 else float("nan"))
    packing = os.path.join(os.path.dirname(case_dir), "packing.h5")
    if os.path.exists(packing):
        row["particles"], row["solid_fraction"] = packing_info(packing)
    return row


def fmt(v, spec):
    if v == "" or v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    return format(v, spec)


def rel(a, b):
    return (a - b) / b if b else float("nan")


def table_head(title, notes, columns, left=()):
    """The lines that open a section: its heading, each note as a paragraph and the head of its
    Markdown table (every column right-aligned but those named in `left`)."""
    lines = [f"## {title}", ""]
    for note in notes:
        lines += [note, ""]
    return lines + ["| " + " | ".join(columns) + " |", "|" + "".join("---|" if c in left else "---:|" for c in columns)]


def tables(rows):
    md = []
    angles = sorted({r["angle_deg"] for r in rows})
    ok = [r for r in rows if r["status"] == "ok"]

    xi = [r for r in rows if r["knob"] == "time-step factor"]
    if xi:
        md += table_head("Time-step factor ξ (Eq. 16)",
                         ["ΔD_r: relative difference of the damage ratio from the smallest ξ."],
                         ["θ (°)", "ξ", "status", "Δt (s)", "steps", "D_r", "ΔD_r", "B_r", "fragments", "energy error",
                          "CPU (s)", "bond-steps/s"], left={"status"})
        for a in angles:
            sub = sorted([r for r in xi if r["angle_deg"] == a], key=lambda r: float(r["setting"]))
            ref = next((r for r in sub if r["status"] == "ok"), None)
            for r in sub:
                if r["status"] != "ok":
                    md.append(f"| {a:g} | {r['setting']} | {r['status']} | | | | | | | | {fmt(r['wall_s'], '.1f')} (wall) | |")
                    continue
                md.append(f"| {a:g} | {r['setting']} | ok | {r['time_step']:.3g} | {r['steps']:,} | {r['damage_ratio']:.4f} | "
                          f"{rel(r['damage_ratio'], ref['damage_ratio']):+.2%} | {r['breakage_ratio']:.4f} | {r['fragments']} | "
                          f"{r['max_energy_error']:.2g} | {r['cpu_s']:.1f} | {r['bond_steps_per_s']:.3g} |")
        aborts = [r for r in xi if r["status"] != "ok"]
        for r in aborts:
            md += ["", f"ξ = {r['setting']}, θ = {r['angle_deg']:g}°: {r['status']}: `{r['message']}`"]
        md.append("")

    res = [r for r in ok if r["knob"] == "resolution R/r"]
    if res:
        md += table_head("Resolution R/r̄ (particle radii scaled, assembly radius, materials and bond strengths fixed)",
                         ["Per setting: mean ± sample standard deviation over the pack seeds; ΔD_r from the finest mean."],
                         ["θ (°)", "R/r̄", "seeds", "particles", "φ", "bonds", "D_r", "sd", "ΔD_r", "B_r", "fragments",
                          "energy error", "CPU (s)", "bond-steps/s"])
        for a in angles:
            by_k = {}
            for r in res:
                if r["angle_deg"] == a:
                    by_k.setdefault(float(r["setting"]), []).append(r)
            if not by_k:
                continue
            ref = statistics.mean(r["damage_ratio"] for r in by_k[max(by_k)])
            for k in sorted(by_k):
                g = by_k[k]
                d = [r["damage_ratio"] for r in g]
                sd = statistics.stdev(d) if len(d) > 1 else float("nan")
                mean = lambda key: statistics.mean(float(r[key]) for r in g)
                md.append(f"| {a:g} | {k:g} | {len(g)} | {mean('particles'):,.0f} | {mean('solid_fraction'):.3f} | "
                          f"{mean('bonds'):,.0f} | {statistics.mean(d):.4f} | {fmt(sd, '.4f')} | "
                          f"{rel(statistics.mean(d), ref):+.2%} | {mean('breakage_ratio'):.4f} | {mean('fragments'):.0f} | "
                          f"{max(r['max_energy_error'] for r in g):.2g} | {mean('cpu_s'):.1f} | {mean('bond_steps_per_s'):.3g} |")
        md.append("")

    sw = [r for r in ok if r["knob"] == "switch"]
    if sw:
        md += table_head("Physics switches (one changed at a time from the scene)", [],
                         ["θ (°)", "switch", "D_r", "ΔD_r", "B_r", "fragments", "energy error", "steps", "CPU (s)",
                          "bond-steps/s", "cost vs base"], left={"switch"})
        for a in angles:
            sub = [r for r in sw if r["angle_deg"] == a]
            base = next((r for r in sub if r["setting"] == "base"), None)
            for r in sorted(sub, key=lambda r: (r["setting"] != "base", r["setting"])):
                d = rel(r["damage_ratio"], base["damage_ratio"]) if base else float("nan")
                c = r["cpu_s"] / base["cpu_s"] if base else float("nan")
                md.append(f"| {a:g} | {r['setting']} | {r['damage_ratio']:.4f} | {d:+.2%} | {r['breakage_ratio']:.4f} | "
                          f"{r['fragments']} | {r['max_energy_error']:.2g} | {r['steps']:,} | {r['cpu_s']:.1f} | "
                          f"{r['bond_steps_per_s']:.3g} | {c:.2f} |")
        md.append("")
    return md


GNUPLOT = r"""
set terminal pngcairo size {width},620 enhanced font "DejaVu Sans,13" linewidth 1.5
set output '{png}'
set multiplot layout 1,{n} title "{title}"
set logscale x
set xrange [{xlo}:{xhi}]
set yrange [{ylo}:{yhi}]
set grid lc rgb '#dddddd'
set xlabel 'cost: CPU seconds of simulate (one thread)'
set ylabel 'damage ratio D_r'
set key outside right top vertical box opaque spacing 1.1 font ",11"
{panels}
unset multiplot
"""

SWITCH_STYLE = [(9, "#7570b3"), (11, "#e7298a"), (13, "#66a61e"), (15, "#e6ab02"), (4, "#a6761d"), (6, "#666666"),
                (8, "#1f78b4"), (10, "#b15928")]


def number(v):
    try:
        x = float(v)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def plot_layers(rows, angle):
    """The data blocks and plot clauses of one panel: ξ (a line, each point labelled with ξ),
    resolution (mean over seeds with ± sd bars, labelled R/r̄) and one point style per switch
    (named in the key: labels beside points that sit within a few percent of each other overlap)."""
    at = [r for r in rows if f"{float(r['angle_deg']):g}" == angle and number(r["cpu_s"]) and number(r["cpu_s"]) > 0
          and number(r["damage_ratio"]) is not None]
    blocks, clauses = [], []

    def block(lines):
        blocks.append("\n".join(lines))
        return len(blocks) - 1

    xi = sorted((r for r in at if r["knob"] == "time-step factor"), key=lambda r: float(r["setting"]))
    if xi:
        k = block([f"{number(r['cpu_s']):.6g} {number(r['damage_ratio']):.6g} {r['setting']}" for r in xi])
        clauses += [f"index {k} using 1:2 with linespoints pt 7 ps 1.2 lc rgb '#1b9e77' title 'ξ'",
                    f"index {k} using 1:2:3 with labels offset 0,1.1 rotate by 30 left font ',10' tc rgb '#1b9e77' notitle"]
    res = {}
    for r in at:
        if r["knob"] == "resolution R/r":
            res.setdefault(float(r["setting"]), []).append(r)
    if res:
        lines = []
        for key in sorted(res):
            g = res[key]
            d = [number(r["damage_ratio"]) for r in g]
            sd = number(g[0].get("damage_sd")) if len(g) == 1 else (statistics.stdev(d) if len(d) > 1 else None)
            lines.append(f"{statistics.mean(number(r['cpu_s']) for r in g):.6g} {statistics.mean(d):.6g} "
                         f"{sd if sd is not None else 0:.6g} {key:g}")
        k = block(lines)
        clauses += [f"index {k} using 1:2:3 with yerrorbars pt 5 ps 1.0 lc rgb '#d95f02' "
                    "title 'R/r̄ (mean ± sd, seeds)'",
                    f"index {k} using 1:2:4 with labels offset 0,-1.1 font ',10' tc rgb '#d95f02' notitle"]
    sw = sorted((r for r in at if r["knob"] == "switch"), key=lambda r: (r["setting"] != "base", r["setting"]))
    for i, r in enumerate(sw):
        pt, colour = SWITCH_STYLE[i % len(SWITCH_STYLE)]
        k = block([f"{number(r['cpu_s']):.6g} {number(r['damage_ratio']):.6g}"])
        clauses.append(f"index {k} using 1:2 with points pt {pt} ps 1.5 lc rgb '{colour}' "
                       f"title 'switch: {r['setting']}'")
    return blocks, clauses


def plot(rows, png, title):
    """convergence.png: one panel per angle of the finished rows (see plot_layers)."""
    ok = [r for r in rows if r["status"] == "ok"]
    angles = sorted({f"{float(r['angle_deg']):g}" for r in ok}, key=float)
    data_path = png + ".tmp.dat"
    blocks, panels = [], []
    for a in angles:
        b, clauses = plot_layers(ok, a)
        if not clauses:
            continue
        first = len(blocks)
        blocks += b
        clauses = [re.sub(r"^index (\d+)", lambda m: f"index {int(m.group(1)) + first}", c) for c in clauses]
        panels.append(f"set title 'θ = {a}°'\nplot '{data_path}' " + ", \\\n     '' ".join(clauses))
    if not panels:
        panels = ["set title 'no finished run'\nplot 1/0 notitle"]
    costs = [number(r["cpu_s"]) for r in ok if number(r["cpu_s"]) and number(r["cpu_s"]) > 0] or [1.0]
    damage = [number(r["damage_ratio"]) for r in ok if number(r["damage_ratio"]) is not None] or [0.5]
    script = GNUPLOT.format(png=png + ".tmp.png", panels="\n".join(panels), n=len(panels), width=960 * len(panels),
                            title=title.replace('"', "'"), xlo=min(costs) / 2, xhi=max(costs) * 2,
                            ylo=max(min(damage) - 0.08, 0), yhi=min(max(damage) + 0.08, 1.05))
    try:
        write_atomic(data_path, "\n\n\n".join(blocks) + "\n")
        run(["gnuplot"], what=f"gnuplot drawing {png}", input=script)
        os.replace(png + ".tmp.png", png)
    finally:
        for t in (data_path, png + ".tmp.png"):
            if os.path.exists(t):
                os.remove(t)


def plot_title(rows, scene):
    """The scene's name and the speed: no folder (a build or results path means nothing to a reader)."""
    speeds = sorted({float(r["velocity"]) for r in rows})
    return f"{scene}: v = {', '.join(f'{v:g}' for v in speeds)} m/s" if speeds else scene


def tabulate(root, outputs):
    rows = [row_of(root, p) for p in outputs]
    csv_path = os.path.join(root, "table.csv")
    out = io.StringIO()
    w = csv.writer(out)
    w.writerow(COLUMNS)
    for r in rows:
        w.writerow(["%g" % r[c] if isinstance(r[c], float) else r[c] for c in COLUMNS])
    write_atomic(csv_path, out.getvalue())
    ok = [r for r in rows if r["status"] == "ok"]
    md = [f"# Speed versus accuracy: {os.path.normpath(root)}", "",
          f"{len(ok)} runs ({sum(r['cpu_s'] for r in ok if isinstance(r['cpu_s'], float)):.0f} CPU s of simulate, one thread each); "
          "generated by pipelines/convergence.py from the files of pipelines/convergence.mk.", ""]
    md += tables(rows)
    write_atomic(os.path.join(root, "table.md"), "\n".join(md) + "\n")
    png = os.path.join(root, "convergence.png")
    plot([{k: ("%g" % v if isinstance(v, float) else str(v)) for k, v in r.items()} for r in rows], png,
         plot_title(rows, scene_name(root, rows)))
    print(f"convergence: {len(rows)} runs tabulated in {os.path.join(root, 'table.md')}, plot {png}")
    return 0


def scene_name(root, rows):
    """The scene of the runs (impact.h5's `scene_name`), else the name of the folder above DIR."""
    names = sorted({r["scene_name"] for r in rows if r.get("scene_name")})
    return names[0] if names else os.path.basename(os.path.dirname(os.path.normpath(root)))


def main(argv):
    if len(argv) == 5 and argv[1] == "--plot":
        with open(argv[2], encoding="utf-8", newline="") as f:
            rows = list(csv.DictReader(f))
        for key in ("knob", "setting", "angle_deg", "velocity", "status", "damage_ratio", "cpu_s"):
            if rows and key not in rows[0]:
                raise ScriptError(f"{argv[2]}: column {key}: missing", 2)
        plot(rows, argv[3], argv[4])
        print(f"convergence: {len(rows)} rows of {argv[2]} drawn in {argv[3]}")
        return 0
    if len(argv) >= 4 and argv[1] == "--expect-abort" and "--" in argv:
        k = argv.index("--")
        return expect_abort(argv[2], argv[k + 1:])
    if len(argv) < 3 or argv[1].startswith("-"):
        raise ScriptError("usage: convergence.py DIR OUTPUT... | --expect-abort OUT -- COMMAND... | "
                          "--plot TABLE.csv OUT.png TITLE", 2)
    return tabulate(argv[1], argv[2:])


if __name__ == "__main__":
    main_guard(main)
