#include "physics/ebpm.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dembreak::ebpm {

Stiffness make_stiffness(double E, double nu, double rb, double L, double fs) {
  Stiffness k;
  k.length = L;
  k.radius = rb;
  k.area = std::numbers::pi * rb * rb;
  k.inertia = std::numbers::pi * rb * rb * rb * rb / 4;
  const double G = E / (2 * (1 + nu));
  const double EI_L = E * k.inertia / L;
  k.axial = E * k.area / L;
  k.torsional = EI_L / (1 + nu);  // G J / L with J = 2 I
  k.phi = 12 * fs * E * k.inertia / (G * k.area * L * L);
  k.bend = EI_L / (L * L * (1 + k.phi));
  return k;
}

Dof12 load_increment(const Stiffness& k, const Dof12& du) {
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

std::array<double, 144> stiffness_matrix(const Stiffness& k) {
  std::array<double, 144> K{};
  for (int col = 0; col < 12; ++col) {
    Dof12 e{};
    e[static_cast<std::size_t>(col)] = 1;
    const Dof12 f = load_increment(k, e);
    for (int row = 0; row < 12; ++row) K[static_cast<std::size_t>(row * 12 + col)] = f[static_cast<std::size_t>(row)];
  }
  return K;
}

double strain_energy(const Stiffness& k, const Dof12& F) {
  const double EI = k.bend * k.length * k.length * k.length * (1 + k.phi);
  const double L = k.length;
  auto plane = [&](double ma, double mb) {
    return L * (ma * ma - ma * mb + mb * mb) / (6 * EI) + (ma + mb) * (ma + mb) * k.phi * L / (24 * EI);
  };
  return F[B_F] * F[B_F] / (2 * k.axial) + F[B_M] * F[B_M] / (2 * k.torsional) +
         plane(F[A_M + 2], F[B_M + 2]) + plane(F[A_M + 1], F[B_M + 1]);
}

Stresses stresses(const Stiffness& k, const Dof12& F) {
  const double axial = F[B_F] / k.area;  // F_βx / A_b, > 0 in tension (Eq. 9)
  const double bend_a = k.radius * std::hypot(F[A_M + 1], F[A_M + 2]) / k.inertia;
  const double bend_b = k.radius * std::hypot(F[B_M + 1], F[B_M + 2]) / k.inertia;
  const double bend = std::max(bend_a, bend_b);
  Stresses s;
  s.tension = axial + bend;       // Eqs 9, 11
  s.compression = bend - axial;   // Eqs 10, 12: −min_i σ_C,i
  s.shear = std::abs(F[A_M]) * k.radius / (2 * k.inertia) +
            4 * std::hypot(F[A_F + 1], F[A_F + 2]) / (3 * k.area);  // Eq. 13
  return s;
}

FailureMode failure(const Stresses& s, const Strengths& strength, double* ratio) {
  const double rt = s.tension / strength.tensile;
  const double rc = s.compression / strength.compressive;
  const double rs = s.shear / strength.shear;
  const double worst = std::max({rt, rc, rs});
  if (ratio) *ratio = worst;
  if (!(worst >= 1)) return FailureMode::intact;
  if (worst == rt) return FailureMode::tension;
  if (worst == rc) return FailureMode::compression;
  return FailureMode::shear;
}

Frame initial_frame(const Vec3& axis) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(axis[i]) < std::abs(axis[k])) k = i;
  return {axis, axis.cross(Vec3::Unit(k)).normalized()};
}

Vec3 carry(const Vec3& y, const Vec3& a, const Vec3& b, double spin) {
  // Smallest rotation a → b applied to y ⊥ a: R y = y − ((b·y) / (1 + a·b)) (a + b).
  Vec3 r = y - (b.dot(y) / (1 + a.dot(b))) * (a + b);
  if (spin != 0) r = std::cos(spin) * r + std::sin(spin) * b.cross(r);
  r -= r.dot(b) * b;
  return r.normalized();
}

Dof12 advance(const Stiffness& k, Frame& frame, Dof12& F, const Vec3& axis_new, const Vec3& dd_a, const Vec3& dd_b,
              const Vec3& dtheta_a, const Vec3& dtheta_b) {
  const Vec3 axis_mid = (frame.x + axis_new).normalized();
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

EndLoads end_loads(const Frame& frame, const Dof12& F) {
  const Vec3 z = frame.z();
  auto global = [&](int o) { return Vec3(F[o] * frame.x + F[o + 1] * frame.y + F[o + 2] * z); };
  return {-global(A_F), -global(A_M), -global(B_F), -global(B_M)};
}

}  // namespace dembreak::ebpm
