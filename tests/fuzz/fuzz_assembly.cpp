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

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  dembreak::fuzz::no_hdf5_locking();
  (void)scene();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dembreak;
  static const std::string path = fuzz::temp_file("assembly", ".h5");
  fuzz::write_bytes(path, {reinterpret_cast<const char*>(data), size});
  fuzz::expect_input_error_only([&] { (void)read_assembly(path, scene()); });
  return 0;
}
