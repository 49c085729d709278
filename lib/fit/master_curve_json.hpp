#pragma once
// master-curve.json (docs/file-formats.md; schema in docs/master-curve.schema.json).
#include <span>

#include <nlohmann/json.hpp>

#include "fit/master_curve.hpp"
#include "io/provenance.hpp"

namespace dembreak::fit {

/// The output document, keys in reading order (write it with write_text_atomic(dump(2))): estimates with standard errors and 95 % intervals, R² of each stage, the
/// threshold velocity, per-case v_eq and prediction, the joint fit when run, and `provenance`.
nlohmann::ordered_json master_curve_json(const MasterCurveFit& fit, std::span<const ImpactCase> cases,
                                 const Provenance& provenance);

}  // namespace dembreak::fit
