#pragma once
// Edinburgh Bonded Particle Model bond (Brown, Chen & Ooi 2014, A bond model for DEM simulation of
// cementitious materials and deformable structures, Granular Matter 16:299–311; seed paper Eqs 4–13): a Timoshenko beam between two sphere centres, updated incrementally in a local frame.
//
// Local degrees of freedom per end (x̂ along the bond from A = α to B = β, ŷ, ẑ carried with it):
//   u = (u_x, u_y, u_z, θ_x, θ_y, θ_z) of A, then of B (12 in all).
// F = K u are the end loads (forces, then moments, per end) that hold the deformation; the bond
// acts on A with −F_α, −M_α and on B with −F_β, −M_β (docs/physics.md "Bonds"). F_βx > 0 is tension.
#include <algorithm>
#include <array>
#include <cmath>

#include "core/bond_network.hpp"
#include "core/vec.hpp"

namespace dembreak::ebpm {

using Dof12 = std::array<double, 12>;
// Offsets into a Dof12.
inline constexpr int A_F = 0, A_M = 3, B_F = 6, B_M = 9;

/// The per-bond constants of Eq. 6 (Przemieniecki frame element with the Timoshenko shear term).
struct Stiffness {
  double length = 0;       // L_b, initial
  double radius = 0;       // r_b
  double area = 0;         // A_b = π r_b²
  double inertia = 0;      // I_b = π r_b⁴ / 4 (J = 2 I_b)
  double axial = 0;        // E_b A_b / L_b
  double torsional = 0;    // G_b J / L_b = k / (1 + ν_b), k = E_b I_b / L_b
  double phi = 0;          // φ = 12 f_s E_b I_b / (G_b A_b L_b²)
  double bend = 0;         // s = E_b I_b / (L_b³ (1 + φ)), the factor of the bending blocks
  // The section factors of Eqs 9–13 as multipliers (the stresses take no division).
  double inv_area = 0;       // 1 / A_b
  double radius_over_inertia = 0;  // r_b / I_b
};

Stiffness make_stiffness(double youngs_modulus, double poisson_ratio, double bond_radius, double length,
                         double shear_form_factor);

/// ΔF = K Δu (Eq. 6), written out block by block (the 12×12 product costs 144 multiply-adds).
Dof12 load_increment(const Stiffness& k, const Dof12& du);

/// The full 12×12 K of Eq. 6, row-major (for tests and for the time step, not the hot loop).
std::array<double, 144> stiffness_matrix(const Stiffness& k);

/// Strain energy ½ uᵀ K u of the deformation held by the loads F (F in the range of K): axial
/// F_βx² / (2 k_a), torsion M_βx² / (2 k_t), and per bending plane
/// L (M_α² − M_α M_β + M_β²) / (6 E I) + (M_α + M_β)² φ L / (24 E I) (bending plus shear).
double strain_energy(const Stiffness& k, const Dof12& F);

/// v / |v| as one division and three products (v itself when |v| = 0): the hot loops' normalise,
/// which the SIMD bond lanes restate operation for operation.
inline Vec3 unit(const Vec3& v) {
  const double n2 = v.squaredNorm();
  if (!(n2 > 0)) return v;
  const double inv = 1 / std::sqrt(n2);
  return Vec3(v[0] * inv, v[1] * inv, v[2] * inv);
}

/// Stresses of Eqs 9–13 from the current end loads. `tension_bending` is c in
/// σ_T = F_βx/A + c r_b|M⊥|/I: 1 is Eq. 11 (the default); the scene's bond.tensile_stress picks
/// −1 or ½ to test other codes' conventions (docs/physics.md, "Tensile stress convention").
struct Stresses {
  double tension = 0;      // σ_T,max = max_i F_βx/A + r_b |M_i⊥| / I
  double compression = 0;  // −min_i σ_C,i = max_i (r_b |M_i⊥| / I − F_βx/A)
  double shear = 0;        // τ_max = |M_αx| r_b / (2 I) + 4 |F_α⊥| / (3 A)
};
Stresses stresses(const Stiffness& k, const Dof12& F, double tension_bending = 1.0);

using dembreak::FailureMode;  // the modes of /bonds/failure_mode (core/bond_network.hpp)

struct Strengths {
  double tensile = 0, compressive = 0, shear = 0;  // S_T, S_C, S_S
};

/// The failure check of Eqs 9–13: the mode whose stress/strength ratio is largest among those
/// ≥ 1, or intact. `ratio` receives the largest of the three ratios (the stress/strength field).
FailureMode failure(const Stresses& s, const Strengths& strength, double* ratio = nullptr);

/// The bond's local frame. x̂ is the current axis; ŷ is carried; ẑ = x̂ × ŷ.
struct Frame {
  Vec3 x, y;
  Vec3 z() const { return x.cross(y); }
};

/// The initial frame: ŷ = normalise(x̂ × e_k), e_k the global axis least aligned with x̂.
Frame initial_frame(const Vec3& axis);

/// Carries ŷ from axis a to axis b by the smallest rotation that maps a onto b, then spins it by
/// `spin` radians about b, and re-orthonormalises (docs/physics.md "Bonds").
Vec3 carry(const Vec3& y, const Vec3& a, const Vec3& b, double spin);

/// One incremental step of a bond (Eqs 4–8, docs/physics.md "Bonds"): the end displacements Δd and rotations
/// Δθ of A and B over the step are projected on the mid-step frame (x̂_mid = normalise(x̂_old +
/// x̂_new), ŷ carried to it with half the mean spin ½(Δθ_A + Δθ_B)·x̂_mid), F += K Δu, and the
/// frame is carried on to the new axis with the other half of the spin. F stays in local
/// components: the frame update is what rotates the shear forces and moments with the bond.
/// Returns the local increment Δu.
Dof12 advance(const Stiffness& k, Frame& frame, Dof12& F, const Vec3& axis_new, const Vec3& dd_a, const Vec3& dd_b,
              const Vec3& dtheta_a, const Vec3& dtheta_b);

/// The loads the bond applies, in global components: −F_α, −M_α on A and −F_β, −M_β on B.
struct EndLoads {
  Vec3 force_a, moment_a, force_b, moment_b;
};
EndLoads end_loads(const Frame& frame, const Dof12& F);


// ---- Hot-loop kernels, defined here so that the engine's bond loop inlines them. ----

inline Dof12 load_increment(const Stiffness& k, const Dof12& du) {
  const double L = k.length, phi = k.phi, s = k.bend;
  const double a = 12 * s, b = 6 * s * L, c = (4 + phi) * s * L * L, d = (2 - phi) * s * L * L;
  Dof12 f{};
  // Axial and torsion.
  const double fx = k.axial * (du[A_F + 0] - du[B_F + 0]);
  const double mx = k.torsional * (du[A_M + 0] - du[B_M + 0]);
  f[A_F + 0] = fx;
  f[B_F + 0] = -fx;
  f[A_M + 0] = mx;
  f[B_M + 0] = -mx;
  // Bending in the x–y plane: (u_y, θ_z) of A and B.
  const double dy = du[A_F + 1] - du[B_F + 1];
  const double fy = a * dy + b * (du[A_M + 2] + du[B_M + 2]);
  f[A_F + 1] = fy;
  f[B_F + 1] = -fy;
  f[A_M + 2] = b * dy + c * du[A_M + 2] + d * du[B_M + 2];
  f[B_M + 2] = b * dy + d * du[A_M + 2] + c * du[B_M + 2];
  // Bending in the x–z plane: (u_z, θ_y) of A and B (the coupling terms change sign).
  const double dz = du[A_F + 2] - du[B_F + 2];
  const double fz = a * dz - b * (du[A_M + 1] + du[B_M + 1]);
  f[A_F + 2] = fz;
  f[B_F + 2] = -fz;
  f[A_M + 1] = -b * dz + c * du[A_M + 1] + d * du[B_M + 1];
  f[B_M + 1] = -b * dz + d * du[A_M + 1] + c * du[B_M + 1];
  return f;
}

inline Stresses stresses(const Stiffness& k, const Dof12& F, double tension_bending) {
  const double axial = F[B_F] * k.inv_area;  // F_βx / A_b, > 0 in tension (Eq. 9)
  // max_i r_b |M_i⊥| / I_b as r_b / I_b · √(max_i |M_i⊥|²): √ is monotone, so this is the larger
  // end's value exactly.
  const double ma2 = F[A_M + 1] * F[A_M + 1] + F[A_M + 2] * F[A_M + 2];
  const double mb2 = F[B_M + 1] * F[B_M + 1] + F[B_M + 2] * F[B_M + 2];
  const double bend = k.radius_over_inertia * std::sqrt(std::max(ma2, mb2));
  Stresses s;
  s.tension = axial + tension_bending * bend;  // Eqs 9, 11 (c = 1: exactly axial + bend)
  s.compression = bend - axial;   // Eqs 10, 12: −min_i σ_C,i
  s.shear = std::abs(F[A_M]) * (0.5 * k.radius_over_inertia) +
            std::sqrt(F[A_F + 1] * F[A_F + 1] + F[A_F + 2] * F[A_F + 2]) * (4.0 / 3.0 * k.inv_area);  // Eq. 13
  return s;
}

inline FailureMode failure(const Stresses& s, const Strengths& strength, double* ratio) {
  // As products with 1/S, as the SIMD lanes form them (with the reciprocals precomputed).
  const double rt = s.tension * (1 / strength.tensile);
  const double rc = s.compression * (1 / strength.compressive);
  const double rs = s.shear * (1 / strength.shear);
  const double worst = std::max({rt, rc, rs});
  if (ratio) *ratio = worst;
  if (!(worst >= 1)) return FailureMode::intact;
  if (worst == rt) return FailureMode::tension;
  if (worst == rc) return FailureMode::compression;
  return FailureMode::shear;
}

inline Vec3 carry(const Vec3& y, const Vec3& a, const Vec3& b, double spin) {
  // Smallest rotation a → b applied to y ⊥ a: R y = y − ((b·y) / (1 + a·b)) (a + b).
  Vec3 r = y - (b.dot(y) / (1 + a.dot(b))) * (a + b);
  if (spin != 0) {
    // A step's spin is small (|ω Δt| ~ 1e-3): the series to 4th/5th order is exact to rounding
    // below 1e-2 rad and avoids sincos in the hot loop.
    const double s2 = spin * spin;
    const double c = std::abs(spin) < 1e-2 ? 1 - s2 / 2 + s2 * s2 / 24 : std::cos(spin);
    const double sn = std::abs(spin) < 1e-2 ? spin * (1 - s2 / 6 + s2 * s2 / 120) : std::sin(spin);
    r = c * r + sn * b.cross(r);
  }
  r -= r.dot(b) * b;
  return unit(r);
}

inline Dof12 advance(const Stiffness& k, Frame& frame, Dof12& F, const Vec3& axis_new, const Vec3& dd_a, const Vec3& dd_b,
              const Vec3& dtheta_a, const Vec3& dtheta_b) {
  const Vec3 axis_mid = unit(frame.x + axis_new);
  const double spin = 0.5 * (dtheta_a + dtheta_b).dot(axis_mid);
  const Vec3 y_mid = carry(frame.y, frame.x, axis_mid, 0.5 * spin);
  const Vec3 z_mid = axis_mid.cross(y_mid);
  const Dof12 du = {dd_a.dot(axis_mid),     dd_a.dot(y_mid),     dd_a.dot(z_mid),     dtheta_a.dot(axis_mid),
                    dtheta_a.dot(y_mid),    dtheta_a.dot(z_mid), dd_b.dot(axis_mid),  dd_b.dot(y_mid),
                    dd_b.dot(z_mid),        dtheta_b.dot(axis_mid), dtheta_b.dot(y_mid), dtheta_b.dot(z_mid)};
  const Dof12 dF = load_increment(k, du);  // Eq. 6
  for (std::size_t i = 0; i < 12; ++i) F[i] += dF[i];
  frame.y = carry(y_mid, axis_mid, axis_new, 0.5 * spin);
  frame.x = axis_new;
  return du;
}

inline EndLoads end_loads(const Frame& frame, const Dof12& F) {
  const Vec3 z = frame.z();
  auto global = [&](int o) { return Vec3(F[o] * frame.x + F[o + 1] * frame.y + F[o + 2] * z); };
  return {-global(A_F), -global(A_M), -global(B_F), -global(B_M)};
}

}  // namespace dembreak::ebpm
