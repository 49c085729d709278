#include "sim/engine.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "physics/tangential.hpp"
#include "sim/adjacency.hpp"
#include "sim/contact_kernel.hpp"
#include "sim/deterministic.hpp"

namespace dembreak {

using ebpm::Dof12;

namespace {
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

/// −n with +0 for the zero components (n's zeros negated would be −0, which the plate's
/// arithmetic never had).
Vec3 towards_wall(const Vec3& normal) { return Vec3(-normal[0] + 0.0, -normal[1] + 0.0, -normal[2] + 0.0); }
}  // namespace

EngineConfig engine_config(const Scene& scene, const RunOptions& run) {
  EngineConfig c;
  const auto& mat = scene.particle;
  c.particle_contact = pair_constants(mat.youngs_modulus, mat.poisson_ratio, mat.youngs_modulus, mat.poisson_ratio,
                                      scene.particle_particle);
  if (scene.plate)
    c.wall_contact = pair_constants(mat.youngs_modulus, mat.poisson_ratio, scene.plate->youngs_modulus,
                                    scene.plate->poisson_ratio, scene.particle_plate);
  c.gravity = scene.impact.gravity;
  c.time_step_factor = scene.numerics.time_step_factor;
  c.energy_interval = scene.numerics.energy_interval;
  c.energy_tolerance = scene.numerics.energy_tolerance;
  c.strength_cov = scene.bond.strength_cov;
  c.run = run;
  return c;
}

Engine::Engine(const EngineConfig& config, const TimeStepBounds& bounds, Particles particles, BondSet bonds,
               std::vector<PlanarWall> walls)
    : run_(config.run), abort_{config.time_step_factor, config.energy_tolerance}, bounds_(bounds),
      energy_interval_(config.energy_interval), walls_(std::move(walls)) {
  const std::size_t n = particles.size(), m = bonds.size();
  if (n == 0) throw InputError("the assembly has no particles");
  terms_.walls = !walls_.empty();
  terms_.gravity = config.gravity.squaredNorm() > 0;
  terms_.bonds = m > 0;
  terms_.pp_friction = config.particle_contact.static_friction > 0;
  terms_.pp_rolling = config.particle_contact.rolling_friction > 0;
  terms_.pw_friction = terms_.walls && config.wall_contact.static_friction > 0;
  terms_.pw_rolling = terms_.walls && config.wall_contact.rolling_friction > 0;
  terms_.strength_scatter = terms_.bonds && config.strength_cov > 0;
  pp_ = config.particle_contact;
  pw_ = config.wall_contact;
  gravity_ = config.gravity;

  // Particles.
  x_ = std::move(particles.position);
  v_ = std::move(particles.velocity);
  w_ = std::move(particles.angular_velocity);
  r_ = std::move(particles.radius);
  m_ = std::move(particles.mass);
  inertia_ = std::move(particles.inertia);
  x0_ = x_;
  r_min_ = *std::min_element(r_.begin(), r_.end());
  r_max_ = *std::max_element(r_.begin(), r_.end());
  inv_m_.resize(n);
  inv_inertia_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    inv_m_[i] = 1 / m_[i];
    inv_inertia_[i] = 1 / inertia_[i];
  }
  f_.assign(n, Vec3::Zero());
  t_.assign(n, Vec3::Zero());
  dissipated_.assign(n, 0.0);
  wall_work_.assign(n, 0.0);
  const std::size_t nw = walls_.size() * n;
  near_wall_.assign(nw, 0);
  wall_ref_.assign(nw, 0.0);
  wall_xi_.assign(nw, Vec3::Zero());
  wall_st_prev_.assign(nw, 0.0);
  wall_power_prev_.assign(nw, 0.0);
  wall_energy_.assign(nw, 0.0);
  wall_normal_force_.assign(nw, 0.0);
  wall_work_power_prev_.assign(nw, 0.0);
  for (const auto& wall : walls_) {
    moving_walls_ = moving_walls_ || wall.moving();
    int axis = -1;
    for (int k = 0; k < 3; ++k)
      if (std::abs(wall.normal[k]) == 1 && wall.normal.squaredNorm() == 1) axis = k;
    wall_axis_.push_back(axis);
  }

  // Bonds.
  bonds_ = make_bond_state(bonds);
  bond_pairs_ = std::move(bonds.pairs);
  bond_radius_ = std::move(bonds.radius);
  bond_length_ = std::move(bonds.length);
  mode_.assign(m, 0);
  break_time_.assign(m, std::numeric_limits<double>::quiet_NaN());
  intact_.assign(m, 1);
  bond_id_.resize(m);
  std::iota(bond_id_.begin(), bond_id_.end(), 0u);
  bond_slot_ = bond_id_;
  live_bonds_ = m;
  bond_force_.assign(n, Vec3::Zero());
  bond_torque_.assign(n, Vec3::Zero());
  bond_ranges_ = static_cast<std::ptrdiff_t>(m) >= run_.parallel_min ? static_cast<std::size_t>(std::max(1, run_.threads)) : 1;
  deferred_.resize(bond_ranges_);
  break_candidates_.resize(bond_ranges_);
  layout_bonds();

  dt_ = config.time_step_factor * bounds_.critical();
  // The half kicks' factors per component (kick_drift, gather_kick): ½Δt · 1/m, the h · inv_m
  // of the per-sphere form, so (h · inv_m) · f bit for bit.
  kick_v_.resize(3 * n);
  kick_w_.resize(3 * n);
  v_pred_.assign(n, Vec3::Zero());
  w_pred_.assign(n, Vec3::Zero());
  for (std::size_t j = 0; j < 3 * n; ++j) {
    kick_v_[j] = 0.5 * dt_ * inv_m_[j / 3];
    kick_w_[j] = 0.5 * dt_ * inv_inertia_[j / 3];
  }
  steps_planned_ = static_cast<std::int64_t>(std::ceil(run_.end_time / dt_ - 1e-9));
  skin_ = run_.neighbor_skin * r_min_;
  rebuild_lists(true, terms_.walls, 0.0);
  force_time_ = 0;
  predict_velocities();
  compute_forces(0.0, false);  // F(0): no increments, only what the initial state holds
  sample(false);
  next_sample_ = energy_interval_;
}

double Engine::wall_distance(std::size_t w, std::size_t i, double t) const {
  const PlanarWall& wall = walls_[w];
  return (x_[i] - wall.point).dot(wall.normal) - wall.travel(t);
}

double Engine::wall_force(std::size_t k) const {
  const std::size_t n = x_.size();
  return deterministic_sum<double>(n, run_.threads, [&](std::size_t i) { return wall_normal_force_[k * n + i]; });
}

std::size_t Engine::sphere_begin(std::size_t k, std::size_t shares) const { return x_.size() * k / shares; }

SnapshotView Engine::snapshot_view() const {
  return SnapshotView{time_, step_, x_, v_, w_, r_, bond_pairs_, intact_, mode_, stress_ratio()};
}

const std::vector<double>& Engine::stress_ratio() const {
  ratio_by_bond_.resize(bond_id_.size());
  for (std::size_t k = 0; k < bond_id_.size(); ++k) ratio_by_bond_[bond_id_[k]] = bonds_.ratio[k];
  return ratio_by_bond_;
}

void Engine::layout_bonds() {
  // Per-particle bond lists in slot order, which is bond order among the live bonds: the fixed
  // summation order of the bond sums.
  const std::size_t n = x_.size(), m = live_bonds_;
  build_adjacency(n, bonds_.a, bonds_.b, bond_adj_start_, bond_adj_, m);
  bond_direct_.assign(m, 0);
  auto range_of = [&](std::size_t b) {  // the range holding slot b
    std::size_t r = 0;
    while (r + 1 < bond_ranges_ && b >= bond_range_begin(r + 1)) ++r;
    return r;
  };
  std::vector<std::size_t> first_range(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (bond_adj_start_[i] < bond_adj_start_[i + 1]) first_range[i] = range_of(bond_adj_[bond_adj_start_[i]] >> 1);
  for (std::size_t b = 0; b < m; ++b) {
    const std::size_t r = range_of(b);
    bond_direct_[b] = static_cast<std::uint8_t>((first_range[bonds_.a[b]] == r ? 1 : 0) | (first_range[bonds_.b[b]] == r ? 2 : 0));
  }
}

void Engine::compact_bonds() {
  std::vector<std::uint32_t> order;  // new slot → old slot: the live ones, then the broken ones
  order.reserve(bonds_.size());
  for (std::uint32_t k = 0; k < bonds_.size(); ++k)
    if (bonds_.alive[k] != 0.0) order.push_back(k);
  live_bonds_ = order.size();
  for (std::uint32_t k = 0; k < bonds_.size(); ++k)
    if (bonds_.alive[k] == 0.0) order.push_back(k);
  reslot(order);
}

void Engine::restore_bond_order() {
  live_bonds_ = bonds_.size();
  reslot(std::vector<std::uint32_t>(bond_slot_));  // slot b ← the slot that held bond b
}

void Engine::reslot(const std::vector<std::uint32_t>& order) {
  permute_bonds(bonds_, order);
  std::vector<std::uint32_t> id(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) id[k] = bond_id_[order[k]];
  bond_id_.swap(id);
  for (std::uint32_t k = 0; k < bond_id_.size(); ++k) bond_slot_[bond_id_[k]] = k;
  dead_in_live_ = 0;
  layout_bonds();
}

void Engine::kick_drift(double t, bool& rebuild_pairs_now, bool& rebuild_walls_now, double& drifted) {
  // The predicted velocities are the half-step ones kicked once more by the same F(t).
  const double dt = dt_;
  double *__restrict x = x_.data()->data(), *__restrict v = v_.data()->data(), *__restrict w = w_.data()->data();
  double *__restrict vp = v_pred_.data()->data(), *__restrict wp = w_pred_.data()->data();
  const double *__restrict f = f_.data()->data(), *__restrict tq = t_.data()->data();
  const double *__restrict kv = kick_v_.data(), *__restrict kw = kick_w_.data();
  const std::size_t n = x_.size();
  // The displacement check: pair distances are translation invariant, so each sphere's
  // displacement is measured against the body's mean displacement, and the list is not rebuilt
  // just because the body flies. A wall's list is rebuilt when a sphere has come more than half
  // the skin closer to it.
  double max_dev2 = 0, max_approach = 0;
  mean_chunks_.resize(reduction_chunks(n));
#pragma omp parallel num_threads(run_.threads) reduction(max : max_dev2, max_approach) if (static_cast<std::ptrdiff_t>(n) >= run_.parallel_min)
  {
    const auto shares = static_cast<std::size_t>(omp_get_num_threads()), me = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t first = sphere_begin(me, shares), last = sphere_begin(me + 1, shares);
    // Each thread its spheres (sphere_begin), whose 3 components each run in SIMD lanes.
    const auto lo = static_cast<std::ptrdiff_t>(3 * first), hi = static_cast<std::ptrdiff_t>(3 * last);
#pragma omp simd
    for (std::ptrdiff_t j = lo; j < hi; ++j) {
      v[j] += kv[j] * f[j];
      w[j] += kw[j] * tq[j];
      x[j] += dt * v[j];
      vp[j] = v[j] + kv[j] * f[j];
      wp[j] = w[j] + kw[j] * tq[j];
    }
#pragma omp barrier
#pragma omp master
    drifted = omp_get_wtime();
    const Vec3 mean = team_deterministic_sum<Vec3>(n, [&](std::size_t i) -> Vec3 { return x_[i]; }, mean_chunks_.data(), Vec3::Zero()) /
                      static_cast<double>(n);
    const Vec3 drift = mean - mean_ref_;
    for (std::size_t i = first; i < last; ++i) max_dev2 = std::max(max_dev2, (x_[i] - x_ref_[i] - drift).squaredNorm());
    for (std::size_t wl = 0; wl < walls_.size(); ++wl)
      for (std::size_t i = first; i < last; ++i) max_approach = std::max(max_approach, wall_ref_[wl * n + i] - wall_distance(wl, i, t));
  }
  rebuild_pairs_now = max_dev2 > 0.25 * skin_ * skin_;
  rebuild_walls_now = max_approach > 0.5 * skin_;
}

void Engine::predict_velocities() {
  double *__restrict vp = v_pred_.data()->data(), *__restrict wp = w_pred_.data()->data();
  const double *__restrict v = v_.data()->data(), *__restrict w = w_.data()->data();
  const double *__restrict f = f_.data()->data(), *__restrict t = t_.data()->data();
  const double *__restrict kv = kick_v_.data(), *__restrict kw = kick_w_.data();
  for (std::size_t j = 0; j < 3 * x_.size(); ++j) {
    vp[j] = v[j] + kv[j] * f[j];
    wp[j] = w[j] + kw[j] * t[j];
  }
}

void Engine::rebuild_lists(bool pairs, bool walls, double t) {
  if (pairs) {
    const std::size_t n = x_.size();
    rebuild_pairs();
    x_ref_ = x_;
    mean_ref_ = deterministic_sum<Vec3>(n, run_.threads, [&](std::size_t i) -> Vec3 { return x_[i]; }, Vec3::Zero()) /
                static_cast<double>(n);
    ++rebuilds_;
  }
  if (walls) rebuild_wall_lists(t);
}

void Engine::rebuild_pairs() {
  const std::size_t n = x_.size();
  // Old pairs (sorted by key) with their history, to carry ξ_t over to the new list.
  std::vector<std::uint32_t> order(ci_.size());
  std::iota(order.begin(), order.end(), 0u);
  auto key = [&](std::uint32_t c) { return (static_cast<std::uint64_t>(ci_[c]) << 32) | cj_[c]; };
  // The list is in key order from its last rebuild except for the pairs of bonds broken since.
  const auto by_key = [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); };
  if (!std::is_sorted(order.begin(), order.end(), by_key)) std::sort(order.begin(), order.end(), by_key);

  // The new pairs, i ascending and j ascending within i: found in one contiguous range of i per
  // thread and joined in range order, so the list is the same for any thread count.
  cells_.build(x_, 2 * r_max_ + skin_);
  const std::size_t ranges = static_cast<std::ptrdiff_t>(n) >= run_.parallel_min ? static_cast<std::size_t>(std::max(1, run_.threads)) : 1;
  std::vector<std::vector<std::uint32_t>> range_i(ranges), range_j(ranges);
#pragma omp parallel for schedule(static, 1) num_threads(static_cast<int>(ranges)) if (ranges > 1)
  for (std::ptrdiff_t r = 0; r < static_cast<std::ptrdiff_t>(ranges); ++r) {
    const auto k = static_cast<std::size_t>(r);
    std::vector<std::uint32_t>& ni = range_i[k];
    std::vector<std::uint32_t>& nj = range_j[k];
    ni.reserve((ci_.size() + n) / ranges + 16);
    nj.reserve((ci_.size() + n) / ranges + 16);
    std::vector<std::uint32_t> near;
    // i's intact bond partners, marked while i is searched: intact bonded pairs interact only
    // through the bond (docs/physics.md "Contacts").
    std::vector<std::uint8_t> partner(n, 0);
    for (auto i = static_cast<std::uint32_t>(n * k / ranges); i < n * (k + 1) / ranges; ++i) {
      const std::uint32_t e0 = bond_adj_start_[i], e1 = bond_adj_start_[i + 1];
      for (std::uint32_t e = e0; e < e1; ++e) {
        const std::uint32_t b = bond_adj_[e] >> 1;
        if (bonds_.intact[b]) partner[bonds_.a[b] ^ bonds_.b[b] ^ i] = 1;
      }
      near.clear();
      cells_.candidates_above(x_, i, near);
      // The pairs within reach that no intact bond joins, then in ascending j (the list's order).
      std::size_t kept = 0;
      for (const std::uint32_t j : near) {
        const double cut = r_[i] + r_[j] + skin_;
        if ((x_[j] - x_[i]).squaredNorm() <= cut * cut && !partner[j]) near[kept++] = j;
      }
      std::sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(kept));
      for (std::size_t q = 0; q < kept; ++q) {
        ni.push_back(i);
        nj.push_back(near[q]);
      }
      for (std::uint32_t e = e0; e < e1; ++e) {
        const std::uint32_t b = bond_adj_[e] >> 1;
        partner[bonds_.a[b] ^ bonds_.b[b] ^ i] = 0;
      }
    }
  }
  std::vector<std::uint32_t> ni = std::move(range_i[0]), nj = std::move(range_j[0]);
  for (std::size_t k = 1; k < ranges; ++k) {
    ni.insert(ni.end(), range_i[k].begin(), range_i[k].end());
    nj.insert(nj.end(), range_j[k].begin(), range_j[k].end());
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

void Engine::size_contact_results(std::size_t keep) {
  // The per-contact results of the first `keep` contacts stay, the others are zero.
  const std::size_t c = ci_.size();
  auto fit = [&](auto& column, auto zero) {
    column.resize(std::min(keep, column.size()));
    column.resize(c, zero);
  };
  fit(energy_c_, 0.0);
  fit(diss_c_, 0.0);
  fit(cf_, Vec3::Zero());
  fit(cti_, Vec3::Zero());
  fit(ctj_, Vec3::Zero());
  if (terms_.pp_rolling) {
    fit(crolli_, 0.0);
    fit(crollj_, 0.0);
  }
}

void Engine::append_contacts(std::size_t old_count) {
  size_contact_results(old_count);
  append_adjacency(x_.size(), ci_, cj_, old_count, c_adj_start_, c_adj_);
}

void Engine::rebuild_contact_adjacency() {
  size_contact_results(0);
  build_adjacency(x_.size(), ci_, cj_, c_adj_start_, c_adj_);
}

void Engine::rebuild_wall_lists(double t) {
  const std::size_t n = x_.size();
  for (std::size_t wl = 0; wl < walls_.size(); ++wl)
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t s = wl * n + i;
      const double d = wall_distance(wl, i, t);
      const bool near = d - r_[i] < skin_;
      if (!near && near_wall_[s]) {  // leaving the list: the contact has ended
        dissipated_[i] += 0.5 * wall_st_prev_[s] * wall_xi_[s].squaredNorm();
        wall_xi_[s].setZero();
        wall_st_prev_[s] = 0;
        wall_power_prev_[s] = 0;
        wall_energy_[s] = 0;
        wall_normal_force_[s] = 0;
        wall_work_[i] += 0.5 * wall_work_power_prev_[s] * dt_;
        wall_work_power_prev_[s] = 0;
      }
      near_wall_[s] = near;
      wall_ref_[s] = d;
    }
}

void Engine::bond_kernel() {
  // One contiguous range of bonds per thread, each advanced lane-parallel and adding its end
  // loads to the particle sums; then the deferred ends, range by range (see bond_direct_).
  const auto ranges = static_cast<std::ptrdiff_t>(bond_ranges_);
#pragma omp parallel for schedule(static, 1) num_threads(static_cast<int>(bond_ranges_)) if (ranges > 1)
  for (std::ptrdiff_t r = 0; r < ranges; ++r) {
    const auto k = static_cast<std::size_t>(r);
    deferred_[k].clear();
    break_candidates_[k].clear();
    BondLoadSums out;
    out.force = bond_force_.data()->data();
    out.torque = bond_torque_.data()->data();
    out.direct = bond_direct_.data();
    out.deferred = &deferred_[k];
    out.candidates = &break_candidates_[k];
    advance_bonds(bonds_, bond_range_begin(k), bond_range_begin(k + 1), x_, v_, w_, dt_, out);
  }
  for (std::size_t r = 1; r < bond_ranges_; ++r)
    for (const DeferredLoad& d : deferred_[r]) {
      bond_force_[d.particle] += Vec3(d.f[0], d.f[1], d.f[2]);
      bond_torque_[d.particle] += Vec3(d.t[0], d.t[1], d.t[2]);
    }
}

void Engine::resum_bond_loads(std::uint32_t p) {
  Vec3 f = Vec3::Zero(), t = Vec3::Zero();
  for (std::uint32_t e = bond_adj_start_[p]; e < bond_adj_start_[p + 1]; ++e) {
    const std::uint32_t b = bond_adj_[e] >> 1;
    if (bonds_.alive[b] == 0.0) continue;  // no load (adds +0: no change, see advance_bonds)
    const ebpm::EndLoads L = bond_end_loads(bonds_, b);
    const bool beta = bond_adj_[e] & 1;  // β's force is −F_α exactly, and x + (−a) = x − a
    f += beta ? L.force_b : L.force_a;
    t += beta ? L.moment_b : L.moment_a;
  }
  bond_force_[p] = f;
  bond_torque_[p] = t;
}

void Engine::process_breaks() {
  // Serial, in bond order: the bonds the lanes left to the scalar path, then the breaks; the
  // contact list, the counts and the energy bank stay deterministic.
  const double t_new = time_ + dt_;
  const std::size_t contacts_before = ci_.size();
  bool any = false;
  std::vector<std::uint32_t> resum;  // the ends of the bonds that went the scalar way
  // The kernel's candidates, in bond order: live bonds with ratio ≥ 1; the lanes give a bond
  // they left to the scalar path ratio +inf, so the one test finds both kinds.
  for (const auto& candidates : break_candidates_)
    for (const std::uint32_t b : candidates) {
      if (!(std::abs(bonds_.spin[b]) < kLaneSpinLimit)) {
        advance_bond_scalar(bonds_, b, x_, v_, w_, dt_);
        ++scalar_bond_steps_;
        resum.push_back(bonds_.a[b]);
        resum.push_back(bonds_.b[b]);
        if (!(bonds_.ratio[b] >= 1)) continue;
      }
      const FailureMode mode = ebpm::failure(ebpm::stresses(bonds_.stiffness[b], bonds_.load(b), bonds_.tension_bending),
                                                bonds_.strength(b));
      bonds_.set_broken(b);
      any = true;
      const std::uint32_t id = bond_id_[b];
      intact_[id] = 0;
      ++dead_in_live_;
      mode_[id] = static_cast<std::int8_t>(mode);
      ++broken_[static_cast<int>(mode)];
      break_time_[id] = t_new;
      const std::uint32_t i = bonds_.a[b], j = bonds_.b[b];
      // The energy the bond held when its load was last applied (mid-step: velocity Verlet applies
      // F(t) for the first half-kick and, the bond being broken, no F(t+Δt) for the second):
      // U(t) + ½ F(t)·Δu = U(t+Δt) − ½ F(t+Δt)·Δu. Booking U(t+Δt) instead leaves a first-order
      // energy error at every break. It is lost; the contact the pair starts with (ξ_t = 0) keeps
      // the elastic energy of its overlap (docs/physics.md "Energy bookkeeping").
      const double break_energy = ebpm::strain_energy(bonds_.stiffness[b], bonds_.load(b)) - 0.5 * bonds_.half_work[b];
      double contact_energy = 0;
      const double overlap = r_[i] + r_[j] - (x_[j] - x_[i]).norm();
      hm::Pair p = pp_;
      p.R_star = r_[i] * r_[j] / (r_[i] + r_[j]);
      if (overlap > 0) contact_energy = hm::normal_energy(p, overlap);
      dissipated_bank_ += break_energy - contact_energy;
      bonds_.set_load(b, Dof12{});
      ci_.push_back(std::min(i, j));
      cj_.push_back(std::max(i, j));
      xi_.push_back(Vec3::Zero());
      power_prev_.push_back(0.0);
      st_prev_.push_back(overlap > 0 ? hm::tangential_stiffness(p, overlap) : 0.0);
    }
  // A bond on the scalar path added nothing in the kernel: its particles' sums are made again in
  // bond order with its new loads.
  for (const std::uint32_t p : resum) resum_bond_loads(p);
  if (any) append_contacts(contacts_before);
}

template <bool Friction, bool Rolling>
void Engine::contact_kernel(double increment_dt, std::size_t me, std::size_t shares) {
  const std::size_t c = ci_.size();
  ContactInput in;
  in.x = components(x_);
  in.v = components(v_);
  in.w = components(w_);
  // Predicted v(t+Δt), ω(t+Δt) for damping (v_pred_, w_pred_); v_, w_ hold the half-step values.
  in.v_pred = components(v_pred_);
  in.w_pred = components(w_pred_);
  in.radius = r_.data();
  in.mass = m_.data();
  in.inertia = inertia_.data();
  in.i = ci_.data();
  in.j = cj_.data();
  in.pair = pp_;
  in.dt = dt_;
  in.increment_dt = increment_dt;
  ContactState s;
  s.xi = components(xi_);
  s.st_prev = st_prev_.data();
  s.power_prev = power_prev_.data();
  s.energy = energy_c_.data();
  s.dissipated = diss_c_.data();
  s.force = components(cf_);
  s.torque_i = components(cti_);
  s.torque_j = components(ctj_);
  s.roll_i = crolli_.data();  // its work is booked per particle in gather_kick
  s.roll_j = crollj_.data();
  // One contiguous range of pairs per thread (a short list on the first thread alone); each pair's
  // results are its own, so any split gives the same bits.
  if (static_cast<std::ptrdiff_t>(c) < run_.parallel_min) {
    if (me == 0) advance_contacts<Friction, Rolling>(in, s, 0, c);
  } else {
    advance_contacts<Friction, Rolling>(in, s, c * me / shares, c * (me + 1) / shares);
  }
}

template <bool Friction, bool Rolling>
void Engine::wall_contact(std::size_t w, std::size_t i, double increment_dt, Vec3& f, Vec3& t, double& roll) {
  // The wall is the second body: n̂ = −normal from the sphere to the wall, R* = r, m* = m.
  const PlanarWall& wall = walls_[w];
  const std::size_t s = w * x_.size() + i;
  const double overlap = r_[i] - wall_distance(w, i, force_time_);
  if (overlap <= 0) {  // apart: the spring energy left (e.g. held by damping alone) is lost
    dissipated_[i] += 0.5 * wall_st_prev_[s] * wall_xi_[s].squaredNorm();
    wall_xi_[s].setZero();
    wall_st_prev_[s] = wall_power_prev_[s] = wall_energy_[s] = wall_normal_force_[s] = 0;
    if (wall_work_power_prev_[s] != 0) {
      wall_work_[i] += 0.5 * wall_work_power_prev_[s] * increment_dt;
      wall_work_power_prev_[s] = 0;
    }
    return;
  }
  const double h = 0.5 * dt_;
  hm::Pair p = pw_;
  p.R_star = r_[i];
  p.m_star = m_[i];
  const Vec3 n = towards_wall(wall.normal);
  const Vec3 &vi = v_pred_[i], &wi = w_pred_[i];
  // The wall's velocity at mid-step (for the slip increment) and at the end (with the predicted
  // sphere velocity); zero for a fixed wall.
  const bool moving = wall.moving();
  const Vec3 u_mid = wall.speed_at(force_time_ - h) * wall.normal, u_end = wall.speed_at(force_time_) * wall.normal;
  auto relative = [&](const Vec3& u, const Vec3& v) { return moving ? Vec3(u - v) : Vec3(-v); };
  const double vn = relative(u_end, vi).dot(n);
  const hm::Normal N = hm::normal_force(p, overlap, vn);
  Vec3 force = N.total * n;  // on the wall
  hm::StepEnergy e;
  e.power = -(N.total - N.elastic) * vn;
  e.energy = 0.4 * N.elastic * overlap;
  const double l = r_[i] - overlap;
  if constexpr (Friction) {
    Vec3& xi = wall_xi_[s];
    // The wall's tangent plane does not turn: drop any normal component (exactly, for a wall
    // normal to a coordinate axis).
    if (wall_axis_[w] >= 0) xi[wall_axis_[w]] = 0;
    else xi -= xi.dot(n) * n;
    auto slip = [&](const Vec3& u, const Vec3& v, const Vec3& om) {
      const Vec3 rel = relative(u, v);
      return Vec3(rel - rel.dot(n) * n - (l * om).cross(n));
    };
    const Vec3 ft = hm::tangential_step(p, overlap, N.total, increment_dt * slip(u_mid, v_[i], w_[i]),
                                        slip(u_end, vi, wi), xi, wall_st_prev_[s], e);
    force += ft;
    t -= l * n.cross(ft);
  }
  if constexpr (Rolling) {
    const double c = hm::rolling_coefficient(p.rolling_friction, N.total, l, wi, inertia_[i], dt_);
    t += hm::rolling_torque_of(c, wi);
    roll += c;
  }
  f -= force;
  dissipated_[i] += e.loss + 0.5 * (wall_power_prev_[s] + e.power) * increment_dt;
  wall_power_prev_[s] = e.power;
  wall_energy_[s] = e.energy;
  wall_normal_force_[s] = N.total;
  if (moving) {  // the wall's work on the sphere, trapezoidal: ∫ (−F_on_wall) · u dt
    const double power = -force.dot(u_end);
    wall_work_[i] += 0.5 * (wall_work_power_prev_[s] + power) * increment_dt;
    wall_work_power_prev_[s] = power;
  }
}

bool Engine::gather_kick(bool kick, double increment_dt, std::size_t me, std::size_t threads) {
  const double h = 0.5 * dt_;
  const bool pf = terms_.pw_friction, pr = terms_.pw_rolling, pp_rolling = terms_.pp_rolling, gravity = terms_.gravity;
  const std::size_t walls = walls_.size(), np = x_.size();
  // The thread's one contiguous range of spheres for two loops: the per-sphere sums, then the kick
  // and the finiteness check over the same spheres' 3 components each, which run in SIMD lanes.
  // The second loop reads only what the first wrote: no barrier.
  const auto first = static_cast<std::ptrdiff_t>(sphere_begin(me, threads)), last = static_cast<std::ptrdiff_t>(sphere_begin(me + 1, threads));
  for (std::ptrdiff_t i = first; i < last; ++i) {
    // The bonds first (their sum in bond order, made by the bond kernel), cleared for the next step.
    Vec3 f = bond_force_[i], t = bond_torque_[i];
    bond_force_[i].setZero();
    bond_torque_[i].setZero();
    double diss = 0;
    double roll = 0;  // Σ c of the rolling torques on i, each −c ω_pred
    for (std::uint32_t e = c_adj_start_[i]; e < c_adj_start_[i + 1]; ++e) {
      const std::uint32_t k = c_adj_[e] >> 1;
      if (c_adj_[e] & 1) {
        f += cf_[k];
        t += ctj_[k];
        if (pp_rolling) roll += crollj_[k];
      } else {
        f -= cf_[k];
        t += cti_[k];
        if (pp_rolling) roll += crolli_[k];
      }
      diss += diss_c_[k];
    }
    dissipated_[i] += 0.5 * diss;
    const auto p = static_cast<std::size_t>(i);
    for (std::size_t wl = 0; wl < walls; ++wl) {
      if (!near_wall_[wl * np + p]) continue;
      if (pf && pr) wall_contact<true, true>(wl, p, increment_dt, f, t, roll);
      else if (pf) wall_contact<true, false>(wl, p, increment_dt, f, t, roll);
      else if (pr) wall_contact<false, true>(wl, p, increment_dt, f, t, roll);
      else wall_contact<false, false>(wl, p, increment_dt, f, t, roll);
    }
    // Without gravity m g = +0, which would change no sum (one that starts at +0 is never −0).
    if (gravity) f += m_[i] * gravity_;
    // The ω every rolling torque on i was computed with (predicted from the previous torque);
    // only for a sphere with rolling contacts (most of a bonded body's have none).
    const bool rolls = roll != 0;  // only a sphere with rolling contacts has a nonzero Σ c
    const Vec3 w_pred = rolls ? w_pred_[i] : Vec3::Zero();
    f_[i] = f;
    t_[i] = t;
    if (rolls) {
      // The rolling torques' work, exactly as velocity Verlet applies them: a half kick by the
      // total torque T takes ω to ω + (h/I)T, and a torque τ in it does h τ·(ω_before + ω_after)/2.
      // Booked here for both half kicks that use T(t+Δt): this step's (when kick) and the next
      // step's first. (A trapezoid in −τ·ω with ω predicted from the previous step's T was off by
      // h²τ·ΔT/I per step; at a platen, where τ flips with ω every step, that is first order: 16 %
      // of the platen work by strain 0.015 at ξ 0.1, docs/physics.md "Energy bookkeeping".)
      const Vec3 torque = -roll * w_pred;
      // ω after this step's half kick (the second loop's kick, bit for bit), and after the next's.
      const Vec3 w_kicked = kick ? Vec3(w_[i] + h * inv_inertia_[i] * t) : w_[i];
      const Vec3 w_next = w_kicked + h * inv_inertia_[i] * t;
      double work = 0.5 * h * torque.dot(w_kicked + w_next);
      if (kick) work += 0.5 * h * torque.dot(w_[i] + w_kicked);
      dissipated_[i] -= work;
    }
  }
  // The second half kick, v ← v + (½Δt/m) F (kick_drift's factors), and the non-finite state:
  // 0·s is NaN exactly when s is ±inf or NaN, and s = ((f + t) + (x + v)) + ω is when one of
  // them is (or, harmlessly, when finite ones sum past 1.8e308; sums that vectorise, where
  // allFinite branches per component).
  const std::ptrdiff_t lo = 3 * first, hi = 3 * last;
  double *__restrict v = v_.data()->data(), *__restrict w = w_.data()->data();
  const double *__restrict x = x_.data()->data(), *__restrict f = f_.data()->data(), *__restrict t = t_.data()->data();
  const double *__restrict kv = kick_v_.data(), *__restrict kw = kick_w_.data();
  double zero = 0;
  if (kick) {
#pragma omp simd reduction(+ : zero)
    for (std::ptrdiff_t j = lo; j < hi; ++j) {
      v[j] += kv[j] * f[j];
      w[j] += kw[j] * t[j];
      zero += 0.0 * (((f[j] + t[j]) + (x[j] + v[j])) + w[j]);
    }
  } else {
#pragma omp simd reduction(+ : zero)
    for (std::ptrdiff_t j = lo; j < hi; ++j) zero += 0.0 * (((f[j] + t[j]) + (x[j] + v[j])) + w[j]);
  }
  return !(zero == 0.0);
}

void Engine::compute_forces(double increment_dt, bool kick) {
  double clock = omp_get_wtime();
  auto lap = [&clock](double& part) {  // adds the time since the last lap to `part`
    const double now = omp_get_wtime();
    part += now - clock;
    clock = now;
  };
  if (terms_.bonds && increment_dt > 0) {
    bond_kernel();
    lap(times_.bonds);
    process_breaks();
    // A broken bond costs the kernel as much as a live one: once the broken ones are 1/16 of its
    // range, they are moved out of it (at most ~16 ln(1/(1 − D_r)) times in a run).
    if (run_.compact_bonds && dead_in_live_ > 0 && 16 * dead_in_live_ >= live_bonds_) compact_bonds();
    lap(times_.breaks);
  }
  // The contacts and the gather in one parallel region: a barrier between them (a sphere's sums
  // read the results of contacts that other threads computed) instead of a second fork and join.
  const bool f = terms_.pp_friction, r = terms_.pp_rolling;
  bool bad = false;
#pragma omp parallel num_threads(run_.threads) reduction(|| : bad) if (static_cast<std::ptrdiff_t>(x_.size()) >= run_.parallel_min)
  {
    const auto shares = static_cast<std::size_t>(omp_get_num_threads()), me = static_cast<std::size_t>(omp_get_thread_num());
    if (f && r) contact_kernel<true, true>(increment_dt, me, shares);
    else if (f) contact_kernel<true, false>(increment_dt, me, shares);
    else if (r) contact_kernel<false, true>(increment_dt, me, shares);
    else contact_kernel<false, false>(increment_dt, me, shares);
#pragma omp barrier
#pragma omp master
    lap(times_.contacts);
    bad = gather_kick(kick, increment_dt, me, shares);
  }
  nonfinite_ = bad;
  lap(times_.gather);
}

void Engine::sample(bool check) {
  const std::size_t n = x_.size();
  const int th = run_.threads;
  EnergySample e;
  e.time = time_;
  e.kinetic = deterministic_sum<double>(n, th, [&](std::size_t i) {
    return 0.5 * m_[i] * v_[i].squaredNorm() + 0.5 * inertia_[i] * w_[i].squaredNorm();
  });
  e.bond = deterministic_sum<double>(bonds_.size(), th, [&](std::size_t id) {  // in bond order
    const std::size_t b = bond_slot_[id];
    return bonds_.intact[b] ? ebpm::strain_energy(bonds_.stiffness[b], bonds_.load(b)) : 0.0;
  });
  e.contact = deterministic_sum<double>(energy_c_.size(), th, [&](std::size_t k) { return energy_c_[k]; }) +
              deterministic_sum<double>(wall_energy_.size(), th, [&](std::size_t s) { return wall_energy_[s]; });
  e.dissipated = dissipated_bank_ + deterministic_sum<double>(n, th, [&](std::size_t i) { return dissipated_[i]; });
  if (terms_.gravity)
    e.work = deterministic_sum<double>(n, th, [&](std::size_t i) { return m_[i] * gravity_.dot(x_[i] - x0_[i]); });
  if (moving_walls_) e.work += deterministic_sum<double>(n, th, [&](std::size_t i) { return wall_work_[i]; });
  const double error = ledger_.record(e);

  HistorySample hs;
  hs.time = time_;
  hs.broken_tension = broken_[static_cast<int>(FailureMode::tension)];
  hs.broken_compression = broken_[static_cast<int>(FailureMode::compression)];
  hs.broken_shear = broken_[static_cast<int>(FailureMode::shear)];
  hs.contacts = static_cast<std::int64_t>(std::count_if(energy_c_.begin(), energy_c_.end(), [](double u) { return u > 0; }));
  hs.plate_force = walls_.empty() ? 0.0 : wall_force(0);
  history_.push_back(hs);

  if (check) abort_.check_energy(step_, error, ledger_.samples().back(), ledger_.first());
}

void Engine::step() {
  // A non-finite state is caught at the end of the step that made it; this catches one the run
  // started from (the set-up's forces), before the drift moves it into the cell list.
  if (nonfinite_) abort_.non_finite(step_, time_);
  const double start = omp_get_wtime();
  bool rebuild_pairs_now = false, rebuild_walls_now = false;
  double drifted = start;
  kick_drift(time_ + dt_, rebuild_pairs_now, rebuild_walls_now, drifted);
  times_.kick_drift += drifted - start;
  rebuild_lists(rebuild_pairs_now, rebuild_walls_now, time_ + dt_);
  times_.neighbor += omp_get_wtime() - drifted;
  force_time_ = static_cast<double>(step_ + 1) * dt_;
  compute_forces(dt_, true);
  ++step_;
  time_ = static_cast<double>(step_) * dt_;
  if (nonfinite_) abort_.non_finite(step_, time_);
  const double eps = 1e-9 * dt_;
  if (time_ >= next_sample_ - eps || step_ == steps_planned_) {
    const double before = omp_get_wtime();
    sample(true);
    times_.sample += omp_get_wtime() - before;
    while (next_sample_ <= time_ + eps) next_sample_ += energy_interval_;
  }
}

std::string step_times_table(const StepTimes& t, std::int64_t steps) {
  const std::pair<const char*, double> parts[] = {
      {"kick + drift", t.kick_drift}, {"neighbour lists", t.neighbor}, {"bond kernel", t.bonds},
      {"bond breaks", t.breaks},      {"contacts", t.contacts},        {"gather + kick", t.gather},
      {"energy samples", t.sample}};
  const double total = t.total(), per = steps > 0 ? 1e6 / static_cast<double>(steps) : 0.0;
  std::string text = "part              wall s      %   us/step\n";
  char line[128];
  for (const auto& [name, seconds] : parts) {
    std::snprintf(line, sizeof line, "%-15s %8.3f %6.1f %9.1f\n", name, seconds,
                  total > 0 ? 100 * seconds / total : 0.0, seconds * per);
    text += line;
  }
  std::snprintf(line, sizeof line, "%-15s %8.3f %6.1f %9.1f\n", "stepping", total, 100.0, total * per);
  return text + line;
}

void Engine::run(const ProgressFn& progress, const std::function<void(const SnapshotView&)>& snapshot) {
  run_until(progress, snapshot, {});
}

void Engine::run_until(const ProgressFn& progress, const std::function<void(const SnapshotView&)>& snapshot,
                       const std::function<bool()>& stop) {
  const int snaps = run_.snapshots;
  auto snapshot_time = [&](int k) { return snaps <= 1 ? run_.end_time : run_.end_time * k / (snaps - 1); };
  auto emit = [&] {
    if (snapshot) snapshot(snapshot_view());
    ++next_snapshot_;
  };
  if (snaps > 1 && step_ == 0 && next_snapshot_ == 0) emit();  // the state at t = 0
  while (step_ < steps_planned_) {
    step();
    while (next_snapshot_ < snaps && (time_ >= snapshot_time(next_snapshot_) - 0.5 * dt_ || step_ == steps_planned_))
      emit();
    if (progress && step_ % 500 == 0) {
      const std::int64_t total_broken = broken_[1] + broken_[2] + broken_[3];
      progress(static_cast<double>(step_) / static_cast<double>(steps_planned_),
               "t = " + format_number("%.4g", time_) + " s, step " + thousands(step_) + "/" + thousands(steps_planned_) + ", broken " +
                   thousands(total_broken));
    }
    if (stop && step_ < steps_planned_ && stop()) return;
  }
}

}  // namespace dembreak
