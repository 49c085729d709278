#!/bin/bash
# Seeds as a sweep dimension (docs/workflow.md, "Seeds" and "Statistics over seeds"), on a copy of
# data/scenes/e2e.json with a shorter end time (0.15 ms: the pipeline is under test, not physics):
#  0. the t quantiles and bootstrap resamples of pipelines/stats.py;
#  1. SEEDS that are not distinct positive integers stop make with a message naming SEEDS, before
#     anything is written;
#  2. the default run (the scene's seed 1) has one seed per case and no intervals;
#  3. SEEDS="2 1" then makes only seed 2's body and its 6 runs (the top-level files untouched);
#     the per-case mean, sd and 95 % interval agree with an independent computation (numpy and
#     the tabulated t quantile), and the exact bootstrap over 2 seeds (resamples {1,1}, {1,2},
#     {2,2}) gives the range of the three fits as its percentile interval and the value ±
#     t(0.975, 1) × its standard error as the 95 % interval;
#  4. switching SEEDS back redoes only the statistics, figures and report;
#  5. a sweep too small for the master curve (2 speeds at 90° and 45°) still gets its figures and
#     a report that says why there is no master curve;
#  6. a LAUNCH that fails: a clear message, no target.
# Usage: bash tests/e2e/seeds.sh BIN_DIR SOURCE_DIR
set -u
export LC_ALL=C
source "$(dirname "$0")/../tools/lib.sh"
R=$WORK/results
$PY - "$SRC/data/scenes/e2e.json" "$WORK/e2e.json" "$WORK/small.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
s["numerics"]["end_time"] = 1.5e-4
json.dump(s, open(sys.argv[2], "w"), indent=1)
s["impact"]["velocities"] = [3, 6]
s["impact"]["angles_deg"] = [90, 45]
json.dump(s, open(sys.argv[3], "w"), indent=1)
EOF
dag() { make --no-print-directory -C "$SRC" -f Makefile.workflow SCENE=e2e SCENE_FILE="$WORK/e2e.json" BIN="$BIN" "$@"; }
start=$(date +%s)

# 0. pipelines/stats.py: Student's t quantiles against the tables (Abramowitz & Stegun, Table
# 26.10; 7 digits, so tolerance 1e-6), and the exact bootstrap's resamples of 3 seeds (C(5, 3) = 10
# distinct multisets whose multinomial weights sum to 1).
PYTHONPATH="$SRC/pipelines" $PY - <<'EOF' || fail "pipelines/stats.py"
import math, random
import stats
table = {1: 12.7062047, 2: 4.3026527, 3: 3.1824463, 4: 2.7764451, 5: 2.5705818, 10: 2.2281389, 30: 2.0422725}
for dof, t in table.items():
    assert abs(stats.t_quantile(0.975, dof) - t) < 1e-6, (dof, stats.t_quantile(0.975, dof), t)
assert abs(stats.t_quantile(0.025, 4) + table[4]) < 1e-6
r = stats.resamples(3, 1000, random.Random(1))
assert len(r) == 10 and abs(math.fsum(w for _, w in r) - 1) < 1e-12
w = dict((tuple(i), w) for i, w in r)
assert w[(0, 0, 0)] == 1 / 27 and w[(0, 1, 2)] == 6 / 27, w
assert len(stats.resamples(7, 1000, random.Random(1))) == 1000  # C(13, 7) = 1716 > 1000: Monte Carlo
assert stats.weighted_quantile([3, 1, 2], [0.25, 0.25, 0.5], 0.025) == 1
assert stats.weighted_quantile([3, 1, 2], [0.25, 0.25, 0.5], 0.975) == 3
EOF

# 1. Bad SEEDS.
for bad in "0" "x" "1 1" "-3" "01" "1.5" ""; do
  dag RESULTS="$R" SEEDS="$bad" >"$WORK/bad.log" 2>&1
  code=$?
  [ "$code" = 2 ] || fail "SEEDS='$bad': exit $code, expected 2"
  grep -q "\*\*\* SEEDS: " "$WORK/bad.log" || fail "SEEDS='$bad': no message naming SEEDS: $(head -2 "$WORK/bad.log")"
  [ ! -e "$R" ] || fail "SEEDS='$bad' created $R"
done

# 2. The default: the scene's seed only.
dag -j2 RESULTS="$R" >"$WORK/run1.log" 2>&1 || { fail "default run failed:"; tail -20 "$WORK/run1.log"; exit 1; }
cp "$R/master-curve.json" "$WORK/mc-seed1.json"
[ ! -e "$R/seed1" ] || fail "the scene's own seed got a seed1/ folder"
$PY - "$R/statistics.json" <<'EOF' || fail "default statistics.json"
import json, sys
st = json.load(open(sys.argv[1]))
assert st["seeds"] == [1], st["seeds"]
assert len(st["cases"]) == 6
for c in st["cases"]:
    for k in ("damage_ratio", "breakage_ratio"):
        assert c[k]["n"] == 1 and c[k]["sd"] is None and c[k]["ci95"] is None, c
assert st["master_curve"]["status"] == "fitted" and "bootstrap" not in st["master_curve"]
EOF
grep -q "Every case ran on 1 seed" "$R/report.md" || fail "the default report does not say 1 seed"
(cd "$R" && find . -path ./seed2 -prune -o -name '*.h5' -printf '%p %T@\n' | sort) >"$WORK/top1"

# 3. Adding seed 2 (given out of order) makes only its body and its runs.
dag -j2 RESULTS="$R" SEEDS="2 1" >"$WORK/run2.log" 2>&1 || { fail "SEEDS='2 1' failed:"; tail -20 "$WORK/run2.log"; }
[ "$(grep -c 'bin/pack ' "$WORK/run2.log")" = 1 ] || fail "SEEDS='2 1' ran pack $(grep -c 'bin/pack ' "$WORK/run2.log") times, expected 1"
[ "$(grep -c 'bin/simulate ' "$WORK/run2.log")" = 6 ] || fail "SEEDS='2 1' ran simulate $(grep -c 'bin/simulate ' "$WORK/run2.log") times, expected 6"
[ "$(grep 'bin/simulate ' "$WORK/run2.log" | grep -c -- "--set assembly.seed=2 $R/seed2/assembly.h5")" = 6 ] ||
  fail "the new runs are not simulate --set assembly.seed=2 on seed2/assembly.h5"
(cd "$R" && find . -path ./seed2 -prune -o -name '*.h5' -printf '%p %T@\n' | sort) >"$WORK/top2"
cmp -s "$WORK/top1" "$WORK/top2" || fail "adding seed 2 touched the seed-1 files: $(diff "$WORK/top1" "$WORK/top2" | head -3)"
$PY - "$R/statistics.json" "$WORK/mc-seed1.json" "$R/master-curve.json" <<'EOF' || fail "statistics over 2 seeds"
import json, math, sys
import numpy as np
st = json.load(open(sys.argv[1]))
assert st["seeds"] == [1, 2], st["seeds"]
t975_1 = 12.706204736174698  # Student's t, 0.975 quantile, 1 degree of freedom (tables; = tan(0.475 pi))
assert abs(t975_1 - math.tan(0.475 * math.pi)) < 1e-9
for c in st["cases"]:
    for k in ("damage_ratio", "breakage_ratio"):
        s = c[k]
        x = np.array(s["values"], dtype=float)
        assert s["n"] == 2 and len(x) == 2, s
        # Tolerance: a mean and sd of two doubles, a few ulps.
        assert abs(s["mean"] - x.mean()) <= 1e-12, (c["case"], k, s)
        assert abs(s["sd"] - x.std(ddof=1)) <= 1e-12, (c["case"], k, s)
        half = t975_1 * x.std(ddof=1) / math.sqrt(2)
        assert abs(s["ci95"][0] - (x.mean() - half)) <= 1e-9 and abs(s["ci95"][1] - (x.mean() + half)) <= 1e-9, s
mc = st["master_curve"]
assert mc["status"] == "fitted" and mc["bootstrap"]["method"] == "exact", mc.get("bootstrap")
entries = mc["bootstrap"]["entries"]
assert sorted(tuple(e["seeds"]) for e in entries) == [(1, 1), (1, 2), (2, 2)], entries
assert sorted(e["weight"] for e in entries) == [0.25, 0.25, 0.5], entries
seed1 = json.load(open(sys.argv[2]))
both = json.load(open(sys.argv[3]))
per = {e["seed"]: e for e in mc["per_seed"]}
for p in ("f_mat", "w_min", "psi"):
    # Seed 1 alone is the default run's fit (the same files, the same order): equal to the last digit.
    assert abs(per[1][p] - seed1[p]) <= 1e-12 * abs(seed1[p]), (p, per[1][p], seed1[p])
    # {1,1} duplicates every run of seed 1: the same least-squares minimum as seed 1 alone
    # (tolerance: the solver's convergence, 1e-6 relative).
    e11 = next(e for e in entries if e["seeds"] == [1, 1])
    assert abs(e11[p] - seed1[p]) <= 1e-6 * abs(seed1[p]) + 1e-9, (p, e11[p], seed1[p])
    # The 2.5 % and 97.5 % points of three values of weight 1/4, 1/2, 1/4 are their min and max.
    values = np.array([e[p] for e in entries])
    weights = np.array([e["weight"] for e in entries])
    lo, hi = mc[p]["seeds"]["percentile95"]
    assert lo == values.min() and hi == values.max(), (p, lo, hi, values)
    assert mc[p]["value"] == both[p]
    # The interval: value ± t(0.975, 1) · se, se = weighted sd of the resamples · √(2/1)
    # (recomputed here with numpy; tolerance 1e-9 relative, a few ulps of t and the sums).
    mean = np.sum(weights * values)
    se = math.sqrt(np.sum(weights * (values - mean) ** 2)) * math.sqrt(2)
    lo, hi = mc[p]["seeds"]["ci95"]
    scale = 1e-9 * (abs(both[p]) + t975_1 * se)
    assert abs(lo - (both[p] - t975_1 * se)) <= scale and abs(hi - (both[p] + t975_1 * se)) <= scale, (p, lo, hi)
EOF
grep -q "| case | v (m/s) | θ (°) | seeds | damage ratio | ± (95 %) | sd |" "$R/report.md" || fail "report.md: no ± table"
grep -q "95 % interval over seeds" "$R/report.md" || fail "report.md: no master-curve intervals"
grep -q "^| \`v3_a90\` | 3 | 90 | 2 |" "$R/report.md" || fail "report.md: v3_a90 does not say 2 seeds"
for f in fig13_damage_ratio fig18_breakage_ratio fig19_damage_vs_breakage fig20_master_curve; do
  grep -q "^errorbars = 1" "$R/figures/data/$f.vars.gp" || fail "$f: no error bars with 2 seeds"
done
dag -q RESULTS="$R" SEEDS="1 2" || fail "make -q SEEDS='1 2' (same seeds, other order) is not up to date"

# 4. Back to the default seed: only the statistics, figures and report are redone.
dag -j2 RESULTS="$R" >"$WORK/run3.log" 2>&1 || fail "back to one seed failed"
grep -qE 'bin/(pack|bond|simulate|label-fragments|fit-ellipsoid|size-distribution) ' "$WORK/run3.log" &&
  fail "back to one seed reran a tool: $(grep -E '^\+ ' "$WORK/run3.log" | head -2)"
$PY -c 'import json,sys; st=json.load(open(sys.argv[1])); assert st["seeds"] == [1]' "$R/statistics.json" ||
  fail "back to one seed: statistics.json still has two seeds"
cmp -s <($PY -c 'import json,sys; m=json.load(open(sys.argv[1])); print(m["f_mat"], m["w_min"], m["psi"])' "$R/master-curve.json") \
       <($PY -c 'import json,sys; m=json.load(open(sys.argv[1])); print(m["f_mat"], m["w_min"], m["psi"])' "$WORK/mc-seed1.json") ||
  fail "back to one seed: master-curve.json differs from the first one-seed run"

# 5. Too small for the master curve: report and figures all the same.
S=$WORK/small
make --no-print-directory -C "$SRC" -f Makefile.workflow SCENE=small SCENE_FILE="$WORK/small.json" BIN="$BIN" RESULTS="$S" -j2 \
  >"$WORK/small.log" 2>&1 || { fail "the two-speed sweep stopped make:"; tail -5 "$WORK/small.log"; }
[ ! -e "$S/master-curve.json" ] || fail "the two-speed sweep has a master-curve.json"
grep -q "needs at least 3" "$S/statistics.json" || fail "statistics.json does not give the fit's reason"
grep -q "^\*\*No master curve:\*\* .*needs at least 3" "$S/report.md" || fail "report.md does not say why there is no master curve"
for f in fig05_failure_modes fig06_bond_breakage fig08_velocity_stress fig13_damage_ratio fig17_size_distribution fig18_breakage_ratio fig19_damage_vs_breakage fig20_master_curve; do
  [ -s "$S/figures/$f.png" ] && [ -s "$S/figures/$f.svg" ] || fail "the two-speed sweep lacks $f"
done
grep -q "No master curve" "$S/figures/fig20_master_curve.svg" || fail "Fig. 20 does not say why the curve is missing"

# 6. A LAUNCH that fails.
rm "$R/v6_a45/psd.json"
dag RESULTS="$R" LAUNCH=false >"$WORK/launch.log" 2>&1 && fail "a failing LAUNCH did not stop make"
grep -q "timed.py: error: $R/v6_a45/psd.json not made: false exited with 1" "$WORK/launch.log" ||
  fail "no clear message for a failing LAUNCH: $(grep error "$WORK/launch.log" | head -2)"
[ ! -e "$R/v6_a45/psd.json" ] || fail "a failing LAUNCH left psd.json"

echo "seeds: $failures failures, $(($(date +%s) - start)) s"
[ "$failures" = 0 ]
