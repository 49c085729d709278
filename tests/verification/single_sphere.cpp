// One sphere on the plate against Hertz theory, EDEM's restitution, independent ODE solutions
// (GSL odeiv2, rk8pd: the normal contact, and the Mindlin spring with its Coulomb limit for oblique
// impacts in the sliding and sticking regimes) and rigid-body impulse theory (docs/physics.md
// "Contacts", "Verification").
#include <gtest/gtest.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include "sim/engine.hpp"
#include "sim/impact.hpp"
#include "support/mindlin_ode.hpp"
#include "support/test_scene.hpp"

using namespace dembreak;

namespace {
const double r = 1.43e-3, rho = 2650;
const double mass = 4.0 / 3.0 * std::numbers::pi * r * r * r * rho;

struct Impact {
  double duration = 0, max_overlap = 0;
  Vec3 v_out, w_out;
  double dt = 0;
};

/// Drops one sphere on the plate and steps until it has left the contact.
Impact drop(double v, double angle_deg, double e, double mu, double xi = 0.05) {
  const Scene scene = test::paper_scene({"contact.particle_plate.restitution=" + std::to_string(e),
                                         "contact.particle_plate.static_friction=" + std::to_string(mu),
                                         "contact.particle_plate.rolling_friction=0",
                                         "numerics.time_step_factor=" + std::to_string(xi)});
  const Assembly a = test::make_assembly({Vec3(0, 0, 0.01)}, {r});
  ImpactSetup s;
  s.velocity = v;
  s.angle_deg = angle_deg;
  s.end_time = 1;  // stepped by hand
  Engine engine = impact_engine(scene, a, s);
  Impact out;
  out.dt = engine.time_step();
  double previous = 0;
  bool touched = false;
  for (int step = 0; step < 3000; ++step) {  // ≈ 40 contact durations
    engine.step();
    const double overlap = r - engine.position()[0][2];
    if (overlap > 0) touched = true;
    out.max_overlap = std::max(out.max_overlap, overlap);
    if (touched && overlap <= 0) {
      // The overlap crosses zero between the last two steps: interpolate linearly.
      out.duration = engine.time() - engine.time_step() + engine.time_step() * previous / (previous - overlap);
      break;
    }
    previous = overlap;
  }
  out.v_out = engine.velocity()[0];
  out.w_out = engine.angular_velocity()[0];
  return out;
}

// The sphere–plate constants from the moduli and e directly (not via lib/physics).
double e_star() {
  const double nu = 0.25;
  return 1 / ((1 - nu * nu) / 70e9 + (1 - nu * nu) / 200e9);
}
double damping_ratio(double e) { return std::log(e) / std::sqrt(std::log(e) * std::log(e) + std::numbers::pi * std::numbers::pi); }

/// The same normal contact ODE (docs/physics.md "Contacts") solved by GSL: m δ'' = −F_n, F_n = F_el(δ) + c(δ) δ',
/// with the impulses that bound friction: J⁺ = ∫ max(F_n, 0) dt and L⁺ = ∫ (r − δ) max(F_n, 0) dt.
struct OdeResult {
  double duration, restitution, positive_impulse, lever_impulse;
};
OdeResult ode_contact(double v, double e) {
  struct P {
    double k, c0;
  } p{4.0 / 3.0 * e_star() * std::sqrt(r), 0};
  // c = 2 √(5/6) |β| √(S_n m), S_n = 2 E* √(R δ)  →  c = c0 δ^{1/4}.
  p.c0 = 2 * std::sqrt(5.0 / 6.0) * -damping_ratio(e) * std::sqrt(2 * e_star() * std::sqrt(r) * mass);
  auto rhs = [](double, const double y[], double f[], void* params) -> int {
    const auto* q = static_cast<const P*>(params);
    const double d = std::max(y[0], 0.0);
    const double fn = q->k * std::pow(d, 1.5) + q->c0 * std::pow(d, 0.25) * y[1];
    f[0] = y[1];
    f[1] = -fn / mass;
    f[2] = std::max(fn, 0.0);
    f[3] = (r - d) * std::max(fn, 0.0);
    return GSL_SUCCESS;
  };
  gsl_odeiv2_system sys{rhs, nullptr, 4, &p};
  gsl_odeiv2_driver* drv = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-12, 1e-10, 1e-10);
  double t = 0, y[4] = {0, v, 0, 0};
  const double h = 1e-9;
  // March in fixed output steps to the sign change, then bisect on the restart.
  double y_prev[4], t_prev = 0;
  for (;;) {
    std::copy(y, y + 4, y_prev);
    t_prev = t;
    if (gsl_odeiv2_driver_apply(drv, &t, t + h, y) != GSL_SUCCESS) ADD_FAILURE() << "odeiv2 failed";
    if (y[0] <= 0 && t > 10 * h) break;
  }
  // Bisection on [t_prev, t] for δ = 0.
  double lo = t_prev, hi = t, y_out[4];
  std::copy(y, y + 4, y_out);
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    double tt = t_prev, yy[4];
    std::copy(y_prev, y_prev + 4, yy);
    gsl_odeiv2_driver_reset(drv);
    gsl_odeiv2_driver_apply(drv, &tt, mid, yy);
    if (yy[0] > 0) lo = mid;
    else {
      hi = mid;
      std::copy(yy, yy + 4, y_out);
    }
  }
  gsl_odeiv2_driver_free(drv);
  return {0.5 * (lo + hi), -y_out[1] / v, y_out[2], y_out[3]};
}
}  // namespace

TEST(SingleSphere, ElasticImpactAgainstHertzTheory) {
  const double v = 10;
  const Impact i = drop(v, 90, 1.0, 0.0);
  // Hertz: δ_max = (15 m v² / (16 E* √R))^{2/5}, t_c = 2 (δ_max / v) ∫₀¹ dx / √(1 − x^{5/2}),
  // the integral being (2/5) B(2/5, 1/2).
  const double d_max = std::pow(15 * mass * v * v / (16 * e_star() * std::sqrt(r)), 0.4);
  const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  const double t_c = 2 * d_max / v * integral;
  std::cout << "Hertz e = 1: rebound/v " << i.v_out[2] / v << ", max overlap/theory " << i.max_overlap / d_max
            << ", duration/theory " << i.duration / t_c << ", steps per contact " << t_c / i.dt << "\n";
  EXPECT_NEAR(i.v_out[2] / v, 1.0, 0.005);
  EXPECT_NEAR(i.max_overlap / d_max, 1.0, 0.01);
  EXPECT_NEAR(i.duration / t_c, 1.0, 0.01);
  EXPECT_GT(t_c / i.dt, 50);  // the contact is resolved (≈ 70 steps at ξ = 0.05)
}

TEST(SingleSphere, RestitutionIsExactAndDurationMatchesTheOde) {
  for (double e : {0.7, 0.9}) {
    const double v = 10;
    const Impact i = drop(v, 90, e, 0.0);
    EXPECT_NEAR(i.v_out[2] / v / e, 1.0, 0.005) << "e = " << e;
    const OdeResult ode = ode_contact(v, e);
    std::cout << "e = " << e << ": restitution/e " << i.v_out[2] / v / e << ", ODE restitution/e " << ode.restitution / e
              << ", duration/ODE " << i.duration / ode.duration << "\n";
    EXPECT_NEAR(ode.restitution / e, 1.0, 1e-3) << "e = " << e;  // Antypov & Elliott (2011): exact
    EXPECT_NEAR(i.duration / ode.duration, 1.0, 0.01) << "e = " << e;
  }
}

TEST(SingleSphere, ZeroRestitutionStopsTheSphere) {
  const Impact i = drop(10, 90, 0.0, 0.0);
  EXPECT_TRUE(i.v_out.allFinite());
  // e = 0 gives β = −1: the sphere keeps at most a few per cent of its speed (not a rebound e).
  EXPECT_LT(std::abs(i.v_out[2]), 0.1 * 10);
}

TEST(SingleSphere, SlidingObliqueImpactsAgainstImpulseTheory) {
  // Gross sliding throughout (v_t > 7/2 μ (1 + e) v_n, and 6 G*/E* v_t/v_n > μ from first contact):
  // v_t' = v_t − μ (1 + e) v_n, ω' = (5/2) μ (1 + e) v_n / r about +y (the lever r − δ differs from
  // r by less than δ_max/r ≈ 1 %: tolerance 1.5 % on the spin). e = 1 keeps F_n ≥ 0 throughout.
  const double v = 10, mu = 0.3, e = 1.0;
  for (double angle : {10.0, 20.0, 25.0}) {
    const double th = angle * std::numbers::pi / 180, vn = v * std::sin(th), vt = v * std::cos(th);
    ASSERT_GT(vt, 3.5 * mu * (1 + e) * vn);
    const Impact i = drop(v, angle, e, mu);
    std::cout << "sliding " << angle << " deg: v_t'/theory " << i.v_out[0] / (vt - mu * (1 + e) * vn) << ", spin/theory "
              << i.w_out[1] / (2.5 * mu * (1 + e) * vn / r) << "\n";
    EXPECT_NEAR(i.v_out[0] / (vt - mu * (1 + e) * vn), 1.0, 0.005) << angle;
    EXPECT_NEAR(i.v_out[2] / (e * vn), 1.0, 0.005) << angle;
    EXPECT_NEAR(i.w_out[1] / (2.5 * mu * (1 + e) * vn / r), 1.0, 0.015) << angle;
  }
}

TEST(SingleSphere, StickingRegimeEndsBelowTheRollingLimit) {
  // Near-normal impacts stick: the contact point's tangential velocity is reversed or brought
  // near zero, so v_t' lies between the rolling limit 5/7 v_t … and the sliding bound
  // v_t − μ(1+e) v_n; and the tangential impulse cannot exceed the Coulomb bound.
  const double v = 10, mu = 0.3, e = 1.0, angle = 80;
  const double th = angle * std::numbers::pi / 180, vn = v * std::sin(th), vt = v * std::cos(th);
  const Impact i = drop(v, angle, e, mu);
  const double impulse = mass * (vt - i.v_out[0]);
  EXPECT_LE(impulse, mu * mass * (1 + e) * vn * 1.005);
  EXPECT_GT(impulse, 0.0);
  // Angular momentum about the contact point is conserved (the contact force passes through it
  // up to the lever r − δ): m r v_t = m r v_t' + I ω'.
  const double L0 = mass * r * vt, L1 = mass * r * i.v_out[0] + 0.4 * mass * r * r * i.w_out[1];
  EXPECT_NEAR(L1 / L0, 1.0, 0.015);
}

TEST(SingleSphere, SecondOrderConvergenceInTheTimeStep) {
  // e = 1 removes the damping (and its δ^{1/4} kink at separation): velocity Verlet is second
  // order, so halving ξ must cut the rebound error by ≥ 3 (4 in the asymptotic range).
  const double v = 10;
  const double err1 = std::abs(drop(v, 90, 1.0, 0.0, 0.2).v_out[2] - v);
  const double err2 = std::abs(drop(v, 90, 1.0, 0.0, 0.1).v_out[2] - v);
  const double err4 = std::abs(drop(v, 90, 1.0, 0.0, 0.05).v_out[2] - v);
  std::cout << "rebound error at xi 0.2, 0.1, 0.05: " << err1 << " " << err2 << " " << err4 << " m/s\n";
  EXPECT_GT(err1 / err2, 3.0) << err1 << " " << err2;
  EXPECT_GT(err2 / err4, 3.0) << err2 << " " << err4;
}

namespace {
/// The sphere–plate pair of the paper's scene, from the moduli directly (not via lib/physics).
test::MindlinImpact paper_sphere_on_plate(double mu) {
  const double nu = 0.25, E1 = 70e9, E2 = 200e9;
  const double E_star = 1 / ((1 - nu * nu) / E1 + (1 - nu * nu) / E2);
  const double G_star = 1 / (2 * (2 - nu) * (1 + nu) / E1 + 2 * (2 - nu) * (1 + nu) / E2);
  return {r, mass, 0.4 * mass * r * r, E_star, G_star, mu};
}
}  // namespace

TEST(SingleSphere, MindlinOdeReferenceIsExactWhenSliding) {
  // Checks of the reference itself. In gross sliding with e = 1 the normal motion is Hertz's, the
  // tangential impulse is μ · 2 m v_n and the spin follows in closed form from ∫ δ F_n dt =
  // m ∫ δ̇² dt = 2 m v_n δ_max I₂, I₂ = ∫₀¹ √(1 − x^{5/2}) dx = (2/5) B(2/5, 3/2):
  // ω' = 2 μ m v_n (r − I₂ δ_max) / I (the lever r − δ and the torque's sign).
  const double v = 10, mu = 0.35, th = 15 * std::numbers::pi / 180, vn = v * std::sin(th), vt = v * std::cos(th);
  const test::MindlinImpact c = paper_sphere_on_plate(mu);
  const test::ReboundState ode = test::mindlin_rebound(c, vn, vt);
  EXPECT_TRUE(ode.started_sliding);
  EXPECT_EQ(ode.switches, 0);
  EXPECT_NEAR(ode.u, vt - 2 * mu * vn, 1e-8 * v);
  EXPECT_NEAR(ode.normal_velocity, vn, 1e-8 * v);
  const double d_max = std::pow(15 * mass * vn * vn / (16 * e_star() * std::sqrt(r)), 0.4);
  const double i2 = 0.4 * std::tgamma(0.4) * std::tgamma(1.5) / std::tgamma(1.9);
  EXPECT_NEAR(ode.omega, 2 * mu * mass * vn * (r - i2 * d_max) / c.inertia, 1e-7 * vt / r);
  // With stick/slip switches: a 4× finer output step and a 10× tighter tolerance agree to 1e-7.
  const double th2 = 45 * std::numbers::pi / 180;
  const test::ReboundState a = test::mindlin_rebound(c, v * std::sin(th2), v * std::cos(th2));
  const test::ReboundState b = test::mindlin_rebound(c, v * std::sin(th2), v * std::cos(th2), 16000, 1e-12);
  EXPECT_EQ(a.switches, b.switches);
  EXPECT_NEAR(a.u, b.u, 1e-7 * v);
  EXPECT_NEAR(a.omega * r, b.omega * r, 1e-7 * v);
}

TEST(SingleSphere, ObliqueImpactsAgainstTheMindlinOde) {
  // Sliding, slide-then-stick and stick-then-slip regimes (Maw, Barber & Fawcett 1976), e = 1.
  // With k = μ E*/(6 G*) (the Coulomb limit ξ_c = k δ of the spring) the sphere slides from first
  // touch iff v_t > k v_n, θ < atan(1/k) = 74.8° for μ = 0.35, ν = 0.25; and it slides throughout
  // iff σ s − k δ̇ = v_t − 3.5 μ P − k (v_n − P) stays > 0 up to rebound (P = 2 v_n):
  // θ < atan(1/(7μ − k)) = 24.7°. 24° and 26° sit on either side of that boundary. Errors are
  // measured in the scale of the tangential velocity change, min(μ (1 + e) v_n, v_t) (the Coulomb
  // bound, or v_t near normal incidence). Velocity Verlet is second order, but the projection
  // onto the Coulomb limit is first order at each switch: the error is C Δt/t_c of the scale,
  // Δt/t_c = 1/72 at ξ = 0.05, with C ≈ 0.07 measured here (≤ 0.10 % at every angle); the
  // tolerance 0.5 % is 5× that. Two halvings of ξ, from 0.0125 to 0.003125 (asymptotic even at
  // 26°, where the stick phase lasts few steps at ξ = 0.05), must cut the error by ≥ 3 (order
  // ≥ 0.8; measured 3.6–8).
  const double v = 10, mu = 0.35;
  const test::MindlinImpact c = paper_sphere_on_plate(mu);
  const double k = mu * c.E_star / (6 * c.G_star);
  const double stick_first = std::atan(1 / k) * 180 / std::numbers::pi;
  const double slide_throughout = std::atan(1 / (7 * mu - k)) * 180 / std::numbers::pi;
  EXPECT_NEAR(stick_first, 74.77, 0.01);
  EXPECT_NEAR(slide_throughout, 24.66, 0.01);
  for (double angle : {20.0, 24.0, 26.0, 30.0, 45.0, 60.0, 70.0, 75.0, 80.0, 85.0, 89.0}) {
    const double th = angle * std::numbers::pi / 180, vn = v * std::sin(th), vt = v * std::cos(th);
    const test::ReboundState ode = test::mindlin_rebound(c, vn, vt);
    EXPECT_EQ(ode.started_sliding, angle < stick_first) << angle;
    EXPECT_EQ(ode.switches == 0, angle < slide_throughout) << angle;
    const double scale = std::min(mu * 2 * vn, vt);
    double error[3] = {0, 0, 0};
    int n = 0;
    for (double xi : {0.05, 0.0125, 0.003125}) {
      const Impact i = drop(v, angle, 1.0, mu, xi);
      const double eu = std::abs(i.v_out[0] - ode.u) / scale, ew = std::abs(i.w_out[1] - ode.omega) * r / scale;
      std::cout << angle << " deg, xi " << xi << ": reference v_t'/v_t " << ode.u / vt << ", r w'/v_t "
                << ode.omega * r / vt << ", " << ode.switches << " switches; error/scale v_t' " << eu << ", r w' "
                << ew << "\n";
      EXPECT_LT(eu, 0.005) << angle << " deg, xi " << xi;
      EXPECT_LT(ew, 0.005) << angle << " deg, xi " << xi;
      error[n++] = std::max(eu, ew);
    }
    // Without a switch the engine's error is second order and already at round-off level (< 1e-5).
    if (error[0] > 1e-5) {
      EXPECT_GT(error[1] / error[2], 3.0) << angle;
    }
  }
}

TEST(SingleSphere, DampedSlidingImpactsStayWithinTheCoulombImpulse) {
  // e < 1: the Coulomb limit applies to the total tangential force (spring + damping) against
  // μ max(F_n, 0), F_n the total normal force with its damping, and ξ_t is reset so that spring
  // plus damping equals the limit (docs/physics.md "Contacts"). In gross sliding the tangential impulse is bounded
  // by μ J⁺, J⁺ = ∫ max(F_n, 0) dt from the GSL solution of the damped normal contact; a cap on
  // the spring alone would exceed it by the damping force (here 10–15× the limit at first touch, 15° and 10°).
  // The bound is not reached: while δ is small the damping c_t |v_s| exceeds μ F_n, the reset
  // leaves the spring holding ξ_t = (c_t |v_s| − μ F_n)/S_t against it, and as S_t ∝ √δ grows
  // the spring's force S_t ξ_t outgrows the damping's (∝ S_t^{1/2}) and pulls the total below
  // the limit. This is the model's own continuous limit (it converges in Δt, below), not a
  // time-step error: measured deficit 2.7–3.4 % of μ J⁺ at e = 0.7 and 0.2–0.3 % at e = 0.9 for
  // ξ → 0 (1.3 % and 0.6 % at ξ = 0.05, 10° and 15°, e = 0.7; docs/physics.md).
  const double v = 10, mu = 0.35;
  for (double e : {0.7, 0.9}) {
    for (double angle : {10.0, 15.0}) {
      const double th = angle * std::numbers::pi / 180, vn = v * std::sin(th), vt = v * std::cos(th);
      const OdeResult ode = ode_contact(vn, e);
      const double bound = mu * ode.positive_impulse / mass;  // the largest possible |Δv_t|
      ASSERT_GT(vt, 3.5 * bound);  // the contact point slides until separation
      double fraction[3];
      int n = 0;
      for (double xi : {0.05, 0.0125, 0.003}) {
        const Impact i = drop(v, angle, e, mu, xi);
        fraction[n] = (vt - i.v_out[0]) / bound;
        // The spin follows from the same force through the lever r − δ: I ω' = ∫ (r − δ) F_t dt ≤ μ L⁺.
        const double spin_fraction = i.w_out[1] * 0.4 * mass * r * r / (mu * ode.lever_impulse);
        std::cout << "damped sliding e " << e << ", " << angle << " deg, xi " << xi << ": impulse / mu J+ "
                  << fraction[n] << ", torque impulse / mu L+ " << spin_fraction << "\n";
        EXPECT_LT(fraction[n], 1.005) << e << " " << angle << " " << xi;
        EXPECT_LT(spin_fraction, 1.005) << e << " " << angle << " " << xi;
        EXPECT_GT(fraction[n], e < 0.8 ? 0.95 : 0.99) << e << " " << angle << " " << xi;
        EXPECT_NEAR(spin_fraction, fraction[n], 0.005) << e << " " << angle << " " << xi;
        ++n;
      }
      EXPECT_NEAR(fraction[1], fraction[2], 0.002) << e << " " << angle;  // converged in Δt
    }
  }
}
