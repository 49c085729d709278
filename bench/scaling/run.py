#!/usr/bin/python3
"""run.py SIMULATE [options]: simulate's cost per bond-step and memory per bond against body size.

Bodies: copies of a scene (default paper-80mm) with the assembly radius scaled so that `pack` +
`bond` give about the requested number of bonds, R = R_0 (B / B_0)^(1/3) from the scene's own
(R_0, B_0) = (0.04 m, 56,979); the paper's radii, materials and bond rule throughout. The largest
body is packed with `pack`; each smaller one is the central sphere of radius R cut from that packing
(one microstructure for all sizes); all are bonded with `bond` (both from --tools, default:
SIMULATE's directory), built once into --workdir and reused.

Each body runs the scene's 20 m/s normal impact with the bond strengths raised to 1e30 Pa
(`--set`), one thread, at two step counts (default 200 and 1,200). Unbreakable bonds keep the work per
step proportional to the bonds at every size: with the paper's strengths the small bodies lose most
of their bonds within the window (1,019 bonds: 86 % broken by step 1,200) and a broken bond costs
nothing, which would make them look cheap. Cost per bond-step = (CPU_long − CPU_short) / (bonds × (steps_long − steps_short)), CPU =
user + system of the child (wait4), so reading, set-up and writing cancel; the median over the
repeats. Peak RSS: GNU time's %M of the long run (the whole process: the binary, its libraries and
HDF5 included, ≈ 18 MiB for the smallest body); also printed per added bond between sizes.
Printed as a table; --tsv writes it for plot.sh. The timed runs are pinned to one CPU (--cpu; on a
VM the vCPUs can differ in speed by 2x, bench/cpu_probe.py).
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time

PROG = "run.py"
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import cpu_probe  # noqa: E402  (bench/cpu_probe.py)
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
R0, B0 = 0.04, 56979  # paper-80mm: assembly radius and its bond count (bench/README.md)


def fail(message):
    print(f"{PROG}: error: {message}", file=sys.stderr)
    sys.exit(2)


def run(command, log_path, env=None):
    """(CPU seconds, wall seconds, peak RSS KiB) of the child; fails with the log's end on error.

    The child runs under GNU time, whose %M is the peak RSS of the command alone: a child forked
    straight from this Python process would report Python's own RSS (~50 MiB) as its ru_maxrss,
    because Linux carries the pre-exec peak over. The CPU time from wait4 includes GNU time's waited
    child, so it is the command's (plus GNU time's ~1 ms)."""
    rss_file = f"{log_path}.rss"
    command = ["/usr/bin/time", "-f", "%M", "-o", rss_file] + command
    with open(log_path, "w", encoding="utf-8") as log:
        start = time.monotonic()
        proc = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.monotonic() - start
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        with open(log_path, encoding="utf-8", errors="replace") as f:
            tail = "".join(f.readlines()[-10:])
        fail(f"{' '.join(command)} exited {code}; the end of {log_path}:\n{tail}")
    with open(rss_file, encoding="utf-8") as f:
        rss = int(f.read().split()[-1])
    os.unlink(rss_file)
    return usage.ru_utime + usage.ru_stime, wall, rss


def scene_for(scene_path, bonds_target, work):
    with open(scene_path, encoding="utf-8") as f:
        scene = json.load(f)
    radius = R0 * (bonds_target / B0) ** (1 / 3)
    scene["name"] = f"scaling-{bonds_target:g}"
    scene["assembly"]["radius"] = round(radius, 6)
    scene_file = os.path.join(work, f"b{bonds_target:g}.json")
    with open(scene_file, "w", encoding="utf-8") as f:
        json.dump(scene, f, indent=1)
    return scene_file, radius


def prepare(tools, scene_path, targets, work):
    """Scene copies, packings and assemblies for every size (built once, reused).

    Only the largest body is packed; every smaller one is the central sphere of radius R of that
    packing (the spheres with |x| + r <= R), so all sizes share one microstructure (pack cannot
    reach φ = 0.63 in a sphere of a few hundred spheres, and a separate packing per size would mix
    wall effects into the scaling)."""
    import h5py
    import numpy as np
    big = max(targets)
    bodies = {}
    mother_scene, mother_radius = scene_for(scene_path, big, work)
    mother = os.path.join(work, f"b{big:g}_packing.h5")
    if not os.path.exists(mother):
        cpu, wall, rss = run([os.path.join(tools, "pack"), mother_scene, "-o", mother],
                             os.path.join(work, f"b{big:g}_pack.log"))
        print(f"  pack b{big:g}: {cpu:.1f} CPU-s, {wall:.1f} s wall, peak RSS {rss / 1024:.0f} MiB",
              file=sys.stderr, flush=True)
    with h5py.File(mother, "r") as f:
        x, r, m = f["/particles/position"][()], f["/particles/radius"][()], f["/particles/mass"][()]
    for t in targets:
        scene_file, radius = scene_for(scene_path, t, work)
        packing, assembly = os.path.join(work, f"b{t:g}_packing.h5"), os.path.join(work, f"b{t:g}_assembly.h5")
        if t == big:
            if not os.path.exists(assembly):
                run([os.path.join(tools, "bond"), scene_file, mother, "-o", assembly],
                    os.path.join(work, f"b{t:g}_bond.log"))
            bodies[t] = (scene_file, assembly, radius)
            continue
        # A cut-out has fewer bonds per sphere near its surface than the scene's R_0, B_0 predict:
        # grow the cut radius by (target / bonds)^(1/3) until the count is within 5 % (≤ 8 tries).
        for _ in range(8):
            if os.path.exists(assembly):
                with h5py.File(assembly, "r") as f:
                    got = len(f["/bonds/particles"])
                if abs(got / t - 1) <= 0.05:
                    break
                radius *= (t / got) ** (1 / 3)
                os.unlink(assembly)
            keep = np.linalg.norm(x, axis=1) + r <= radius
            temp = f"{packing}.tmp.{os.getpid()}"
            with h5py.File(temp, "w") as f:
                f["/particles/position"], f["/particles/radius"], f["/particles/mass"] = x[keep], r[keep], m[keep]
            os.replace(temp, packing)
            run([os.path.join(tools, "bond"), scene_file, packing, "-o", assembly], os.path.join(work, f"b{t:g}_bond.log"))
        bodies[t] = (scene_file, assembly, radius)
    return [bodies[t] for t in targets]


def main(argv):
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0].split(": ", 1)[1],
                                epilog=__doc__.split("\n\n", 1)[1], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("simulate", help="the simulate binary to measure")
    p.add_argument("--tools", help="directory with pack and bond [default: SIMULATE's]")
    p.add_argument("--scene", default=os.path.join(ROOT, "data/scenes/paper-80mm.json"))
    p.add_argument("--bonds", default="1e3,3e3,1e4,3e4,1e5,3e5,1e6", help="target bond counts [default: %(default)s]")
    p.add_argument("--workdir", default="bench-scaling-work")
    p.add_argument("--steps", type=int, nargs=2, default=[200, 1200], metavar=("SHORT", "LONG"))
    p.add_argument("--repeats", type=int, default=3, help="repeats below 2e5 bonds (one above) [default: 3]")
    p.add_argument("--prepare-only", action="store_true", help="build the assemblies and stop")
    p.add_argument("--tsv", help="write the table here (for plot.sh)")
    p.add_argument("--cpu", type=int, default=None,
                   help="run the timed simulate runs pinned to this CPU [default: the fastest one by "
                        "bench/cpu_probe.py; -1: not pinned]")
    p.add_argument("--version", action="version", version=f"{PROG} (dembreak) 0.1.0")
    args = p.parse_args(argv[1:])
    try:
        targets = [float(b) for b in args.bonds.split(",")]
    except ValueError:
        fail(f"--bonds: not a comma list of numbers: '{args.bonds}'")
    if not all(t >= 100 for t in targets):
        fail(f"--bonds: every count must be >= 100, got {args.bonds}")
    if not (0 < args.steps[0] < args.steps[1]):
        fail(f"--steps: need 0 < SHORT < LONG, got {args.steps}")
    simulate = os.path.abspath(args.simulate)
    tools = os.path.abspath(args.tools or os.path.dirname(simulate))
    os.makedirs(args.workdir, exist_ok=True)
    work = os.path.abspath(args.workdir)
    import h5py
    import numpy as np

    bodies = prepare(tools, args.scene, targets, work)
    if args.prepare_only:
        return 0
    version = subprocess.run([simulate, "--version"], capture_output=True, text=True).stdout.strip()
    args.cpu, speeds = cpu_probe.pin(args.cpu, fail)  # inherited by every child
    print(f"CPUs: {cpu_probe.describe(speeds)}; {'timed runs on cpu %d' % args.cpu if args.cpu >= 0 else 'not pinned'}")
    print(f"simulate: {simulate} ({version}); steps {args.steps[0]} and {args.steps[1]}; "
          f"load average {os.getloadavg()[0]:.2f} at start")
    print(f"{'bonds':>9} {'spheres':>8} {'R (m)':>7} {'ns/bond-step':>12} {'spread':>7} {'peak RSS MiB':>12} "
          f"{'B/bond':>7} {'broken':>7}")
    env = dict(os.environ, OMP_NUM_THREADS="1")
    unbreakable = [a for k in ("tensile", "compressive", "shear") for a in ("--set", f"bond.{k}_strength=1e30")]
    rows = []
    for (scene_file, assembly, radius), target in zip(bodies, targets):
        with h5py.File(assembly, "r") as f:
            bonds = len(f["/bonds/particles"])
            spheres = len(f["/particles/radius"])
        tag = f"b{target:g}"
        probe = os.path.join(work, f"{tag}_probe.h5")
        run([simulate, scene_file, assembly, "--velocity", "20", "--angle", "90", "--end-time", "1e-15",
             "--threads", "1", "-o", probe], os.path.join(work, f"{tag}_probe.log"), env)
        with h5py.File(probe, "r") as f:
            dt = float(f.attrs["time_step"])
        costs, rss, broken = [], 0, 0
        for k in range(args.repeats if bonds < 2e5 else 1):
            cpu = []
            for steps in args.steps:
                out = os.path.join(work, f"{tag}_run.h5")
                c, _, m = run([simulate, scene_file, assembly, "--velocity", "20", "--angle", "90",
                               "--end-time", repr(steps * dt), "--threads", "1", "-o", out] + unbreakable,
                              os.path.join(work, f"{tag}_{steps}.log"), env)
                cpu.append(c)
                if steps == args.steps[1]:
                    rss = max(rss, m)
                    with h5py.File(out, "r") as f:
                        if int(f.attrs["steps"]) != steps:
                            fail(f"{out}: {int(f.attrs['steps'])} steps, expected {steps}")
                        broken = int(np.sum(f["/bonds/intact"][()] == 0))
                os.unlink(out)
            costs.append((cpu[1] - cpu[0]) / (bonds * (args.steps[1] - args.steps[0])))
        cost = statistics.median(costs)
        spread = (max(costs) - min(costs)) / cost if len(costs) > 1 else float("nan")
        row = {"target": target, "bonds": bonds, "spheres": spheres, "radius": radius, "dt": dt,
               "ns_per_bond_step": cost * 1e9, "spread": spread, "repeats": len(costs),
               "peak_rss_kib": rss, "bytes_per_bond": rss * 1024 / bonds, "broken": broken}
        rows.append(row)
        print(f"{bonds:>9,} {spheres:>8,} {radius:>7.4f} {cost * 1e9:>12.1f} {spread:>7.1%} {rss / 1024:>12.1f} "
              f"{rss * 1024 / bonds:>7.0f} {broken:>7,}", flush=True)
    for a, b in zip(rows, rows[1:]):
        marginal = (b["peak_rss_kib"] - a["peak_rss_kib"]) * 1024 / (b["bonds"] - a["bonds"])
        print(f"  marginal memory {a['bonds']:,} -> {b['bonds']:,} bonds: {marginal:.0f} B per added bond")
    print(f"load average {os.getloadavg()[0]:.2f} at the end")
    if args.tsv:
        with open(args.tsv, "w", encoding="utf-8") as f:
            f.write("# bonds spheres ns_per_bond_step bytes_per_bond peak_rss_kib broken repeats spread\n")
            for r in rows:
                f.write(f"{r['bonds']} {r['spheres']} {r['ns_per_bond_step']:.4f} {r['bytes_per_bond']:.1f} "
                        f"{r['peak_rss_kib']} {r['broken']} {r['repeats']} {r['spread']:.4f}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
