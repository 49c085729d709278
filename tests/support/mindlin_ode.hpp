#pragma once
// An independent reference for one sphere's oblique impact on the plate: the Hertz–Mindlin
// no-slip contact of docs/physics.md ("Contacts") with e = 1 (no damping) and the Coulomb
// limit, written as a piecewise-smooth ODE with explicit stick and slip phases and integrated by
// GSL odeiv2 (rk8pd, tolerances 1e-11), each phase switch located by bisection.
//
// In-plane motion: overlap δ, its rate δ̇ (= −v_z), tangential velocity u (= v_x), spin ω (= ω_y),
// spring displacement ξ (the plate's tangential displacement relative to the sphere's contact
// point). Lever ℓ = r − δ, slip rate s = −(u − ℓω). Forces on the sphere:
//   m δ̈ = −F_n,  F_n = 4/3 E* √r δ^{3/2}
//   m u̇ = F_t,  I ω̇ = −ℓ F_t
//   stick: F_t = S_t ξ, S_t = 8 G* √(r δ), ξ̇ = s, while |ξ| < ξ_c(δ)
//   slip:  F_t = σ μ F_n (σ = sign ξ),     ξ = σ ξ_c(δ), while σ s > ξ̇_c
// with ξ_c(δ) = μ F_n / S_t = μ E* δ / (6 G*), the spring displacement at the Coulomb limit (linear
// in δ). This is the continuous-time limit of the engine's rule (ξ += s Δt, then scaled back to the
// limit); the engine's code is not used here.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dembreak::test {

struct MindlinImpact {
  double r, m, inertia;  // sphere radius, mass, moment of inertia
  double E_star, G_star;  // effective moduli of the sphere–plate pair
  double mu;              // static friction
};

struct ReboundState {
  double u = 0, omega = 0, normal_velocity = 0;  // v_x, ω_y and v_z at separation
  int switches = 0;                              // stick ↔ slip transitions (start excluded)
  bool started_sliding = false;
};

namespace mindlin_detail {
struct Params {
  const MindlinImpact* c;
  bool slip;
  double sigma;
};
inline double hertz(const MindlinImpact& c, double d) { return 4.0 / 3.0 * c.E_star * std::sqrt(c.r) * d * std::sqrt(d); }
inline double xi_c_per_overlap(const MindlinImpact& c) { return c.mu * c.E_star / (6 * c.G_star); }
inline int rhs(double, const double y[], double f[], void* params) {
  const auto& p = *static_cast<const Params*>(params);
  const MindlinImpact& c = *p.c;
  const double d = std::max(y[0], 0.0), lever = c.r - d;
  const double fn = hertz(c, d);
  const double slip = -(y[2] - lever * y[3]);
  const double ft = p.slip ? p.sigma * c.mu * fn : 8 * c.G_star * std::sqrt(c.r * d) * y[4];
  f[0] = y[1];
  f[1] = -fn / c.m;
  f[2] = ft / c.m;
  f[3] = -lever * ft / c.inertia;
  f[4] = p.slip ? p.sigma * xi_c_per_overlap(c) * y[1] : slip;
  return GSL_SUCCESS;
}
}  // namespace mindlin_detail

/// Integrates the contact from first touch (δ = 0, δ̇ = v_n, u = v_t, ω = 0) to separation, with
/// `steps_per_contact` output steps per Hertz contact time (each phase switch is located by
/// bisection inside one) and odeiv2 tolerance `tol`.
inline ReboundState mindlin_rebound(const MindlinImpact& c, double v_n, double v_t, double steps_per_contact = 4000,
                                    double tol = 1e-11) {
  using namespace mindlin_detail;
  const double k = xi_c_per_overlap(c);
  Params p{&c, std::abs(v_t) > k * v_n, v_t > 0 ? -1.0 : 1.0};  // slides from the start iff |s| > ξ̇_c
  ReboundState out;
  out.started_sliding = p.slip;
  gsl_odeiv2_system sys{rhs, nullptr, 5, &p};
  gsl_odeiv2_driver* drv = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-12, tol, tol);
  auto integrate = [&](double& t, double t1, double y[]) {
    if (gsl_odeiv2_driver_apply(drv, &t, t1, y) != GSL_SUCCESS) {
      gsl_odeiv2_driver_free(drv);
      throw std::runtime_error("mindlin_rebound: odeiv2 failed");
    }
  };
  // > 0 while the current phase lasts: slip while σ s > ξ̇_c, stick while |ξ| < ξ_c.
  auto phase_lasts = [&](const double y[]) {
    const double lever = c.r - y[0], slip = -(y[2] - lever * y[3]);
    return p.slip ? p.sigma * slip - k * y[1] : k * y[0] - std::abs(y[4]);
  };
  // Rough contact time (Hertz, e = 1) sets the output step.
  const double d_max = std::pow(15 * c.m * v_n * v_n / (16 * c.E_star * std::sqrt(c.r)), 0.4);
  const double h = 3.3 * d_max / v_n / steps_per_contact;
  double t = 0, y[5] = {0, v_n, v_t, 0, 0};
  bool fresh = true;  // first output step of a phase: its start sits on the switching surface (g = 0)
  for (;;) {
    if (t > 100 * h * steps_per_contact || out.switches > 1000) {
      gsl_odeiv2_driver_free(drv);
      throw std::runtime_error("mindlin_rebound: no separation, or stick/slip chattering");
    }
    double t0 = t, y0[5];
    std::copy(y, y + 5, y0);
    const bool monitored = fresh || phase_lasts(y0) > 0;
    fresh = false;
    auto event = [&](const double yy[]) { return yy[0] <= 0 || (monitored && phase_lasts(yy) <= 0); };
    integrate(t, t + h, y);
    if (!event(y)) continue;
    // Bisect on [t0, t] for the first event; re-integrate from (t0, y0) each time.
    double lo = t0, hi = t, y_hi[5];
    std::copy(y, y + 5, y_hi);
    for (int it = 0; it < 80 && hi - lo > 1e-15 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      double tt = t0, yy[5];
      std::copy(y0, y0 + 5, yy);
      gsl_odeiv2_driver_reset(drv);
      integrate(tt, mid, yy);
      if (event(yy)) {
        hi = mid;
        std::copy(yy, yy + 5, y_hi);
      } else {
        lo = mid;
      }
    }
    t = hi;
    std::copy(y_hi, y_hi + 5, y);
    gsl_odeiv2_driver_reset(drv);
    if (y[0] <= 0) break;  // separated
    // A phase switch: stick → slip keeps ξ on the limit; slip → stick starts from it.
    if (!p.slip) p.sigma = y[4] >= 0 ? 1.0 : -1.0;
    y[4] = p.sigma * k * std::max(y[0], 0.0);
    p.slip = !p.slip;
    fresh = true;
    ++out.switches;
  }
  gsl_odeiv2_driver_free(drv);
  out.u = y[2];
  out.omega = y[3];
  out.normal_velocity = -y[1];
  return out;
}

}  // namespace dembreak::test
