// bond SCENE packing.h5 -o assembly.h5: bonds every pair with |xA − xB| ≤ η (rA + rB) (DESIGN §2).
#include <chrono>
#include <cstdio>
#include <cmath>
#include <numbers>

#include "bond/bond.hpp"
#include "cli/tool.hpp"
#include "core/errors.hpp"
#include "core/format.hpp"
#include "io/hdf5.hpp"
#include "io/provenance.hpp"

int main(int argc, char** argv) {
  using namespace dembreak;
  cli::Tool tool("bond", "Bond every pair of spheres closer than eta (rA + rB); bond radius lambda min(rA, rB)");
  tool.add_scene_options();
  std::string packing;
  tool.add_input("packing", packing, "packing.h5 from pack (/particles/{position,radius})");
  tool.add_output_option("assembly.h5 to write (/particles/*, /bonds/{particles,radius,length})");
  return tool.run(argc, argv, [&] {
    const auto start = std::chrono::steady_clock::now();
    const Scene scene = tool.load_scene();
    const H5Reader in(packing);
    in.require_kind("a packing.h5 from pack", {"pack"});
    const Vec3Array x = in.read_vec3("/particles/position");
    if (x.empty()) throw InputError(packing + ": dataset /particles/position: holds no particles");
    const std::vector<double> r = in.read_f64("/particles/radius", static_cast<std::int64_t>(x.size()));
    check_particles(x, r, packing);
    std::vector<double> mass;
    if (in.has("/particles/mass")) {
      mass = in.read_f64("/particles/mass", static_cast<std::int64_t>(x.size()));
      for (std::size_t i = 0; i < mass.size(); ++i)
        if (!(mass[i] > 0) || !std::isfinite(mass[i]))
          throw InputError(packing + ": dataset /particles/mass: must be finite and > 0, got " + num(mass[i]) +
                           " at index " + std::to_string(i));
    } else {  // a hand-written packing: solid spheres of the scene's density (DESIGN §4)
      for (double ri : r) mass.push_back(4.0 / 3.0 * std::numbers::pi * ri * ri * ri * scene.particle.density);
    }
    const Bonds b = make_bonds(x, r, scene.bond.contact_radius_multiplier, scene.bond.radius_multiplier);
    const BondStats st = bond_stats(b, x.size());

    H5Writer out(tool.output());
    out.write_vec3("/particles/position", x);
    out.write_f64("/particles/radius", r);
    out.write_f64("/particles/mass", mass);
    out.write_i64("/bonds/particles", b.particles, 2);
    out.write_f64("/bonds/radius", b.radius);
    out.write_f64("/bonds/length", b.length);
    // Own provenance first; then the packing's scene attributes (scene, scene_name, seed …) so the
    // file names the scene and seed its particles descend from. The bond scene is kept apart.
    Provenance prov = make_provenance("bond", tool.command_line(), &scene);
    prov.parameters.erase("seed");  // the seed is the packing's (copied below), not the bond scene's
    prov.parameters["packing"] = packing;
    prov.parameters["bond_scene_file"] = scene.source;
    prov.parameters["bond_scene_sha256"] = scene.sha256;
    prov.parameters["contact_radius_multiplier"] = scene.bond.contact_radius_multiplier;
    prov.parameters["radius_multiplier"] = scene.bond.radius_multiplier;
    prov.parameters["bonds"] = st.bonds;
    prov.parameters["isolated_particles"] = st.isolated;
    prov.write(out);
    copy_scene_attributes(in, out);
    out.commit();
    cli::summary("bond", thousands(st.bonds) + " bonds, " + format_number("%.2f", st.per_particle) +
                             " bonds per particle, mean coordination " + format_number("%.2f", st.mean_coordination) + ", " +
                             thousands(st.isolated) + " isolated particles, " + format_number("%.1f", cli::seconds_since(start)) +
                             " s");
  });
}
