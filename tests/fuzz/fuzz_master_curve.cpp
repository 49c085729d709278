// Fuzzes the input of fit-master-curve: the NUL-separated parts of the input are psd.json files
// (at most 12), read and cross-checked by read_psd_files and then fitted. A fit may fail on a
// valid but degenerate set of cases (RunError, exit 1); that is an answer, not a finding.
#include <algorithm>

#include "fit/master_curve.hpp"
#include "fit/psd_cases.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dembreak;
  auto parts = fuzz::split_nul({reinterpret_cast<const char*>(data), size});
  parts.resize(std::min<std::size_t>(parts.size(), 12));
  std::vector<std::string> paths;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    paths.push_back(fuzz::temp_file("mc" + std::to_string(k), ".json"));
    fuzz::write_bytes(paths.back(), parts[k]);
  }
  fuzz::expect_input_error_only(
      [&] {
        const fit::PsdInputs in = fit::read_psd_files(paths, std::nullopt, std::nullopt);
        fit::MasterCurveOptions options;
        options.size = in.size;
        options.impact_number = in.impact_number;
        options.solver.max_iterations = 50;
        (void)fit::fit_master_curve(in.cases, options);
      },
      true);
  return 0;
}
