// One sphere on the plate against Hertz theory, EDEM's restitution, independent ODE solutions
// (GSL odeiv2, rk8pd: the normal contact, and the Mindlin spring with its Coulomb limit for oblique
// impacts in the sliding and sticking regimes) and rigid-body impulse theory (issue 3,
// verification items 3, 4, 5 and 7).
#include <gtest/gtest.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "physics/hertz_mindlin.hpp"
#include "sim/engine.hpp"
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
  Engine engine(scene, a, s);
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

double e_star() { return hm::effective_modulus(70e9, 0.25, 200e9, 0.25); }

/// The same normal contact ODE (DESIGN §4) solved by GSL: m δ'' = −F_el(δ) − c(δ) δ'.
struct OdeResult {
  double duration, restitution;
};
OdeResult ode_contact(double v, double e) {
  struct P {
    double k, c0;
  } p{4.0 / 3.0 * e_star() * std::sqrt(r), 0};
  const double beta = hm::damping_ratio(e);
  // c = 2 √(5/6) |β| √(S_n m), S_n = 2 E* √(R δ)  →  c = c0 δ^{1/4}.
  p.c0 = 2 * std::sqrt(5.0 / 6.0) * -beta * std::sqrt(2 * e_star() * std::sqrt(r) * mass);
  auto rhs = [](double, const double y[], double f[], void* params) -> int {
    const auto* q = static_cast<const P*>(params);
    const double d = std::max(y[0], 0.0);
    f[0] = y[1];
    f[1] = -(q->k * std::pow(d, 1.5) + q->c0 * std::pow(d, 0.25) * y[1]) / mass;
    return GSL_SUCCESS;
  };
  gsl_odeiv2_system sys{rhs, nullptr, 2, &p};
  gsl_odeiv2_driver* drv = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-12, 1e-10, 1e-10);
  double t = 0, y[2] = {0, v};
  const double h = 1e-9;
  // March in fixed output steps to the sign change, then bisect on the restart.
  double y_prev[2] = {0, v};
  double t_prev = 0;
  for (;;) {
    y_prev[0] = y[0];
    y_prev[1] = y[1];
    t_prev = t;
    gsl_odeiv2_driver_apply(drv, &t, t + h, y);
    if (y[0] <= 0 && t > 10 * h) break;
  }
  // Bisection on [t_prev, t] for δ = 0.
  double lo = t_prev, hi = t, vout = y[1];
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    double tt = t_prev, yy[2] = {y_prev[0], y_prev[1]};
    gsl_odeiv2_driver_reset(drv);
    gsl_odeiv2_driver_apply(drv, &tt, mid, yy);
    if (yy[0] > 0) lo = mid;
    else {
      hi = mid;
      vout = yy[1];
    }
  }
  gsl_odeiv2_driver_free(drv);
  return {0.5 * (lo + hi), -vout / v};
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

TEST(SingleSphere, MindlinOdeReferenceReproducesImpulseTheoryWhenSliding) {
  // Check of the reference itself: in gross sliding with e = 1 the tangential impulse is exactly
  // μ · 2 m v_n, whatever the lever.
  const double v = 10, mu = 0.35, th = 15 * std::numbers::pi / 180, vn = v * std::sin(th), vt = v * std::cos(th);
  const test::ReboundState ode = test::mindlin_rebound(paper_sphere_on_plate(mu), vn, vt);
  EXPECT_TRUE(ode.started_sliding);
  EXPECT_EQ(ode.switches, 0);
  EXPECT_NEAR(ode.u, vt - 2 * mu * vn, 1e-8 * v);
  EXPECT_NEAR(ode.normal_velocity, vn, 1e-8 * v);
}

TEST(SingleSphere, ObliqueImpactsAgainstTheMindlinOde) {
  // Sliding, slide-then-stick and stick-then-slip regimes (Maw, Barber & Fawcett 1976): with
  // μ = 0.35, e = 1 and ν = 0.25 the sphere slides from first touch below θ = atan(6G*/(μE*)) =
  // 74.8° and slides throughout below atan(1/(3.5 μ (1 + e))) = 22.2°. Errors are measured in the
  // scale of the tangential velocity change, min(μ (1 + e) v_n, v_t) (the Coulomb bound, or v_t
  // near normal incidence, where the spin is only ≈ 1 % of v_t/r). Velocity Verlet is second order, but the projection onto
  // the Coulomb limit is first order at each stick/slip switch, so the bound is O(Δt / t_c) =
  // 1/72 of the scale at ξ = 0.05; the tolerance is a third of that, 0.5 % (measured: ≤ 0.10 %),
  // and two halvings of ξ must cut the error by ≥ 2 (first order gives 4; measured 4.8–27).
  const double v = 10, mu = 0.35;
  for (double angle : {20.0, 30.0, 45.0, 60.0, 70.0, 75.0, 80.0, 85.0, 89.0}) {
    const double th = angle * std::numbers::pi / 180, vn = v * std::sin(th), vt = v * std::cos(th);
    const test::ReboundState ode = test::mindlin_rebound(paper_sphere_on_plate(mu), vn, vt);
    EXPECT_EQ(ode.started_sliding, angle < 74.8) << angle;
    EXPECT_EQ(ode.switches == 0, angle < 22.2) << angle;
    const double scale = std::min(mu * 2 * vn, vt);
    double error[2] = {0, 0};
    int k = 0;
    for (double xi : {0.05, 0.0125}) {
      const Impact i = drop(v, angle, 1.0, mu, xi);
      const double eu = std::abs(i.v_out[0] - ode.u) / scale, ew = std::abs(i.w_out[1] - ode.omega) * r / scale;
      std::cout << angle << " deg, xi " << xi << ": reference v_t'/v_t " << ode.u / vt << ", r w'/v_t "
                << ode.omega * r / vt << ", " << ode.switches << " switches; error/scale v_t' " << eu << ", r w' "
                << ew << "\n";
      EXPECT_LT(eu, 0.005) << angle << " deg, xi " << xi;
      EXPECT_LT(ew, 0.005) << angle << " deg, xi " << xi;
      error[k++] = std::max(eu, ew);
    }
    // Pure sliding has no switch: the engine is exact to round-off there (< 1e-5), nothing to converge.
    if (error[0] > 1e-5) {
      EXPECT_GT(error[0] / error[1], 2.0) << angle;
    }
  }
}
