#!/usr/bin/python3
"""export_lammps.py SCENE ASSEMBLY -o BODY.data [--settings BODY.in] [--no-bonds] [--impact V DEG]

Writes a dembreak assembly (assembly.h5 of `bond`, or packing.h5) as a LAMMPS data file, and
optionally a LAMMPS include file with the scene's contact laws, so that the same body can be run in
LAMMPS (Debian 12's `lammps`, 2022) for a cross-check or a benchmark. docs/tools/export-lammps.md
has the mapping of every parameter and what LAMMPS cannot reproduce (the Timoshenko beam: only the
bond's axial spring is exported).

- Atoms: `atom_style hybrid sphere bond`, one atom type, diameter 2 r, density = the scene's
  particle.density (LAMMPS then has m = 4/3 π r³ ρ, I = 2/5 m r², as simulate).
- Bonds: `bond_style harmonic`, one bond type per bond, so that every bond has its own stiffness
  and rest length: K = k/2 with k = E_b A_b / L_b, A_b = π r_b² (LAMMPS's harmonic energy is
  K (r − r0)², the force 2K (r − r0)), r0 = the centre distance in the file (the bond is formed
  unstressed, as simulate forms it). r_b and L_b come from /bonds/radius and /bonds/length, or,
  without them, from λ min(r_A, r_B) and the centre distance (docs/file-formats.md).
- --impact V DEG: translate the body so that its lowest sphere surface touches z = 0 and give every
  sphere v = (V cos θ, 0, −V sin θ) plus /particles/velocity and /particles/angular_velocity when
  the file has them (simulate's set-up, docs/tools/simulate.md). Without it the positions are
  written as they are and velocities only when the file has them.
- --contact-gap F: LAMMPS 2021's granular neighbour lists ignore special_bonds, so a bonded pair
  that overlaps also gets a Hertz-Mindlin force there (simulate never gives an intact bonded pair
  a contact). Packings have their touching pairs at overlap ~0; F (e.g. 1e-5) shrinks the LAMMPS
  diameters by 1 - F with the mass kept, so that no bonded pair overlaps at t = 0 (I = 2/5 m r^2
  changes by (1 - F)^2).
- --settings FILE: `special_bonds`, `bond_style`, `read_data` of the data file (absolute path),
  `pair_style granular` + `pair_coeff` and the
  plate as `fix plate all wall/gran granular ... zplane 0.0 NULL` with the scene's values
  (the plate is left out for a scene with "plate": null). The time step is not written: it is the
  caller's (LAMMPS variable `dt` is not used here).

Errors (missing file or dataset, bad scene key) print `export_lammps.py: error: ...` and exit 2;
outputs are written under a temporary name and renamed, so a failed export leaves nothing.
"""
import argparse
import json
import math
import os
import sys

VERSION = "0.1.0"
PROG = "export_lammps.py"


def fail(message):
    print(f"{PROG}: error: {message}", file=sys.stderr)
    sys.exit(2)


def number(scene, path, scene_file, low=None, high=None, low_open=False):
    """scene[path] as a float, failing with the file, key and value when absent or out of range."""
    node = scene
    for key in path.split("."):
        if not isinstance(node, dict) or key not in node:
            fail(f"{scene_file}: missing key '{path}'")
        node = node[key]
    if isinstance(node, bool) or not isinstance(node, (int, float)) or not math.isfinite(node):
        fail(f"{scene_file}: '{path}' must be a finite number, got {json.dumps(node)}")
    value = float(node)
    if low is not None and (value < low or (low_open and value == low)):
        fail(f"{scene_file}: '{path}' must be {'>' if low_open else '>='} {low:g}, got {value:g}")
    if high is not None and value > high:
        fail(f"{scene_file}: '{path}' must be <= {high:g}, got {value:g}")
    return value


def read_scene(path):
    try:
        with open(path, encoding="utf-8") as f:
            scene = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: cannot read the scene: {e}")
    if not isinstance(scene, dict):
        fail(f"{path}: the scene must be a JSON object")
    s = {"density": number(scene, "particle.density", path, 0, low_open=True),
         "E": number(scene, "particle.youngs_modulus", path, 0, low_open=True),
         "nu": number(scene, "particle.poisson_ratio", path, -1, 0.5, low_open=True),
         "E_bond": number(scene, "bond.youngs_modulus", path, 0, low_open=True),
         "lambda": number(scene, "bond.radius_multiplier", path, 0, 1, low_open=True)}
    if "plate" not in scene:
        fail(f"{path}: missing key 'plate'")
    s["plate"] = None
    if scene["plate"] is not None:
        s["plate"] = {"E": number(scene, "plate.youngs_modulus", path, 0, low_open=True),
                      "nu": number(scene, "plate.poisson_ratio", path, -1, 0.5, low_open=True)}
    for kind in ("particle_particle", "particle_plate"):
        if kind == "particle_plate" and s["plate"] is None:
            continue
        s[kind] = {k: number(scene, f"contact.{kind}.{k}", path, 0, 1 if k == "restitution" else None)
                   for k in ("restitution", "static_friction", "rolling_friction")}
    return s


def read_assembly(path):
    try:
        import h5py
        import numpy as np
    except ImportError as e:
        fail(f"needs h5py and numpy (Debian: python3-h5py python3-numpy): {e}")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        fail(f"{path}: cannot open as HDF5: {e}")
    with f:
        def dataset(name, shape_tail):
            if name not in f:
                fail(f"{path}: missing dataset {name}")
            a = np.asarray(f[name][()], dtype=float if name != "/bonds/particles" else np.int64)
            if a.shape[1:] != shape_tail:
                fail(f"{path}: {name} has shape {a.shape}, expected (*{''.join(', %d' % d for d in shape_tail)})")
            return a
        a = {"x": dataset("/particles/position", (3,)), "r": dataset("/particles/radius", ())}
        n = len(a["r"])
        if len(a["x"]) != n:
            fail(f"{path}: /particles/position has {len(a['x'])} rows, /particles/radius {n}")
        if not (np.all(np.isfinite(a["x"])) and np.all(np.isfinite(a["r"])) and np.all(a["r"] > 0)):
            fail(f"{path}: /particles/position or /particles/radius has a non-finite or non-positive value")
        for name in ("velocity", "angular_velocity"):
            a[name] = dataset(f"/particles/{name}", (3,)) if f"/particles/{name}" in f else np.zeros((n, 3))
            if len(a[name]) != n:
                fail(f"{path}: /particles/{name} has {len(a[name])} rows, expected {n}")
        a["pairs"] = dataset("/bonds/particles", (2,)) if "/bonds/particles" in f else np.zeros((0, 2), np.int64)
        m = len(a["pairs"])
        if m and (a["pairs"].min() < 0 or a["pairs"].max() >= n):
            fail(f"{path}: /bonds/particles refers to a particle outside 0..{n - 1}")
        a["bond_radius"] = dataset("/bonds/radius", ()) if "/bonds/radius" in f else None
        a["bond_length"] = dataset("/bonds/length", ()) if "/bonds/length" in f else None
        for name in ("bond_radius", "bond_length"):
            if a[name] is not None and len(a[name]) != m:
                fail(f"{path}: /bonds/{name[5:]} has {len(a[name])} rows, /bonds/particles {m}")
    return a


def tsuji_alpha(e):
    """LAMMPS's damping prefactor for `tsuji` from the restitution it is given (Tsuji et al. 1992)."""
    return 1.2728 - 4.2783 * e + 11.087 * e**2 - 22.348 * e**3 + 27.467 * e**4 - 18.022 * e**5 + 4.8218 * e**6


def lammps_damping_parameter(e):
    """The restitution to give LAMMPS's `tsuji` damping so that its coefficient equals simulate's.

    simulate: c_n = −2 √(5/6) β √(S_n m*), S_n = 2 E* a, β = ln e / √(ln² e + π²) (docs/physics.md).
    LAMMPS tsuji: η_n = α(e') √(m* k_n) with k_n = 4/3 E* a, the Hertz force over δ.
    Equal when α(e') = 2 √(5/6) |β| √(2 E* a) / √(4/3 E* a) = √5 |β|. α is decreasing on [0, 1]
    (1.2728 at 0, 3e-4 at 1): bisection to 1e-12."""
    beta = -1.0 if e == 0 else math.log(e) / math.sqrt(math.log(e) ** 2 + math.pi ** 2)
    target = math.sqrt(5) * abs(beta)
    if target >= tsuji_alpha(0.0):
        return 0.0
    if target <= tsuji_alpha(1.0):
        return 1.0
    lo, hi = 0.0, 1.0
    while hi - lo > 1e-12:
        mid = 0.5 * (lo + hi)
        if tsuji_alpha(mid) > target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def effective(E1, nu1, E2, nu2):
    """E* and G* of docs/physics.md: 1/E* = Σ(1−ν²)/E, 1/G* = Σ 2(2−ν)(1+ν)/E."""
    E_star = 1 / ((1 - nu1**2) / E1 + (1 - nu2**2) / E2)
    G_star = 1 / (2 * (2 - nu1) * (1 + nu1) / E1 + 2 * (2 - nu2) * (1 + nu2) / E2)
    return E_star, G_star


def contact_args(E_star, G_star, c, rolling_radius_ratio, k_roll):
    """The granular model keywords for one contact kind.

    LAMMPS mixes E and ν for a pair (1/E_eff = Σ(1−ν²)/E) and the wall uses its own formula; with
    ν = 0 and E = 2 E* every form gives E_eff = E*, so the exported values do not depend on the
    version's mixing. k_t = 8 G* is given explicitly (LAMMPS multiplies it by the contact radius a,
    as S_t = 8 G* a). Tangential damping: simulate damps the slip with √(S_t m*), LAMMPS with
    x_γ,t η_n, so x_γ,t = √(S_t / S_n) = √(8 G* / (2 E*)). Rolling: LAMMPS has no constant-torque law;
    `rolling sds` with the slider limit μ_roll F_n acting at R* gives simulate's torque μ_r F_n ℓ
    (ℓ ≈ r) for μ_roll = μ_r r / R*."""
    e = lammps_damping_parameter(c["restitution"])
    words = [f"hertz/material {2 * E_star:.10g} {e:.10g} 0.0", "damping tsuji"]
    if c["static_friction"] > 0:
        words.append(f"tangential mindlin {8 * G_star:.10g} {math.sqrt(4 * G_star / E_star):.10g} "
                     f"{c['static_friction']:.10g}")
    else:
        words.append("tangential linear_nohistory 0.0 0.0")
    if c["rolling_friction"] > 0:
        words.append(f"rolling sds {k_roll:.10g} 0.0 {c['rolling_friction'] * rolling_radius_ratio:.10g}")
    return " ".join(words)


def write_atomic(path, text):
    temp = f"{path}.tmp.{os.getpid()}"
    try:
        with open(temp, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(temp, path)
    except OSError as e:
        try:
            os.unlink(temp)
        except OSError:
            pass
        fail(f"{path}: cannot write: {e}")


def main(argv):
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[1],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scene", help="scene JSON (materials, contact values)")
    p.add_argument("assembly", help="assembly.h5 (bond) or packing.h5 (pack)")
    p.add_argument("-o", "--output", required=True, help="LAMMPS data file to write")
    p.add_argument("--settings", help="also write a LAMMPS include file with the contact laws")
    p.add_argument("--no-bonds", action="store_true", help="leave the bonds out (the granular body)")
    p.add_argument("--impact", nargs=2, type=float, metavar=("V", "DEG"),
                   help="simulate's set-up: lowest sphere on z = 0, velocity V (m/s) at DEG from the plate")
    p.add_argument("--contact-gap", type=float, default=0.0, metavar="F",
                   help="shrink every diameter by the factor 1 - F, keeping the mass (density / (1 - F)^3), "
                        "so that bonded pairs touching in the file do not overlap at t = 0 [default: 0]")
    p.add_argument("--rolling-stiffness", type=float, default=None, metavar="K",
                   help="k_roll of LAMMPS's rolling sds (N/m) [default: 8 G* a at δ = 0.005 r̄, see docs]")
    p.add_argument("--version", action="version", version=f"{PROG} (dembreak) {VERSION}")
    args = p.parse_args(argv[1:])
    if args.impact is not None:
        v, deg = args.impact
        if not (math.isfinite(v) and v >= 0):
            fail(f"--impact: velocity must be >= 0, got {v:g}")
        if not (math.isfinite(deg) and 0 < deg <= 90):
            fail(f"--impact: angle must be in (0, 90], got {deg:g}")
    if not (math.isfinite(args.contact_gap) and 0 <= args.contact_gap < 0.01):
        fail(f"--contact-gap: must be in [0, 0.01), got {args.contact_gap:g}")
    scene = read_scene(args.scene)
    a = read_assembly(args.assembly)
    import numpy as np

    x, r_file = a["x"].copy(), a["r"]
    shrink = 1 - args.contact_gap
    r = r_file * shrink  # the LAMMPS radii; bonds keep the file's r_b and L_b
    vel, omega = a["velocity"].copy(), a["angular_velocity"]
    if args.impact is not None:
        x[:, 2] -= np.min(x[:, 2] - r)
        theta = math.radians(args.impact[1])
        vel += np.array([args.impact[0] * math.cos(theta), 0.0, -args.impact[0] * math.sin(theta)])
    pairs = np.zeros((0, 2), np.int64) if args.no_bonds else a["pairs"]
    m = len(pairs)
    if m:
        dist = np.linalg.norm(x[pairs[:, 1]] - x[pairs[:, 0]], axis=1)
        rb = (a["bond_radius"] if a["bond_radius"] is not None
              else scene["lambda"] * np.minimum(r_file[pairs[:, 0]], r_file[pairs[:, 1]]))
        lb = a["bond_length"] if a["bond_length"] is not None else dist
        if np.any(dist <= 0) or np.any(lb <= 0) or np.any(rb <= 0):
            fail(f"{args.assembly}: a bond has a zero length or radius")
        K = 0.5 * scene["E_bond"] * math.pi * rb**2 / lb  # K = k/2, k = E_b A_b / L_b

    lo = x - r[:, None]
    hi = x + r[:, None]
    margin = 2 * r.max()
    out = [f"LAMMPS data file: {os.path.basename(args.assembly)} by {PROG} {VERSION} "
           f"(dembreak; scene {os.path.basename(args.scene)})", "",
           f"{len(r)} atoms", "1 atom types"]
    if m:
        out += [f"{m} bonds", f"{m} bond types"]
    out += [""] + [f"{lo[:, k].min() - margin:.17g} {hi[:, k].max() + margin:.17g} {c}lo {c}hi"
                   for k, c in enumerate("xyz")]
    if m:
        out += ["", "Bond Coeffs # harmonic", ""]
        out += [f"{b + 1} {K[b]:.17g} {dist[b]:.17g}" for b in range(m)]
    # hybrid sphere bond: atom-ID atom-type x y z diameter density molecule-ID
    out += ["", "Atoms # hybrid", ""]
    rho = scene["density"] / shrink**3  # the mass of the file's sphere
    out += [f"{i + 1} 1 {x[i, 0]:.17g} {x[i, 1]:.17g} {x[i, 2]:.17g} {2 * r[i]:.17g} {rho:.17g} 1"
            for i in range(len(r))]
    if np.any(vel != 0) or np.any(omega != 0):
        out += ["", "Velocities", ""]
        out += [f"{i + 1} {vel[i, 0]:.17g} {vel[i, 1]:.17g} {vel[i, 2]:.17g} "
                f"{omega[i, 0]:.17g} {omega[i, 1]:.17g} {omega[i, 2]:.17g}" for i in range(len(r))]
    if m:
        out += ["", "Bonds", ""]
        out += [f"{b + 1} {b + 1} {pairs[b, 0] + 1} {pairs[b, 1] + 1}" for b in range(m)]
    text = "\n".join(out) + "\n"

    settings = None
    if args.settings:
        rbar = float(np.mean(r_file))
        Epp, Gpp = effective(scene["E"], scene["nu"], scene["E"], scene["nu"])
        # k_roll: 8 G* a at the overlap 0.005 r̄ of two mean spheres, a = √(R* δ) (docs/tools/export-lammps.md).
        k_roll = args.rolling_stiffness or 8 * Gpp * math.sqrt(0.5 * rbar * 0.005 * rbar)
        # μ_roll = μ_r ℓ / R*: pair ℓ ≈ r̄, R* = r̄/2 → 2; plate ℓ ≈ r, R* = r → 1.
        s = [f"# LAMMPS settings for {os.path.basename(args.scene)}, written by {PROG} {VERSION} (dembreak).",
             "# Include after units/atom_style/boundary; it reads the body itself.",
             "# Only the 1-2 (bonded) pairs are excluded from the contacts, as in simulate.",
             "special_bonds lj 0.0 1.0 1.0"]
        if m:
            s.append("bond_style harmonic  # before read_data: the data file holds the Bond Coeffs")
        s += [f"read_data {os.path.abspath(args.output)}",
              "pair_style granular",
              "pair_coeff * * " + contact_args(Epp, Gpp, scene["particle_particle"], 2.0, k_roll),
              "comm_modify vel yes"]
        if scene["plate"] is not None:
            Epw, Gpw = effective(scene["E"], scene["nu"], scene["plate"]["E"], scene["plate"]["nu"])
            s.append("fix plate all wall/gran granular "
                     + contact_args(Epw, Gpw, scene["particle_plate"], 1.0, k_roll) + " zplane 0.0 NULL")
        settings = "\n".join(s) + "\n"
    write_atomic(args.output, text)
    if settings is not None:
        write_atomic(args.settings, settings)
    print(f"{PROG}: {len(r)} atoms, {m} bonds -> {args.output}"
          + (f", settings -> {args.settings}" if settings is not None else ""), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
