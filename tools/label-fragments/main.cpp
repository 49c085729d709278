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
  return tool.run_summarised(argc, argv, [&] {
    const auto r = run_label_fragments(impact, tool.output(), tool.command_line());
    const auto count = [](std::size_t n) { return thousands(static_cast<std::int64_t>(n)); };
    return count(r.fragments) + " fragments of " + count(r.particles) + " particles (" + count(r.intact_bonds) + " of " +
           count(r.bonds) + " bonds intact), largest mass fraction " + sig(r.largest_mass_fraction) + ", " +
           count(r.singletons) + " singletons, ParaView " + r.pvd;
  });
}
