// Fuzzes the psd.json reader of fit-master-curve (docs/file-formats.md): JSON parsing and the
// impact case of one document, with and without particle_size / impact_number required.
#include "fit/psd_cases.hpp"
#include "fuzz_common.hpp"
#include "io/json_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dembreak;
  return fuzz::read_one_file(fuzz::as_bytes(data, size), "psd", ".json", [](const std::string& path) {
    const auto j = read_json(path);
    (void)fit::case_from_psd(j, path, false, false);
    (void)fit::case_from_psd(j, path, true, true);
  });
}
