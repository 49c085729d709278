#include "sim/contact_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/vec.hpp"
#include "physics/tangential.hpp"
#include "sim/simd_rows.hpp"

namespace dembreak {

namespace {
Vec3 load3(const double* p, std::size_t k) { return Vec3(p[3 * k], p[3 * k + 1], p[3 * k + 2]); }
void store3(double* p, std::size_t k, const Vec3& a) {
  p[3 * k] = a[0];
  p[3 * k + 1] = a[1];
  p[3 * k + 2] = a[2];
}
}  // namespace

template <bool Friction, bool Rolling>
void advance_contact_scalar(const ContactInput& in, const ContactState& s, std::size_t k) {
  const std::uint32_t i = in.i[k], j = in.j[k];
  const Vec3 d = load3(in.x, j) - load3(in.x, i);
  const double dist = d.norm();
  const double overlap = in.radius[i] + in.radius[j] - dist;
  if (overlap <= 0) {  // apart: no force; the history ends and its spring energy is lost
    s.dissipated[k] = 0.5 * s.st_prev[k] * load3(s.xi, k).squaredNorm();
    store3(s.xi, k, Vec3::Zero());
    s.st_prev[k] = s.power_prev[k] = s.energy[k] = 0;
    store3(s.force, k, Vec3::Zero());
    store3(s.torque_i, k, Vec3::Zero());
    store3(s.torque_j, k, Vec3::Zero());
    if constexpr (Rolling) s.roll_i[k] = s.roll_j[k] = 0;
    return;
  }
  hm::Pair p = in.pair;
  p.R_star = in.radius[i] * in.radius[j] / (in.radius[i] + in.radius[j]);
  p.m_star = in.mass[i] * in.mass[j] / (in.mass[i] + in.mass[j]);
  const Vec3 n = d / dist;  // from i to j
  const Vec3 vi = load3(in.v_pred, i), vj = load3(in.v_pred, j);
  const Vec3 wi = load3(in.w_pred, i), wj = load3(in.w_pred, j);
  const double vn = (vj - vi).dot(n);
  const hm::Normal N = hm::normal_force(p, overlap, vn);
  Vec3 force = N.total * n;
  hm::StepEnergy e;
  e.power = -(N.total - N.elastic) * vn;  // dissipation rate of damping (and of clipping)
  e.energy = 0.4 * N.elastic * overlap;   // 8/15 E* √R* δ^{5/2} = (2/5) F_el δ
  const double li = in.radius[i] - 0.5 * overlap, lj = in.radius[j] - 0.5 * overlap;
  Vec3 ti = Vec3::Zero(), tj = Vec3::Zero();
  if constexpr (Friction) {
    Vec3 xi = load3(s.xi, k);
    // Carry ξ_t onto the new tangent plane, keeping its magnitude.
    const double mag = xi.norm();
    xi -= xi.dot(n) * n;
    const double mag_new = xi.norm();
    if (mag_new > 0) xi *= mag / mag_new;
    auto slip = [&](const Vec3& a, const Vec3& b, const Vec3& oa, const Vec3& ob) {
      const Vec3 rel = b - a;
      return Vec3(rel - rel.dot(n) * n - (li * oa + lj * ob).cross(n));
    };
    const Vec3 ds = in.increment_dt * slip(load3(in.v, i), load3(in.v, j), load3(in.w, i), load3(in.w, j));
    const Vec3 ft = hm::tangential_step(p, overlap, N.total, ds, slip(vi, vj, wi, wj), xi, s.st_prev[k], e);
    store3(s.xi, k, xi);
    force += ft;
    ti = -li * n.cross(ft);
    tj = -lj * n.cross(ft);
  }
  if constexpr (Rolling) {
    const double ci = hm::rolling_coefficient(p.rolling_friction, N.total, li, wi, in.inertia[i], in.dt);
    const double cj = hm::rolling_coefficient(p.rolling_friction, N.total, lj, wj, in.inertia[j], in.dt);
    ti += hm::rolling_torque_of(ci, wi);
    tj += hm::rolling_torque_of(cj, wj);
    s.roll_i[k] = ci;  // its work is booked per particle by the engine
    s.roll_j[k] = cj;
  }
  // Dissipation over the step: trapezoidal in the dissipation rate, plus the spring losses.
  s.dissipated[k] = e.loss + 0.5 * (s.power_prev[k] + e.power) * in.increment_dt;
  s.power_prev[k] = e.power;
  s.energy[k] = e.energy;
  store3(s.force, k, force);
  store3(s.torque_i, k, ti);
  store3(s.torque_j, k, tj);
}

namespace {
// Eigen's order for a 3-vector dot product or squared norm, (a0 b0 + a1 b1) + a2 b2.
inline double dot3(double a0, double a1, double a2, double b0, double b1, double b2) {
  return (a0 * b0 + a1 * b1) + a2 * b2;
}

constexpr std::size_t kBlock = 64;

/// The slip velocity rel − (rel·n) n − (li oa + lj ob) × n, rel = b − a, in Eigen's order (the
/// scalar law's `slip`). Values, not references: an address-taken local stops the vectoriser.
__attribute__((always_inline)) inline void slip(double a0, double a1, double a2, double b0, double b1, double b2,
                                                double oa0, double oa1, double oa2, double ob0, double ob1,
                                                double ob2, double n0, double n1, double n2, double li, double lj,
                                                double& s0, double& s1, double& s2) {
  const double r0 = b0 - a0, r1 = b1 - a1, r2 = b2 - a2;
  const double rn = dot3(r0, r1, r2, n0, n1, n2);
  const double q0 = li * oa0 + lj * ob0, q1 = li * oa1 + lj * ob1, q2 = li * oa2 + lj * ob2;
  s0 = r0 - rn * n0 - (q1 * n2 - q2 * n1);
  s1 = r1 - rn * n1 - (q2 * n0 - q0 * n2);
  s2 = r2 - rn * n2 - (q0 * n1 - q1 * n0);
}

/// hm::rolling_coefficient on components, its branch a select.
__attribute__((always_inline)) inline double rolling_coefficient(double mu_r, double normal_total, double lever,
                                                                 double o0, double o1, double o2, double inertia,
                                                                 double dt) {
  const double w = std::sqrt(dot3(o0, o1, o2, o0, o1, o2));
  const double grip = mu_r * normal_total * lever, cap = inertia * w / dt;
  const double magnitude = cap < grip ? cap : grip;  // std::min(grip, cap)
  return (w == 0) | (normal_total <= 0) ? 0.0 : magnitude / w;
}

/// t += hm::rolling_torque_of(c, ω) on components, its branch (c = 0: no torque) a select.
__attribute__((always_inline)) inline void add_rolling_torque(double c, double o0, double o1, double o2, double& t0,
                                                              double& t1, double& t2) {
  t0 += c == 0 ? 0.0 : -c * o0;
  t1 += c == 0 ? 0.0 : -c * o1;
  t2 += c == 0 ? 0.0 : -c * o2;
}

/// One block's touching pairs, a column per component: what the lanes read (gathered) and write
/// (stored back to the per-pair arrays after the lanes). Column l holds pair k[l].
struct Scratch {
  std::size_t k[kBlock];                 // the pair
  double d[3][kBlock];                   // x_j − x_i
  double dist[kBlock];                   // |x_j − x_i|
  double vi[3][kBlock], vj[3][kBlock];   // half-step v
  double wi[3][kBlock], wj[3][kBlock];   // half-step ω
  double pvi[3][kBlock], pvj[3][kBlock]; // predicted v
  double pwi[3][kBlock], pwj[3][kBlock]; // predicted ω
  double ri[kBlock], rj[kBlock], mi[kBlock], mj[kBlock], ii[kBlock], ij[kBlock];
  double xi[3][kBlock];                  // ξ_t in, and out
  double st_prev[kBlock], power_prev[kBlock];
  double f[3][kBlock], ti[3][kBlock], tj[3][kBlock];
  double diss[kBlock], power[kBlock], held[kBlock], st[kBlock], ci[kBlock], cj[kBlock];
};

/// The apart pairs of [first, first + count) settled at once, as the scalar law does: no force,
/// the history ends and its spring energy ½ S_t |ξ_t|² is dissipated. The touching ones are
/// listed in g.k, with x_j − x_i, its length and the radii (the same operations as the scalar law's
/// test, so the same pairs touch); returns how many touch. In a bonded body most pairs in the
/// neighbour list do not touch, and this keeps them out of the lanes.
inline std::size_t sort_out_apart(const ContactInput& in, const ContactState& s, std::size_t first,
                                  std::size_t count, bool rolling, Scratch& g) {
  std::size_t m = 0;
  for (std::size_t k = first; k < first + count; ++k) {
    const std::uint32_t i = in.i[k], j = in.j[k];
    const double d0 = in.x[3 * j] - in.x[3 * i], d1 = in.x[3 * j + 1] - in.x[3 * i + 1],
                 d2 = in.x[3 * j + 2] - in.x[3 * i + 2];
    const double dist = std::sqrt(dot3(d0, d1, d2, d0, d1, d2));
    const double ri = in.radius[i], rj = in.radius[j];
    if (ri + rj - dist > 0) {
      g.k[m] = k;
      g.d[0][m] = d0;
      g.d[1][m] = d1;
      g.d[2][m] = d2;
      g.dist[m] = dist;
      g.ri[m] = ri;
      g.rj[m] = rj;
      ++m;
      continue;
    }
    double* xi = s.xi + 3 * k;
    s.dissipated[k] = 0.5 * s.st_prev[k] * dot3(xi[0], xi[1], xi[2], xi[0], xi[1], xi[2]);
    xi[0] = xi[1] = xi[2] = 0;
    s.st_prev[k] = s.power_prev[k] = s.energy[k] = 0;
    for (int c = 0; c < 3; ++c) s.force[3 * k + c] = s.torque_i[3 * k + c] = s.torque_j[3 * k + c] = 0;
    if (rolling) s.roll_i[k] = s.roll_j[k] = 0;
  }
  return m;
}

/// The scalar gather of the touching pairs [l_begin, l_end): the particles' rows into the
/// scratch's columns, and ξ_t.
inline void gather_pairs(const ContactInput& in, const double* xi, std::size_t l_begin, std::size_t l_end,
                         bool friction, bool rolling, Scratch& g) {
  for (std::size_t l = l_begin; l < l_end; ++l) {
    const std::size_t i = 3 * static_cast<std::size_t>(in.i[g.k[l]]);
    const std::size_t j = 3 * static_cast<std::size_t>(in.j[g.k[l]]);
    for (int c = 0; c < 3; ++c) {
      g.pvi[c][l] = in.v_pred[i + c];
      g.pvj[c][l] = in.v_pred[j + c];
      g.xi[c][l] = xi[3 * g.k[l] + c];
      if (friction) {
        g.vi[c][l] = in.v[i + c];
        g.vj[c][l] = in.v[j + c];
        g.wi[c][l] = in.w[i + c];
        g.wj[c][l] = in.w[j + c];
      }
      if (friction || rolling) {
        g.pwi[c][l] = in.w_pred[i + c];
        g.pwj[c][l] = in.w_pred[j + c];
      }
    }
  }
}

/// Each touching pair's scalars: m (and I with rolling friction) of both particles, S_t and the
/// damping power of the last step.
inline void gather_scalars(const ContactInput& in, const ContactState& s, std::size_t count, bool rolling,
                           Scratch& g) {
  for (std::size_t l = 0; l < count; ++l) {
    const std::size_t k = g.k[l];
    const std::uint32_t i = in.i[k], j = in.j[k];
    g.mi[l] = in.mass[i];
    g.mj[l] = in.mass[j];
    if (rolling) {
      g.ii[l] = in.inertia[i];
      g.ij[l] = in.inertia[j];
    }
    g.st_prev[l] = s.st_prev[k];
    g.power_prev[l] = s.power_prev[k];
  }
}

/// The scalar copy of the touching pairs' results [l_begin, l_end) from the scratch's columns back
/// to their rows.
inline void store_pairs(const Scratch& g, std::size_t l_begin, std::size_t l_end, const ContactState& s) {
  for (std::size_t l = l_begin; l < l_end; ++l) {
    const std::size_t k = 3 * g.k[l];
    for (int c = 0; c < 3; ++c) {
      s.force[k + c] = g.f[c][l];
      s.torque_i[k + c] = g.ti[c][l];
      s.torque_j[k + c] = g.tj[c][l];
      s.xi[k + c] = g.xi[c][l];
    }
  }
}

/// Each touching pair's scalar results.
inline void store_scalars(const Scratch& g, std::size_t count, bool rolling, const ContactState& s) {
  for (std::size_t l = 0; l < count; ++l) {
    const std::size_t k = g.k[l];
    s.dissipated[k] = g.diss[l];
    s.power_prev[k] = g.power[l];
    s.energy[k] = g.held[l];
    s.st_prev[k] = g.st[l];
    if (rolling) {
      s.roll_i[k] = g.ci[l];
      s.roll_j[k] = g.cj[l];
    }
  }
}

/// The gather of a block's count touching pairs (g.k). Function multiversioning picks the
/// version for the CPU at load time; both copy the same doubles.
__attribute__((target("default"))) void gather_block(const ContactInput& in, const ContactState& s,
                                                      std::size_t count, bool friction, bool rolling, Scratch& g) {
  gather_pairs(in, s.xi, 0, count, friction, rolling, g);
  gather_scalars(in, s, count, rolling, g);
}

/// The touching pairs' results back from the scratch.
__attribute__((target("default"))) void store_block(const Scratch& g, std::size_t count, bool rolling,
                                                     const ContactState& s) {
  store_pairs(g, 0, count, s);
  store_scalars(g, count, rolling, s);
}

#if defined(__x86_64__)
using simd_rows::copy_columns;
using simd_rows::store_rows;

/// AVX2: four pairs at a time, their particles' rows transposed to the scratch's columns in
/// registers (sim/simd_rows.hpp).
__attribute__((target("avx2"))) void gather_block(const ContactInput& in, const ContactState& s,
                                                   std::size_t count, bool friction, bool rolling, Scratch& g) {
  std::size_t l = 0;
  for (; l + 4 <= count; l += 4) {
    const std::size_t* k = g.k + l;
    const std::size_t i0 = 3 * std::size_t{in.i[k[0]]}, i1 = 3 * std::size_t{in.i[k[1]]},
                      i2 = 3 * std::size_t{in.i[k[2]]}, i3 = 3 * std::size_t{in.i[k[3]]};
    const std::size_t j0 = 3 * std::size_t{in.j[k[0]]}, j1 = 3 * std::size_t{in.j[k[1]]},
                      j2 = 3 * std::size_t{in.j[k[2]]}, j3 = 3 * std::size_t{in.j[k[3]]};
    copy_columns(in.v_pred, i0, i1, i2, i3, g.pvi[0], g.pvi[1], g.pvi[2], l);
    copy_columns(in.v_pred, j0, j1, j2, j3, g.pvj[0], g.pvj[1], g.pvj[2], l);
    copy_columns(s.xi, 3 * k[0], 3 * k[1], 3 * k[2], 3 * k[3], g.xi[0], g.xi[1], g.xi[2], l);
    if (friction) {
      copy_columns(in.v, i0, i1, i2, i3, g.vi[0], g.vi[1], g.vi[2], l);
      copy_columns(in.v, j0, j1, j2, j3, g.vj[0], g.vj[1], g.vj[2], l);
      copy_columns(in.w, i0, i1, i2, i3, g.wi[0], g.wi[1], g.wi[2], l);
      copy_columns(in.w, j0, j1, j2, j3, g.wj[0], g.wj[1], g.wj[2], l);
    }
    if (friction || rolling) {
      copy_columns(in.w_pred, i0, i1, i2, i3, g.pwi[0], g.pwi[1], g.pwi[2], l);
      copy_columns(in.w_pred, j0, j1, j2, j3, g.pwj[0], g.pwj[1], g.pwj[2], l);
    }
  }
  gather_pairs(in, s.xi, l, count, friction, rolling, g);
  gather_scalars(in, s, count, rolling, g);
}

__attribute__((target("avx2"))) void store_block(const Scratch& g, std::size_t count, bool rolling,
                                                  const ContactState& s) {
  std::size_t l = 0;
  for (; l + 4 <= count; l += 4) {
    const std::size_t* k = g.k + l;
    const std::size_t k0 = 3 * k[0], k1 = 3 * k[1], k2 = 3 * k[2], k3 = 3 * k[3];
    store_rows(g.f[0], g.f[1], g.f[2], l, s.force, k0, k1, k2, k3);
    store_rows(g.ti[0], g.ti[1], g.ti[2], l, s.torque_i, k0, k1, k2, k3);
    store_rows(g.tj[0], g.tj[1], g.tj[2], l, s.torque_j, k0, k1, k2, k3);
    store_rows(g.xi[0], g.xi[1], g.xi[2], l, s.xi, k0, k1, k2, k3);
  }
  store_pairs(g, l, count, s);
  store_scalars(g, count, rolling, s);
}
#endif

/// The lanes of advance_contacts, for one instruction set (the caller is a target clone).
template <bool Friction, bool Rolling>
__attribute__((always_inline)) inline void contact_lanes(const ContactInput& in, const ContactState& s,
                                                         std::size_t begin, std::size_t end) {
  Scratch g;
  // The pair constants as plain doubles: a hm::Pair in the loop would be an addressable
  // per-lane struct, which stops the vectoriser.
  const double E_star = in.pair.E_star, G_star = in.pair.G_star, mu_s = in.pair.static_friction,
               mu_r = in.pair.rolling_friction;
  const double damping_factor = -2 * std::sqrt(5.0 / 6.0) * in.pair.beta;  // hm::damping_coefficient
  // hm::normal_force's clip as a floor: 0 when the scene clips, else −∞ (never above a force).
  // A bool here would be mixed with the loop's double masks, which GCC 12 cannot convert in lanes.
  const double floor = in.pair.clip_normal_force ? 0.0 : -std::numeric_limits<double>::infinity();
  const double dt = in.dt, inc = in.increment_dt;
  for (std::size_t block = begin; block < end; block += kBlock) {
    const std::size_t count = sort_out_apart(in, s, block, std::min(kBlock, end - block), Rolling, g);
    gather_block(in, s, count, Friction, Rolling, g);

#pragma omp simd
    for (std::size_t l = 0; l < count; ++l) {
      const double d0 = g.d[0][l], d1 = g.d[1][l], d2 = g.d[2][l];
      const double dist = g.dist[l];
      const double ri = g.ri[l], rj = g.rj[l];
      const double overlap = ri + rj - dist;
      const double R_star = ri * rj / (ri + rj);
      const double m_star = g.mi[l] * g.mj[l] / (g.mi[l] + g.mj[l]);
      const double n0 = d0 / dist, n1 = d1 / dist, n2 = d2 / dist;
      const double vi0 = g.pvi[0][l], vi1 = g.pvi[1][l], vi2 = g.pvi[2][l];
      const double vn = dot3(g.pvj[0][l] - vi0, g.pvj[1][l] - vi1, g.pvj[2][l] - vi2, n0, n1, n2);
      // hm::normal_force, with its clipping as a select.
      const double root = std::sqrt(R_star * overlap);
      const double elastic = 4.0 / 3.0 * E_star * root * overlap;
      const double normal_damping = -(damping_factor * std::sqrt(2 * E_star * root * m_star)) * vn;
      const double unclipped = elastic + normal_damping;
      const double total = unclipped < floor ? floor : unclipped;
      double f0 = total * n0, f1 = total * n1, f2 = total * n2;
      double loss = 0;
      double power = -(total - elastic) * vn;
      double held = 0.4 * elastic * overlap;
      const double li = ri - 0.5 * overlap, lj = rj - 0.5 * overlap;
      double ti0 = 0, ti1 = 0, ti2 = 0, tj0 = 0, tj1 = 0, tj2 = 0;
      const double old_st = g.st_prev[l];
      double new_st = old_st;
      const double x0 = g.xi[0][l], x1 = g.xi[1][l], x2 = g.xi[2][l];
      double xn0 = x0, xn1 = x1, xn2 = x2;  // without friction a touching pair keeps its ξ_t
      if constexpr (Friction) {
        // Carry ξ_t onto the new tangent plane, keeping its magnitude.
        const double mag = std::sqrt(dot3(x0, x1, x2, x0, x1, x2));
        const double along = dot3(x0, x1, x2, n0, n1, n2);
        double c0 = x0 - along * n0, c1 = x1 - along * n1, c2 = x2 - along * n2;
        const double mag_new = std::sqrt(dot3(c0, c1, c2, c0, c1, c2));
        const double scale = mag / mag_new;
        c0 = mag_new > 0 ? c0 * scale : c0;
        c1 = mag_new > 0 ? c1 * scale : c1;
        c2 = mag_new > 0 ? c2 * scale : c2;
        double u0, u1, u2, vs0, vs1, vs2;
        slip(g.vi[0][l], g.vi[1][l], g.vi[2][l], g.vj[0][l], g.vj[1][l], g.vj[2][l], g.wi[0][l], g.wi[1][l],
             g.wi[2][l], g.wj[0][l], g.wj[1][l], g.wj[2][l], n0, n1, n2, li, lj, u0, u1, u2);
        const double ds0 = inc * u0, ds1 = inc * u1, ds2 = inc * u2;
        slip(vi0, vi1, vi2, g.pvj[0][l], g.pvj[1][l], g.pvj[2][l], g.pwi[0][l], g.pwi[1][l], g.pwi[2][l],
             g.pwj[0][l], g.pwj[1][l], g.pwj[2][l], n0, n1, n2, li, lj, vs0, vs1, vs2);
        // hm::tangential_step with hm::tangential_force.
        const double st = 8 * G_star * std::sqrt(R_star * overlap);  // hm::tangential_stiffness
        const double o0 = c0, o1 = c1, o2 = c2;  // ξ_old
        c0 += ds0;
        c1 += ds1;
        c2 += ds2;
        const double cd = -(damping_factor * std::sqrt(st * m_star));
        const double dm0 = cd * vs0, dm1 = cd * vs1, dm2 = cd * vs2;
        double ft0 = -st * c0 + dm0, ft1 = -st * c1 + dm1, ft2 = -st * c2 + dm2;
        const double limit = mu_s * (total < 0.0 ? 0.0 : total);  // std::max(total, 0.0)
        const double magnitude = std::sqrt(dot3(ft0, ft1, ft2, ft0, ft1, ft2));
        const bool sliding = magnitude > limit;
        const double cut = magnitude > 0 ? limit / magnitude : 0.0;
        ft0 = sliding ? ft0 * cut : ft0;
        ft1 = sliding ? ft1 * cut : ft1;
        ft2 = sliding ? ft2 * cut : ft2;
        c0 = sliding ? -(ft0 - dm0) / st : c0;
        c1 = sliding ? -(ft1 - dm1) / st : c1;
        c2 = sliding ? -(ft2 - dm2) / st : c2;
        // hm::spring_loss, and the rest of hm::tangential_step's booking.
        const double q0 = old_st * o0 + st * c0, q1 = old_st * o1 + st * c1, q2 = old_st * o2 + st * c2;
        loss += 0.5 * dot3(q0, q1, q2, ds0, ds1, ds2) + 0.5 * old_st * dot3(o0, o1, o2, o0, o1, o2) -
                0.5 * st * dot3(c0, c1, c2, c0, c1, c2);
        new_st = st;
        power -= dot3(dm0, dm1, dm2, vs0, vs1, vs2);
        held += 0.5 * st * dot3(c0, c1, c2, c0, c1, c2);
        xn0 = c0;
        xn1 = c1;
        xn2 = c2;
        f0 += ft0;
        f1 += ft1;
        f2 += ft2;
        const double x0n = n1 * ft2 - n2 * ft1, x1n = n2 * ft0 - n0 * ft2, x2n = n0 * ft1 - n1 * ft0;  // n × ft
        ti0 = -li * x0n;
        ti1 = -li * x1n;
        ti2 = -li * x2n;
        tj0 = -lj * x0n;
        tj1 = -lj * x1n;
        tj2 = -lj * x2n;
      }
      double ci = 0, cj = 0;
      if constexpr (Rolling) {
        // hm::rolling_coefficient and hm::rolling_torque_of, for each body.
        const double a0 = g.pwi[0][l], a1 = g.pwi[1][l], a2 = g.pwi[2][l];
        const double b0 = g.pwj[0][l], b1 = g.pwj[1][l], b2 = g.pwj[2][l];
        ci = rolling_coefficient(mu_r, total, li, a0, a1, a2, g.ii[l], dt);
        cj = rolling_coefficient(mu_r, total, lj, b0, b1, b2, g.ij[l], dt);
        add_rolling_torque(ci, a0, a1, a2, ti0, ti1, ti2);
        add_rolling_torque(cj, b0, b1, b2, tj0, tj1, tj2);
      }
      // The touching pair's results, to the columns (stored to the pairs' rows after the loop).
      g.diss[l] = loss + 0.5 * (g.power_prev[l] + power) * inc;
      g.power[l] = power;
      g.held[l] = held;
      g.st[l] = new_st;
      g.f[0][l] = f0;
      g.f[1][l] = f1;
      g.f[2][l] = f2;
      g.ti[0][l] = ti0;
      g.ti[1][l] = ti1;
      g.ti[2][l] = ti2;
      g.tj[0][l] = tj0;
      g.tj[1][l] = tj1;
      g.tj[2][l] = tj2;
      g.xi[0][l] = xn0;
      g.xi[1][l] = xn1;
      g.xi[2][l] = xn2;
      g.ci[l] = ci;
      g.cj[l] = cj;
    }

    store_block(g, count, Rolling, s);
  }
}

// One clone set per physics variant (target_clones does not take templates).
#define DEMBREAK_CONTACT_CLONES(NAME, F, R)                                                              \
  __attribute__((target_clones("avx512f", "avx2", "default"))) void NAME(                               \
      const ContactInput& in, const ContactState& s, std::size_t begin, std::size_t end) {             \
    contact_lanes<F, R>(in, s, begin, end);                                                               \
  }
DEMBREAK_CONTACT_CLONES(contacts_friction_rolling, true, true)
DEMBREAK_CONTACT_CLONES(contacts_friction, true, false)
DEMBREAK_CONTACT_CLONES(contacts_rolling, false, true)
DEMBREAK_CONTACT_CLONES(contacts_normal, false, false)
#undef DEMBREAK_CONTACT_CLONES
}  // namespace

template <bool Friction, bool Rolling>
void advance_contacts(const ContactInput& in, const ContactState& s, std::size_t begin, std::size_t end) {
  if constexpr (Friction && Rolling) contacts_friction_rolling(in, s, begin, end);
  else if constexpr (Friction) contacts_friction(in, s, begin, end);
  else if constexpr (Rolling) contacts_rolling(in, s, begin, end);
  else contacts_normal(in, s, begin, end);
}

template void advance_contacts<true, true>(const ContactInput&, const ContactState&, std::size_t, std::size_t);
template void advance_contacts<true, false>(const ContactInput&, const ContactState&, std::size_t, std::size_t);
template void advance_contacts<false, true>(const ContactInput&, const ContactState&, std::size_t, std::size_t);
template void advance_contacts<false, false>(const ContactInput&, const ContactState&, std::size_t, std::size_t);
template void advance_contact_scalar<true, true>(const ContactInput&, const ContactState&, std::size_t);
template void advance_contact_scalar<true, false>(const ContactInput&, const ContactState&, std::size_t);
template void advance_contact_scalar<false, true>(const ContactInput&, const ContactState&, std::size_t);
template void advance_contact_scalar<false, false>(const ContactInput&, const ContactState&, std::size_t);

}  // namespace dembreak
