#include <chrono>

#include "analysis/runs.hpp"
#include "cli/tool.hpp"
#include "core/format.hpp"

int main(int argc, char** argv) {
  using namespace dembreak;
  cli::Tool tool("label-fragments",
                 "Label the fragments of an impact result: connected components of the intact-bond graph "
                 "(breadth-first search), numbered by decreasing mass (0 = the largest). Also writes <stem>.vtu "
                 "and <stem>.pvd of the final state for ParaView.");
  std::string impact;
  tool.add_input("impact", impact, "impact.h5 from simulate");
  tool.add_output_option("fragments.h5 to write");
  return tool.run(argc, argv, [&] {
    const auto start = std::chrono::steady_clock::now();
    const auto r = run_label_fragments(impact, tool.output(), tool.command_line());
    cli::summary(tool.name(), thousands(static_cast<std::int64_t>(r.fragments)) + " fragments of " +
                                  thousands(static_cast<std::int64_t>(r.particles)) + " particles (" +
                                  thousands(static_cast<std::int64_t>(r.intact_bonds)) + " of " +
                                  thousands(static_cast<std::int64_t>(r.bonds)) + " bonds intact), largest mass fraction " +
                                  sig(r.largest_mass_fraction) + ", " +
                                  thousands(static_cast<std::int64_t>(r.singletons)) + " singletons, " +
                                  sig(cli::seconds_since(start)) + " s; ParaView: " + r.pvd);
  });
}
