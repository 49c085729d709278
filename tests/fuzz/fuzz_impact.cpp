// Fuzzes the readers of impact.h5 (docs/file-formats.md) that the analysis tools share: final
// state, bond state, initial positions, failure modes, the impact case and the recorded scene.
#include "analysis/analysis_files.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  dembreak::fuzz::no_hdf5_locking();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dembreak;
  static const std::string path = fuzz::temp_file("impact", ".h5");
  fuzz::write_bytes(path, {reinterpret_cast<const char*>(data), size});
  fuzz::expect_input_error_only([&] {
    const H5Reader in(path);
    const ImpactState state = read_impact_state(in);
    (void)read_initial_position(in, state.particle_count());
    (void)read_failure_mode(in, state.bond_count());
    (void)read_impact_case(in);
    const auto scene = analysis_scene(in, {});
    (void)parse_analysis(scene, path);
    (void)parse_master_curve(scene, path);
  });
  return 0;
}
