#pragma once
// Edinburgh Bonded Particle Model bond (Brown, Chen & Ooi 2014, Powder Technol. 262:1; seed paper
// Eqs 4–13): a Timoshenko beam between two sphere centres, updated incrementally in a local frame.
//
// Local degrees of freedom per end (x̂ along the bond from A = α to B = β, ŷ, ẑ carried with it):
//   u = (u_x, u_y, u_z, θ_x, θ_y, θ_z) of A, then of B (12 in all).
// F = K u are the end loads (forces, then moments, per end) that hold the deformation; the bond
// acts on A with −F_α, −M_α and on B with −F_β, −M_β (DESIGN §4). F_βx > 0 is tension.
#include <array>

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

/// Stresses of Eqs 9–13 from the current end loads.
struct Stresses {
  double tension = 0;      // σ_T,max = max_i F_βx/A + r_b |M_i⊥| / I
  double compression = 0;  // −min_i σ_C,i = max_i (r_b |M_i⊥| / I − F_βx/A)
  double shear = 0;        // τ_max = |M_αx| r_b / (2 I) + 4 |F_α⊥| / (3 A)
};
Stresses stresses(const Stiffness& k, const Dof12& F);

enum class FailureMode : signed char { intact = 0, tension = 1, compression = 2, shear = 3 };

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
/// `spin` radians about b, and re-orthonormalises (DESIGN §4).
Vec3 carry(const Vec3& y, const Vec3& a, const Vec3& b, double spin);

/// One incremental step of a bond (Eqs 4–8, DESIGN §4): the end displacements Δd and rotations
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

}  // namespace dembreak::ebpm
