// The platen test against elasticity theory (docs/scene.md `loading`): a simple cubic lattice of
// identical spheres and bonds compressed along a lattice axis between the platens. At spacing
// d = 2.02 r only the axial neighbours are bonded (η = 1.1: 2.2 r; the face diagonal is 2.86 r), the
// lateral bonds are not strained and the columns act in parallel, so the lattice's Young's modulus
// is E = E_b A_b / d² (A_b = π r_b²: the Timoshenko beam's axial stiffness is exactly E_b A_b / L).
// The strain is measured between the mean heights of the top and bottom layers (the platen
// approach also includes the Hertz compliance of the particle–platen contacts); the stress is the
// mean platen force over the columns' cross-section n_x n_y d².
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/loading.hpp"
#include "support/test_scene.hpp"

using namespace dembreak;

namespace {

Scene lattice_scene(double speed) {
  return load_scene(std::string(DEMBREAK_SOURCE_DIR) + "/data/scenes/ucs-tiny.json",
                    {"loading.platen_speed=" + std::to_string(speed), "loading.ramp_time=2e-4", "loading.max_strain=0.004",
                     "loading.output_interval=2e-6",
                     // Unbreakable bonds: the whole record is elastic.
                     "bond.tensile_strength=1e15", "bond.shear_strength=1e15", "bond.compressive_strength=1e15"});
}

struct Column {
  Assembly assembly;
  std::vector<std::size_t> bottom, top;  // the particles of the end layers
  int nx = 0, nz = 0;
  double d = 0, r = 0;
};

Column lattice(int nx, int nz) {
  Column c;
  c.nx = nx;
  c.nz = nz;
  c.r = 1.43e-3;
  c.d = 2.02 * c.r;
  Vec3Array x;
  std::vector<double> radius;
  std::vector<std::pair<int, int>> bonds;
  auto id = [&](int i, int j, int k) { return (k * nx + j) * nx + i; };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < nx; ++j)
      for (int i = 0; i < nx; ++i) {
        x.push_back(c.d * Vec3(i - 0.5 * (nx - 1), j - 0.5 * (nx - 1), k - 0.5 * (nz - 1)));
        radius.push_back(c.r);
        if (k == 0) c.bottom.push_back(x.size() - 1);
        if (k == nz - 1) c.top.push_back(x.size() - 1);
        if (i > 0) bonds.emplace_back(id(i - 1, j, k), id(i, j, k));
        if (j > 0) bonds.emplace_back(id(i, j - 1, k), id(i, j, k));
        if (k > 0) bonds.emplace_back(id(i, j, k - 1), id(i, j, k));
      }
  c.assembly = test::make_assembly(x, radius, bonds, 0.5);
  return c;
}

/// Least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i] / x.size(), my += y[i] / y.size();
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxy / sxx;
}

}  // namespace

TEST(LoadingElastic, CubicLatticeModulusIsEbAbOverD2) {
  const Scene scene = lattice_scene(0.01);
  const Column c = lattice(3, 8);
  LoadingModel model = make_loading(scene, c.assembly);
  // The walls touch the end layers at t = 0.
  EXPECT_NEAR(model.platen_gap, (c.nz - 1) * c.d + 2 * c.r, 1e-15);
  RunOptions run;
  run.end_time = time_of_approach(*scene.loading, scene.loading->max_strain * model.platen_gap);
  Engine engine(engine_config(scene, run), model.bounds, std::move(model.particles), std::move(model.bonds),
                std::move(model.walls));
  const double h0 = (c.nz - 1) * c.d;
  std::vector<double> strain, stress;
  const double area = c.nx * c.nx * c.d * c.d;
  const LoadingRecord rec = run_platens(engine, *scene.loading, model.platen_gap, std::numeric_limits<double>::infinity(), 0,
                                        {}, {}, [&](const Engine& e) {
                                          double zb = 0, zt = 0;
                                          for (auto i : c.bottom) zb += e.position()[i].z() / c.bottom.size();
                                          for (auto i : c.top) zt += e.position()[i].z() / c.top.size();
                                          strain.push_back((h0 - (zt - zb)) / h0);
                                          stress.push_back(0.5 * (e.wall_force(0) + e.wall_force(1)) / area);
                                        });
  EXPECT_EQ(rec.stop_reason, "max_strain");
  EXPECT_EQ(engine.broken(FailureMode::tension) + engine.broken(FailureMode::compression) + engine.broken(FailureMode::shear), 0);
  // The slope over the second half of the record (after the ramp and the seating of the Hertz
  // contacts), well below the 1 % strain at which neighbours would touch (2.02 r → 2 r).
  std::vector<double> xs, ys;
  for (std::size_t i = strain.size() / 2; i < strain.size(); ++i) xs.push_back(strain[i]), ys.push_back(stress[i]);
  ASSERT_GT(xs.size(), 50u);
  ASSERT_LT(xs.back(), 0.008);
  const double rb = 0.5 * c.r;
  const double theory = scene.bond.youngs_modulus * std::numbers::pi * rb * rb / (c.d * c.d);
  // 2 %: the acceptance bound. Measured: 1.3e-7 relative (platen 0.01 m/s, about 200 wave transits
  // to the end of the record: the quasi-static error and the lateral bonds' second-order strain are
  // far below the bound).
  EXPECT_NEAR(slope(xs, ys), theory, 0.02 * theory) << "theory " << theory;
  // The platen approach includes the Hertz compliance of the particle–platen contacts in series:
  // its slope is well below the lattice's (why the strain is measured between the end layers).
  std::vector<double> xa, ya;
  for (std::size_t i = rec.time.size() / 2; i < rec.time.size(); ++i)
    xa.push_back(rec.displacement[i] / model.platen_gap), ya.push_back(0.5 * (rec.force_top[i] + rec.force_bottom[i]) / area);
  EXPECT_LT(slope(xa, ya), 0.9 * theory);
}
