#include "core/sphere.hpp"
#include "geometry/pairs.hpp"
#include "io/hdf5.hpp"
#include "io/provenance.hpp"
#include "pack/pack.hpp"

namespace dembreak {

PackReport run_pack(Scene scene, const PackRequest& rq, const ProgressFn& progress) {
  if (rq.seed) {
    scene.assembly.seed = *rq.seed;
    scene.resolved["assembly"]["seed"] = static_cast<std::int64_t>(*rq.seed);
  }
  H5Writer out(rq.output);  // fails early (exit 2) when the output folder does not exist
  const Packing p = pack_spheres(scene.assembly, scene.assembly.seed, progress, scene.source);
  PackReport report{p.stats, mean_coordination(pairs_within(p.position, p.radius, scene.bond.contact_radius_multiplier).size(),
                                               p.radius.size())};

  std::vector<double> mass(p.radius.size());
  for (std::size_t i = 0; i < mass.size(); ++i) mass[i] = sphere_mass(p.radius[i], scene.particle.density);
  out.write_vec3("/particles/position", p.position);
  out.write_f64("/particles/radius", p.radius);
  out.write_f64("/particles/mass", mass);
  Provenance prov = make_provenance("pack", rq.command_line, &scene);
  prov.parameters["count"] = p.stats.count;
  prov.parameters["solid_fraction"] = p.stats.solid_fraction;
  prov.parameters["max_overlap"] = p.stats.max_overlap;
  prov.parameters["max_overlap_ratio"] = p.stats.max_overlap_ratio;
  prov.parameters["mean_coordination"] = report.mean_coordination;
  prov.parameters["iterations"] = p.stats.iterations;
  prov.write(out);
  out.commit();
  return report;
}

}  // namespace dembreak
