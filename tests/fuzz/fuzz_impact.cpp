// Fuzzes the readers of impact.h5 (docs/file-formats.md) that the analysis tools share: final
// state, bond state, initial positions, failure modes, the impact case and the recorded scene.
#include "analysis/analysis_files.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) { return dembreak::fuzz::initialize_hdf5(); }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dembreak;
  return fuzz::read_one_file(fuzz::as_bytes(data, size), "impact", ".h5", [](const std::string& path) {
    const H5Reader in(path);
    const ImpactState state = read_impact_state(in);
    (void)read_initial_position(in, state.particle_count());
    (void)read_failure_mode(in, state.bond_count());
    (void)read_impact_case(in);
    const auto scene = analysis_scene(in, {});
    (void)parse_analysis(scene, path);
    (void)parse_master_curve(scene, path);
  });
}
