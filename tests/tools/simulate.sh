#!/bin/bash
# simulate from the outside: a hand-written assembly runs and writes the datasets of docs/file-formats.md and a
# ParaView snapshot series (read back with VTK); every bad input fails with exit 2, names the
# file, dataset or option and the value, and leaves no output behind.
set -u
BIN=$1
SRC=$2
PY=/usr/bin/python3
TOOL=$BIN/simulate
SCENE=$SRC/data/scenes/paper.json
source "$(dirname "$0")/lib.sh"

# Hand-written inputs (h5py): one free sphere, a bonded pair, and the bad variants.
$PY - "$WORK" <<'PYEOF' || fail "making inputs"
import sys, h5py, numpy as np
w = sys.argv[1]
r = 1.43e-3
def make(name, pos, rad, bonds=None, vel=None, extra=None):
    with h5py.File(f"{w}/{name}.h5", "w") as f:
        if pos is not None: f["/particles/position"] = np.array(pos, dtype=float)
        if rad is not None: f["/particles/radius"] = np.array(rad, dtype=float)
        if bonds is not None: f["/bonds/particles"] = np.array(bonds, dtype=np.int32)
        if vel is not None: f["/particles/velocity"] = np.array(vel, dtype=float)
        for k, v in (extra or {}).items(): f[k] = v
make("one", [[0, 0, 0.01]], [r])
make("pair", [[0, 0, 0.01], [2 * r, 0, 0.01]], [r, r], bonds=[[0, 1]])
make("moving", [[0, 0, 0.01], [2 * r, 0, 0.01]], [r, r], bonds=[[0, 1]], vel=[[0, 0, -5], [0, 0, -5]])
make("noradius", [[0, 0, 0.01]], None)
make("badbond", [[0, 0, 0.01], [2 * r, 0, 0.01]], [r, r], bonds=[[0, 2]])
# A 10 x 10 x 10 simple-cubic block of bonded spheres (its 2,700 bonds give --timings work to time).
g = np.stack(np.meshgrid(*[np.arange(10)] * 3, indexing="ij"), -1).reshape(-1, 3)
idx = {tuple(p): k for k, p in enumerate(g)}
block_bonds = [[idx[tuple(p)], idx[tuple(p + e)]] for p in g for e in np.eye(3, dtype=int) if tuple(p + e) in idx]
make("block", 2 * r * g + [0, 0, 0.01], [r] * len(g), bonds=block_bonds)
make("nan", [[0, 0, np.nan], [2 * r, 0, 0.01]], [r, r])
make("overlap", [[0, 0, 0.01], [1.9 * r, 0, 0.01]], [r, r])
with open(f"{w}/text.h5", "w") as f: f.write("not hdf5")
PYEOF

# --help
"$TOOL" --help >"$WORK/help" || fail "--help exit code"
for word in Usage --velocity --angle --end-time --threads --snapshots --set --explain --timings "Exit codes"; do
  grep -qF -- "$word" "$WORK/help" || fail "--help lacks $word"
done

# A run: datasets and attributes of docs/file-formats.md, and the energy balance.
"$TOOL" "$SCENE" "$WORK/pair.h5" --velocity 10 --angle 60 --end-time 2e-5 -o "$WORK/impact.h5" --snapshots 3 \
  --set numerics.energy_interval=1e-6 >"$WORK/stdout" 2>"$WORK/stderr" || fail "pair run: $(cat "$WORK/stderr")"
grep -q '^simulate: .* steps of 7.53e-08 s, broken bonds' "$WORK/stdout" || fail "summary: $(cat "$WORK/stdout")"
$PY - "$WORK/impact.h5" <<'PYEOF' || fail "impact.h5 contents"
import sys, json, math, h5py, numpy as np
f = h5py.File(sys.argv[1])
for d in ["/particles/position", "/particles/radius", "/particles/mass", "/particles/velocity",
          "/particles/angular_velocity", "/particles/damage_ratio", "/initial/position", "/bonds/particles",
          "/bonds/radius", "/bonds/length", "/bonds/intact", "/bonds/failure_mode", "/bonds/break_time",
          "/energy/time", "/energy/kinetic", "/energy/bond", "/energy/contact", "/energy/dissipated",
          "/energy/work", "/energy/total", "/history/time", "/history/broken_tension",
          "/history/broken_compression", "/history/broken_shear", "/history/plate_force"]:
    assert d in f, d
a = f.attrs
for k in ["tool", "version", "git_commit", "scene", "scene_name", "scene_sha256", "seed", "command_line",
          "time_step", "velocity", "angle_deg", "end_time", "steps"]:
    assert k in a, k
assert a["velocity"] == 10 and a["angle_deg"] == 60
assert json.loads(a["scene"])["numerics"]["energy_interval"] == 1e-6
# The lowest sphere surface touches the plate at t = 0; mass from the scene's density.
x0 = f["/initial/position"][:]
r = f["/particles/radius"][:]
assert abs((x0[:, 2] - r).min()) < 1e-15
m = 4 / 3 * math.pi * r**3 * 2650
assert np.allclose(f["/particles/mass"][:], m, rtol=1e-14)
t = f["/energy/total"][:]
assert len(t) == len(f["/energy/time"]) >= 20
assert abs(t - t[0]).max() / f["/energy/kinetic"][0] < 3e-3  # measured 1.0e-3: first order from the damping kink at separation
assert np.isnan(f["/bonds/break_time"][:]).all() == bool(f["/bonds/intact"][0])
PYEOF
# The snapshots open in VTK (what ParaView reads).
[ -f "$WORK/impact.pvd" ] || fail "no impact.pvd"
$PY - "$WORK" <<'PYEOF' || fail "VTU snapshots"
import sys, glob, vtk
files = sorted(glob.glob(sys.argv[1] + "/impact_snapshots/state_*.vtu"))
assert len(files) == 3, files
for fn in files:
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(fn)
    r.Update()
    g = r.GetOutput()
    assert g.GetNumberOfPoints() == 2, g.GetNumberOfPoints()
    pd, cd = g.GetPointData(), g.GetCellData()
    for name in ["radius", "velocity", "damage_ratio"]:
        assert pd.GetArray(name) is not None, name
    for name in ["intact", "failure_mode", "stress_ratio"]:
        assert cd.GetArray(name) is not None, name
    assert abs(pd.GetArray("radius").GetValue(0) - 1.43e-3) < 1e-12
PYEOF

# The same run with 1 and 2 threads: bitwise-identical datasets.
for n in 1 2; do
  "$TOOL" "$SCENE" "$WORK/pair.h5" --velocity 30 --angle 45 --end-time 3e-5 -o "$WORK/t$n.h5" --threads $n >/dev/null 2>&1 ||
    fail "threads $n run"
done
$PY - "$WORK/t1.h5" "$WORK/t2.h5" <<'PYEOF' || fail "1 vs 2 threads differ"
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
names = []
a.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
for n in names:
    assert np.array_equal(a[n][:], b[n][:], equal_nan=True), n
PYEOF

# --explain names each term with the scene key and value that switch it.
"$TOOL" "$SCENE" "$WORK/pair.h5" --velocity 10 --angle 60 --end-time 1e-7 --explain -o "$WORK/explain.h5" \
  --set contact.particle_particle.rolling_friction=0 >"$WORK/stdout" 2>"$WORK/stderr" || fail "--explain run"
grep -qE '^  particle-particle rolling +off +contact.particle_particle.rolling_friction = 0$' "$WORK/stderr" ||
  fail "--explain: rolling off: $(cat "$WORK/stderr")"
grep -qE '^  particle-plate friction +on +contact.particle_plate.static_friction = 0.35$' "$WORK/stderr" ||
  fail "--explain: plate friction on: $(cat "$WORK/stderr")"
grep -qE '^  bonds \(EBPM, Eqs 4-13\) +on +1 bonds in the assembly$' "$WORK/stderr" || fail "--explain: bonds"

# --timings: the parts' seconds add up to the stepping row (each printed to 1 ms), their shares to
# 100 % (each to 0.1 %), and µs per step is seconds / steps (the step count as printed).
"$TOOL" "$SCENE" "$WORK/block.h5" --velocity 10 --angle 60 --end-time 2e-5 --timings -o "$WORK/timings.h5" \
  >"$WORK/stdout" 2>"$WORK/stderr" || fail "--timings run"
$PY - "$WORK/stderr" <<'PYEOF' || fail "--timings table: $(cat "$WORK/stderr")"
import re, sys
text = open(sys.argv[1]).read()
steps = int(re.search(r"stepping time by part \(([0-9,]+) steps\)", text).group(1).replace(",", ""))
rows = dict((m.group(1).strip(), tuple(map(float, m.group(2, 3, 4))))
            for m in re.finditer(r"^([a-z +]+?) +([0-9.]+) +([0-9.]+) +([0-9.]+)$", text, re.M))
parts = ["kick + drift", "neighbour lists", "bond kernel", "bond breaks", "contacts", "gather + kick", "energy samples"]
assert sorted(rows) == sorted(parts + ["stepping"]), rows
total = rows["stepping"][0]
assert abs(sum(rows[p][0] for p in parts) - total) <= 7 * 0.0005 + 1e-9, rows
assert total > 0.01, rows  # enough to make the shares meaningful
assert abs(sum(rows[p][1] for p in parts) - 100) <= 7 * 0.05 + 1e-9, rows
for p in parts + ["stepping"]:
    assert abs(rows[p][2] - 1e6 * rows[p][0] / steps) <= 0.05 + 1e6 * 0.0005 / steps, (p, rows[p], steps)
PYEOF

# Velocity 0 is allowed when the file carries velocities.
"$TOOL" "$SCENE" "$WORK/moving.h5" --velocity 0 --angle 90 --end-time 1e-5 -o "$WORK/m.h5" >/dev/null 2>&1 ||
  fail "--velocity 0 with /particles/velocity"

# Bad input: exit 2, naming what is wrong.
O=(-o "$WORK/out.h5")
expect 2 "dataset /particles/radius: missing" "$TOOL" "$SCENE" "$WORK/noradius.h5" --velocity 10 --angle 90 "${O[@]}"
expect 2 "dataset /bonds/particles: bond 0: must be a particle index in [0, 2), got 2" "$TOOL" "$SCENE" "$WORK/badbond.h5" --velocity 10 --angle 90 "${O[@]}"
expect 2 "dataset /particles/position: row 0: must be finite, got (0, 0, nan)" "$TOOL" "$SCENE" "$WORK/nan.h5" --velocity 10 --angle 90 "${O[@]}"
expect 2 "spheres 0 and 1 overlap by" "$TOOL" "$SCENE" "$WORK/overlap.h5" --velocity 10 --angle 90 "${O[@]}"
expect 2 "not an HDF5 file" "$TOOL" "$SCENE" "$WORK/text.h5" --velocity 10 --angle 90 "${O[@]}"
expect 2 "no such file" "$TOOL" "$SCENE" "$WORK/missing.h5" --velocity 10 --angle 90 "${O[@]}"
expect 2 "--angle: must be in (0, 90] degrees, got 0" "$TOOL" "$SCENE" "$WORK/one.h5" --velocity 10 --angle 0 "${O[@]}"
expect 2 "--angle: must be in (0, 90] degrees, got 95" "$TOOL" "$SCENE" "$WORK/one.h5" --velocity 10 --angle 95 "${O[@]}"
expect 2 "--velocity: must be a finite number >= 0, got -1" "$TOOL" "$SCENE" "$WORK/one.h5" --velocity -1 --angle 90 "${O[@]}"
expect 2 "an impact velocity of 0 is allowed only when" "$TOOL" "$SCENE" "$WORK/one.h5" --velocity 0 --angle 90 "${O[@]}"
expect 2 "--end-time: must be > 0, got 0" "$TOOL" "$SCENE" "$WORK/one.h5" --velocity 10 --angle 90 --end-time 0 "${O[@]}"
expect 2 "numerics.time_step_factor: must be in (0, 10], got 0" "$TOOL" "$SCENE" "$WORK/one.h5" --velocity 10 --angle 90 \
  --set numerics.time_step_factor=0 "${O[@]}"
expect 2 "bond.tensile_strength: must be > 0, got -6e+07" "$TOOL" "$SCENE" "$WORK/one.h5" --velocity 10 --angle 90 \
  --set bond.tensile_strength=-6e7 "${O[@]}"
expect 2 "output folder" "$TOOL" "$SCENE" "$WORK/one.h5" --velocity 10 --angle 90 -o "$WORK/nowhere/out.h5"
expect 2 "required" "$TOOL" "$SCENE"
grep -q "Usage" "$EXPECT_STDERR" || fail "missing arguments: no Usage"

# An unstable time-step factor stops the run with exit 1 and names the cause.
expect 1 "time-step factor 2 is at or above the measured stable limit" "$TOOL" "$SCENE" "$WORK/pair.h5" --velocity 10 \
  --angle 90 --end-time 2e-5 --set numerics.time_step_factor=2 -o "$WORK/out.h5"

# A run killed midway leaves no impact.h5.
"$TOOL" "$SCENE" "$WORK/pair.h5" --velocity 10 --angle 90 --end-time 10 -o "$WORK/killed.h5" >/dev/null 2>&1 &
sleep 1
kill -9 $! 2>/dev/null
wait $! 2>/dev/null
[ ! -e "$WORK/killed.h5" ] || fail "killed run left killed.h5"

finish simulate.sh
