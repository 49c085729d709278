#include "sim/engine.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "core/rng.hpp"
#include "sim/deterministic.hpp"

namespace dembreak {

using ebpm::Dof12;
using ebpm::FailureMode;


namespace {
/// What to tell a user whose run went unstable at time-step factor ξ. The stable limit measured
/// on the shipped scenes lies between 0.5 and 1 (demo, paper-80mm; 0.69 on a 27-sphere test
/// cluster: docs/speed-accuracy.md); ξ ≤ 0.3 keeps the energy error below 0.5 %.
std::string time_step_advice(double xi) {
  const std::string f = "time-step factor " + num(xi);
  if (xi >= 0.5) return f + " is at or above the measured stable limit (0.5-1 on the shipped scenes); try <= 0.3";
  if (xi > 0.3) return f + " is near the measured stable limit (0.5-1 on the shipped scenes); try <= 0.3";
  return f + " should be stable: check the scene's stiffnesses and the assembly, or try a smaller one";
}

/// Energy the tangential spring loses over a step: the trapezoidal work of the spring force on
/// the bodies, ½(S_old ξ_old + S_new ξ_new)·Δs (what velocity Verlet does with it), minus the
/// change of ½ S_t |ξ_t|². It is the Coulomb slip loss plus the change of ½ S_t ξ_t² caused by δ
/// changing at fixed ξ_t (DESIGN §4), booked so that the balance is second order in Δt (booking
/// them separately, ½ S (|ξ_before|² − |ξ_after|²) and −½ ΔS |ξ_old|², leaves O(Δt) errors).
double spring_loss(double s_old, const Vec3& xi_old, double s_new, const Vec3& xi_new, const Vec3& ds) {
  return 0.5 * (s_old * xi_old + s_new * xi_new).dot(ds) + 0.5 * s_old * xi_old.squaredNorm() -
         0.5 * s_new * xi_new.squaredNorm();
}

/// One step of a contact's tangential spring, shared by pair and plate contacts: ξ_t += Δs (the
/// slip over the step, at mid-step velocities), the Hertz–Mindlin tangential force with damping at
/// the predicted slip velocity `vs` and the Coulomb limit (ξ_t reset), and the bookkeeping: the
/// spring's loss, the damping power and the spring energy. Returns the tangential force on the
/// second body; `st_prev` carries S_t from step to step.
inline Vec3 tangential_step(const hm::Pair& p, double overlap, double normal_total, const Vec3& ds, const Vec3& vs,
                            Vec3& xi, double& st_prev, double& loss, double& power, double& energy) {
  const double st = hm::tangential_stiffness(p, overlap);
  const Vec3 xi_old = xi;
  xi += ds;
  const hm::Tangential T = hm::tangential_force(p, st, xi, vs, normal_total);
  loss += spring_loss(st_prev, xi_old, st, xi, ds);
  st_prev = st;
  power -= T.damping.dot(vs);
  energy += 0.5 * st * xi.squaredNorm();
  return T.force;
}

/// Per-particle lists (CSR) of the pairs (first[k], second[k]) a particle belongs to, in pair
/// order: entry 2k for the first particle, 2k + 1 for the second.
void build_adjacency(std::size_t n, const std::vector<std::uint32_t>& first, const std::vector<std::uint32_t>& second,
                     std::vector<std::uint32_t>& start, std::vector<std::uint32_t>& entries) {
  start.assign(n + 1, 0);
  for (std::size_t k = 0; k < first.size(); ++k) {
    ++start[first[k] + 1];
    ++start[second[k] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  entries.resize(2 * first.size());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::uint32_t k = 0; k < first.size(); ++k) {
    entries[fill[first[k]]++] = 2 * k;
    entries[fill[second[k]]++] = 2 * k + 1;
  }
}

hm::Pair pair_constants(double E1, double nu1, double E2, double nu2, const ContactParams& c) {
  hm::Pair p;
  p.E_star = hm::effective_modulus(E1, nu1, E2, nu2);
  p.G_star = hm::effective_shear_modulus(E1, nu1, E2, nu2);
  p.beta = hm::damping_ratio(c.restitution);
  p.static_friction = c.static_friction;
  p.rolling_friction = c.rolling_friction;
  p.clip_normal_force = c.clip_normal_force;
  return p;
}
}  // namespace

Engine::Engine(const Scene& scene, const Assembly& assembly, const ImpactSetup& setup) : scene_(scene), setup_(setup) {
  terms_.plate = scene.plate.has_value();
  terms_.gravity = scene.impact.gravity.squaredNorm() > 0;
  terms_.bonds = assembly.bond_count() > 0;
  terms_.pp_friction = scene.particle_particle.static_friction > 0;
  terms_.pp_rolling = scene.particle_particle.rolling_friction > 0;
  terms_.pw_friction = terms_.plate && scene.particle_plate.static_friction > 0;
  terms_.pw_rolling = terms_.plate && scene.particle_plate.rolling_friction > 0;
  terms_.strength_scatter = terms_.bonds && scene.bond.strength_cov > 0;
  const auto& mat = scene.particle;
  pp_ = pair_constants(mat.youngs_modulus, mat.poisson_ratio, mat.youngs_modulus, mat.poisson_ratio,
                       scene.particle_particle);
  if (terms_.plate)
    pw_ = pair_constants(mat.youngs_modulus, mat.poisson_ratio, scene.plate->youngs_modulus,
                         scene.plate->poisson_ratio, scene.particle_plate);
  gravity_ = scene.impact.gravity;
  setup_particles(assembly, setup);
  setup_bonds(assembly);
  compute_time_step();
  steps_planned_ = static_cast<std::int64_t>(std::ceil(setup_.end_time / dt_ - 1e-9));
  skin_ = setup_.neighbor_skin * r_min_;
  update_neighbor_lists(true);
  compute_forces(0.0, false);  // F(0): no increments, only what the initial state holds
  sample(false);
  next_sample_ = scene.numerics.energy_interval;
}

void Engine::setup_particles(const Assembly& a, const ImpactSetup& s) {
  const std::size_t n = a.size();
  x_ = a.position;
  r_ = a.radius;
  r_min_ = *std::min_element(r_.begin(), r_.end());
  r_max_ = *std::max_element(r_.begin(), r_.end());
  // The plate z = 0 touches the lowest sphere surface at t = 0 (DESIGN §4).
  if (terms_.plate) {
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) lowest = std::min(lowest, x_[i][2] - r_[i]);
    for (auto& x : x_) x[2] -= lowest;
  }
  x0_ = x_;
  const double theta = s.angle_deg * std::numbers::pi / 180;
  const Vec3 impact(s.velocity * std::cos(theta), 0, -s.velocity * std::sin(theta));  // Eqs 19–20
  v_.resize(n);
  w_ = a.angular_velocity;
  for (std::size_t i = 0; i < n; ++i) v_[i] = a.velocity[i] + impact;
  m_.resize(n);
  inv_m_.resize(n);
  inertia_.resize(n);
  inv_inertia_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    m_[i] = 4.0 / 3.0 * std::numbers::pi * r_[i] * r_[i] * r_[i] * scene_.particle.density;
    inertia_[i] = 0.4 * m_[i] * r_[i] * r_[i];
    inv_m_[i] = 1 / m_[i];
    inv_inertia_[i] = 1 / inertia_[i];
  }
  f_.assign(n, Vec3::Zero());
  t_.assign(n, Vec3::Zero());
  dissipated_.assign(n, 0.0);
  near_plate_.assign(n, 0);
  z_plate_ref_.assign(n, 0.0);
  plate_xi_.assign(n, Vec3::Zero());
  plate_st_prev_.assign(n, 0.0);
  plate_power_prev_.assign(n, 0.0);
  plate_energy_.assign(n, 0.0);
  plate_force_.assign(n, 0.0);
}

void Engine::setup_bonds(const Assembly& a) {
  const std::size_t m = a.bond_count(), n = a.size();
  const auto& bp = scene_.bond;
  bond_pairs_ = a.bond_pairs;
  bond_radius_ = a.bond_radius;
  bond_length_ = a.bond_length;
  ba_.resize(m);
  bb_.resize(m);
  stiffness_.resize(m);
  strength_.resize(m);
  frame_x_.resize(m);
  frame_y_.resize(m);
  load_.assign(m, Dof12{});
  fa_.assign(m, Vec3::Zero());
  ma_ = fb_ = mb_ = fa_;
  intact_.assign(m, 1);
  mode_.assign(m, 0);
  broke_now_.assign(m, 0);
  break_time_.assign(m, std::numeric_limits<double>::quiet_NaN());
  break_energy_.assign(m, 0.0);
  ratio_.assign(m, 0.0);
  Rng rng(scene_.assembly.seed);
  // Strengths: normal with coefficient of variation cov, truncated at > 0, drawn in bond order.
  auto draw = [&](double mean) {
    if (!terms_.strength_scatter) return mean;
    for (;;) {
      const double s = mean * (1 + bp.strength_cov * rng.normal());
      if (s > 0) return s;
    }
  };
  for (std::size_t b = 0; b < m; ++b) {
    ba_[b] = static_cast<std::uint32_t>(a.bond_pairs[2 * b]);
    bb_[b] = static_cast<std::uint32_t>(a.bond_pairs[2 * b + 1]);
    stiffness_[b] = ebpm::make_stiffness(bp.youngs_modulus, bp.poisson_ratio, a.bond_radius[b], a.bond_length[b],
                                         bp.shear_form_factor);
    strength_[b].tensile = draw(bp.tensile_strength);
    strength_[b].compressive = draw(bp.compressive_strength);
    strength_[b].shear = draw(bp.shear_strength);
    const auto frame = ebpm::initial_frame((x_[bb_[b]] - x_[ba_[b]]).normalized());
    frame_x_[b] = frame.x;
    frame_y_[b] = frame.y;
  }
  // Per-particle bond lists, in bond order: the fixed summation order of the gather.
  build_adjacency(n, ba_, bb_, bond_adj_start_, bond_adj_);
}

void Engine::compute_time_step() {
  // Eqs 14–16 over the simulated particles and bonds; no bonds → only the Rayleigh bound.
  const double m_min = *std::min_element(m_.begin(), m_.end());
  const double i_min = *std::min_element(inertia_.begin(), inertia_.end());
  double k_max = 0, k_rot_max = 0;
  const double nu_b = scene_.bond.poisson_ratio;
  for (const auto& k : stiffness_) {
    const double L = k.length, ei_l = scene_.bond.youngs_modulus * k.inertia / L;
    k_max = std::max({k_max, k.axial, 12 * ei_l / (L * L * (1 + k.phi))});
    k_rot_max = std::max({k_rot_max, ei_l / (1 + nu_b), ei_l * (4 + k.phi) / (1 + k.phi)});
  }
  if (k_max > 0) bounds_.bond = 2 * std::sqrt(m_min / k_max);
  if (k_rot_max > 0) bounds_.rotational = 2 * std::sqrt(i_min / k_rot_max);
  bounds_.rayleigh = rayleigh_time_step(r_min_, scene_.particle.density, scene_.particle.youngs_modulus,
                                        scene_.particle.poisson_ratio);
  dt_ = scene_.numerics.time_step_factor * bounds_.critical();
}

void Engine::kick_drift() {
  const double h = 0.5 * dt_, dt = dt_;
  const auto n = static_cast<std::ptrdiff_t>(x_.size());
#pragma omp parallel for schedule(static) num_threads(setup_.threads) if (n >= setup_.parallel_min)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    v_[i] += h * inv_m_[i] * f_[i];
    w_[i] += h * inv_inertia_[i] * t_[i];
    x_[i] += dt * v_[i];
  }
}

void Engine::update_neighbor_lists(bool force) {
  const std::size_t n = x_.size();
  bool rebuild_pairs_now = force, rebuild_plate_now = force && terms_.plate;
  if (!force) {
    // Pair distances are translation invariant: measure each sphere's displacement against the
    // body's mean displacement, so that the list is not rebuilt just because the body flies.
    const Vec3 mean = deterministic_sum<Vec3>(n, setup_.threads, [&](std::size_t i) -> Vec3 { return x_[i]; }, Vec3::Zero()) /
                      static_cast<double>(n);
    const Vec3 drift = mean - mean_ref_;
    double max_dev2 = 0, max_drop = 0;
    const auto nn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) num_threads(setup_.threads) reduction(max : max_dev2, max_drop) if (nn >= setup_.parallel_min)
    for (std::ptrdiff_t i = 0; i < nn; ++i) {
      max_dev2 = std::max(max_dev2, (x_[i] - x_ref_[i] - drift).squaredNorm());
      max_drop = std::max(max_drop, z_plate_ref_[i] - x_[i][2]);
    }
    rebuild_pairs_now = max_dev2 > 0.25 * skin_ * skin_;
    rebuild_plate_now = terms_.plate && max_drop > 0.5 * skin_;
  }
  if (rebuild_pairs_now) {
    rebuild_pairs();
    x_ref_ = x_;
    mean_ref_ = deterministic_sum<Vec3>(n, setup_.threads, [&](std::size_t i) -> Vec3 { return x_[i]; }, Vec3::Zero()) /
                static_cast<double>(n);
    ++rebuilds_;
  }
  if (rebuild_plate_now) rebuild_plate_list();
}

void Engine::rebuild_pairs() {
  const std::size_t n = x_.size();
  // Old pairs (sorted by key) with their history, to carry ξ_t over to the new list.
  std::vector<std::uint32_t> order(ci_.size());
  std::iota(order.begin(), order.end(), 0u);
  auto key = [&](std::uint32_t c) { return (static_cast<std::uint64_t>(ci_[c]) << 32) | cj_[c]; };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });

  std::vector<std::uint32_t> ni, nj;
  ni.reserve(ci_.size() + n);
  nj.reserve(ci_.size() + n);
  cells_.build(x_, 2 * r_max_ + skin_);
  for (std::uint32_t i = 0; i < n; ++i) {
    scratch_.clear();
    cells_.candidates_above(x_, i, scratch_);
    std::sort(scratch_.begin(), scratch_.end());
    for (std::uint32_t j : scratch_) {
      const double cut = r_[i] + r_[j] + skin_;
      if ((x_[j] - x_[i]).squaredNorm() > cut * cut) continue;
      // Intact bonded pairs interact only through the bond (DESIGN §4).
      bool bonded = false;
      for (std::uint32_t e = bond_adj_start_[i]; e < bond_adj_start_[i + 1]; ++e) {
        const std::uint32_t b = bond_adj_[e] >> 1;
        if (intact_[b] && (ba_[b] == j || bb_[b] == j)) {
          bonded = true;
          break;
        }
      }
      if (bonded) continue;
      ni.push_back(i);
      nj.push_back(j);
    }
  }
  const std::size_t c = ni.size();
  std::vector<Vec3> xi(c, Vec3::Zero());
  std::vector<double> st(c, 0.0), pw(c, 0.0);
  std::size_t o = 0;
  for (std::size_t k = 0; k < c; ++k) {
    const std::uint64_t kk = (static_cast<std::uint64_t>(ni[k]) << 32) | nj[k];
    while (o < order.size() && key(order[o]) < kk) ++o;
    if (o < order.size() && key(order[o]) == kk) {
      xi[k] = xi_[order[o]];
      st[k] = st_prev_[order[o]];
      pw[k] = power_prev_[order[o]];
    }
  }
  ci_ = std::move(ni);
  cj_ = std::move(nj);
  xi_ = std::move(xi);
  st_prev_ = std::move(st);
  power_prev_ = std::move(pw);
  rebuild_contact_adjacency();
}

void Engine::rebuild_contact_adjacency() {
  const std::size_t n = x_.size(), c = ci_.size();
  energy_c_.assign(c, 0.0);
  diss_c_.assign(c, 0.0);
  cf_.assign(c, Vec3::Zero());
  cti_.assign(c, Vec3::Zero());
  ctj_.assign(c, Vec3::Zero());
  build_adjacency(n, ci_, cj_, c_adj_start_, c_adj_);
}

void Engine::rebuild_plate_list() {
  for (std::size_t i = 0; i < x_.size(); ++i) {
    const bool near = x_[i][2] - r_[i] < skin_;
    if (!near && near_plate_[i]) {  // leaving the list: the contact has ended
      dissipated_[i] += 0.5 * plate_st_prev_[i] * plate_xi_[i].squaredNorm();
      plate_xi_[i].setZero();
      plate_st_prev_[i] = 0;
      plate_power_prev_[i] = 0;
      plate_energy_[i] = 0;
      plate_force_[i] = 0;
    }
    near_plate_[i] = near;
    z_plate_ref_[i] = x_[i][2];
  }
}

void Engine::bond_kernel() {
  const double dt = dt_, t_new = time_ + dt_;
  const auto m = static_cast<std::ptrdiff_t>(ba_.size());
#pragma omp parallel for schedule(static) num_threads(setup_.threads) if (m >= setup_.parallel_min)
  for (std::ptrdiff_t b = 0; b < m; ++b) {
    if (!intact_[b]) continue;
    const std::uint32_t i = ba_[b], j = bb_[b];
    ebpm::Frame frame{frame_x_[b], frame_y_[b]};
    Dof12& F = load_[b];
    const Dof12 du = ebpm::advance(stiffness_[b], frame, F, (x_[j] - x_[i]).normalized(), dt * v_[i], dt * v_[j],
                                   dt * w_[i], dt * w_[j]);
    frame_x_[b] = frame.x;
    frame_y_[b] = frame.y;
    // Failure (Eqs 9–13), evaluated on F(t + Δt).
    double ratio = 0;
    const FailureMode mode = ebpm::failure(ebpm::stresses(stiffness_[b], F), strength_[b], &ratio);
    ratio_[b] = ratio;
    if (mode != FailureMode::intact) {
      broke_now_[b] = 1;
      mode_[b] = static_cast<std::int8_t>(mode);
      break_time_[b] = t_new;
      // The energy the bond held when its load was last applied (mid-step: velocity Verlet
      // applies F(t) for the first half-kick and, the bond being broken, no F(t+Δt) for the
      // second): U(t) + ½ F(t)·Δu = U(t+Δt) − ½ F(t+Δt)·Δu. Booking U(t+Δt) instead leaves a
      // first-order energy error at every break.
      double half_work = 0;
      for (std::size_t q = 0; q < 12; ++q) half_work += F[q] * du[q];
      break_energy_[b] = ebpm::strain_energy(stiffness_[b], F) - 0.5 * half_work;
      fa_[b].setZero();
      ma_[b].setZero();
      fb_[b].setZero();
      mb_[b].setZero();
      continue;
    }
    const ebpm::EndLoads loads = ebpm::end_loads(frame, F);
    fa_[b] = loads.force_a;
    ma_[b] = loads.moment_a;
    fb_[b] = loads.force_b;
    mb_[b] = loads.moment_b;
  }
}

void Engine::process_breaks() {
  // Serial, in bond order: the contact list, the counts and the energy bank stay deterministic.
  bool any = false;
  for (std::size_t b = 0; b < broke_now_.size(); ++b) {
    if (!broke_now_[b]) continue;
    broke_now_[b] = 0;
    intact_[b] = 0;
    any = true;
    ++broken_[mode_[b]];
    const std::uint32_t i = ba_[b], j = bb_[b];
    // The bond's strain energy is lost; the contact the pair starts with (ξ_t = 0) keeps the
    // elastic energy of its overlap (DESIGN §4).
    double contact_energy = 0;
    const double overlap = r_[i] + r_[j] - (x_[j] - x_[i]).norm();
    if (overlap > 0) {
      hm::Pair p = pp_;
      p.R_star = r_[i] * r_[j] / (r_[i] + r_[j]);
      contact_energy = hm::normal_energy(p, overlap);
    }
    dissipated_bank_ += break_energy_[b] - contact_energy;
    load_[b] = Dof12{};
    ci_.push_back(std::min(i, j));
    cj_.push_back(std::max(i, j));
    xi_.push_back(Vec3::Zero());
    power_prev_.push_back(0.0);
    hm::Pair p = pp_;
    p.R_star = r_[i] * r_[j] / (r_[i] + r_[j]);
    st_prev_.push_back(overlap > 0 ? hm::tangential_stiffness(p, overlap) : 0.0);
  }
  if (any) rebuild_contact_adjacency();
}

template <bool Friction, bool Rolling>
void Engine::contact_kernel(double increment_dt) {
  const double h = 0.5 * dt_, dt = dt_;
  const auto c = static_cast<std::ptrdiff_t>(ci_.size());
#pragma omp parallel for schedule(static) num_threads(setup_.threads) if (c >= setup_.parallel_min)
  for (std::ptrdiff_t k = 0; k < c; ++k) {
    const std::uint32_t i = ci_[k], j = cj_[k];
    const Vec3 d = x_[j] - x_[i];
    const double dist = d.norm();
    const double overlap = r_[i] + r_[j] - dist;
    if (overlap <= 0) {  // apart: no force; the history ends and its spring energy is lost
      diss_c_[k] = 0.5 * st_prev_[k] * xi_[k].squaredNorm();
      xi_[k].setZero();
      st_prev_[k] = power_prev_[k] = energy_c_[k] = 0;
      cf_[k].setZero();
      cti_[k].setZero();
      ctj_[k].setZero();
      continue;
    }
    hm::Pair p = pp_;
    p.R_star = r_[i] * r_[j] / (r_[i] + r_[j]);
    p.m_star = m_[i] * m_[j] / (m_[i] + m_[j]);
    const Vec3 n = d / dist;  // from i to j
    // Predicted v(t+Δt), ω(t+Δt) for damping; v_, w_ hold the half-step values.
    const Vec3 vi = v_[i] + h * inv_m_[i] * f_[i], vj = v_[j] + h * inv_m_[j] * f_[j];
    const Vec3 wi = w_[i] + h * inv_inertia_[i] * t_[i], wj = w_[j] + h * inv_inertia_[j] * t_[j];
    const double vn = (vj - vi).dot(n);
    const hm::Normal N = hm::normal_force(p, overlap, vn);
    Vec3 force = N.total * n;
    double power = -(N.total - N.elastic) * vn;  // dissipation rate of damping (and of clipping)
    double loss = 0;
    double energy = 0.4 * N.elastic * overlap;  // 8/15 E* √R* δ^{5/2} = (2/5) F_el δ
    const double li = r_[i] - 0.5 * overlap, lj = r_[j] - 0.5 * overlap;
    Vec3 ti = Vec3::Zero(), tj = Vec3::Zero();
    if constexpr (Friction) {
      Vec3& xi = xi_[k];
      // Carry ξ_t onto the new tangent plane, keeping its magnitude.
      const double mag = xi.norm();
      xi -= xi.dot(n) * n;
      const double mag_new = xi.norm();
      if (mag_new > 0) xi *= mag / mag_new;
      auto slip = [&](const Vec3& a, const Vec3& b, const Vec3& oa, const Vec3& ob) {
        const Vec3 rel = b - a;
        return Vec3(rel - rel.dot(n) * n - (li * oa + lj * ob).cross(n));
      };
      const Vec3 ft = tangential_step(p, overlap, N.total, increment_dt * slip(v_[i], v_[j], w_[i], w_[j]),
                                      slip(vi, vj, wi, wj), xi, st_prev_[k], loss, power, energy);
      force += ft;
      ti = -li * n.cross(ft);
      tj = -lj * n.cross(ft);
    }
    if constexpr (Rolling) {
      const Vec3 ri = hm::rolling_torque(p.rolling_friction, N.total, li, wi, inertia_[i], dt);
      const Vec3 rj = hm::rolling_torque(p.rolling_friction, N.total, lj, wj, inertia_[j], dt);
      power -= ri.dot(wi) + rj.dot(wj);
      ti += ri;
      tj += rj;
    }
    // Dissipation over the step: trapezoidal in the dissipation rate, plus the spring losses.
    diss_c_[k] = loss + 0.5 * (power_prev_[k] + power) * increment_dt;
    power_prev_[k] = power;
    energy_c_[k] = energy;
    cf_[k] = force;
    cti_[k] = ti;
    ctj_[k] = tj;
  }
}

template <bool Friction, bool Rolling>
void Engine::plate_contact(std::size_t i, double increment_dt, Vec3& f, Vec3& t) {
  // The plate is the second body: n̂ = −ẑ from the sphere to the plate, R* = r, m* = m.
  const double overlap = r_[i] - x_[i][2];
  if (overlap <= 0) {  // apart: the spring energy left (e.g. held by damping alone) is lost
    dissipated_[i] += 0.5 * plate_st_prev_[i] * plate_xi_[i].squaredNorm();
    plate_xi_[i].setZero();
    plate_st_prev_[i] = plate_power_prev_[i] = plate_energy_[i] = plate_force_[i] = 0;
    return;
  }
  const double h = 0.5 * dt_;
  hm::Pair p = pw_;
  p.R_star = r_[i];
  p.m_star = m_[i];
  const Vec3 n(0, 0, -1);
  const Vec3 vi = v_[i] + h * inv_m_[i] * f_[i];
  const Vec3 wi = w_[i] + h * inv_inertia_[i] * t_[i];
  const double vn = (-vi).dot(n);
  const hm::Normal N = hm::normal_force(p, overlap, vn);
  Vec3 force = N.total * n;  // on the plate
  double power = -(N.total - N.elastic) * vn, loss = 0;
  double energy = 0.4 * N.elastic * overlap;
  const double l = r_[i] - overlap;
  if constexpr (Friction) {
    Vec3& xi = plate_xi_[i];
    xi[2] = 0;  // the tangent plane of the plate is fixed
    auto slip = [&](const Vec3& v, const Vec3& w) {
      const Vec3 rel = -v;
      return Vec3(rel - rel.dot(n) * n - (l * w).cross(n));
    };
    const Vec3 ft = tangential_step(p, overlap, N.total, increment_dt * slip(v_[i], w_[i]), slip(vi, wi), xi,
                                    plate_st_prev_[i], loss, power, energy);
    force += ft;
    t -= l * n.cross(ft);
  }
  if constexpr (Rolling) {
    const Vec3 rt = hm::rolling_torque(p.rolling_friction, N.total, l, wi, inertia_[i], dt_);
    power -= rt.dot(wi);
    t += rt;
  }
  f -= force;
  dissipated_[i] += loss + 0.5 * (plate_power_prev_[i] + power) * increment_dt;
  plate_power_prev_[i] = power;
  plate_energy_[i] = energy;
  plate_force_[i] = N.total;
}

void Engine::gather_kick(bool kick, double increment_dt) {
  const double h = 0.5 * dt_;
  const auto n = static_cast<std::ptrdiff_t>(x_.size());
  const bool pf = terms_.pw_friction, pr = terms_.pw_rolling, plate = terms_.plate;
  bool bad = false;
#pragma omp parallel for schedule(static) num_threads(setup_.threads) reduction(|| : bad) if (n >= setup_.parallel_min)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (std::uint32_t e = bond_adj_start_[i]; e < bond_adj_start_[i + 1]; ++e) {
      const std::uint32_t b = bond_adj_[e] >> 1;
      if (bond_adj_[e] & 1) {
        f += fb_[b];
        t += mb_[b];
      } else {
        f += fa_[b];
        t += ma_[b];
      }
    }
    double diss = 0;
    for (std::uint32_t e = c_adj_start_[i]; e < c_adj_start_[i + 1]; ++e) {
      const std::uint32_t k = c_adj_[e] >> 1;
      if (c_adj_[e] & 1) {
        f += cf_[k];
        t += ctj_[k];
      } else {
        f -= cf_[k];
        t += cti_[k];
      }
      diss += diss_c_[k];
    }
    dissipated_[i] += 0.5 * diss;
    if (plate && near_plate_[i]) {
      const auto p = static_cast<std::size_t>(i);
      if (pf && pr) plate_contact<true, true>(p, increment_dt, f, t);
      else if (pf) plate_contact<true, false>(p, increment_dt, f, t);
      else if (pr) plate_contact<false, true>(p, increment_dt, f, t);
      else plate_contact<false, false>(p, increment_dt, f, t);
    }
    f += m_[i] * gravity_;
    f_[i] = f;
    t_[i] = t;
    if (kick) {
      v_[i] += h * inv_m_[i] * f;
      w_[i] += h * inv_inertia_[i] * t;
    }
    bad = bad || !(f.allFinite() && t.allFinite() && x_[i].allFinite() && v_[i].allFinite() && w_[i].allFinite());
  }
  nonfinite_ = bad;
}

void Engine::compute_forces(double increment_dt, bool kick) {
  if (terms_.bonds) {
    if (increment_dt > 0) {
      bond_kernel();
      process_breaks();
    }
  }
  const bool f = terms_.pp_friction, r = terms_.pp_rolling;
  if (f && r) contact_kernel<true, true>(increment_dt);
  else if (f) contact_kernel<true, false>(increment_dt);
  else if (r) contact_kernel<false, true>(increment_dt);
  else contact_kernel<false, false>(increment_dt);
  gather_kick(kick, increment_dt);
}

void Engine::check_finite() const {
  if (!nonfinite_) return;
  throw RunError("step " + std::to_string(step_) + " (t = " + format_number("%.4g", time_) +
                 " s): a position, velocity or force is not finite; " + time_step_advice(scene_.numerics.time_step_factor));
}

void Engine::sample(bool check) {
  const std::size_t n = x_.size();
  EnergySample e;
  e.time = time_;
  e.kinetic = deterministic_sum<double>(n, setup_.threads, [&](std::size_t i) {
    return 0.5 * m_[i] * v_[i].squaredNorm() + 0.5 * inertia_[i] * w_[i].squaredNorm();
  });
  e.bond = deterministic_sum<double>(ba_.size(), setup_.threads, [&](std::size_t b) {
    return intact_[b] ? ebpm::strain_energy(stiffness_[b], load_[b]) : 0.0;
  });
  e.contact = deterministic_sum<double>(energy_c_.size(), setup_.threads, [&](std::size_t k) { return energy_c_[k]; }) +
              deterministic_sum<double>(n, setup_.threads, [&](std::size_t i) { return plate_energy_[i]; });
  e.dissipated = dissipated_bank_ + deterministic_sum<double>(n, setup_.threads, [&](std::size_t i) { return dissipated_[i]; });
  if (terms_.gravity)
    e.work = deterministic_sum<double>(n, setup_.threads, [&](std::size_t i) { return m_[i] * gravity_.dot(x_[i] - x0_[i]); });
  e.total = e.kinetic + e.bond + e.contact + e.dissipated - e.work;
  energy_.push_back(e);

  HistorySample hs;
  hs.time = time_;
  hs.broken_tension = broken_[1];
  hs.broken_compression = broken_[2];
  hs.broken_shear = broken_[3];
  hs.contacts = static_cast<std::int64_t>(std::count_if(energy_c_.begin(), energy_c_.end(), [](double u) { return u > 0; }));
  hs.plate_force = deterministic_sum<double>(n, setup_.threads, [&](std::size_t i) { return plate_force_[i]; });
  history_.push_back(hs);

  if (energy_.size() == 1) {
    energy_reference_ = e.kinetic;
    return;
  }
  const double scale = std::max(energy_reference_ + std::abs(e.work), 1e-30);
  const double error = std::abs(e.total - energy_.front().total) / scale;
  max_energy_error_ = std::max(max_energy_error_, error);
  if (check && error > scene_.numerics.energy_tolerance) {
    throw RunError("step " + std::to_string(step_) + " (t = " + format_number("%.4g", time_) + " s): energy balance error " +
                   format_number("%.4g", error) + " exceeds numerics.energy_tolerance " + num(scene_.numerics.energy_tolerance) +
                   " (E_total " + format_number("%.4g", e.total) + " J vs " + format_number("%.4g", energy_.front().total) + " J at t = 0); " +
                   time_step_advice(scene_.numerics.time_step_factor));
  }
}

void Engine::step() {
  kick_drift();
  update_neighbor_lists(false);
  compute_forces(dt_, true);
  ++step_;
  time_ = static_cast<double>(step_) * dt_;
  check_finite();
  const double eps = 1e-9 * dt_;
  if (time_ >= next_sample_ - eps || step_ == steps_planned_) {
    sample(true);
    while (next_sample_ <= time_ + eps) next_sample_ += scene_.numerics.energy_interval;
  }
}

void Engine::run(const ProgressFn& progress, const std::function<void(const SnapshotView&)>& snapshot) {
  const int snaps = setup_.snapshots;
  int next_snap = 0;
  auto snapshot_time = [&](int k) { return snaps <= 1 ? setup_.end_time : setup_.end_time * k / (snaps - 1); };
  auto emit = [&] {
    if (snapshot) snapshot(SnapshotView{time_, step_, x_, v_, w_, r_, bond_pairs_, intact_, mode_, ratio_});
    ++next_snap;
  };
  if (snaps > 1) emit();  // the state at t = 0
  while (step_ < steps_planned_) {
    step();
    while (next_snap < snaps && (time_ >= snapshot_time(next_snap) - 0.5 * dt_ || step_ == steps_planned_)) emit();
    if (progress && step_ % 500 == 0) {
      const std::int64_t total_broken = broken_[1] + broken_[2] + broken_[3];
      progress(static_cast<double>(step_) / static_cast<double>(steps_planned_),
               "t = " + format_number("%.4g", time_) + " s, step " + thousands(step_) + "/" + thousands(steps_planned_) + ", broken " +
                   thousands(total_broken));
    }
  }
}

std::string Engine::explain() const {
  auto line = [](const char* term, bool on, const std::string& why) {
    std::string s = std::string("  ") + term;
    s.resize(36, ' ');
    return s + (on ? "on   " : "off  ") + why + "\n";
  };
  auto key = [](const char* name, double value) { return std::string(name) + " = " + num(value); };
  const Scene& sc = scene_;
  const Vec3& g = sc.impact.gravity;
  std::string out;
  out += line("bonds (EBPM, Eqs 4-13)", terms_.bonds, thousands(static_cast<std::int64_t>(ba_.size())) + " bonds in the assembly");
  out += line("bond strength scatter", terms_.strength_scatter,
              terms_.bonds ? key("bond.strength_cov", sc.bond.strength_cov) : "no bonds");
  out += line("plate (Hertz-Mindlin, z = 0)", terms_.plate, terms_.plate ? "scene plate: an object" : "scene plate: null");
  out += line("particle-particle friction", terms_.pp_friction,
              key("contact.particle_particle.static_friction", sc.particle_particle.static_friction));
  out += line("particle-particle rolling", terms_.pp_rolling,
              key("contact.particle_particle.rolling_friction", sc.particle_particle.rolling_friction));
  out += line("particle-plate friction", terms_.pw_friction,
              terms_.plate ? key("contact.particle_plate.static_friction", sc.particle_plate.static_friction)
                           : "no plate");
  out += line("particle-plate rolling", terms_.pw_rolling,
              terms_.plate ? key("contact.particle_plate.rolling_friction", sc.particle_plate.rolling_friction)
                           : "no plate");
  out += line("gravity", terms_.gravity, "impact.gravity = (" + num(g[0]) + ", " + num(g[1]) + ", " + num(g[2]) + ") m/s^2");
  out += "  Friction and rolling friction have one kernel per combination, chosen once per step, so an off\n"
         "  term costs nothing there; gravity off adds a zero (one multiply-add per particle). Always: intact\n"
         "  bonded pairs are not in the contact list; plate contacts only for particles within the Verlet\n"
         "  skin of z = 0; energies sampled every numerics.energy_interval = " +
         num(sc.numerics.energy_interval) + " s.\n";
  return out;
}

}  // namespace dembreak
