#include "fit/master_curve_json.hpp"

#include <algorithm>
#include <cmath>

namespace dembreak::fit {
namespace {

nlohmann::ordered_json stage_json(const StageFit& s) {
  nlohmann::ordered_json j;
  for (std::size_t k = 0; k < s.names.size(); ++k) {
    j[s.names[k]] = s.values[k];
    j[s.names[k] + "_stderr"] = s.standard_errors[k];
    j[s.names[k] + "_ci95"] = {s.ci_low[k], s.ci_high[k]};
  }
  j["cases"] = s.cases;
  j["chi_squared"] = s.chi_squared;
  j["degrees_of_freedom"] = s.degrees_of_freedom;
  j["r_squared"] = s.r_squared;
  j["iterations"] = s.iterations;
  j["starts"] = s.starts;
  j["status"] = s.status;
  return j;
}

}  // namespace

nlohmann::ordered_json master_curve_json(const MasterCurveFit& fit, std::span<const ImpactCase> cases,
                                 const Provenance& provenance) {
  nlohmann::ordered_json j;
  j["model"] = "vogel-peukert";
  j["f_mat"] = fit.model.f_mat;
  j["f_mat_stderr"] = fit.normal.standard_error("f_mat");
  j["f_mat_ci95"] = {fit.normal.ci_low[0], fit.normal.ci_high[0]};
  j["w_min"] = fit.model.w_min;
  j["w_min_stderr"] = fit.normal.standard_error("w_min");
  j["w_min_ci95"] = {fit.normal.ci_low[1], fit.normal.ci_high[1]};
  j["psi"] = fit.psi;
  j["psi_stderr"] = fit.oblique ? fit.oblique->standard_error("psi") : 0.0;
  j["psi_ci95"] = fit.oblique ? nlohmann::ordered_json{fit.oblique->ci_low[0], fit.oblique->ci_high[0]}
                              : nlohmann::ordered_json{fit.psi, fit.psi};
  j["psi_fixed"] = fit.psi_fixed;
  j["particle_size"] = fit.model.size;
  j["impact_number"] = static_cast<long long>(fit.model.impact_number);
  j["r_squared_normal"] = fit.normal.r_squared;
  j["r_squared_oblique"] = fit.oblique ? nlohmann::ordered_json(fit.oblique->r_squared) : nlohmann::ordered_json(nullptr);
  j["r_squared_master"] = fit.r_squared_master;
  j["threshold_velocity"] = fit.threshold_velocity;
  j["units"] = {{"f_mat", "kg/(J m)"}, {"w_min", "J/kg"}, {"psi", "1"}, {"particle_size", "m"},
                {"threshold_velocity", "m/s"}, {"velocity", "m/s"}, {"angle_deg", "degree"}};
  j["stages"]["normal"] = stage_json(fit.normal);
  if (fit.oblique) j["stages"]["oblique"] = stage_json(*fit.oblique);
  if (fit.joint) {
    j["joint"] = stage_json(*fit.joint);
    const double w = fit.joint->value("w_min");
    j["joint"]["threshold_velocity"] = std::sqrt(2.0 * std::max(w, 0.0));
    if (fit.psi_fixed) j["joint"]["psi"] = fit.psi;
  }
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& c : cases) {
    nlohmann::ordered_json e{{"velocity", c.velocity},
                     {"angle_deg", c.angle_deg},
                     {"equivalent_velocity", equivalent_velocity(c.velocity, c.angle_deg, fit.psi)},
                     {"breakage_ratio", c.breakage_ratio},
                     {"predicted", breakage_probability(fit.model, specific_energy(c.velocity, c.angle_deg, fit.psi))},
                     {"file", c.file}};
    if (c.damage_ratio) e["damage_ratio"] = *c.damage_ratio;
    list.push_back(std::move(e));
  }
  j["cases"] = std::move(list);
  j["warnings"] = fit.warnings;
  j["provenance"] = nlohmann::ordered_json::parse(provenance.to_json().dump());
  return j;
}

}  // namespace dembreak::fit
