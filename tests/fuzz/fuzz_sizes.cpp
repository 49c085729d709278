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
    using dembreak::H5Reader;
    Inputs in;
    in.impact = dembreak::read_impact_state(H5Reader(DEMBREAK_SOURCE_DIR "/tests/fuzz/sizes.impact.h5"));
    in.fragments = dembreak::read_fragments(H5Reader(DEMBREAK_SOURCE_DIR "/tests/fuzz/sizes.fragments.h5"), in.impact);
    return in;
  }();
  return s;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) { return dembreak::fuzz::initialize_hdf5(inputs); }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dembreak;
  return fuzz::read_one_file(fuzz::as_bytes(data, size), "sizes", ".h5", [](const std::string& path) {
    (void)read_sizes(H5Reader(path), inputs().fragments, inputs().impact);
  });
}
