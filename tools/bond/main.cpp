// bond SCENE packing.h5 -o assembly.h5: bonds every pair with |xA − xB| ≤ η (rA + rB)
// (docs/tools/bond.md). A thin main over run_bond().
#include "bond/bond.hpp"
#include "cli/tool.hpp"
#include "core/errors.hpp"
#include "core/format.hpp"

int main(int argc, char** argv) {
  using namespace dembreak;
  cli::Tool tool("bond", "Bond every pair of spheres closer than eta (rA + rB); bond radius lambda min(rA, rB)");
  tool.add_scene_options();
  std::string packing;
  tool.add_input("packing", packing, "packing.h5 from pack (/particles/{position,radius})");
  tool.add_output_option("assembly.h5 to write (/particles/*, /bonds/{particles,radius,length})");
  return tool.run_summarised(argc, argv, [&] {
    const BondStats st = run_bond(tool.load_scene(), {packing, tool.output(), tool.command_line()});
    return thousands(st.bonds) + " bonds, " + fixed(st.per_particle, 2) + " bonds per particle, mean coordination " +
           fixed(st.mean_coordination, 2) + ", " + thousands(st.isolated) + " isolated particles";
  });
}
