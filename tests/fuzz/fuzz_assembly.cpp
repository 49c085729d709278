// Fuzzes read_assembly (assembly.h5, the input of simulate; docs/file-formats.md) with the tiny scene.
#include "core/scene.hpp"
#include "fuzz_common.hpp"
#include "sim/assembly.hpp"

namespace {
const dembreak::Scene& scene() {
  static const dembreak::Scene s = dembreak::load_scene(DEMBREAK_SOURCE_DIR "/data/scenes/tiny.json");
  return s;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) { return dembreak::fuzz::initialize_hdf5(scene); }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return dembreak::fuzz::read_one_file(dembreak::fuzz::as_bytes(data, size), "assembly", ".h5",
                                       [](const std::string& path) { (void)dembreak::read_assembly(path, scene()); });
}
