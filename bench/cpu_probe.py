"""cpu_probe: how fast each CPU this process may run on is right now, and pinning to one.

On a VM the virtual CPUs need not be equal: on the 2-vCPU machine of bench/README.md (session 9)
one of them ran every program, simulate, LAMMPS and a Python loop alike, at half the speed of the
other, for at least half an hour at a time, and the scheduler put a process on either. A benchmark that does not
say which CPU it ran on then measures the scheduler's choice. bench/peers pins both codes to one
CPU; bench/threads, which needs both, prints each CPU's speed so that a speed-up can be read
against what the machine can give (two CPUs of relative speeds 1 and s give at most 1 + s).
"""
import os
import time

_LOOP = 2_000_000


def _spin():
    s = 0
    for i in range(_LOOP):
        s += i * i
    return s


def cpu_speeds(repeats=3):
    """{cpu: the best of `repeats` CPU-times of a fixed Python loop pinned to it, in s}; the
    process's affinity is restored afterwards."""
    allowed = sorted(os.sched_getaffinity(0))
    times = {}
    try:
        for cpu in allowed:
            os.sched_setaffinity(0, {cpu})
            best = float("inf")
            for _ in range(repeats):
                start = time.process_time()
                _spin()
                best = min(best, time.process_time() - start)
            times[cpu] = best
    finally:
        os.sched_setaffinity(0, set(allowed))
    return times


def describe(times):
    """One line: each CPU's loop time and its speed relative to the fastest."""
    fastest = min(times.values())
    return ", ".join(f"cpu {c}: {t * 1e3:.0f} ms ({fastest / t:.2f})" for c, t in sorted(times.items()))


def pin(cpu, fail):
    """Pins this process (and so every child it starts) to `cpu`, or to the fastest CPU when cpu is
    None; cpu < 0 leaves it unpinned. Returns (the CPU pinned to or -1, cpu_speeds()); `fail` is
    called with a message for a CPU the process may not use."""
    speeds = cpu_speeds()
    if cpu is None:
        cpu = min(speeds, key=speeds.get)
    if cpu >= 0:
        if cpu not in speeds:
            fail(f"--cpu: {cpu} is not among this process's CPUs {sorted(speeds)}")
        os.sched_setaffinity(0, {cpu})
    return cpu, speeds
