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
  k.inv_area = 1 / k.area;
  k.radius_over_inertia = rb / k.inertia;
  return k;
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





Frame initial_frame(const Vec3& axis) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(axis[i]) < std::abs(axis[k])) k = i;
  return {axis, axis.cross(Vec3::Unit(k)).normalized()};
}







}  // namespace dembreak::ebpm
