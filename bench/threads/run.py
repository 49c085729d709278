#!/usr/bin/python3
"""run.py SIMULATE [options]: simulate's wall time with 1 and 2 threads, by OMP_WAIT_POLICY, idle and busy.

For each condition (idle: the machine as it is; busy: one `yes > /dev/null` per core started by this
script, at the script's own niceness, so it competes with simulate on equal terms) and each
OMP_WAIT_POLICY (unset, passive, active; or spin<N>: OMP_WAIT_POLICY unset and GOMP_SPINCOUNT=N, the
iterations a waiting thread spins before it sleeps; simulate's own default is one of these), simulate runs the body (default: paper-80mm at 20 m/s
normal) with --threads 1 and 2 at two step counts (default 100 and 400). The stepping wall time is
the difference of the two (reading, set-up and writing cancel); the median over the repeats. The
configurations of a repeat run in turn, so a change in the machine's load spreads over all of them.

Printed per condition: the stepping wall time of each configuration, the speed-up 1 → 2 threads per
policy, and each configuration against the fastest of its condition (the target: a default within
10 % of the best, idle and busy). The load average (uptime) and each CPU's speed (bench/cpu_probe.py:
on a VM the virtual CPUs can differ by 2x, which bounds what two threads can give) are printed at
the start and the end, and so is the core-to-core round trip of a cache line (bench/sim/core_latency.cpp,
if built): every sphere two threads touch in a step pays it.
"""
import argparse
import os
import statistics
import subprocess
import sys
import time

PROG = "run.py"
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.dirname(HERE))
import cpu_probe  # noqa: E402  (bench/cpu_probe.py)
POLICIES = ("unset", "passive", "active")


def fail(message):
    print(f"{PROG}: error: {message}", file=sys.stderr)
    sys.exit(2)


def wall_of(command, env, log_path):
    with open(log_path, "w", encoding="utf-8") as log:
        start = time.monotonic()
        proc = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.monotonic() - start
    if os.waitstatus_to_exitcode(status) != 0:
        with open(log_path, encoding="utf-8", errors="replace") as f:
            fail(f"{' '.join(command)} failed:\n{''.join(f.readlines()[-10:])}")
    return wall, usage.ru_utime + usage.ru_stime



def print_cpu_speeds(when):
    """Each CPU's speed now, and the most a split over all of them can give against the fastest."""
    speeds = cpu_probe.cpu_speeds()
    fastest = min(speeds.values())
    bound = sum(fastest / t for t in speeds.values())
    print(f"CPUs {when}: {cpu_probe.describe(speeds)}; the most {len(speeds)} threads can give against one "
          f"thread on the fastest: {bound:.2f}x")

def print_core_latency(probe, when):
    """The core-to-core round trip of a cache line (bench/sim/core_latency.cpp), if it is built."""
    if not probe or not os.access(probe, os.X_OK):
        print(f"core-to-core latency {when}: not measured (build the bench_sim_core_latency target, or pass --latency-probe)")
        return
    out = subprocess.run([probe], capture_output=True, text=True)
    print(f"core-to-core latency {when}: {(out.stdout or out.stderr).strip()}")


def main(argv):
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0].split(": ", 1)[1],
                                epilog=__doc__.split("\n\n", 1)[1], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("simulate", help="the simulate binary to measure")
    p.add_argument("--scene", default=os.path.join(ROOT, "data/scenes/paper-80mm.json"))
    p.add_argument("--assembly", required=True, help="assembly.h5 (e.g. the one bench/peers/run.py built)")
    p.add_argument("--workdir", default="bench-threads-work")
    p.add_argument("--steps", type=int, nargs=2, default=[100, 400], metavar=("SHORT", "LONG"))
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--conditions", default="idle,busy", help="comma list of idle, busy [default: %(default)s]")
    p.add_argument("--policies", default=",".join(POLICIES),
                   help="comma list of unset, passive, active, spin<N> [default: %(default)s]")
    p.add_argument("--latency-probe", default=None,
                   help="the core_latency binary [default: bench/bench_sim_core_latency in simulate's build tree]")
    p.add_argument("--version", action="version", version=f"{PROG} (dembreak) 0.1.0")
    args = p.parse_args(argv[1:])
    conditions = args.conditions.split(",")
    if any(c not in ("idle", "busy") for c in conditions):
        fail(f"--conditions: expected idle and/or busy, got '{args.conditions}'")
    policies = args.policies.split(",")
    for pol in policies:
        if pol not in POLICIES and not (pol.startswith("spin") and pol[4:].isdigit()):
            fail(f"--policies: expected unset, passive, active or spin<N>, got '{pol}'")
    if not (0 < args.steps[0] < args.steps[1]):
        fail(f"--steps: need 0 < SHORT < LONG, got {args.steps}")
    simulate = os.path.abspath(args.simulate)
    os.makedirs(args.workdir, exist_ok=True)
    work = os.path.abspath(args.workdir)
    import h5py

    probe = os.path.join(work, "probe.h5")
    base = [simulate, args.scene, args.assembly, "--velocity", "20", "--angle", "90"]
    wall_of(base + ["--end-time", "1e-15", "--threads", "1", "-o", probe], dict(os.environ), os.path.join(work, "probe.log"))
    with h5py.File(probe, "r") as f:
        dt = float(f.attrs["time_step"])
    version = subprocess.run([simulate, "--version"], capture_output=True, text=True).stdout.strip()
    cores = os.cpu_count() or 1
    print(f"simulate: {simulate} ({version}); {cores} cores; steps {args.steps[0]} and {args.steps[1]}, "
          f"{args.repeats} repeats; niceness {os.nice(0)}")
    print(f"uptime at start: {subprocess.run(['uptime'], capture_output=True, text=True).stdout.strip()}")
    print_cpu_speeds("at start")
    probe = args.latency_probe or os.path.join(os.path.dirname(os.path.dirname(simulate)), "bench", "bench_sim_core_latency")
    print_core_latency(probe, "at start")
    configs = [(pol, t) for pol in policies for t in (1, 2)]
    results = {}
    for cond in conditions:
        hogs = []
        try:
            if cond == "busy":
                hogs = [subprocess.Popen(["yes"], stdout=subprocess.DEVNULL) for _ in range(cores)]
                time.sleep(1)
            walls = {c: [] for c in configs}
            cpus = {c: [] for c in configs}
            for k in range(args.repeats):
                for pol, t in configs:
                    env = dict(os.environ)
                    for var in ("OMP_WAIT_POLICY", "OMP_NUM_THREADS", "GOMP_SPINCOUNT"):
                        env.pop(var, None)
                    if pol.startswith("spin"):
                        env["GOMP_SPINCOUNT"] = pol[4:]
                    elif pol != "unset":
                        env["OMP_WAIT_POLICY"] = pol
                    w, c = [], []
                    for steps in args.steps:
                        out = os.path.join(work, "run.h5")
                        wall, cpu = wall_of(base + ["--end-time", repr(steps * dt), "--threads", str(t), "-o", out], env,
                                            os.path.join(work, f"{cond}_{pol}_{t}_{steps}.log"))
                        os.unlink(out)
                        w.append(wall)
                        c.append(cpu)
                    walls[(pol, t)].append(w[1] - w[0])
                    cpus[(pol, t)].append(c[1] - c[0])
        finally:
            for h in hogs:
                h.kill()
                h.wait()
        med = {c: statistics.median(walls[c]) for c in configs}
        best = min(med.values())
        print(f"\n{cond}{' (+%d x yes)' % cores if cond == 'busy' else ''}: stepping wall time of "
              f"{args.steps[1] - args.steps[0]} steps (median of {args.repeats}), CPU time beside it")
        for pol, t in configs:
            print(f"  {pol:<12} threads {t}: {med[(pol, t)]:6.2f} s wall, "
                  f"{statistics.median(cpus[(pol, t)]):6.2f} s CPU, {med[(pol, t)] / best:5.2f} x the best")
        for pol in policies:
            print(f"  speed-up 1 -> 2 threads, {pol}: {med[(pol, 1)] / med[(pol, 2)]:.2f}")
        results[cond] = med
    print(f"\nuptime at the end: {subprocess.run(['uptime'], capture_output=True, text=True).stdout.strip()}")
    print_cpu_speeds("at the end")
    print_core_latency(probe, "at the end")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
