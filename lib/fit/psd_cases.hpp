#pragma once
// Reading the impact cases of the master curve from psd.json files (docs/file-formats.md, written by
// `size-distribution`): velocity, angle_deg, particle_size, impact_number, breakage_ratio and,
// when present and not null, damage_ratio; every other field is ignored.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fit/master_curve.hpp"

namespace dembreak::fit {

struct PsdCase {
  ImpactCase impact;
  std::optional<double> particle_size;   // x, m (absent when not needed: --size given)
  std::optional<double> impact_number;   // k
};

/// One psd.json document; InputError `<file>: <key>: <what>, got <value>` for a missing, non-numeric,
/// non-finite (null: how a NaN is written) or out-of-range field. `need_size`/`need_impact_number`
/// make particle_size/impact_number required.
PsdCase case_from_psd(const nlohmann::json& psd, const std::string& file, bool need_size, bool need_impact_number);

struct PsdInputs {
  std::vector<ImpactCase> cases;
  double size = 0;           // x for Eq. 26: --size, else the value all files agree on
  double impact_number = 0;  // k: --impact-number, else the common value
};

/// Reads every file; all must agree on particle_size and impact_number unless overridden.
PsdInputs read_psd_files(const std::vector<std::string>& paths, std::optional<double> size_override,
                         std::optional<double> impact_number_override);

}  // namespace dembreak::fit
