// Fuzzes read_fragments (fragments.h5; docs/file-formats.md) against a fixed, valid impact.h5
// (tests/fuzz/fragments.impact.h5, the one the seed corpus was labelled from).
#include "analysis/analysis_files.hpp"
#include "fuzz_common.hpp"

namespace {
const dembreak::ImpactState& impact() {
  static const dembreak::ImpactState s =
      dembreak::read_impact_state(dembreak::H5Reader(DEMBREAK_SOURCE_DIR "/tests/fuzz/fragments.impact.h5"));
  return s;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) { return dembreak::fuzz::initialize_hdf5(impact); }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dembreak;
  return fuzz::read_one_file(fuzz::as_bytes(data, size), "fragments", ".h5",
                             [](const std::string& path) { (void)read_fragments(H5Reader(path), impact()); });
}
