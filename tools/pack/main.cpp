// pack SCENE -o packing.h5 [--seed N]: random dense packing of the assembly (DESIGN §2).
#include <chrono>
#include <cstdio>
#include <cmath>
#include <numbers>
#include <optional>

#include "bond/bond.hpp"
#include "cli/progress.hpp"
#include "cli/tool.hpp"
#include "core/format.hpp"
#include "io/hdf5.hpp"
#include "io/provenance.hpp"
#include "pack/pack.hpp"

int main(int argc, char** argv) {
  using namespace dembreak;
  cli::Tool tool("pack", "Random dense packing of spheres in the assembly (a sphere or a z-axis cylinder) to the scene's solid fraction");
  tool.add_scene_options();
  std::optional<std::int64_t> seed;
  tool.app().add_option("--seed", seed, "Random seed (default: the scene's assembly.seed); recorded in the output")
      ->check(CLI::NonNegativeNumber);
  tool.add_output_option("packing.h5 to write (/particles/{position,radius,mass})");
  return tool.run(argc, argv, [&] {
    const auto start = std::chrono::steady_clock::now();
    Scene scene = tool.load_scene();
    if (seed) {
      scene.assembly.seed = static_cast<std::uint64_t>(*seed);
      scene.resolved["assembly"]["seed"] = *seed;
    }
    H5Writer out(tool.output());  // fails early (exit 2) when the output folder does not exist
    cli::StderrProgress progress("pack");
    const Packing p = pack_spheres(scene.assembly, scene.assembly.seed, progress.callback(), scene.source);
    const auto bonds = make_bonds(p.position, p.radius, scene.bond.contact_radius_multiplier, 0);
    const double coordination = bond_stats(bonds, p.radius.size()).mean_coordination;

    std::vector<double> mass(p.radius.size());
    for (std::size_t i = 0; i < mass.size(); ++i)
      mass[i] = 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3) * scene.particle.density;
    out.write_vec3("/particles/position", p.position);
    out.write_f64("/particles/radius", p.radius);
    out.write_f64("/particles/mass", mass);
    Provenance prov = make_provenance("pack", tool.command_line(), &scene);
    prov.parameters["count"] = p.stats.count;
    prov.parameters["solid_fraction"] = p.stats.solid_fraction;
    prov.parameters["max_overlap"] = p.stats.max_overlap;
    prov.parameters["max_overlap_ratio"] = p.stats.max_overlap_ratio;
    prov.parameters["mean_coordination"] = coordination;
    prov.parameters["iterations"] = p.stats.iterations;
    prov.write(out);
    out.commit();
    cli::summary("pack", thousands(p.stats.count) + " spheres, solid fraction " + format_number("%.3f", p.stats.solid_fraction) +
                             ", mean coordination " + format_number("%.1f", coordination) + ", max overlap " +
                             format_number("%.1e", p.stats.max_overlap_ratio) + " r_min, " +
                             format_number("%.1f", cli::seconds_since(start)) + " s");
  });
}
