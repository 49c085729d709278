#pragma once
// fit-master-curve as a library call (docs/tools/fit-master-curve.md; the main parses the CLI and
// prints the summary): read the psd.json files, fit Eq. 26 with the equivalent velocity of
// Eq. 25, write master-curve.json and the requested figures atomically.
#include <optional>
#include <string>
#include <vector>

#include "fit/master_curve.hpp"

namespace dembreak::fit {

struct MasterCurveRequest {
  std::vector<std::string> inputs;      // psd.json files, one per impact case
  std::string output, command_line;     // master-curve.json
  std::optional<double> size;           // x of Eq. 26 for all cases (default: the inputs' particle_size)
  std::optional<double> impact_number;  // k of Eq. 26 for all cases (default: the inputs' impact_number)
  std::optional<double> fixed_psi;      // ψ given instead of fitted
  bool joint = false;                   // also fit f_Mat, W_min and ψ together
  std::vector<std::string> plots;       // figures to draw (.png, or .svg by the name's ending)
  SolverOptions solver;
};

struct MasterCurveReport {
  std::size_t cases = 0;
  MasterCurveFit fit;
};

/// The JSON and every figure appear only when all of them succeeded.
MasterCurveReport run_fit_master_curve(const MasterCurveRequest& request);

}  // namespace dembreak::fit
