// Fuzzes read_sizes (sizes.h5; docs/file-formats.md) against a fixed, valid impact.h5 and
// fragments.h5 (tests/fuzz/sizes.{impact,fragments}.h5, those the seed corpus was fitted from).
#include "analysis/analysis_files.hpp"
#include "fuzz_common.hpp"

namespace {
struct Inputs {
  dembreak::ImpactState impact;
  dembreak::FragmentsData fragments;
};
const Inputs& inputs() {
  static const Inputs s = [] {
    Inputs in;
    const dembreak::H5Reader i(DEMBREAK_SOURCE_DIR "/tests/fuzz/sizes.impact.h5");
    in.impact = dembreak::read_impact_state(i);
    const dembreak::H5Reader f(DEMBREAK_SOURCE_DIR "/tests/fuzz/sizes.fragments.h5");
    in.fragments = dembreak::read_fragments(f, in.impact);
    return in;
  }();
  return s;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  dembreak::fuzz::no_hdf5_locking();
  (void)inputs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dembreak;
  static const std::string path = fuzz::temp_file("sizes", ".h5");
  fuzz::write_bytes(path, {reinterpret_cast<const char*>(data), size});
  fuzz::expect_input_error_only([&] {
    const H5Reader in(path);
    (void)read_sizes(in, inputs().fragments, inputs().impact);
  });
  return 0;
}
