#include "pack/soft_spheres.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/cell_grid.hpp"
#include "pack/pack.hpp"

namespace dembreak {

SoftSpheres::SoftSpheres(Vec3Array x, std::vector<double> r, const Container& container)
    : x_(std::move(x)), v_(x_.size(), Vec3::Zero()), f_(x_.size(), Vec3::Zero()), r_(std::move(r)),
      container_(&container), half_width_(container.half_width()) {
  for (double ri : r_) r_max_ = std::max(r_max_, ri);
  skin_ = 0.5 * r_max_;
  id_.resize(r_.size());
  for (std::size_t i = 0; i < id_.size(); ++i) id_[i] = static_cast<std::int32_t>(i);
}

void SoftSpheres::set_scale(double s) { s_ = s; }

void SoftSpheres::build_neighbours() {
  // Keep the spheres in Morton order so that neighbours are close in memory.
  const auto order = morton_order(x_, half_width_);
  auto permute = [&](auto& a) {
    auto old = a;
    for (std::size_t k = 0; k < order.size(); ++k) a[k] = old[order[k]];
  };
  permute(x_);
  permute(v_);
  permute(f_);
  permute(r_);
  permute(id_);
  pair_i_.clear();
  pair_j_.clear();
  const double reach_max = 2 * s_ * r_max_ + skin_;
  for_each_pair_within(
      x_, half_width_, reach_max, [&](std::size_t i, std::size_t j) { return s_ * (r_[i] + r_[j]) + skin_; },
      [&](std::size_t i, std::size_t j, double) {
        pair_i_.push_back(static_cast<std::int32_t>(i));
        pair_j_.push_back(static_cast<std::int32_t>(j));
      });
  x_built_ = x_;
  s_built_ = s_;
  ++rebuilds_;
}

void SoftSpheres::ensure_neighbours() {
  if (s_built_ < 0) return build_neighbours();
  // A pair not in the list was farther than s_b(ri + rj) + skin; it can overlap only if the two
  // moved towards each other by more than skin − 2 (s − s_b) r_max in total.
  double max_move2 = 0;
  for (std::size_t i = 0; i < x_.size(); ++i) max_move2 = std::max(max_move2, (x_[i] - x_built_[i]).squaredNorm());
  const double margin = skin_ - 2 * std::max(0.0, s_ - s_built_) * r_max_;
  if (2 * std::sqrt(max_move2) >= margin) build_neighbours();
}

double SoftSpheres::forces() {
  ensure_neighbours();
  std::fill(f_.begin(), f_.end(), Vec3::Zero());
  double worst = 0;
  for (std::size_t k = 0; k < pair_i_.size(); ++k) {
    const auto i = static_cast<std::size_t>(pair_i_[k]);
    const auto j = static_cast<std::size_t>(pair_j_[k]);
    const Vec3 d = x_[j] - x_[i];
    const double sigma = s_ * (r_[i] + r_[j]);
    const double d2 = d.squaredNorm();
    if (d2 >= sigma * sigma) continue;
    const double dist = std::sqrt(d2);
    const double overlap = sigma - dist;
    worst = std::max(worst, overlap);
    const Vec3 push = dist > 0 ? Vec3(d * (overlap / dist)) : Vec3(overlap, 0, 0);
    f_[i] -= push;
    f_[j] += push;
  }
  for (std::size_t i = 0; i < x_.size(); ++i) {
    const double out = container_->wall_push(x_[i], s_ * r_[i], f_[i]);
    if (out > 0) worst = std::max(worst, out);
  }
  max_overlap_ = worst;
  return worst;
}

double SoftSpheres::relax(std::int64_t max_steps, double goal) {
  // FIRE parameters of Bitzek et al. (2006), with the FIRE 2.0 half-step back-off on uphill moves
  // (Guénolé et al. 2020, Comput. Mater. Sci. 175, 109584).
  constexpr double dt_start = 0.1, dt_max = 0.5, f_inc = 1.1, f_dec = 0.5, alpha_start = 0.1, f_alpha = 0.99;
  constexpr int n_min = 5;
  double dt = dt_start, alpha = alpha_start;
  int positive = 0;
  std::fill(v_.begin(), v_.end(), Vec3::Zero());
  double worst = forces();
  for (std::int64_t step = 0; step < max_steps && worst > goal; ++step) {
    double power = 0, v2 = 0, f2 = 0;
    for (std::size_t i = 0; i < x_.size(); ++i) {
      power += f_[i].dot(v_[i]);
      v2 += v_[i].squaredNorm();
      f2 += f_[i].squaredNorm();
    }
    if (power > 0) {
      const double mix = f2 > 0 ? alpha * std::sqrt(v2 / f2) : 0;
      for (std::size_t i = 0; i < x_.size(); ++i) v_[i] = (1 - alpha) * v_[i] + mix * f_[i];
      if (++positive > n_min) {
        dt = std::min(dt * f_inc, dt_max);
        alpha *= f_alpha;
      }
    } else {
      for (std::size_t i = 0; i < x_.size(); ++i) {
        x_[i] -= 0.5 * dt * v_[i];
        v_[i].setZero();
      }
      positive = 0;
      dt *= f_dec;
      alpha = alpha_start;
    }
    for (std::size_t i = 0; i < x_.size(); ++i) {  // semi-implicit Euler
      v_[i] += dt * f_[i];
      x_[i] += dt * v_[i];
    }
    worst = forces();
    ++steps_;
  }
  return worst;
}

void SoftSpheres::anneal(Rng& rng, std::int64_t steps, double temperature, double s_end, double dt,
                         const std::function<void(double)>& tick) {
  const double target_v2 = 3 * temperature * static_cast<double>(x_.size());
  for (auto& v : v_) v = Vec3(rng.normal(), rng.normal(), rng.normal());
  const double s_start = s_;
  forces();
  for (std::int64_t step = 0; step < steps; ++step) {
    double v2 = 0;
    for (const auto& v : v_) v2 += v.squaredNorm();
    const double scale = v2 > 0 ? std::sqrt(target_v2 / v2) : 0;
    for (std::size_t i = 0; i < x_.size(); ++i) {
      v_[i] = scale * v_[i] + 0.5 * dt * f_[i];
      x_[i] += dt * v_[i];
    }
    s_ = s_start + (s_end - s_start) * static_cast<double>(step + 1) / static_cast<double>(steps);
    forces();
    for (std::size_t i = 0; i < x_.size(); ++i) v_[i] += 0.5 * dt * f_[i];
    ++steps_;
    if (tick && (step + 1) % 500 == 0) tick(static_cast<double>(step + 1) / static_cast<double>(steps));
  }
  std::fill(v_.begin(), v_.end(), Vec3::Zero());
}

void SoftSpheres::confine() {
  for (std::size_t i = 0; i < x_.size(); ++i) x_[i] = container_->confine(x_[i], s_ * r_[i]);
}

}  // namespace dembreak
