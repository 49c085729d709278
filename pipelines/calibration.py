#!/usr/bin/python3
"""calibration.py CAL_DIR SPEED: the report of the platen tests (docs/workflow.md "calibration").

Reads CAL_DIR/<test>/v<speed>_s<seed>[_xi<xi>]/{strength.json,test.h5,test.time.json} for the tests
ucs and bts, and writes, each atomically:
  CAL_DIR/report.md         strengths (mean ± sd over the seeds at SPEED) against the paper's
                            Appendix A (UCS 27.9 MPa, BTS 4.9 MPa), the loading-rate study, the
                            time-step check and the cost of every run;
  CAL_DIR/stress_strain.png the stress-strain curves (σ = F / (π D² / 4) for UCS, 2F / (π D t) for
                            BTS, against the platen strain) of every seed at SPEED;
  CAL_DIR/rate.png          strength against platen speed (seed 1);
  CAL_DIR/cracks.png        where the bonds broke (seed 1 at SPEED): the midpoints of the broken
                            bonds at their t = 0 positions, projected along y for UCS (the side
                            view of the cone or shear band) and along the axis x for BTS (the end
                            view of the splitting crack), over the spheres in grey.
Exit 2 (`calibration.py: error: …`) when an input is missing or unreadable.
"""
import glob
import math
import os
import re
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from script_io import fail, read_json  # noqa: E402

PAPER = {"ucs": 27.9e6, "bts": 4.9e6}  # Wang, Ge & Chen (2022), Appendix A
NAME = {"ucs": "UCS", "bts": "BTS"}
RUN = re.compile(r"v(?P<v>[0-9.e-]+)_s(?P<s>[0-9]+)(_xi(?P<xi>[0-9.e-]+))?$")


def write_atomic(path, data, mode="w"):
    temp = f"{path}.tmp.{os.getpid()}"
    with open(temp, mode, **({} if "b" in mode else {"encoding": "utf-8"})) as f:
        f.write(data)
    os.replace(temp, path)


def runs(cal):
    """{(test, speed, seed, xi): {"strength": json, "h5": path, "cpu": s or None}}."""
    out = {}
    for test in PAPER:
        for d in sorted(glob.glob(os.path.join(cal, test, "v*_s*"))):
            m = RUN.match(os.path.basename(d))
            if not m or not os.path.exists(os.path.join(d, "strength.json")):
                continue
            s = read_json(os.path.join(d, "strength.json"), "strength.json")
            t = os.path.join(d, "test.time.json")
            cpu = read_json(t, "timing")["cpu_seconds"] if os.path.exists(t) else None
            key = (test, float(m["v"]), int(m["s"]), float(m["xi"]) if m["xi"] else None)
            h5 = os.path.join(d, "test.h5")
            try:
                with h5py.File(h5, "r") as h:
                    steps = int(h.attrs["steps"])
            except (OSError, KeyError) as e:
                fail(f"{h5}: cannot read the attribute steps: {e}")
            out[key] = {"strength": s, "h5": h5, "cpu": cpu, "dir": d, "steps": steps}
    return out


def curve(path, test):
    """(strain, stress) of a test.h5: mean platen force over the strength formula's area."""
    try:
        with h5py.File(path, "r") as h:
            d = h["/loading/displacement"][()]
            f = 0.5 * (h["/loading/force_top"][()] + h["/loading/force_bottom"][()])
            D, t, g = (float(h.attrs[k]) for k in ("specimen_diameter", "specimen_length", "platen_gap"))
    except (OSError, KeyError) as e:
        fail(f"{path}: cannot read the /loading series: {e}")
    area = math.pi * D * D / 4 if test == "ucs" else math.pi * D * t / 2
    return d / g, f / area


def cracks(path, test, data_dir):
    """Writes <test>_spheres.dat and <test>_broken.dat (mm, the projection's two coordinates)."""
    try:
        with h5py.File(path, "r") as h:
            x = h["/initial/position"][()]
            pairs = h["/bonds/particles"][()].reshape(-1, 2)
            intact = h["/bonds/intact"][()]
    except (OSError, KeyError) as e:
        fail(f"{path}: cannot read the bond state: {e}")
    axes = (0, 2) if test == "ucs" else (1, 2)  # UCS: x-z side view; BTS (axis on x): y-z end view
    mid = 0.5 * (x[pairs[:, 0]] + x[pairs[:, 1]])[intact == 0]
    np.savetxt(os.path.join(data_dir, f"{test}_spheres.dat"), 1e3 * x[:, axes], fmt="%.5g")
    np.savetxt(os.path.join(data_dir, f"{test}_broken.dat"), 1e3 * mid[:, axes] if len(mid) else np.zeros((0, 2)), fmt="%.5g")
    return len(mid)


def mean_sd(xs):
    xs = np.asarray(xs, dtype=float)
    return xs.mean(), (xs.std(ddof=1) if len(xs) > 1 else float("nan"))


def gnuplot(png, script, size="900,600"):
    temp = f"{png}.tmp.{os.getpid()}.png"
    proc = subprocess.run(["gnuplot"], input=f'set terminal pngcairo size {size} enhanced font "DejaVu Sans,14"\n'
                          f'set output "{temp}"\n{script}', text=True, capture_output=True, check=False)
    if proc.returncode != 0 or not os.path.exists(temp) or os.path.getsize(temp) == 0:
        fail(f"{png}: gnuplot failed (exit {proc.returncode}): {proc.stderr.strip()[:300]}")
    os.replace(temp, png)


def main(argv):
    if len(argv) != 3:
        fail("usage: calibration.py CAL_DIR SPEED")
    cal, speed = argv[1], float(argv[2])
    rs = runs(cal)
    if not rs:
        fail(f"{cal}: no <test>/v<speed>_s<seed>/strength.json found")
    data_dir = os.path.join(cal, "data")
    os.makedirs(data_dir, exist_ok=True)
    lines = ["# Platen tests: UCS and BTS against the paper's Appendix A", "",
             "Made by `make -f Makefile.workflow calibration` (pipelines/calibration.mk, pipelines/calibration.py); "
             "the scenes, tools and file formats: docs/scene.md `loading`, docs/tools/measure-strength.md.", ""]

    # 1. Strengths over the seeds at the chosen speed.
    lines += [f"## Strength at platen speed {speed:g} m/s (each platen)", "",
              "| test | seeds | strength (MPa) | paper (MPa) | ours / paper | strain at peak | E_50 (GPa) | "
              "top/bottom imbalance at peak | broken bonds: tension / compression / shear | CPU s per run |",
              "|---|---:|---:|---:|---:|---:|---:|---:|---|---:|"]
    plots = []
    for test in PAPER:
        sel = sorted((k, r) for k, r in rs.items() if k[0] == test and k[1] == speed and k[3] is None)
        if not sel:
            continue
        st = [r["strength"]["strength"] for _, r in sel]
        m, sd = mean_sd(st)
        eps = mean_sd([r["strength"]["strain_at_peak"] for _, r in sel])[0]
        e50 = [r["strength"]["secant_modulus"] for _, r in sel if r["strength"]["secant_modulus"] is not None]
        imb = max(r["strength"]["force_imbalance_at_peak"] for _, r in sel)
        b = [r["strength"]["bonds"] for _, r in sel]
        modes = " / ".join(f"{np.mean([x[k] for x in b]):.0f}" for k in ("tension", "compression", "shear"))
        cpu = [r["cpu"] for _, r in sel if r["cpu"] is not None]
        lines.append(f"| {NAME[test]} | {len(sel)} | {m / 1e6:.3g}" + (f" ± {sd / 1e6:.2g}" if len(sel) > 1 else "") +
                     f" | {PAPER[test] / 1e6:g} | {m / PAPER[test]:.2f} | {eps:.3g} | " +
                     (f"{np.mean(e50) / 1e9:.3g}" if e50 else "–") + f" | {imb:.3f} (largest) | {modes} (mean of "
                     f"{b[0]['initial']} bonds) | " + (f"{np.mean(cpu):.3g}" if cpu else "–") + " |")
        for (k, r) in sel:
            x, y = curve(r["h5"], test)
            name = f"{test}_s{k[2]}"
            np.savetxt(os.path.join(data_dir, name + ".dat"), np.column_stack([x, y / 1e6]), fmt="%.6g")
            plots.append((name, f"{NAME[test]} seed {k[2]}"))
    lines += ["", "Strength = F / (π D² / 4) (UCS) and 2F / (π D t) (BTS), F the peak of the mean platen force; "
              "± is the sample standard deviation over the packing seeds. E_50 is the secant modulus at half the "
              "peak from the platen approach (it includes the particle–platen contact compliance).", ""]

    # 2. Loading rate (seed 1).
    lines += ["## Loading rate (seed 1)", "", "| test | platen speed (m/s) | strength (MPa) | change from the next faster | "
              "imbalance at peak | steps | CPU s |", "|---|---:|---:|---:|---:|---:|---:|"]
    rate_blocks = []
    for test in PAPER:
        sel = sorted(((k, r) for k, r in rs.items() if k[0] == test and k[2] == 1 and k[3] is None), key=lambda kr: -kr[0][1])
        prev = None
        rows = []
        for k, r in sel:
            s = r["strength"]["strength"]
            change = f"{(s / prev - 1) * 100:+.1f} %" if prev else "–"
            lines.append(f"| {NAME[test]} | {k[1]:g} | {s / 1e6:.3g} | {change} | {r['strength']['force_imbalance_at_peak']:.3f} | "
                         f"{r['steps']:,} | {r['cpu'] if r['cpu'] is not None else '–'} |")
            rows.append(f"{k[1]:g} {s / PAPER[test]:.6g}")
            prev = s
        if rows:
            rate_blocks.append((test, rows))
    lines += ["", "Each speed is half the last; the rate criterion is a change below 3 % on halving.", ""]

    # 3. Time step.
    xi_rows = [(k, r) for k, r in rs.items() if k[3] is not None]
    if xi_rows:
        lines += ["## Time-step factor (seed 1)", "", "| test | platen speed | ξ | strength (MPa) | against the scene's ξ |",
                  "|---|---:|---:|---:|---:|"]
        for k, r in sorted(xi_rows):
            base = rs.get((k[0], k[1], k[2], None))
            rel = f"{(r['strength']['strength'] / base['strength']['strength'] - 1) * 100:+.2f} %" if base else "–"
            lines.append(f"| {NAME[k[0]]} | {k[1]:g} | {k[3]:g} | {r['strength']['strength'] / 1e6:.4g} | {rel} |")
        lines.append("")

    lines += ["## Figures", "", "![stress-strain](stress_strain.png)", "", "![rate](rate.png)", ""]
    if plots:
        cmd = ", ".join(f'"{os.path.join(data_dir, n)}.dat" using 1:2 with lines lw 2 title "{t}"' for n, t in plots)
        gnuplot(os.path.join(cal, "stress_strain.png"),
                f'set xlabel "platen strain δ/g"\nset ylabel "stress (MPa)"\nset grid\nset key top right\n'
                f'set title "Platen tests at {speed:g} m/s (paper: UCS 27.9, BTS 4.9 MPa)"\nplot {cmd}\n')
    if rate_blocks:
        for test, rows in rate_blocks:
            write_atomic(os.path.join(data_dir, f"rate_{test}.dat"), "\n".join(rows) + "\n")
        cmd = ", ".join(f'"{os.path.join(data_dir, "rate_" + t)}.dat" using 1:2 with linespoints lw 2 pt 7 title "{NAME[t]} / paper"'
                        for t, _ in rate_blocks)
        gnuplot(os.path.join(cal, "rate.png"),
                'set logscale x 2\nset xlabel "platen speed (m/s, each platen)"\nset ylabel "strength / paper\'s"\n'
                f'set grid\nset key top left\nset title "Loading rate (seed 1)"\nplot {cmd}\n')
    crack_tests = [t for t in PAPER if (t, speed, 1, None) in rs]
    if crack_tests:
        parts = []
        for t in crack_tests:
            n = cracks(rs[(t, speed, 1, None)]["h5"], t, data_dir)
            view = "side view" if t == "ucs" else "end view"
            parts.append(f'set title "{NAME[t]}: {n} broken bonds ({view})"\nset size ratio -1\n'
                         f'set xlabel "{"x" if t == "ucs" else "y"} (mm)"\nset ylabel "z (mm, loading axis)"\n'
                         f'plot "{os.path.join(data_dir, t + "_spheres.dat")}" using 1:2 with points pt 7 ps 0.6 lc rgb "#cccccc" '
                         f'title "spheres", "{os.path.join(data_dir, t + "_broken.dat")}" using 1:2 with points pt 7 ps 0.5 '
                         f'lc rgb "#d95f02" title "broken bonds"\n')
        gnuplot(os.path.join(cal, "cracks.png"), f"set multiplot layout 1,{len(parts)} title "
                '"grey: spheres, orange: broken bonds (t = 0 positions)"\nunset key\n' + "".join(parts) + "unset multiplot\n",
                size="1200,650")
        lines += ["![cracks](cracks.png)", ""]
    write_atomic(os.path.join(cal, "report.md"), "\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
