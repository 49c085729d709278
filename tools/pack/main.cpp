// pack SCENE -o packing.h5 [--seed N]: random dense packing of the assembly (docs/tools/pack.md).
// A thin main over run_pack().
#include <optional>

#include "cli/progress.hpp"
#include "cli/tool.hpp"
#include "core/format.hpp"
#include "pack/pack.hpp"

int main(int argc, char** argv) {
  using namespace dembreak;
  cli::Tool tool("pack", "Random dense packing of spheres in the assembly (a sphere or a z-axis cylinder) to the scene's solid fraction");
  tool.add_scene_options();
  std::optional<std::int64_t> seed;
  tool.app().add_option("--seed", seed, "Random seed (default: the scene's assembly.seed); recorded in the output")
      ->check(CLI::NonNegativeNumber);
  tool.add_output_option("packing.h5 to write (/particles/{position,radius,mass})");
  return tool.run_summarised(argc, argv, [&] {
    PackRequest request{tool.output(), tool.command_line(), std::nullopt};
    if (seed) request.seed = static_cast<std::uint64_t>(*seed);
    cli::StderrProgress progress("pack");
    const PackReport r = run_pack(tool.load_scene(), request, progress.callback());
    return thousands(r.stats.count) + " spheres, solid fraction " + fixed(r.stats.solid_fraction, 3) +
           ", mean coordination " + fixed(r.mean_coordination, 1) + ", max overlap " +
           scientific(r.stats.max_overlap_ratio, 1) + " r_min";
  });
}
