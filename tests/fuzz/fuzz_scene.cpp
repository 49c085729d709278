// Fuzzes the scene reader (docs/scene.md) with --set overrides: the input's bytes up to the first
// NUL are the scene file, each further NUL-separated part one KEY=VALUE override.
#include "core/scene.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dembreak;
  const auto parts = fuzz::split_nul({reinterpret_cast<const char*>(data), size});
  static const std::string path = fuzz::temp_file("scene", ".json");
  fuzz::write_bytes(path, parts[0]);
  const std::vector<std::string> overrides(parts.begin() + 1, parts.end());
  fuzz::expect_input_error_only([&] {
    const Scene scene = load_scene(path, overrides);
    // The analysis tools re-read the resolved scene recorded in impact.h5.
    (void)parse_analysis(scene.resolved, path);
    (void)parse_master_curve(scene.resolved, path);
  });
  return 0;
}
