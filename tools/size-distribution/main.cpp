#include "analysis/runs.hpp"
#include "cli/tool.hpp"
#include "core/format.hpp"

int main(int argc, char** argv) {
  using namespace dembreak;
  cli::Tool tool("size-distribution",
                 "Fragment size distribution (cumulative mass fraction undersize vs D2/l0), breakage ratio, "
                 "damage ratio (Eq. 17) and bond counts by failure mode, as psd.json");
  PsdRequest rq;
  tool.add_input("impact", rq.impact, "impact.h5 from simulate");
  tool.add_input("fragments", rq.fragments, "fragments.h5 from label-fragments");
  tool.add_input("sizes", rq.sizes, "sizes.h5 from fit-ellipsoid");
  tool.add_output_option("psd.json to write");
  tool.app().add_option("--debris-cut", rq.debris_cut,
                        "D2/l0 below which a fragment is debris, > 0 (default: analysis.debris_cut, else 0.1)");
  tool.add_override_option(rq.overrides, "Override an analysis.* or master_curve.* key of the impact file's scene");
  return tool.run_summarised(argc, argv, [&] {
    rq.command_line = tool.command_line();
    rq.output = tool.output();
    const auto j = run_size_distribution(rq);
    const auto text = [](const nlohmann::json& v) { return v.is_number() ? sig(v.get<double>()) : std::string("n/a"); };
    return "breakage ratio " + text(j["breakage_ratio"]) + " (debris cut " + text(j["debris_cut"]) + "), damage ratio " +
           text(j["damage_ratio"]) + ", " + thousands(j["fragments"]["count"].get<std::int64_t>()) +
           " fragments, largest mass fraction " + text(j["fragments"]["largest_mass_fraction"]);
  });
}
