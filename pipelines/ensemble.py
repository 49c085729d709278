#!/usr/bin/python3
"""ensemble.py --fit FIT-MASTER-CURVE --master-curve MC.json -o statistics.json --seed S PSD... [--seed T PSD...]

The statistics of a sweep over seeds (docs/workflow.md, "Statistics over seeds"):

1. Per case (velocity, angle): n, mean, sample sd and the 95 % confidence interval of the mean
   (Student's t, pipelines/stats.py) of the damage ratio (Eq. 17) and of the breakage ratio over
   the seeds, with every seed's value.
2. The master curve (Eqs. 25–26) fitted by fit-master-curve on every run at once (all seeds),
   written to MC.json as the tool writes it. When the tool refuses the data (exit 2: too few
   normal impacts, nothing broken, …) MC.json is removed and statistics.json records why
   (`master_curve.status` "not fitted", `reason`): the figures and the report still get made.
3. Intervals of f_Mat, W_m,min and ψ that include the seed scatter: the same fit on bootstrap
   resamples of whole seeds (every run of a drawn seed enters; a seed drawn twice enters twice).
   With up to 1000 distinct resamples (7 seeds would have 1716) all of them are fitted with their
   multinomial weights (the exact bootstrap distribution), else 1000 are drawn with a fixed seed.
   The 95 % interval is the fit on every run ± t_{0.975, n−1} × the bootstrap standard error
   (see `interval`); the 2.5–97.5 % percentile range is recorded beside it. One fit per seed
   alone is recorded too.
   With one seed there is no resampling: the intervals are the fit's own (standard errors).

Every run of the tool (the fit on every run is echoed as `+ command`, like pipelines/timed.py, and
its cost written to MC.time.json) fails the script with exit 1 unless it succeeds or refuses the
data. Bad arguments or unreadable psd.json: exit 2. statistics.json is written atomically, last.
"""
import json
import math
import os
import random
import sys
import tempfile
from datetime import datetime, timezone

import stats
from script_io import ScriptError, error_line, fail, main_guard, read_json, run_measured, write_json_atomic

PARAMETERS = ("f_mat", "w_min", "psi")
BOOTSTRAP_LIMIT = 1000
USAGE = "usage: ensemble.py --fit FIT-MASTER-CURVE --master-curve MC.json -o statistics.json --seed S PSD..."


def parse(argv):
    opts = {"fit": None, "master_curve": None, "out": None}
    seeds = []  # [(seed, [psd paths])]
    i = 1
    while i < len(argv):
        a = argv[i]
        if a in ("--fit", "--master-curve", "-o", "--seed"):
            if i + 1 >= len(argv):
                fail(f"{a}: needs a value; {USAGE}")
            value = argv[i + 1]
            if a == "--seed":
                if not value.isdigit() or int(value) < 1:
                    fail(f"--seed: must be a positive integer, got {value!r}")
                if any(s == int(value) for s, _ in seeds):
                    fail(f"--seed: seed {value} given twice")
                seeds.append((int(value), []))
            else:
                opts[{"--fit": "fit", "--master-curve": "master_curve", "-o": "out"}[a]] = value
            i += 2
        elif a.startswith("-"):
            fail(f"{a}: unknown option; {USAGE}")
        else:
            if not seeds:
                fail(f"{a}: a psd.json before the first --seed; {USAGE}")
            seeds[-1][1].append(a)
            i += 1
    if None in opts.values() or not seeds or not all(p for _, p in seeds):
        fail(USAGE)
    return opts, seeds


def read_run(path, seed):
    psd = read_json(path, "the psd.json of a case")
    for key in ("velocity", "angle_deg", "damage_ratio", "breakage_ratio"):
        if not isinstance(psd, dict) or key not in psd:
            fail(f"{path}: {key}: missing")
    return {"seed": seed, "case": os.path.basename(os.path.dirname(path)), "psd": path,
            "velocity": psd["velocity"], "angle_deg": psd["angle_deg"],
            "damage_ratio": psd["damage_ratio"], "breakage_ratio": psd["breakage_ratio"]}


def case_statistics(runs, seeds):
    groups = {}
    for r in runs:
        groups.setdefault((r["velocity"], r["angle_deg"]), []).append(r)
    cases = []
    for (v, a), rs in sorted(groups.items(), key=lambda kv: (-kv[0][1], kv[0][0])):
        have = sorted(r["seed"] for r in rs)
        if have != sorted(seeds):
            fail(f"case v = {v:g} m/s, θ = {a:g}°: runs for seeds {have}, expected one per seed {sorted(seeds)}")
        rs = sorted(rs, key=lambda r: r["seed"])
        cases.append({"case": rs[0]["case"], "velocity": v, "angle_deg": a, "seeds": [r["seed"] for r in rs],
                      "damage_ratio": stats.summary([r["damage_ratio"] for r in rs]),
                      "breakage_ratio": stats.summary([r["breakage_ratio"] for r in rs])})
    return cases


def run_fit(tool, psds, out, echo=False):
    """(exit code, stdout, stderr, wall s, cpu s) of fit-master-curve on psds into out."""
    command = [tool] + psds + ["-o", out]
    if echo:
        print("+ " + " ".join(command), flush=True)
    proc, wall, cpu = run_measured(command, " (build it: make -f Makefile.workflow build)")
    if proc.returncode not in (0, 2):
        last = proc.stderr.strip().splitlines()[-1:] or [f"killed by signal {-proc.returncode}"]
        raise ScriptError(f"{' '.join(command[:1] + ['...', '-o', out])}: fit-master-curve failed "
                          f"(exit {proc.returncode}): {last[0]}")
    return proc.returncode, proc.stdout, proc.stderr, wall, cpu, command


def refusal(stderr):
    """The tool's one-line reason, without its `fit-master-curve: error: ` prefix."""
    line = error_line(stderr) or "fit-master-curve refused the data"
    return line.split("error: ", 1)[1] if "error: " in line else line


def parameters(path):
    mc = read_json(path, "a bootstrap fit")
    return {p: mc.get(p) for p in PARAMETERS}


def bootstrap(tool, seeds, workdir):
    """The fit on every resample of whole seeds (pipelines/stats.py: resamples); distinct
    resamples are fitted once and their weights summed."""
    draws = stats.resamples(len(seeds), BOOTSTRAP_LIMIT, random.Random(20221))
    merged = {}
    for indices, weight in draws:
        key = tuple(sorted(indices))
        merged[key] = merged.get(key, 0.0) + weight
    out = []
    for k, (key, weight) in enumerate(sorted(merged.items())):
        psds = [p for i in key for p in seeds[i][1]]
        path = os.path.join(workdir, f"resample{k}.json")
        code, _, err, _, _, _ = run_fit(tool, psds, path)
        entry = {"seeds": [seeds[i][0] for i in key], "weight": weight}
        if code == 0:
            entry.update(parameters(path))
        else:
            entry["refused"] = refusal(err)
        out.append(entry)
    exact = math.comb(2 * len(seeds) - 1, len(seeds)) <= BOOTSTRAP_LIMIT
    return out, ("exact" if exact else f"Monte Carlo, {BOOTSTRAP_LIMIT} draws")


def interval(entries, p, value, n):
    """The 95 % interval of parameter p over n seeds: value ± t_{0.975, n−1} · se, se the bootstrap
    standard deviation times √(n/(n−1)) (the plug-in bootstrap's variance is (n−1)/n of the sample
    one); and, for reference, the percentile interval of the bootstrap distribution. The t interval
    is the one to use with few seeds: the percentile interval of n = 3 is the range of the three
    single-seed fits, which covers the true value in about 75 % of sweeps, not 95 %
    (docs/workflow.md, "Statistics over seeds", measured on synthetic sweeps)."""
    ok = [e for e in entries if "refused" not in e and e.get(p) is not None]
    if not ok or value is None:
        return None
    values, weights = [e[p] for e in ok], [e["weight"] for e in ok]
    total = math.fsum(weights)
    mean = math.fsum(v * w for v, w in zip(values, weights)) / total
    sd = math.sqrt(math.fsum(w * (v - mean) ** 2 for v, w in zip(values, weights)) / total)
    se = sd * math.sqrt(n / (n - 1))
    half = stats.t_quantile(0.975, n - 1) * se
    return {"ci95": [value - half, value + half], "se": se, "t": stats.t_quantile(0.975, n - 1),
            "bootstrap_sd": sd, "bootstrap_mean": mean,
            "percentile95": [stats.weighted_quantile(values, weights, 0.025),
                             stats.weighted_quantile(values, weights, 0.975)]}


def main(argv):
    opts, seeds = parse(argv)
    runs = [read_run(p, s) for s, paths in seeds for p in paths]
    cases = case_statistics(runs, [s for s, _ in seeds])
    mc_path = opts["master_curve"]
    sidecar = os.path.splitext(mc_path)[0] + ".time.json"

    all_psds = [p for _, paths in seeds for p in paths]
    code, out, err, wall, cpu, command = run_fit(opts["fit"], all_psds, mc_path, echo=True)
    sys.stdout.write(out)
    master = {"file": mc_path, "runs": len(all_psds), "seeds": len(seeds)}
    if code == 0:
        sys.stderr.write(err)  # the tool's warnings
        write_json_atomic(sidecar, {"command": command, "wall_seconds": round(wall, 3),
                                    "cpu_seconds": round(cpu, 3), "summary": out.strip()})
        mc = read_json(mc_path, "the master curve")
        master.update(status="fitted", reason=None)
        for p in PARAMETERS:
            master[p] = {"value": mc.get(p), "fit_stderr": mc.get(f"{p}_stderr"), "fit_ci95": mc.get(f"{p}_ci95")}
        if len(seeds) >= 2:
            with tempfile.TemporaryDirectory(prefix="ensemble.") as work:
                entries, method = bootstrap(opts["fit"], seeds, work)
                per_seed = []
                for k, (s, paths) in enumerate(seeds):
                    path = os.path.join(work, f"seed{k}.json")
                    c, _, e, _, _, _ = run_fit(opts["fit"], paths, path)
                    per_seed.append({"seed": s, **(parameters(path) if c == 0 else {"refused": refusal(e)})})
            refused = math.fsum(e["weight"] for e in entries if "refused" in e)
            master["bootstrap"] = {"method": method, "resamples": len(entries), "refused_weight": refused,
                                   "entries": entries}
            master["per_seed"] = per_seed
            for p in PARAMETERS:
                master[p]["seeds"] = interval(entries, p, master[p]["value"], len(seeds))
            if refused > 0:
                master.setdefault("warnings", []).append(
                    f"the fit refused {refused:.1%} (by weight) of the seed resamples; the intervals are over the rest")
        print(f"ensemble: master curve on {len(all_psds)} runs of {len(seeds)} seed{'s' if len(seeds) > 1 else ''}"
              + (f", {len(master['bootstrap']['entries'])} bootstrap resamples ({master['bootstrap']['method']})"
                 if len(seeds) >= 2 else ""))
    else:
        for stale in (mc_path, sidecar):
            if os.path.exists(stale):
                os.remove(stale)
        master.update(status="not fitted", reason=refusal(err))
        print(f"ensemble: no master curve: {master['reason']}", file=sys.stderr)

    statistics = {"seeds": [s for s, _ in seeds], "cases": cases,
                  "runs": [{k: r[k] for k in ("seed", "case", "psd")} for r in runs],
                  "master_curve": master,
                  "provenance": {"script": "pipelines/ensemble.py", "command": argv,
                                 "created": datetime.now(timezone.utc).isoformat(timespec="seconds")}}
    write_json_atomic(opts["out"], statistics)
    print(f"ensemble: {opts['out']} ({len(cases)} cases × {len(seeds)} seed{'s' if len(seeds) > 1 else ''})")
    return 0


if __name__ == "__main__":
    main_guard(main)
