#!/usr/bin/python3
"""calibrate_breakage.py: the bond tensile strength at which one impact case has a target breakage
ratio (docs/workflow.md "Calibration of the bond strengths"; docs/paper-comparison.md, row (c)).

  calibrate_breakage.py --bin BIN --scene SCENE.json --assembly assembly.h5 --velocity V --angle DEG
                        --target B --out DIR [--set KEY=VALUE]... [--tolerance 0.03] [--max-trials 8]

The same search as calibrate_strength.py (secant in log-log, bisection of the bracket; S_S = S_T,
S_C = S_T × the scene's S_C / S_T), on the response 1 / B_r, which rises with the strengths: each
trial is a real case, `simulate` at the scene's numerics, then label-fragments, fit-ellipsoid and
size-distribution, and the response is that psd.json's breakage_ratio. The tolerance is relative
on 1 / B_r (≈ relative on B_r); one packing's breakage ratio scatters by about 4 % between
packings at 20 m/s normal (docs/paper-comparison.md, "Noise"), so a tighter tolerance than that
says little.

Writes under DIR: trial_<k>/{impact.h5, fragments.h5, sizes.h5, psd.json, run.json} (run.json
last; a rerun reuses a trial whose run.json has the same S_T and settings) and search.json
(every trial, the result, the target, the command), rewritten atomically after every trial.
Bad input: exit 2 naming the option and value, nothing written.
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from calibrate_strength import SearchStopped, search  # noqa: E402
from script_io import error_line, run_measured, write_json_atomic  # noqa: E402


def fail_input(message):
    print(f"calibrate_breakage: error: {message}", file=sys.stderr)
    sys.exit(2)


def parse(argv):
    p = argparse.ArgumentParser(prog="calibrate_breakage.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--bin", required=True)
    p.add_argument("--scene", required=True)
    p.add_argument("--assembly", required=True)
    p.add_argument("--velocity", type=float, required=True)
    p.add_argument("--angle", type=float, required=True)
    p.add_argument("--target", type=float, required=True, help="target breakage ratio, in (0, 1)")
    p.add_argument("--out", required=True)
    p.add_argument("--set", action="append", default=[], dest="sets")
    p.add_argument("--tolerance", type=float, default=0.03)
    p.add_argument("--max-trials", type=int, default=8)
    a = p.parse_args(argv)
    if not (0 < a.target < 1):
        fail_input(f"--target: must be a breakage ratio in (0, 1), got {a.target}")
    if not (a.velocity > 0 and math.isfinite(a.velocity)):
        fail_input(f"--velocity: must be > 0 m/s, got {a.velocity}")
    if not (0 < a.angle <= 90):
        fail_input(f"--angle: must be in (0, 90] degrees, got {a.angle}")
    if not (0 < a.tolerance < 1):
        fail_input(f"--tolerance: must be in (0, 1), got {a.tolerance}")
    for path, what in ((a.scene, "--scene"), (a.assembly, "--assembly")):
        if not os.path.isfile(path):
            fail_input(f"{what}: {path}: no such file")
    for tool in ("simulate", "label-fragments", "fit-ellipsoid", "size-distribution"):
        if not os.access(os.path.join(a.bin, tool), os.X_OK):
            fail_input(f"--bin: {a.bin}: no executable {tool}")
    return a


def main(argv):
    a = parse(argv)
    scene = json.load(open(a.scene))
    bond = scene["bond"]
    ratio = bond["compressive_strength"] / bond["tensile_strength"]
    os.makedirs(a.out, exist_ok=True)
    target = 1 / a.target
    record = {"command": " ".join(sys.argv), "scene": os.path.abspath(a.scene), "assembly": os.path.abspath(a.assembly),
              "velocity": a.velocity, "angle_deg": a.angle, "target_breakage_ratio": a.target,
              "compressive_over_tensile": ratio, "sets": a.sets, "tolerance": a.tolerance, "trials": []}

    def response(k, s_t):
        d = os.path.join(a.out, f"trial_{k}")
        os.makedirs(d, exist_ok=True)
        settings = {"tensile_strength": s_t, "sets": a.sets, "velocity": a.velocity, "angle_deg": a.angle,
                    "scene": os.path.abspath(a.scene), "assembly_mtime": os.path.getmtime(a.assembly)}
        run_json = os.path.join(d, "run.json")
        if os.path.exists(run_json):
            old = json.load(open(run_json))
            if old.get("settings") == settings:
                print(f"trial {k}: S_T = {s_t / 1e6:.4g} MPa: reused, breakage ratio {old['breakage_ratio']:.4g}")
                return old["result"]
        sets = [f"bond.tensile_strength={s_t!r}", f"bond.shear_strength={s_t!r}",
                f"bond.compressive_strength={s_t * ratio!r}"] + a.sets
        cpu = 0.0
        f = lambda name: os.path.join(d, name)  # noqa: E731
        steps = [[os.path.join(a.bin, "simulate"), a.scene, a.assembly, "--velocity", repr(a.velocity), "--angle",
                  repr(a.angle), "--threads", "1", "--snapshots", "0", "-o", f("impact.h5")]
                 + [x for s in sets for x in ("--set", s)],
                 [os.path.join(a.bin, "label-fragments"), f("impact.h5"), "-o", f("fragments.h5")],
                 [os.path.join(a.bin, "fit-ellipsoid"), f("impact.h5"), f("fragments.h5"), "-o", f("sizes.h5")],
                 [os.path.join(a.bin, "size-distribution"), f("impact.h5"), f("fragments.h5"), f("sizes.h5"),
                  "-o", f("psd.json")]]
        for cmd in steps:
            p, _, step_cpu = run_measured(cmd)
            cpu += step_cpu
            if p.returncode != 0:
                raise SearchStopped(f"{os.path.basename(cmd[0])} failed (exit {p.returncode}): {error_line(p.stderr)}")
        psd = json.load(open(f("psd.json")))
        b_r = psd["breakage_ratio"]
        if not (b_r > 0):
            raise SearchStopped(f"breakage ratio {b_r}: the response 1/B_r is unbounded")
        result = {"mean": 1 / b_r, "breakage_ratio": b_r, "damage_ratio": psd["damage_ratio"],
                  "compressive_strength": s_t * ratio, "shear_strength": s_t, "cpu_seconds": cpu}
        write_json_atomic(run_json, {"settings": settings, "breakage_ratio": b_r, "result": result})
        print(f"trial {k}: S_T = {s_t / 1e6:.4g} MPa: breakage ratio {b_r:.4g}, damage ratio "
              f"{psd['damage_ratio']:.4g}, {result['cpu_seconds']:.3g} CPU-s", flush=True)
        return result

    def on_trial(trials):
        record["trials"] = trials
        write_json_atomic(os.path.join(a.out, "search.json"), record)

    outcome = search(response, bond["tensile_strength"], target, a.tolerance, a.max_trials, on_trial)
    record.update(trials=outcome["trials"], converged=outcome["converged"], message=outcome["message"],
                  result=outcome["result"])
    write_json_atomic(os.path.join(a.out, "search.json"), record)
    if outcome["converged"]:
        r = outcome["result"]
        print(f"calibrate_breakage: converged in {len(outcome['trials'])} trials: S_T = S_S = "
              f"{r['tensile_strength'] / 1e6:.4g} MPa, S_C = {r['compressive_strength'] / 1e6:.4g} MPa give breakage "
              f"ratio {r['breakage_ratio']:.4g} (target {a.target:g})")
    else:  # the search's own message speaks of the response 1 / B_r in "MPa"
        print(f"calibrate_breakage: did not converge (response 1/B_r): {outcome['message']}", file=sys.stderr)
    return 0 if outcome["converged"] else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
