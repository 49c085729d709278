#include "sim/energy_ledger.hpp"

#include <algorithm>
#include <cmath>

namespace dembreak {

double EnergyLedger::record(EnergySample e) {
  e.total = e.kinetic + e.bond + e.contact + e.dissipated - e.work;
  samples_.push_back(e);
  if (samples_.size() == 1) {
    reference_kinetic_ = e.kinetic;
    return 0;
  }
  const double scale = std::max(reference_kinetic_ + std::abs(e.work), 1e-30);
  const double error = std::abs(e.total - samples_.front().total) / scale;
  max_error_ = std::max(max_error_, error);
  return error;
}

}  // namespace dembreak
