#include <cmath>
#include <cstdint>
#include <string>

#include "bond/bond.hpp"
#include "core/errors.hpp"
#include "core/format.hpp"
#include "core/scene.hpp"
#include "core/sphere.hpp"
#include "io/hdf5.hpp"
#include "io/provenance.hpp"

namespace dembreak {

BondStats run_bond(const Scene& scene, const BondRequest& rq) {
  const H5Reader in(rq.packing);
  in.require_kind("a packing.h5 from pack", {"pack"});
  const Vec3Array x = in.read_vec3("/particles/position");
  if (x.empty()) throw InputError(rq.packing + ": dataset /particles/position: holds no particles");
  const std::vector<double> r = in.read_f64("/particles/radius", static_cast<std::int64_t>(x.size()));
  check_particles(x, r, rq.packing);
  std::vector<double> mass;
  if (in.has("/particles/mass")) {
    mass = in.read_f64("/particles/mass", static_cast<std::int64_t>(x.size()));
    for (std::size_t i = 0; i < mass.size(); ++i)
      if (!(mass[i] > 0) || !std::isfinite(mass[i]))
        throw InputError(rq.packing + ": dataset /particles/mass: must be finite and > 0, got " + num(mass[i]) +
                         " at index " + std::to_string(i));
  } else {  // a hand-written packing: solid spheres of the scene's density (docs/physics.md, "Particles")
    for (double ri : r) mass.push_back(sphere_mass(ri, scene.particle.density));
  }
  const Bonds b = make_bonds(x, r, scene.bond.contact_radius_multiplier, scene.bond.radius_multiplier);
  const BondStats st = bond_stats(b, x.size());

  H5Writer out(rq.output);
  out.write_vec3("/particles/position", x);
  out.write_f64("/particles/radius", r);
  out.write_f64("/particles/mass", mass);
  out.write_i64("/bonds/particles", b.particles, 2);
  out.write_f64("/bonds/radius", b.radius);
  out.write_f64("/bonds/length", b.length);
  // Own provenance first; then the packing's scene attributes (scene, scene_name, seed …) so the
  // file names the scene and seed its particles descend from. The bond scene is kept apart.
  Provenance prov = make_provenance("bond", rq.command_line, &scene);
  prov.parameters.erase("seed");  // the seed is the packing's (copied below), not the bond scene's
  prov.parameters["packing"] = rq.packing;
  prov.parameters["bond_scene_file"] = scene.source;
  prov.parameters["bond_scene_sha256"] = scene.sha256;
  prov.parameters["contact_radius_multiplier"] = scene.bond.contact_radius_multiplier;
  prov.parameters["radius_multiplier"] = scene.bond.radius_multiplier;
  prov.parameters["bonds"] = st.bonds;
  prov.parameters["isolated_particles"] = st.isolated;
  prov.write(out);
  copy_scene_attributes(in, out);
  out.commit();
  return st;
}

}  // namespace dembreak
