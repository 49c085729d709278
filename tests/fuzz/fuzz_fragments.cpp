// Fuzzes read_fragments (fragments.h5; docs/file-formats.md) against a fixed, valid impact.h5
// (tests/fuzz/fragments.impact.h5, the one the seed corpus was labelled from).
#include "analysis/analysis_files.hpp"
#include "fuzz_common.hpp"

namespace {
const dembreak::ImpactState& impact() {
  static const dembreak::ImpactState s = [] {
    const dembreak::H5Reader in(DEMBREAK_SOURCE_DIR "/tests/fuzz/fragments.impact.h5");
    return dembreak::read_impact_state(in);
  }();
  return s;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  dembreak::fuzz::no_hdf5_locking();
  (void)impact();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dembreak;
  static const std::string path = fuzz::temp_file("fragments", ".h5");
  fuzz::write_bytes(path, {reinterpret_cast<const char*>(data), size});
  fuzz::expect_input_error_only([&] {
    const H5Reader in(path);
    (void)read_fragments(in, impact());
  });
  return 0;
}
