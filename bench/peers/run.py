#!/usr/bin/python3
"""run.py SIMULATE [options]: simulate against LAMMPS on the same body, in CPU time per step.

Two phases, each run by both codes on the same body, the same time step and the same step counts:
- bonded: the assembly at 20 m/s normal onto the plate, its lowest sphere touching the plate at
  t = 0 (simulate's set-up). LAMMPS has bond_style harmonic with the bonds' axial stiffness and
  pair granular Hertz/material + the plate as a granular wall (bench/peers/in.impact and the
  settings written by export_lammps.py). Rate: bond-steps per CPU-second (initial bonds × steps).
  LAMMPS 2021's granular neighbour lists ignore special_bonds, so a bonded pair that overlaps is
  also a Hertz-Mindlin contact there; the packing's touching pairs overlap by ~0. "bonded" exports
  the LAMMPS body with --contact-gap (default 1e-5: diameters × (1 − 1e-5), mass kept), so that no
  bonded pair overlaps at t = 0 and LAMMPS spends nothing on them until the impact compresses them
  (the fair, conservative comparison); "bonded-touching" exports it as it is (gap 0): LAMMPS then
  also evaluates ~22,000 touching bonded pairs as contacts every step.
- granular: the same spheres without bonds, the positions scaled towards the centroid by
  1 − 0.0025 so that neighbours touching in the packing overlap by 0.0025 (r_A + r_B) ≈ 0.005 r̄ (the
  granular body of bench/sim/engine_step_bench.cpp), at rest, no plate. Rate: contact-steps per
  CPU-second, each code's own count of overlapping pairs integrated over the window between the two
  step counts (simulate: its /history/contacts; LAMMPS: compute contact/atom in one extra, untimed
  run sampled as often as simulate samples, so the timed runs do no sampling in between).

Each code runs alternately at two step counts (default 200 and 1,200); the rate is the work
difference over the CPU-time difference (user + system of the child, from wait4), so read-in,
set-up and output cost cancel. Repeated (default 3 times); printed: each repeat's rates, the median
rates, the ratio of each code's best rate (noise on a shared VM only slows a run, and its speed
switches between spells for minutes, so the best of several repeats is a quiet spell's rate for
both) and the ratio simulate / LAMMPS (the median of the per-repeat ratios: each pair of runs is
adjacent in time, so a change in the machine's load hits both).

Both codes run pinned to one CPU (--cpu; by default the fastest of a short probe, printed): on a
VM the virtual CPUs can differ in speed by 2x for half an hour at a time (bench/cpu_probe.py), and an unpinned
run would measure which one the scheduler picked for each code.

The assembly is built with pack + bond from SIMULATE's directory when --assembly is not given.
Run under `nice -n 10` on a shared machine; bench/README.md has the command and the figures.
"""
import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import time

PROG = "run.py"
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.dirname(HERE))
import cpu_probe  # noqa: E402  (bench/cpu_probe.py)


def fail(message):
    print(f"{PROG}: error: {message}", file=sys.stderr)
    sys.exit(2)


def run_cpu(command, log_path, env=None):
    """Runs command (stdout+stderr to log_path) and returns (CPU seconds of the child, wall s)."""
    with open(log_path, "w", encoding="utf-8") as log:
        start = time.monotonic()
        try:
            proc = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env)
        except FileNotFoundError:
            fail(f"{command[0]}: no such program")
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.monotonic() - start
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        with open(log_path, encoding="utf-8", errors="replace") as f:
            tail = "".join(f.readlines()[-15:])
        fail(f"{' '.join(command)} exited {proc.returncode}; the end of {log_path}:\n{tail}")
    return usage.ru_utime + usage.ru_stime, wall


def h5():
    try:
        import h5py
        import numpy as np
    except ImportError as e:
        fail(f"needs h5py and numpy (Debian: python3-h5py python3-numpy): {e}")
    return h5py, np


def build_assembly(bin_dir, scene, work):
    """pack + bond of the scene into work/ (kept: a second run reuses them)."""
    packing, assembly = os.path.join(work, "packing.h5"), os.path.join(work, "assembly.h5")
    if not os.path.exists(assembly):
        for cmd in ([os.path.join(bin_dir, "pack"), scene, "-o", packing],
                    [os.path.join(bin_dir, "bond"), scene, packing, "-o", assembly]):
            print("+ " + " ".join(cmd), file=sys.stderr, flush=True)
            if subprocess.run(cmd, check=False).returncode != 0:
                fail(f"{cmd[0]} failed")
    return assembly


def granular_body(assembly, out):
    """The assembly's spheres without bonds, compressed by 1 − 0.0025 about the centroid, at rest."""
    h5py, np = h5()
    with h5py.File(assembly, "r") as f:
        x = f["/particles/position"][()]
        r = f["/particles/radius"][()]
    c = x.mean(axis=0)
    x = c + (1 - 0.0025) * (x - c)
    temp = f"{out}.tmp.{os.getpid()}"
    with h5py.File(temp, "w") as f:
        f["/particles/position"] = x
        f["/particles/radius"] = r
        f["/particles/velocity"] = np.zeros_like(x)
        f["/particles/angular_velocity"] = np.zeros_like(x)
    os.replace(temp, out)
    return out


def scene_copy(scene, out, plate):
    with open(scene, encoding="utf-8") as f:
        s = json.load(f)
    if not plate:
        s["plate"] = None
        # At rest the energy check's scale max(E_kin(0) + |work|, 1e-30 J) is 1e-30 J (docs/physics.md,
        # "Stability"), so any rounding stops the run: off for this cost measurement.
        s.setdefault("numerics", {})["energy_tolerance"] = 1e300
    with open(out, "w", encoding="utf-8") as f:
        json.dump(s, f, indent=1)
    return out


class Case:
    def __init__(self, name, args, work, scene, assembly, velocity, angle, gap):
        self.name, self.args, self.work = name, args, work
        self.scene, self.assembly = scene, assembly
        self.velocity, self.angle = velocity, angle
        h5py, np = h5()
        with h5py.File(assembly, "r") as f:
            self.bonds = len(f["/bonds/particles"]) if "/bonds/particles" in f else 0
            self.particles = len(f["/particles/radius"])
            self.r_min = float(np.min(f["/particles/radius"][()]))
        # The time step: simulate's own (Eqs 14–16), from a one-step run.
        probe = os.path.join(work, f"{name}_probe.h5")
        self.simulate(1e-15, probe, os.path.join(work, f"{name}_probe.log"))
        with h5py.File(probe, "r") as f:
            self.dt = float(f.attrs["time_step"])
        self.data = os.path.join(work, f"{name}.data")
        self.settings = os.path.join(work, f"{name}.in")
        cmd = [sys.executable, os.path.join(HERE, "export_lammps.py"), scene, assembly, "-o", self.data,
               "--settings", self.settings, "--contact-gap", repr(gap)]
        if velocity > 0:
            cmd += ["--impact", repr(velocity), repr(angle)]
        if subprocess.run(cmd, check=False).returncode != 0:
            fail("export_lammps.py failed")

    def simulate(self, end_time, out, log):
        cmd = [self.args.simulate, self.scene, self.assembly, "--velocity", repr(self.velocity),
               "--angle", repr(self.angle), "--end-time", repr(end_time), "--threads", "1", "-o", out]
        env = dict(os.environ, OMP_NUM_THREADS="1")
        return run_cpu(cmd, log, env)

    def run_simulate(self, steps, tag):
        out = os.path.join(self.work, f"{self.name}_sim_{tag}.h5")
        cpu, wall = self.simulate(steps * self.dt, out, os.path.join(self.work, f"{self.name}_sim_{tag}.log"))
        h5py, np = h5()
        with h5py.File(out, "r") as f:
            got = int(f.attrs["steps"])
            if got != steps:
                fail(f"{out}: simulate ran {got} steps, expected {steps}")
            samples = list(zip(f["/history/time"][()] / self.dt, f["/history/contacts"][()]))
            contacts = window_integral(samples, self.args.steps[0], steps) if steps > self.args.steps[0] else 0.0
            broken = int(np.sum(f["/bonds/intact"][()] == 0)) if self.bonds else 0
            # Steps in the window (SHORT, steps] in which each bond was evaluated: up to and including
            # the step it failed in, whose end is break_time = t + Δt (docs/file-formats.md).
            live = 0.0
            if self.bonds:
                fail_step = np.round(f["/bonds/break_time"][()] / self.dt)
                fail_step = np.where(np.isnan(fail_step), steps, fail_step)
                live = float(np.sum(np.clip(fail_step - self.args.steps[0], 0, steps - self.args.steps[0])))
            kinetic = float(f["/energy/kinetic"][-1])
        os.unlink(out)
        return {"cpu": cpu, "wall": wall, "contacts": contacts, "broken": broken, "kinetic": kinetic, "live": live}

    def lammps_contacts(self):
        """Contact-steps in the window from one untimed LAMMPS run sampled every
        numerics.energy_interval (simulate's sampling), so that the timed runs print nothing between
        their first and last step."""
        with open(self.scene, encoding="utf-8") as f:
            interval = json.load(f).get("numerics", {}).get("energy_interval", 1e-5)
        every = max(1, round(interval / self.dt))
        rows = self.run_lammps(self.args.steps[1], "count", thermo=every)["rows"]
        return window_integral([(r[0], r[2]) for r in rows], self.args.steps[0], self.args.steps[1])

    def run_lammps(self, steps, tag, thermo=None):
        log = os.path.join(self.work, f"{self.name}_lmp_{tag}.log")
        thermo = thermo or steps
        cmd = [self.args.lmp, "-in", os.path.join(HERE, "in.impact"), "-var", "settings", self.settings,
               "-var", "dt", repr(self.dt), "-var", "steps", str(steps),
               "-var", "skin", repr(self.args.neighbor_skin * self.r_min), "-var", "thermo", str(thermo),
               "-log", "none", "-echo", "none"]
        env = dict(os.environ, OMP_NUM_THREADS="1")
        cpu, wall = run_cpu(cmd, log, env)
        # thermo lines: step cpu pairs E_kin (translational + rotational), between the "Step" header and "Loop time".
        rows, inside = [], False
        with open(log, encoding="utf-8", errors="replace") as f:
            for line in f:
                w = line.split()
                if w[:2] == ["Step", "CPU"]:
                    inside = True
                elif line.startswith("Loop time"):
                    inside = False
                elif inside and len(w) == 4:
                    rows.append([float(v) for v in w])
        if not rows or int(rows[-1][0]) != steps:
            fail(f"{log}: LAMMPS did not report step {steps}")
        return {"cpu": cpu, "wall": wall, "broken": 0, "kinetic": rows[-1][3], "rows": rows}


def window_integral(samples, a, b):
    """∫_a^b c(s) ds of the piecewise-linear interpolation of samples (step, count): contact-steps."""
    total = 0.0
    for (s0, c0), (s1, c1) in zip(samples, samples[1:]):
        lo, hi = max(s0, a), min(s1, b)
        if hi <= lo or s1 <= s0:
            continue
        at = lambda s: c0 + (c1 - c0) * (s - s0) / (s1 - s0)  # noqa: E731
        total += 0.5 * (at(lo) + at(hi)) * (hi - lo)
    return total


def rate(case, short, long_, steps, contact_steps=None):
    """Work per CPU-second from the difference of the two step counts."""
    work = case.bonds * (steps[1] - steps[0]) if case.bonds else contact_steps
    dcpu = long_["cpu"] - short["cpu"]
    return work / dcpu if dcpu > 0 else float("nan")


def main(argv):
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0].split(": ", 1)[1],
                                epilog=__doc__.split("\n\n", 1)[1],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("simulate", help="the simulate binary to measure")
    p.add_argument("--scene", default=os.path.join(ROOT, "data/scenes/paper-80mm.json"))
    p.add_argument("--assembly", help="assembly.h5 [default: pack + bond of the scene into --workdir]")
    p.add_argument("--workdir", default="bench-peers-work", help="scratch directory [default: %(default)s]")
    p.add_argument("--lmp", default=shutil.which("lmp") or shutil.which("lmp_serial") or "lmp")
    p.add_argument("--steps", type=int, nargs=2, default=[200, 1200], metavar=("SHORT", "LONG"))
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--velocity", type=float, default=20.0, help="bonded phase impact speed (m/s)")
    p.add_argument("--phases", default="bonded,bonded-touching,granular",
                   help="comma list of bonded, bonded-touching, granular [default: %(default)s]")
    p.add_argument("--contact-gap", type=float, default=1e-5,
                   help="export_lammps.py --contact-gap for the bonded body [default: %(default)g]")
    p.add_argument("--neighbor-skin", type=float, default=0.25, help="skin / r_min, simulate's default")
    p.add_argument("--json", help="also write the results here")
    p.add_argument("--cpu", type=int, default=None,
                   help="run both codes pinned to this CPU [default: the fastest one by bench/cpu_probe.py; "
                        "-1: not pinned]")
    p.add_argument("--version", action="version", version=f"{PROG} (dembreak) 0.1.0")
    args = p.parse_args(argv[1:])
    args.cpu, speeds = cpu_probe.pin(args.cpu, fail)  # inherited by every child
    if not (0 < args.steps[0] < args.steps[1]):
        fail(f"--steps: need 0 < SHORT < LONG, got {args.steps}")
    if args.repeats < 1:
        fail(f"--repeats: must be >= 1, got {args.repeats}")
    phases = args.phases.split(",")
    for ph in phases:
        if ph not in ("bonded", "bonded-touching", "granular"):
            fail(f"--phases: unknown phase '{ph}'")
    args.simulate = os.path.abspath(args.simulate)
    if not os.access(args.simulate, os.X_OK):
        fail(f"{args.simulate}: not an executable")
    if shutil.which(args.lmp) is None:
        fail(f"{args.lmp}: LAMMPS not found (Debian 12: apt-get install lammps; scripts/install-bench-deps)")
    os.makedirs(args.workdir, exist_ok=True)
    work = os.path.abspath(args.workdir)
    assembly = os.path.abspath(args.assembly) if args.assembly else \
        build_assembly(os.path.dirname(args.simulate), args.scene, work)

    version = subprocess.run([args.simulate, "--version"], capture_output=True, text=True).stdout.strip()
    lmp_version = subprocess.run([args.lmp, "-h"], capture_output=True, text=True).stdout.splitlines()
    lmp_version = next((l for l in lmp_version if l.startswith("Large-scale") or "LAMMPS (" in l), "?").strip()
    print(f"simulate: {args.simulate} ({version})")
    print(f"lammps:   {shutil.which(args.lmp)} ({lmp_version})")
    print(f"body:     {assembly}; steps {args.steps[0]} and {args.steps[1]}, {args.repeats} repeats, "
          f"load average {os.getloadavg()[0]:.2f} at start")
    print(f"CPUs:     {cpu_probe.describe(speeds)} (a Python loop's CPU time, its speed relative to the "
          f"fastest); {'both codes on cpu %d' % args.cpu if args.cpu >= 0 else 'not pinned'}")

    results = {"simulate": args.simulate, "simulate_version": version, "lammps": lmp_version,
               "assembly": assembly, "steps": args.steps, "cpu": args.cpu,
               "cpu_loop_seconds": {str(c): t for c, t in speeds.items()}, "phases": {}}
    for phase in phases:
        if phase in ("bonded", "bonded-touching"):
            gap = args.contact_gap if phase == "bonded" else 0.0
            case = Case(phase, args, work, scene_copy(args.scene, os.path.join(work, "bonded.json"), True),
                        assembly, args.velocity, 90.0, gap)
            unit = "bond-steps"
        else:
            body = granular_body(assembly, os.path.join(work, "granular.h5"))
            case = Case("granular", args, work, scene_copy(args.scene, os.path.join(work, "granular.json"), False),
                        body, 0.0, 90.0, 0.0)
            unit = "contact-steps"
        print(f"\n{phase}: {case.particles} spheres, {case.bonds} bonds, dt {case.dt:.6g} s")
        reps = []
        lammps_window = case.lammps_contacts() if not case.bonds else None
        for k in range(args.repeats):
            row = {}
            for code, fn in (("lammps", case.run_lammps), ("simulate", case.run_simulate)):
                short = fn(args.steps[0], f"{k}s")
                long_ = fn(args.steps[1], f"{k}l")
                window = None
                if not case.bonds:
                    window = long_["contacts"] if code == "simulate" else lammps_window
                    long_["window_contacts"] = window / (args.steps[1] - args.steps[0])
                long_.pop("rows", None)
                short.pop("rows", None)
                row[code] = {"short": short, "long": long_, "rate": rate(case, short, long_, args.steps, window)}
            row["ratio"] = row["simulate"]["rate"] / row["lammps"]["rate"]
            if case.bonds:  # the share of the counted bond-steps whose bond was still intact
                row["live_fraction"] = row["simulate"]["long"]["live"] / (case.bonds * (args.steps[1] - args.steps[0]))
            reps.append(row)
            extra = ""
            if case.bonds:
                extra = (f", simulate broke {row['simulate']['long']['broken']} bonds by step {args.steps[1]}, "
                         f"{row['live_fraction']:.1%} of the counted bond-steps intact")
            else:
                extra = (f", mean contacts in the window: simulate {row['simulate']['long']['window_contacts']:.0f}, "
                         f"LAMMPS {row['lammps']['long']['window_contacts']:.0f}")
            extra += (f", E_kin at step {args.steps[1]}: simulate {row['simulate']['long']['kinetic']:.5g} J, "
                      f"LAMMPS {row['lammps']['long']['kinetic']:.5g} J")
            print(f"  repeat {k + 1}: LAMMPS {row['lammps']['rate']:.3g}, simulate {row['simulate']['rate']:.3g} "
                  f"{unit}/CPU-s, ratio {row['ratio']:.3f} (CPU s: LAMMPS {row['lammps']['short']['cpu']:.2f}/"
                  f"{row['lammps']['long']['cpu']:.2f}, simulate {row['simulate']['short']['cpu']:.2f}/"
                  f"{row['simulate']['long']['cpu']:.2f}{extra})", flush=True)
        med = {c: statistics.median(r[c]["rate"] for r in reps) for c in ("lammps", "simulate")}
        ratio = statistics.median(r["ratio"] for r in reps)
        best = {c: max(r[c]["rate"] for r in reps) for c in ("lammps", "simulate")}
        print(f"  {phase}: LAMMPS {med['lammps']:.3g} {unit}/CPU-s, simulate {med['simulate']:.3g} {unit}/CPU-s, "
              f"ratio simulate/LAMMPS {ratio:.2f} (per repeat {', '.join('%.2f' % r['ratio'] for r in reps)}); "
              f"best of each: LAMMPS {best['lammps']:.3g}, simulate {best['simulate']:.3g}, "
              f"ratio {best['simulate'] / best['lammps']:.2f}")
        results["phases"][phase] = {"unit": unit, "particles": case.particles, "bonds": case.bonds, "dt": case.dt,
                                    "repeats": reps, "lammps_rate": med["lammps"],
                                    "simulate_rate": med["simulate"], "ratio": ratio,
                                    "lammps_best_rate": best["lammps"], "simulate_best_rate": best["simulate"],
                                    "best_ratio": best["simulate"] / best["lammps"]}
    print(f"\nload average {os.getloadavg()[0]:.2f} at the end")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(results, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
