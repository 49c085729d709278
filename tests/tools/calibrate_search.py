#!/usr/bin/python3
"""The strength-calibration search (pipelines/calibrate_strength.py) on synthetic responses, where
the answer is known in closed form, and its command line on bad input. Run by calibrate_search.sh:
calibrate_search.py SRC BIN.

The synthetic responses are noise-free, so the only error is the search's own stopping rule: a
converged search must be within the tolerance (2 %) of the target, and its S_T within the
tolerance's image through the response (for strength ∝ S_T^p: (1.02)^(1/p) − 1).
"""
import json
import math
import os
import subprocess
import sys
import tempfile

SRC, BIN = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(SRC, "pipelines"))
import calibrate_strength as cs  # noqa: E402

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print(f"FAIL: {what}")


def run_search(f, s0, target, **kw):
    calls = []

    def response(k, s):
        calls.append((k, s))
        return {"mean": f(s)}

    out = cs.search(response, s0, target, **kw)
    # Every trial is reported, in order, with the S_T it ran at and the strength it gave.
    check([(t["k"], t["tensile_strength"]) for t in out["trials"]] == calls,
          f"trials reported {[(t['k'], t['tensile_strength']) for t in out['trials']]} != calls {calls}")
    for t in out["trials"]:
        check(abs(t["rel_error"] - (f(t["tensile_strength"]) / target - 1)) < 1e-12, f"rel_error of trial {t['k']}")
    return out


# 1. Power laws strength = a S_T^p (p 0.9 as the brief's example; 0.5 … 1.3 around it), started a
# factor 4.5 below or 3 above the target (the small cylinders start about 4.5 below): trial 2 is
# the proportional step, trial 3 the log-log secant, exact for a power law, so ≤ 5 trials.
S0 = 6e7
for p in (0.5, 0.9, 1.0, 1.3):
    for start in (1 / 4.5, 3.0):
        target = 27.9e6
        a = target * start / S0 ** p  # f(S0) = start × target

        def f(s, a=a, p=p):
            return a * s ** p

        out = run_search(f, S0, target)
        tag = f"power law p={p}, f(S0)/target={start:.3g}"
        check(out["converged"], f"{tag}: not converged: {out['message']}")
        check(len(out["trials"]) <= 5, f"{tag}: {len(out['trials'])} trials > 5")
        r = out["result"]
        if r:
            check(abs(r["mean"] / target - 1) <= 0.02, f"{tag}: result {r['mean']} not within 2 % of {target}")
            s_exact = (target / a) ** (1 / p)
            check(abs(r["tensile_strength"] / s_exact - 1) <= 1.02 ** (1 / p) - 1 + 1e-12,
                  f"{tag}: S_T {r['tensile_strength']} vs exact {s_exact}")
            check(abs(out["trials"][1]["tensile_strength"] / (S0 / start) - 1) < 1e-12, f"{tag}: trial 2 is not S0 × target / f(S0)")

# 2. A monotone response that is not a power law (saturating, S_T / (1 + S_T / S*)): the secant and
# the bracket still converge, in more trials; the bracket is never left.
target = 20e6
out = run_search(lambda s: 0.2 * s / (1 + s / 2e8), S0, target)
check(out["converged"], f"saturating: {out['message']}")
check(len(out["trials"]) <= 8, "saturating: more than 8 trials")

# 3. A response that jumps by 10 % at S* = 100 MPa (two failure paths), the target in the jump:
# no S_T gives it, the secant and bisection steps narrow the bracket around S*, and the search
# stops after 8 trials saying that it did not converge, with all 8 trials.
def jump(s):
    return 0.1 * s * (1.1 if s >= 1e8 else 1.0)


out = run_search(jump, S0, 1.05e7)
check(not out["converged"] and len(out["trials"]) == 8, f"jump: converged or {len(out['trials'])} trials")
check("did not converge" in (out["message"] or ""), f"jump: message {out['message']}")
below = max(t["tensile_strength"] for t in out["trials"] if t["mean"] < 1.05e7)
above = min(t["tensile_strength"] for t in out["trials"] if t["mean"] > 1.05e7)
check(below < 1e8 <= above and above / below < 1.01, f"jump: the bracket [{below}, {above}] does not close on S*")
# 3b. max_trials: a smooth response with a tolerance it cannot meet in 3 trials stops after 3.
out = run_search(lambda s: 0.2 * s / (1 + s / 2e8), S0, 20e6, tolerance=1e-9, max_trials=3)
check(not out["converged"] and len(out["trials"]) == 3 and "did not converge" in out["message"],
      f"max_trials: {out['message']}, {len(out['trials'])} trials")

# 4. Flat: the strength does not depend on S_T: stops after trial 2 saying so.
out = run_search(lambda s: 5e6, S0, 27.9e6)
check(not out["converged"] and len(out["trials"]) == 2, f"flat: converged or {len(out['trials'])} trials")
check("flat response" in (out["message"] or ""), f"flat: message {out['message']}")

# 5. Decreasing (non-monotone for the search): stops after trial 2 naming it.
out = run_search(lambda s: 1e15 / s, S0, 27.9e6)
check(not out["converged"] and len(out["trials"]) == 2, "decreasing: converged or wrong number of trials")
check("non-monotone" in (out["message"] or ""), f"decreasing: message {out['message']}")

# 6. A hump: rises to a peak and falls; trials on both sides of it give a bracket that contradicts
# monotonicity (a larger S_T below the target, a smaller one above it).
try:
    cs.next_strength([(1.0, 0.5), (2.0, 1.5), (3.0, 0.7)], 1.0)
    check(False, "hump: next_strength did not stop")
except cs.SearchStopped as e:
    check("non-monotone" in str(e), f"hump: message {e}")

# 7. The steps themselves. Proportional: S × target / measured.
s, how = cs.next_strength([(2.0, 0.5)], 1.0)
check(abs(s - 4.0) < 1e-12 and "proportional" in how, f"proportional step {s} {how}")
# Log-log secant through (1, 0.5) and (4, 2): slope 1, the target 1 at S = 2.
s, how = cs.next_strength([(1.0, 0.5), (4.0, 2.0)], 1.0)
check(abs(s - 2.0) < 1e-12 and "secant" in how, f"secant step {s} {how}")
# The secant through the last two (both below, nearly flat) leaves the bracket [2.1, 4]: bisection,
# the geometric mean.
s, how = cs.next_strength([(1.0, 0.5), (4.0, 1.5), (2.0, 0.95), (2.1, 0.951)], 1.0)
check(abs(s - math.sqrt(2.1 * 4.0)) < 1e-12 and "bisection" in how, f"bisection step {s} {how}")
# A negative secant slope inside a consistent bracket [1, 3.9]: bisection as well.
s, how = cs.next_strength([(1.0, 0.5), (4.0, 1.2), (3.9, 1.25)], 1.0)
check(abs(s - math.sqrt(3.9)) < 1e-12 and "bisection" in how, f"bisection on a negative slope {s} {how}")
# Without a bracket an extrapolating step is capped at a factor MAX_STEP (slope 0.15, 79 % short).
s, how = cs.next_strength([(1.0, 0.2), (1.5, 0.2 * 1.5 ** 0.15)], 1.0)
check(abs(s - 1.5 * cs.MAX_STEP) < 1e-12 and "capped" in how, f"capped step {s} {how}")

# 8. The command line: bad input exits 2 naming the make variable and the value, and writes nothing.
with tempfile.TemporaryDirectory() as w:
    out_dir = os.path.join(w, "search")
    base = ["--bin", BIN, "--scene", os.path.join(SRC, "data/scenes/ucs-tiny.json"), "--assembly-dir", w,
            "--out", out_dir]
    cases = [
        (["--test", "ucx", "--target-mpa", "5"], "CAL_TARGET (--test): unknown test 'ucx'"),
        (["--test", "ucs", "--target-mpa", "0"], "CAL_TARGET_MPA (--target-mpa, MPa): must be a number > 0, got '0'"),
        (["--test", "ucs", "--target-mpa", "-3"], "got '-3'"),
        (["--test", "ucs", "--target-mpa", "abc"], "got 'abc'"),
        (["--test", "ucs", "--target-mpa", "inf"], "got 'inf'"),
        (["--test", "bts", "--target-mpa", "5"], "loading.type is 'uniaxial', the test bts needs 'brazilian'"),
        (["--test", "ucs", "--target-mpa", "5", "--seeds", "1 x"], "CAL_SEEDS (--seeds): must be positive integers, got '1 x'"),
        (["--test", "ucs", "--target-mpa", "5", "--seeds", "4"], f"seed 4: {w}/seed4/assembly.h5: no such assembly"),
        (["--test", "ucs", "--target-mpa", "5", "--speed", "0"], "CAL_SPEED (--speed, m/s): must be a number > 0, got '0'"),
        (["--test", "ucs", "--target-mpa", "5", "--set", "bond.tensile_strength=1"], "the search sets bond.tensile_strength itself"),
    ]
    for extra, msg in cases:
        proc = subprocess.run([sys.executable, os.path.join(SRC, "pipelines/calibrate_strength.py")] + base + extra,
                              capture_output=True, text=True, check=False)
        check(proc.returncode == 2, f"{extra}: exit {proc.returncode}, expected 2 ({proc.stderr.strip()})")
        check(proc.stderr.startswith("calibrate_strength.py: error: ") and msg in proc.stderr,
              f"{extra}: stderr lacks '{msg}': {proc.stderr.strip()}")
        check(not os.path.exists(out_dir), f"{extra}: wrote {out_dir}")

    # The make target checks the same before it builds anything (make's own exit 2, the message).
    for extra, msg in [(["CAL_TARGET=foo", "CAL_TARGET_MPA=3"], "unknown test 'foo'"),
                       (["CAL_TARGET=ucs", "CAL_TARGET_MPA=-1"], "CAL_TARGET_MPA (--target-mpa, MPa): must be a number > 0, got '-1'"),
                       (["CAL_TARGET=ucs"], "got ''"),
                       (["CAL_TARGET=bts", "CAL_TARGET_MPA=3", "CAL_SIZE=tiny"], "bts-tiny.json: no such scene")]:
        proc = subprocess.run(["make", "-s", "-f", "Makefile.workflow", "calibrate-strength", f"BIN={BIN}",
                               f"CAL={w}/cal"] + extra, cwd=SRC, capture_output=True, text=True, check=False)
        check(proc.returncode == 2 and msg in proc.stderr, f"make {extra}: exit {proc.returncode}: {proc.stderr.strip()}")
        check(not os.path.exists(os.path.join(w, "cal")), f"make {extra}: wrote {w}/cal")

if failures:
    print(f"calibrate_search.py: {len(failures)} failure(s)")
    sys.exit(1)
print("calibrate_search.py: ok")
