#include "pack/pack.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "geometry/cell_grid.hpp"
#include "pack/container.hpp"
#include "pack/soft_spheres.hpp"

namespace dembreak {

namespace {
/// E[r³] for r uniform in [a, b].
double mean_cube(double a, double b) {
  if (b <= a) return a * a * a;
  return (std::pow(b, 4) - std::pow(a, 4)) / (4 * (b - a));
}

std::uint64_t spread_bits(std::uint64_t v) {  // 21 bits → every third bit of 63
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
}  // namespace

std::int64_t particle_count(const AssemblyParams& a) {
  // N · 4/3 π E[r³] = φ V, with V / (4/3 π) = R³ (sphere) or ¾ (D/2)² H (cylinder).
  const double n = a.solid_fraction * make_container(a)->reduced_volume() / mean_cube(a.particle_radius_min, a.particle_radius_max);
  return std::max<std::int64_t>(1, std::llround(n));
}

std::vector<double> draw_radii(const AssemblyParams& a, std::int64_t n, Rng& rng) {
  std::vector<double> r(static_cast<std::size_t>(n));
  for (auto& x : r) x = rng.uniform(a.particle_radius_min, a.particle_radius_max);
  return r;
}

void check_packable(const AssemblyParams& a, const std::string& origin) {
  if (a.solid_fraction > max_random_solid_fraction)
    throw InputError(origin + ": assembly.solid_fraction: above what a random packing of spheres can reach (" +
                     num(max_random_solid_fraction) + "; random close packing is about 0.64), got " +
                     num(a.solid_fraction));
  if (a.particle_radius_max < a.particle_radius_min)
    throw InputError(origin + ": assembly.particle_radius_max: must be >= particle_radius_min (" +
                     num(a.particle_radius_min) + "), got " + num(a.particle_radius_max));
  if (a.shape == "cylinder") {
    if (a.diameter < 2 * a.particle_radius_max)
      throw InputError(origin + ": assembly.diameter: the cylinder must hold at least one particle: must be >= "
                       "2 particle_radius_max (" + num(2 * a.particle_radius_max) + "), got " + num(a.diameter));
    if (a.height < 2 * a.particle_radius_max)
      throw InputError(origin + ": assembly.height: the cylinder must hold at least one particle: must be >= "
                       "2 particle_radius_max (" + num(2 * a.particle_radius_max) + "), got " + num(a.height));
  } else if (a.radius < a.particle_radius_max) {
    throw InputError(origin + ": assembly.radius: the assembly must hold at least one particle: must be >= "
                     "particle_radius_max (" + num(a.particle_radius_max) + "), got " + num(a.radius));
  }
}

std::vector<std::size_t> morton_order(const Vec3Array& x, double half_width) {
  std::vector<std::uint64_t> code(x.size());
  const double scale = static_cast<double>((1 << 21) - 1) / (2 * half_width);
  auto q = [&](double v) {
    const double c = std::clamp((v + half_width) * scale, 0.0, static_cast<double>((1 << 21) - 1));
    return static_cast<std::uint64_t>(c);
  };
  for (std::size_t i = 0; i < x.size(); ++i)
    code[i] = spread_bits(q(x[i].x())) << 2 | spread_bits(q(x[i].y())) << 1 | spread_bits(q(x[i].z()));
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return code[i] != code[j] ? code[i] < code[j] : i < j; });
  return order;
}

double max_pair_overlap(const Vec3Array& x, const std::vector<double>& r, double half_width) {
  if (r.empty()) return 0;
  const double r_max = *std::max_element(r.begin(), r.end());
  double worst = 0;
  for_each_pair_within(
      x, half_width, 2 * r_max, [&](std::size_t i, std::size_t j) { return r[i] + r[j]; },
      [&](std::size_t i, std::size_t j, double d) { worst = std::max(worst, r[i] + r[j] - d); });
  return worst;
}

Packing pack_spheres(const AssemblyParams& a, std::uint64_t seed, const ProgressFn& progress,
                     const std::string& origin, const PackOptions& opt) {
  check_packable(a, origin);
  Rng rng(seed);
  const std::int64_t n = particle_count(a);
  std::vector<double> radius = draw_radii(a, n, rng);

  // Work in units of the mean radius (stiffness 1, mass 1: time steps and temperature are O(1)).
  const double unit = 0.5 * (a.particle_radius_min + a.particle_radius_max);
  const auto container = make_container(a);
  const auto box = container->in_units(unit);
  std::vector<double> r(radius.size());
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = radius[i] / unit;
  Vec3Array x(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) x[i] = box->random_point(rng, r[i]);

  SoftSpheres sys(std::move(x), std::move(r), *box);
  const double goal = opt.overlap_goal * a.particle_radius_min / unit;
  const double aim = opt.overlap_aim * a.particle_radius_min / unit;
  auto report = [&](double fraction, const std::string& what) {
    if (progress) progress(std::min(1.0, fraction), what);
  };

  // 1. Growth by FIRE-relaxed stages (s³ = φ/φ_target) from the start fraction up to where the
  //    structure is still fluid; overlap-free at each stage up to there.
  const double phi0 = std::min(opt.start_fraction, a.solid_fraction);
  const double phi1 = std::min(opt.anneal_from, a.solid_fraction);
  for (int k = 0; k < opt.growth_stages; ++k) {
    const double phi = phi0 + (phi1 - phi0) * (k + 1) / opt.growth_stages;
    sys.set_scale(std::cbrt(phi / a.solid_fraction));
    sys.relax(opt.stage_iterations, goal);
    report(0.1 * (k + 1) / opt.growth_stages, "growing, solid fraction " + sig(phi, 2));
  }
  const double s1 = std::cbrt(phi1 / a.solid_fraction);

  // 2. Lubachevsky–Stillinger compression with agitation: thermostatted dynamics while the radii
  //    grow to their drawn values; then 3. FIRE minimisation of the overlaps. A packing that jams
  //    above the aim is compressed again from phi1, twice as slowly, up to max_attempts times.
  int attempt = 0;
  for (;; ++attempt) {
    const bool compress = a.solid_fraction > phi1 || attempt > 0;
    if (compress) {
      sys.set_scale(s1);
      sys.anneal(rng, opt.anneal_steps << attempt, opt.temperature, 1.0, opt.md_dt, [&](double f) {
        report(0.1 + 0.6 * f, "compressing with agitation" + (attempt > 0 ? " (again, slower)" : std::string()));
      });
    }
    sys.set_scale(1.0);
    report(0.7, "minimising overlaps");
    std::int64_t done = 0;
    while (done < opt.final_iterations && sys.relax(std::min<std::int64_t>(2000, opt.final_iterations - done), goal) > goal) {
      done += 2000;
      report(0.7 + 0.3 * static_cast<double>(done) / static_cast<double>(opt.final_iterations),
             "minimising, largest overlap " + sig(sys.max_overlap() * unit / a.particle_radius_min, 2) + " r_min");
    }
    if (sys.max_overlap() <= aim || attempt + 1 >= opt.max_attempts) break;
    report(0.1, "jammed with overlap " + sig(sys.max_overlap() * unit / a.particle_radius_min, 2) +
                    " r_min; compressing again, slower");
  }
  sys.confine();

  Packing out;
  const auto order = morton_order(sys.positions(), box->half_width());
  const auto& ids = sys.radius_ids();
  out.position.resize(order.size());
  out.radius.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    out.position[k] = sys.positions()[order[k]] * unit;
    out.radius[k] = radius[static_cast<std::size_t>(ids[order[k]])];
  }
  // Inside the container after the change of units as well (rounding of the product above).
  for (std::size_t k = 0; k < order.size(); ++k) out.position[k] = container->clamp_inside(out.position[k], out.radius[k]);

  auto& st = out.stats;
  st.count = n;
  double volume = 0;
  for (double ri : out.radius) volume += ri * ri * ri;
  st.solid_fraction = volume / container->reduced_volume();
  st.max_overlap = max_pair_overlap(out.position, out.radius, container->half_width());
  st.max_overlap_ratio = st.max_overlap / a.particle_radius_min;
  st.iterations = sys.iterations();
  st.neighbour_rebuilds = sys.rebuilds();
  st.attempts = attempt + 1;
  report(1.0, "done");
  if (st.max_overlap_ratio > opt.overlap_limit)
    throw RunError(origin + ": assembly.solid_fraction: the spheres jammed before reaching " + num(a.solid_fraction) +
                   ": largest overlap " + sig(st.max_overlap_ratio, 2) + " r_min is above the limit " +
                   num(opt.overlap_limit) + " r_min; lower the solid fraction or try another seed");
  return out;
}

}  // namespace dembreak
