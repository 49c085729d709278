#include <numeric>

#include "analysis/analysis_files.hpp"
#include "analysis/ellipsoid.hpp"
#include "analysis/fragments.hpp"
#include "analysis/runs.hpp"
#include "core/errors.hpp"
#include "core/format.hpp"
#include "io/provenance.hpp"

namespace dembreak {

FitReport run_fit_ellipsoid(const FitRequest& rq) {
  const H5Reader impact_in(rq.impact);
  const auto impact = read_impact_state(impact_in);
  const H5Reader fragments_in(rq.fragments);
  const auto fragments = read_fragments(fragments_in, impact);
  const auto initial = read_initial_position(impact_in, impact.particle_count());

  // Scene values from the impact file, then the overrides, then the tool's own options
  // (docs/tools/fit-ellipsoid.md).
  auto params = parse_analysis(analysis_scene(impact_in, rq.overrides), rq.impact + ": attribute scene");
  if (rq.alpha) {
    if (!(*rq.alpha > 0 && *rq.alpha <= 1)) throw ParameterError("alpha", "must be in (0, 1], got " + num(*rq.alpha));
    params.alpha = *rq.alpha;
  }
  if (rq.method) {
    if (*rq.method != "moments" && *rq.method != "surface")
      throw ParameterError("method", "must be moments or surface, got " + *rq.method);
    params.ellipsoid_method = *rq.method;
  }
  const auto method = parse_fit_method(params.ellipsoid_method, rq.impact + ": attribute scene: analysis.ellipsoid_method");

  FitReport r;
  r.alpha = params.alpha;
  r.method = params.ellipsoid_method;
  const std::size_t count = fragments.count();
  Vec3Array semi_axes(count), center(count);
  std::vector<double> d1(count), d2(count), axes(9 * count);
  std::vector<std::uint8_t> used(count), fallback(count);
  const auto members = fragment_members(fragments.fragment, count);
  for (std::size_t k = 0; k < count; ++k) {
    const auto fit = fit_fragment(impact.position, impact.radius, impact.mass, members[k], method);
    semi_axes[k] = fit.ellipsoid.semi_axes;
    center[k] = fit.ellipsoid.center;
    for (int row = 0; row < 3; ++row)  // row i: direction of semi-axis i
      for (int col = 0; col < 3; ++col) axes[9 * k + static_cast<std::size_t>(3 * row + col)] = fit.ellipsoid.axes(col, row);
    d1[k] = size_d1(fit.ellipsoid.semi_axes);
    d2[k] = size_d2(fit.ellipsoid.semi_axes, params.alpha);
    used[k] = static_cast<std::uint8_t>(fit.method);
    fallback[k] = static_cast<std::uint8_t>(fit.fallback);
    r.surface += fit.method == FitMethod::surface;
    r.too_few += fit.fallback == Fallback::too_few_particles;
    r.not_ellipsoid += fit.fallback == Fallback::not_an_ellipsoid;
    r.implausible += fit.fallback == Fallback::implausible;
  }
  r.fragments = count;

  // l0: D2 of the whole intact body at t = 0 by the same method (docs/physics.md).
  std::vector<std::int64_t> all(impact.particle_count());
  std::iota(all.begin(), all.end(), 0);
  const auto body = fit_fragment(initial, impact.radius, impact.mass, all, method);
  r.l0 = size_d2(body.ellipsoid.semi_axes, params.alpha);
  r.l0_method = body.method == FitMethod::surface ? "surface" : "moments";

  H5Writer out(rq.output);
  out.write_vec3("/sizes/semi_axes", semi_axes);
  out.write_f64("/sizes/D1", d1);
  out.write_f64("/sizes/D2", d2);
  out.write_f64("/sizes/mass", fragments.mass);
  out.write_i64("/sizes/particle_count", fragments.particle_count);
  out.write_u8("/sizes/method", used);
  out.write_u8("/sizes/fallback", fallback);
  out.write_vec3("/sizes/center", center);
  out.write_f64_matrix("/sizes/axes", axes, count, 9);
  out.write_vec3("/initial/semi_axes", {body.ellipsoid.semi_axes});

  auto prov = make_provenance("fit-ellipsoid", rq.command_line, nullptr);
  prov.parameters["impact_file"] = rq.impact;
  prov.parameters["fragments_file"] = rq.fragments;
  prov.parameters["scene_overrides"] = rq.overrides;
  prov.write(out);
  copy_scene_attributes(impact_in, out);
  out.attr("alpha", params.alpha);
  out.attr("l0", r.l0);
  out.attr("method", r.method);
  out.attr("l0_method", r.l0_method);
  out.attr("surface_min_particles", static_cast<std::int64_t>(surface_min_particles));
  out.attr("impact_digest", impact.digest);
  out.attr("fragments_digest", fragments.digest);
  out.commit();
  return r;
}

}  // namespace dembreak
