// Fuzzes the psd.json reader of fit-master-curve (docs/file-formats.md): JSON parsing and the
// impact case of one document, with and without particle_size / impact_number required.
#include "fit/psd_cases.hpp"
#include "fuzz_common.hpp"
#include "io/json_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dembreak;
  static const std::string path = fuzz::temp_file("psd", ".json");
  fuzz::write_bytes(path, {reinterpret_cast<const char*>(data), size});
  fuzz::expect_input_error_only([&] {
    const auto j = read_json(path);
    (void)fit::case_from_psd(j, path, false, false);
    (void)fit::case_from_psd(j, path, true, true);
  });
  return 0;
}
