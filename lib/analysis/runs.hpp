#pragma once
// The three analysis tools as library calls (the mains only parse the CLI and print the summary):
// read and check the inputs, compute, write the outputs atomically (docs/architecture.md,
// "Data path of each tool").
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace dembreak {

struct LabelReport {
  std::size_t particles = 0, bonds = 0, intact_bonds = 0, fragments = 0, singletons = 0;
  double largest_mass_fraction = 0;
  std::string vtu, pvd;  // the ParaView files written next to the output
};
/// label-fragments: fragments.h5 plus <stem>.vtu and <stem>.pvd of the final state.
LabelReport run_label_fragments(const std::string& impact_path, const std::string& output,
                                const std::string& command_line);

struct FitRequest {
  std::string impact, fragments, output, command_line;
  std::optional<double> alpha;         // --alpha, overrides analysis.alpha
  std::optional<std::string> method;   // --method, overrides analysis.ellipsoid_method
  std::vector<std::string> overrides;  // --set analysis.*=… / master_curve.*=…
};
struct FitReport {
  std::size_t fragments = 0, surface = 0, too_few = 0, not_ellipsoid = 0, implausible = 0;
  double l0 = 0, alpha = 0;
  std::string method, l0_method;
};
/// fit-ellipsoid: sizes.h5 with semi-axes, D1, D2 (Eq. 18) per fragment and l0.
FitReport run_fit_ellipsoid(const FitRequest& request);

struct PsdRequest {
  std::string impact, fragments, sizes, output, command_line;
  std::optional<double> debris_cut;  // --debris-cut, overrides analysis.debris_cut
  std::vector<std::string> overrides;
};
/// size-distribution: the psd.json document (docs/file-formats.md, docs/psd.schema.json), written to
/// request.output and returned.
nlohmann::json run_size_distribution(const PsdRequest& request);

}  // namespace dembreak
