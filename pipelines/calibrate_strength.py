#!/usr/bin/python3
"""calibrate_strength.py: the bond tensile strength that gives a target UCS or BTS (docs/workflow.md
"Calibration of the bond strengths"; make -f Makefile.workflow calibrate-strength).

  calibrate_strength.py --bin BIN --test ucs|bts --target-mpa X --scene SCENE.json --seeds "1 2"
                        --assembly-dir CAL --speed V --out DIR [--set KEY=VALUE]... [--threads N]
                        [--tolerance 0.02] [--max-trials 8]
  calibrate_strength.py --check --test ucs|bts --target-mpa X [--scene SCENE.json] [--seeds "1 2"]
                        validate only (the make target calls it before it builds anything)

The search varies one number, the bond tensile strength S_T, with the shear strength S_S = S_T and
the compressive strength S_C = S_T × the scene's own S_C / S_T (Table 2 of Wang, Ge & Chen 2022:
300 / 60 = 5). Each trial is a real platen test of every seed's assembly
(CAL/seed<S>/assembly.h5, the calibration DAG's): `simulate SCENE assembly.h5 --set
bond.{tensile,shear,compressive}_strength=… --set loading.platen_speed=V --threads N -o test.h5`,
then `measure-strength`; the response is the mean strength over the seeds.

The steps use that the strength is close to proportional to S_T (docs/workflow.md: all strengths
× 4.27 took the small cylinder's UCS from 6.1 to 27.0 MPa): trial 1 at the scene's S_T, trial 2 at
S_T × target / measured, then the secant through the last two trials in log S_T – log strength
(exact for a power law), falling back to bisection (the geometric mean) of the bracket — the
largest S_T below the target and the smallest above it — when the secant step leaves it. Without
a bracket a step is at most a factor MAX_STEP. The search stops at |strength / target − 1| ≤
tolerance (exit 0), or with exit 1 and the table: after max-trials trials, on a non-monotone
response (a larger S_T gave a smaller strength across the target, or the secant slope is negative
before a bracket), on a flat one (secant slope below FLAT_SLOPE before a bracket), when a test
fails or ends before its peak (the strength would be only a lower bound).

Writes, atomically, under DIR: trial_<k>/s<S>/{test.h5,strength.json,run.json,simulate.log}
(run.json last: the trial's parameters, its strength and CPU seconds), search.json (every trial,
the result, the target, the provenance; rewritten after every trial) and report.md (the table).
A rerun reuses every finished trial whose run.json has the same S_T and settings, so an
interrupted search resumes. Bad input (an unknown test, a target that is not a number > 0, a
missing scene or assembly, …): exit 2 naming the make variable and the option with the value,
nothing written.
"""
import argparse
import datetime
import hashlib
import json
import math
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from script_io import error_line, main_guard, run_measured, write_atomic, write_json_atomic  # noqa: E402

NAME = {"ucs": "UCS", "bts": "BTS"}
LOADING = {"ucs": "uniaxial", "bts": "brazilian"}
PAPER_MPA = {"ucs": 27.9, "bts": 4.9}  # Appendix A of the paper, for the report only
FLAT_SLOPE = 0.1  # d ln(strength) / d ln(S_T) below this before a bracket: the response is flat
MAX_STEP = 4.0  # an extrapolating step changes S_T by at most this factor
SAME_S = 1e-9  # two S_T within this relative distance are the same trial


class SearchStopped(Exception):
    """The search cannot go on (non-monotone or flat response, a failed trial); exit 1."""


class InputError(Exception):
    """Bad input: exit 2, nothing written."""


# ---------------------------------------------------------------------------------------------
# The search: pure functions of the trials so far (the tests drive them with synthetic responses).

def describe(s):
    return f"{s / 1e6:.4g} MPa"


def next_strength(trials, target):
    """(S_T of the next trial, how it was chosen) from trials [(S_T, strength), …] in run order.
    Raises SearchStopped on a non-monotone or flat response."""
    if not trials:
        raise ValueError("next_strength needs at least one trial")
    s_last, m_last = trials[-1]
    if len(trials) == 1:
        return s_last * target / m_last, "proportional: S_T × target / measured"
    below = [(s, m) for s, m in trials if m < target]
    above = [(s, m) for s, m in trials if m > target]
    lo = max(below) if below else None  # largest S_T below the target
    hi = min(above) if above else None  # smallest S_T above it
    if lo and hi and lo[0] >= hi[0]:
        raise SearchStopped(
            f"non-monotone response: S_T = {describe(hi[0])} gave {describe(hi[1])} (above the target "
            f"{describe(target)}) but the larger S_T = {describe(lo[0])} gave {describe(lo[1])} (below it)")
    (s_a, m_a), (s_b, m_b) = trials[-2], trials[-1]
    if abs(math.log(s_b / s_a)) < SAME_S:
        raise SearchStopped(f"the last two trials have the same S_T = {describe(s_b)}")
    slope = math.log(m_b / m_a) / math.log(s_b / s_a) + 0.0  # + 0.0: no "-0" in the messages
    step = math.log(target / m_b) / slope if slope != 0 else math.inf
    if lo and hi:
        s_next = s_b * math.exp(step) if slope > 0 and math.isfinite(step) else math.nan
        if math.isfinite(s_next) and lo[0] < s_next < hi[0]:
            return s_next, f"secant in log-log (slope {slope:.3g})"
        return math.sqrt(lo[0] * hi[0]), (f"bisection of [{describe(lo[0])}, {describe(hi[0])}] "
                                         f"(the secant step, slope {slope:.3g}, left the bracket)")
    # No bracket yet: every trial on one side of the target.
    if slope < 0:
        raise SearchStopped(
            f"non-monotone response: S_T {describe(s_a)} → {describe(s_b)} changed the strength "
            f"{describe(m_a)} → {describe(m_b)} (log-log slope {slope:.3g} < 0), both "
            f"{'below' if m_b < target else 'above'} the target {describe(target)}")
    if slope < FLAT_SLOPE:
        raise SearchStopped(
            f"flat response: S_T {describe(s_a)} → {describe(s_b)} changed the strength only "
            f"{describe(m_a)} → {describe(m_b)} (log-log slope {slope:.3g} < {FLAT_SLOPE}); "
            f"the target {describe(target)} is out of reach of the bond strength")
    capped = min(max(step, -math.log(MAX_STEP)), math.log(MAX_STEP))
    how = f"secant in log-log (slope {slope:.3g})"
    if capped != step:
        how += f", capped at a factor {MAX_STEP:g}"
    return s_b * math.exp(capped), how


def search(response, s0, target, tolerance=0.02, max_trials=8, on_trial=None):
    """Runs the search. response(k, S_T) → dict with at least "mean" (the strength, Pa; k from 1);
    it may raise SearchStopped. on_trial(trials) is called after every trial. Returns
    {"converged", "message", "trials": [{"k", "tensile_strength", "method", "mean", "rel_error",
    … the response's fields}], "result": the converged trial or None, "best": the closest trial}."""
    if not (target > 0 and math.isfinite(target)):
        raise ValueError(f"target must be a finite number > 0, got {target}")
    trials, s, how = [], s0, "the scene's strengths"
    converged, message = False, None
    for k in range(1, max_trials + 1):
        try:
            r = dict(response(k, s))
        except SearchStopped as e:
            message = f"trial {k} (S_T = {describe(s)}): {e}"
            break
        r.update(k=k, tensile_strength=s, method=how, rel_error=r["mean"] / target - 1)
        trials.append(r)
        if on_trial:
            on_trial(trials)
        if abs(r["rel_error"]) <= tolerance:
            converged = True
            message = (f"converged: S_T = {describe(s)} gives {describe(r['mean'])} "
                       f"({r['rel_error'] * 100:+.2f} % from the target {describe(target)}) in {k} trials")
            break
        if k == max_trials:
            message = f"did not converge: no trial within {tolerance * 100:g} % of the target in {max_trials} trials"
            break
        try:
            s, how = next_strength([(t["tensile_strength"], t["mean"]) for t in trials], target)
        except SearchStopped as e:
            message = f"stopped after trial {k}: {e}"
            break
    best = min(trials, key=lambda t: abs(t["rel_error"])) if trials else None
    return {"converged": converged, "message": message, "trials": trials,
            "result": trials[-1] if converged else None, "best": best}


# ---------------------------------------------------------------------------------------------
# The real trials: simulate + measure-strength per seed, reused when run.json matches.

def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def fmt(x):
    """A float as --set takes it, exactly (repr round-trips)."""
    return repr(float(x))


class Trials:
    """response(k, S_T) for search(): one platen test per seed in DIR/trial_<k>/s<S>/."""

    def __init__(self, args, scene, ratio):
        self.args, self.scene, self.ratio = args, scene, ratio
        self.scene_sha = sha256(args.scene)
        self.simulate = os.path.join(args.bin, "simulate")
        self.measure = os.path.join(args.bin, "measure-strength")

    def strengths(self, s):
        return {"tensile_strength": s, "shear_strength": s, "compressive_strength": s * self.ratio}

    def settings(self, s):
        """What makes a finished run reusable (besides its files)."""
        a = self.args
        return {"strengths": self.strengths(s), "platen_speed": a.speed, "extra_set": a.set,
                "scene": os.path.abspath(a.scene), "scene_sha256": self.scene_sha, "threads": a.threads}

    def run_seed(self, k, s, seed):
        a = self.args
        d = os.path.join(a.out, f"trial_{k}", f"s{seed}")
        record_path = os.path.join(d, "run.json")
        want = self.settings(s)
        assembly = os.path.join(a.assembly_dir, f"seed{seed}", "assembly.h5")
        if os.path.exists(record_path) and os.path.exists(os.path.join(d, "strength.json")):
            with open(record_path, encoding="utf-8") as f:
                old = json.load(f)
            same_s = abs(old["settings"]["strengths"]["tensile_strength"] / s - 1) <= SAME_S
            if same_s and {**old["settings"], "strengths": None} == {**want, "strengths": None} and \
                    old.get("assembly_mtime") == os.path.getmtime(assembly):
                print(f"calibrate-strength: trial {k} seed {seed}: reused ({d})", flush=True)
                return old
        if os.path.exists(d):
            shutil.rmtree(d)  # a stale trial of another search: rerun it here
        os.makedirs(d)
        st = self.strengths(s)
        test_h5, strength_json = os.path.join(d, "test.h5"), os.path.join(d, "strength.json")
        cmd = [self.simulate, a.scene, assembly, "-o", test_h5, "--threads", str(a.threads),
               "--set", f"bond.tensile_strength={fmt(st['tensile_strength'])}",
               "--set", f"bond.shear_strength={fmt(st['shear_strength'])}",
               "--set", f"bond.compressive_strength={fmt(st['compressive_strength'])}",
               "--set", f"loading.platen_speed={fmt(a.speed)}"]
        for kv in a.set:
            cmd += ["--set", kv]
        print(f"calibrate-strength: trial {k} seed {seed}: S_T = S_S = {describe(s)}, S_C = "
              f"{describe(st['compressive_strength'])}: simulate … (its stderr kept in {d}/simulate.log)", flush=True)
        cpu, wall, summary = 0.0, 0.0, []
        for command, log in ((cmd, "simulate.log"), ([self.measure, test_h5, "-o", strength_json], "measure-strength.log")):
            proc, step_wall, step_cpu = run_measured(command)
            write_atomic(os.path.join(d, log), proc.stderr)
            wall += step_wall
            cpu += step_cpu
            if proc.returncode != 0:
                why = error_line(proc.stderr)
                advice = (" (the energy balance grows with a test's length: try --set numerics.time_step_factor=0.05, "
                          "CAL_SEARCH_SET in the make target)" if "energy" in why else "")
                raise SearchStopped(f"seed {seed}: {os.path.basename(command[0])} exited with {proc.returncode}: "
                                    f"{why}{advice}")
            summary.append(proc.stdout.strip())
        with open(strength_json, encoding="utf-8") as f:
            strength = json.load(f)
        if strength.get("peak_reached") is False:
            raise SearchStopped(
                f"seed {seed}: the test stopped on {strength.get('stop_reason')} before the force fell past its peak, "
                f"so {describe(strength['strength'])} is only a lower bound: give it room with "
                f"--set loading.max_strain=… (CAL_SEARCH_SET in the make target)")
        record = {"settings": want, "seed": seed, "assembly": assembly, "assembly_mtime": os.path.getmtime(assembly),
                  "command": cmd, "strength": strength["strength"], "peak_force": strength["peak_force"],
                  "strain_at_peak": strength["strain_at_peak"],
                  "force_imbalance_at_peak": strength["force_imbalance_at_peak"], "bonds": strength["bonds"],
                  "stop_reason": strength["stop_reason"], "cpu_seconds": round(cpu, 3),
                  "wall_seconds": round(wall, 3), "summary": summary}
        write_json_atomic(record_path, record)
        print(f"calibrate-strength: trial {k} seed {seed}: {NAME[a.test]} {describe(record['strength'])}, "
              f"{record['cpu_seconds']:.1f} CPU-s", flush=True)
        return record

    def __call__(self, k, s):
        runs = [self.run_seed(k, s, seed) for seed in self.args.seeds]
        st = self.strengths(s)
        return {"compressive_strength": st["compressive_strength"], "shear_strength": st["shear_strength"],
                "strength_per_seed": {str(r["seed"]): r["strength"] for r in runs},
                "mean": sum(r["strength"] for r in runs) / len(runs),
                "strain_at_peak": [r["strain_at_peak"] for r in runs],
                "force_imbalance_at_peak": [r["force_imbalance_at_peak"] for r in runs],
                "broken_bonds": [r["bonds"] for r in runs],
                "cpu_seconds": round(sum(r["cpu_seconds"] for r in runs), 3),
                "dir": os.path.join(self.args.out, f"trial_{k}")}


# ---------------------------------------------------------------------------------------------
# Reports.

def table(outcome, test, seeds):
    name = NAME[test]
    head = (f"| trial | S_T = S_S (MPa) | S_C (MPa) | {name} per seed {', '.join(map(str, seeds))} (MPa) | "
            f"mean (MPa) | error | step | CPU s |")
    lines = [head, "|---:|---:|---:|---|---:|---:|---|---:|"]
    for t in outcome["trials"]:
        per = " / ".join(f"{v / 1e6:.4g}" for v in t["strength_per_seed"].values())
        lines.append(f"| {t['k']} | {t['tensile_strength'] / 1e6:.4g} | {t['compressive_strength'] / 1e6:.4g} | {per} | "
                     f"{t['mean'] / 1e6:.4g} | {t['rel_error'] * 100:+.2f} % | {t['method']} | {t['cpu_seconds']:.1f} |")
    return lines


def write_reports(args, outcome, provenance, done):
    target = args.target_mpa * 1e6
    result = outcome["result"]
    record = {
        "test": args.test, "strength_name": NAME[args.test],
        "target": {"strength": target, "tolerance": args.tolerance, "max_trials": args.max_trials},
        "status": ("converged" if outcome["converged"] else "stopped") if done else "running",
        "message": outcome["message"],
        "result": ({k: result[k] for k in ("k", "tensile_strength", "shear_strength", "compressive_strength",
                                            "mean", "rel_error")} if result else None),
        "trials": [{k: t[k] for k in ("k", "tensile_strength", "compressive_strength", "shear_strength",
                                      "strength_per_seed", "mean", "rel_error", "method", "cpu_seconds",
                                      "strain_at_peak", "force_imbalance_at_peak", "broken_bonds", "dir")}
                   for t in outcome["trials"]],
        "provenance": provenance}
    write_json_atomic(os.path.join(args.out, "search.json"), record)
    name = NAME[args.test]
    lines = [f"# Calibration of the bond strengths: {name} {args.target_mpa:g} MPa", "",
             f"Made by `make -f Makefile.workflow calibrate-strength` (pipelines/calibrate_strength.py; "
             f"docs/workflow.md \"Calibration of the bond strengths\"). Scene `{provenance['scene']}`, packing seed(s) "
             f"{', '.join(map(str, args.seeds))}, platen speed {args.speed:g} m/s, ξ {provenance['time_step_factor']:g}"
             + (f", also `--set {' '.join(args.set)}`" if args.set else "") +
             f". S_S = S_T, S_C = {provenance['compressive_to_tensile']:g} × S_T (the scene's ratio); the "
             f"response is the mean {name} over the seeds; the search stops within {args.tolerance * 100:g} % "
             f"or after {args.max_trials} trials.", ""]
    lines += table(outcome, args.test, args.seeds) + [""]
    if done:
        text = f"**Result:** {outcome['message']}." if outcome["converged"] else f"**Not converged:** {outcome['message']}."
        if result:
            text += (f" S_T = S_S = {result['tensile_strength'] / 1e6:.4g} MPa, S_C = "
                     f"{result['compressive_strength'] / 1e6:.4g} MPa (× {result['tensile_strength'] / provenance['scene_tensile_strength']:.3f} "
                     f"the scene's), {name} {result['mean'] / 1e6:.4g} MPa (paper: {PAPER_MPA[args.test]:g} MPa).")
        text += f" Total cost {sum(t['cpu_seconds'] for t in outcome['trials']):.0f} CPU-s."
        lines.append(text)
    write_atomic(os.path.join(args.out, "report.md"), "\n".join(lines) + "\n")


# ---------------------------------------------------------------------------------------------
# Command line.

def parse(argv):
    p = argparse.ArgumentParser(prog="calibrate_strength.py", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--check", action="store_true", help="validate --test, --target-mpa, --scene, --seeds only")
    p.add_argument("--bin", help="folder of simulate and measure-strength")
    p.add_argument("--test", required=True, help="ucs or bts (CAL_TARGET)")
    p.add_argument("--target-mpa", required=True, help="the target strength, MPa (CAL_TARGET_MPA)")
    p.add_argument("--scene", help="the loading scene (data/scenes/$(CAL_TARGET)-$(CAL_SIZE).json)")
    p.add_argument("--seeds", default="1", help='packing seeds, e.g. "1 2 3" (CAL_SEEDS)')
    p.add_argument("--assembly-dir", help="folder with seed<S>/assembly.h5 (CAL)")
    p.add_argument("--speed", default="0.025", help="platen speed, m/s (CAL_SPEED)")
    p.add_argument("--out", help="output folder (CAL/search-<test>)")
    p.add_argument("--set", action="append", default=[], help="extra simulate --set KEY=VALUE (CAL_SEARCH_SET)")
    p.add_argument("--threads", default="1", help="simulate --threads (CAL_THREADS)")
    p.add_argument("--tolerance", default="0.02", help="relative tolerance (CAL_TOLERANCE)")
    p.add_argument("--max-trials", default="8", help="trials before giving up (CAL_MAX_TRIALS)")
    return p.parse_args(argv[1:])


def positive(value, what, integer=False):
    try:
        x = int(value) if integer else float(value)
    except (TypeError, ValueError):
        x = math.nan
    if not (math.isfinite(x) and x > 0):
        raise InputError(f"{what}: must be a {'positive integer' if integer else 'number > 0'}, got '{value}'")
    return x


def validate(args):
    """Checks everything before anything is written; InputError names the variable and value."""
    if args.test not in NAME:
        raise InputError(f"CAL_TARGET (--test): unknown test '{args.test}': ucs (uniaxial) or bts (Brazilian)")
    args.target_mpa = positive(args.target_mpa, "CAL_TARGET_MPA (--target-mpa, MPa)")
    scene = None
    if args.scene is not None:
        if not os.path.isfile(args.scene):
            raise InputError(f"--scene (CAL_TARGET, CAL_SIZE): {args.scene}: no such scene")
        try:
            with open(args.scene, encoding="utf-8") as f:
                scene = json.load(f)
            kind = scene["loading"]["type"]
            bond = scene["bond"]
            s_t, s_c = float(bond["tensile_strength"]), float(bond["compressive_strength"])
            float(scene["numerics"]["time_step_factor"])
        except (OSError, ValueError, KeyError, TypeError) as e:
            raise InputError(f"--scene: {args.scene}: not a loading scene with bond strengths and numerics.time_step_factor ({type(e).__name__}: {e})")
        if kind != LOADING[args.test]:
            raise InputError(f"--scene: {args.scene}: loading.type is '{kind}', the test {args.test} needs '{LOADING[args.test]}'")
        if not (s_t > 0 and s_c > 0):
            raise InputError(f"--scene: {args.scene}: bond strengths must be > 0")
    seeds = args.seeds.split()
    if not seeds:
        raise InputError("CAL_SEEDS (--seeds): empty: give one or more positive integers")
    if any(not s.isdigit() or s.startswith("0") for s in seeds):
        raise InputError(f"CAL_SEEDS (--seeds): must be positive integers, got '{args.seeds}'")
    args.seeds = [int(s) for s in seeds]
    if len(set(args.seeds)) != len(args.seeds):
        raise InputError(f"CAL_SEEDS (--seeds): a seed is given twice, got '{args.seeds}'")
    if args.check:
        return scene
    for opt in ("bin", "scene", "assembly_dir", "out"):
        if getattr(args, opt) is None:
            raise InputError(f"--{opt.replace('_', '-')} is required (unless --check)")
    args.speed = positive(args.speed, "CAL_SPEED (--speed, m/s)")
    args.threads = int(positive(args.threads, "CAL_THREADS (--threads)", integer=True))
    args.tolerance = positive(args.tolerance, "CAL_TOLERANCE (--tolerance)")
    args.max_trials = int(positive(args.max_trials, "CAL_MAX_TRIALS (--max-trials)", integer=True))
    for kv in args.set:
        key = kv.split("=", 1)[0]
        if "=" not in kv or not key:
            raise InputError(f"CAL_SEARCH_SET (--set): '{kv}' is not KEY=VALUE")
        if key.startswith("bond.") and key.endswith("_strength") or key == "loading.platen_speed":
            raise InputError(f"CAL_SEARCH_SET (--set): '{kv}': the search sets {key} itself")
    for tool in ("simulate", "measure-strength"):
        path = os.path.join(args.bin, tool)
        if not os.access(path, os.X_OK):
            raise InputError(f"--bin (BIN): {path}: no such program (build first)")
    for seed in args.seeds:
        path = os.path.join(args.assembly_dir, f"seed{seed}", "assembly.h5")
        if not os.path.isfile(path):
            raise InputError(f"CAL_SEEDS (--seeds): seed {seed}: {path}: no such assembly "
                             f"(the calibration DAG makes it: make -f Makefile.workflow calibration)")
    return scene


def time_step_factor(scene, extra):
    for kv in reversed(extra):
        key, value = kv.split("=", 1)
        if key == "numerics.time_step_factor":
            return float(value)
    return float(scene["numerics"]["time_step_factor"])


def version(program):
    try:
        proc = subprocess.run([program, "--version"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                              check=False)
        return proc.stdout.strip().splitlines()[0] if proc.stdout.strip() else None
    except OSError:
        return None


def main(argv):
    args = parse(argv)
    try:
        scene = validate(args)
    except InputError as e:
        print(f"calibrate_strength.py: error: {e}", file=sys.stderr)
        return 2
    if args.check:
        return 0
    bond = scene["bond"]
    ratio = float(bond["compressive_strength"]) / float(bond["tensile_strength"])
    os.makedirs(args.out, exist_ok=True)
    trials = Trials(args, scene, ratio)
    provenance = {
        "command": argv, "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "scene": args.scene, "scene_sha256": trials.scene_sha, "seeds": args.seeds,
        "assemblies": [os.path.join(args.assembly_dir, f"seed{s}", "assembly.h5") for s in args.seeds],
        "platen_speed": args.speed, "time_step_factor": time_step_factor(scene, args.set), "extra_set": args.set,
        "threads": args.threads, "scene_tensile_strength": float(bond["tensile_strength"]),
        "compressive_to_tensile": ratio, "simulate": version(trials.simulate)}
    target = args.target_mpa * 1e6
    outcome = search(trials, float(bond["tensile_strength"]), target, args.tolerance, args.max_trials,
                     on_trial=lambda ts: write_reports(args, {"converged": False, "message": None, "trials": ts,
                                                              "result": None}, provenance, done=False))
    write_reports(args, outcome, provenance, done=True)
    print("\n".join(table(outcome, args.test, args.seeds)))
    print(f"calibrate-strength: {outcome['message']} ({os.path.join(args.out, 'report.md')})")
    return 0 if outcome["converged"] else 1


if __name__ == "__main__":
    main_guard(main)
