#!/usr/bin/python3
"""check_model.py [--lmp LMP]: checks that export_lammps.py's settings give LAMMPS simulate's forces.

Three one-step-free checks (LAMMPS `run 0`: the forces of the initial state), each against the
closed form of docs/physics.md with the scene paper-80mm.json's values:
1. two unbonded spheres overlapping by δ, approaching at v_n: F = 4/3 E* √R* δ^{3/2} + c_n v_n with
   c_n = 2 √(5/6) |β| √(S_n m*), S_n = 2 E* √(R* δ);
2. one sphere on the plate, the same with the particle–plate E*, β and m* = m, R* = r;
3. a bonded pair stretched by Δ: F = k Δ with k = E_b π r_b² / L_b.
Tolerance 1e-9 relative: the closed forms and LAMMPS evaluate the same expressions in double
precision; the printed forces carry 15 digits. Exit 0 when all pass, 1 otherwise.
"""
import argparse
import math
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import export_lammps as ex  # noqa: E402

SCENE = os.path.join(ROOT, "data/scenes/paper-80mm.json")
IN = """units si
atom_style hybrid sphere bond
boundary f f f
newton off
comm_modify vel yes
include {settings}
neighbor 1e-4 bin
fix integrate all nve/sphere
variable fx1 equal fx[1]
variable fz1 equal fz[1]
thermo_style custom step v_fx1 v_fz1
thermo_modify format float %.15e
run 0
"""


def write_assembly(path, x, r, v, bonds=None):
    import h5py
    import numpy as np
    with h5py.File(path, "w") as f:
        f["/particles/position"] = np.array(x, float)
        f["/particles/radius"] = np.array(r, float)
        f["/particles/velocity"] = np.array(v, float)
        f["/particles/angular_velocity"] = np.zeros((len(r), 3))
        if bonds is not None:
            f["/bonds/particles"] = np.array(bonds, np.int64)


def lammps_force(lmp, work, name, scene, x, r, v, bonds=None, stretch=None):
    """fx, fz on atom 1 from a `run 0` of the exported body."""
    h5 = os.path.join(work, name + ".h5")
    write_assembly(h5, x, r, v, bonds)
    data, settings = os.path.join(work, name + ".data"), os.path.join(work, name + ".in")
    cmd = [sys.executable, os.path.join(HERE, "export_lammps.py"), scene, h5, "-o", data, "--settings", settings]
    subprocess.run(cmd, check=True, capture_output=True)
    if stretch is not None:  # move atom 2 by `stretch` along x after the bond was formed
        lines = open(data, encoding="utf-8").read().split("\n")
        at = lines.index("Atoms # hybrid") + 2
        w = lines[at + 1].split()
        w[2] = repr(float(w[2]) + stretch)
        lines[at + 1] = " ".join(w)
        open(data, "w", encoding="utf-8").write("\n".join(lines))
    script = os.path.join(work, name + ".lmp")
    open(script, "w", encoding="utf-8").write(IN.format(settings=settings))
    out = subprocess.run([lmp, "-in", script, "-log", "none", "-echo", "none"], capture_output=True, text=True,
                         env=dict(os.environ, OMP_NUM_THREADS="1"))
    if out.returncode != 0:
        sys.exit(f"check_model.py: lmp failed on {name}:\n{out.stdout[-2000:]}")
    lines = out.stdout.splitlines()
    row = lines[[i for i, l in enumerate(lines) if l.split()[:1] == ["Step"]][0] + 1].split()
    return float(row[1]), float(row[2])


def hertz_with_damping(E_star, R, m, e, delta, vn):
    beta = math.log(e) / math.sqrt(math.log(e) ** 2 + math.pi ** 2)
    S_n = 2 * E_star * math.sqrt(R * delta)
    return 4 / 3 * E_star * math.sqrt(R) * delta**1.5 + 2 * math.sqrt(5 / 6) * abs(beta) * math.sqrt(S_n * m) * vn


def main(argv):
    p = argparse.ArgumentParser(prog="check_model.py", description=__doc__.split("\n\n")[0].split(": ", 1)[1])
    p.add_argument("--lmp", default=shutil.which("lmp") or "lmp")
    p.add_argument("--version", action="version", version="check_model.py (dembreak) 0.1.0")
    args = p.parse_args(argv[1:])
    s = ex.read_scene(SCENE)
    # The plate check needs the plate; the pair checks are run on a plate-free copy.
    import json
    scene = json.load(open(SCENE, encoding="utf-8"))
    failures = 0
    with tempfile.TemporaryDirectory() as work:
        free = os.path.join(work, "free.json")
        scene_free = dict(scene, plate=None)
        json.dump(scene_free, open(free, "w", encoding="utf-8"))
        r1, r2, delta, vn = 1.4e-3, 1.2e-3, 2e-6, 0.5
        m1 = 4 / 3 * math.pi * r1**3 * s["density"]
        m2 = 4 / 3 * math.pi * r2**3 * s["density"]
        checks = []
        # 1. pair: atom 1 at the origin, atom 2 on +x, approaching (atom 2 moves −x): force on 1 is −x.
        E_pp, _ = ex.effective(s["E"], s["nu"], s["E"], s["nu"])
        fx, _ = lammps_force(args.lmp, work, "pair", free, [[0, 0, 0], [r1 + r2 - delta, 0, 0]], [r1, r2],
                             [[0, 0, 0], [-vn, 0, 0]])
        want = hertz_with_damping(E_pp, r1 * r2 / (r1 + r2), m1 * m2 / (m1 + m2),
                                  s["particle_particle"]["restitution"], delta, vn)
        checks.append(("pair Hertz + damping", -fx, want))
        # 2. plate: the sphere's centre at z = r − δ moving down at v_n.
        E_pw, _ = ex.effective(s["E"], s["nu"], s["plate"]["E"], s["plate"]["nu"])
        _, fz = lammps_force(args.lmp, work, "plate", SCENE, [[0, 0, r1 - delta]], [r1], [[0, 0, -vn]])
        want = hertz_with_damping(E_pw, r1, m1, s["particle_plate"]["restitution"], delta, vn)
        checks.append(("plate Hertz + damping", fz, want))
        # 3. bond: formed at L, atom 2 moved by +Δ: the harmonic bond pulls atom 1 along +x.
        L, stretch = 1.05 * (r1 + r2), 1e-7
        fx, _ = lammps_force(args.lmp, work, "bond", free, [[0, 0, 0], [L, 0, 0]], [r1, r2],
                             [[0, 0, 0], [0, 0, 0]], bonds=[[0, 1]], stretch=stretch)
        rb = s["lambda"] * min(r1, r2)
        checks.append(("bond axial spring", fx, s["E_bond"] * math.pi * rb**2 / L * stretch))
    for name, got, want in checks:
        rel = abs(got - want) / abs(want)
        ok = rel <= 1e-9
        failures += not ok
        print(f"{'ok  ' if ok else 'FAIL'} {name}: LAMMPS {got:.12g} N, closed form {want:.12g} N, rel. diff {rel:.1e}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
