#pragma once
// The energy balance of a run (docs/physics.md "Energy bookkeeping"): kinetic + bond strain +
// contact elastic + dissipated − work of external forces (gravity, moving walls) stays equal to its
// value at t = 0 up to the integrator's error. The ledger keeps the samples and their error.
#include <vector>

namespace dembreak {

struct EnergySample {
  double time = 0, kinetic = 0, bond = 0, contact = 0, dissipated = 0, work = 0, total = 0;
};

class EnergyLedger {
 public:
  /// Records a sample (its total is set here: kinetic + bond + contact + dissipated − work) and
  /// returns its relative error |E_total − E_total(0)| / max(E_kin(0) + |work|, 1e-30 J); the
  /// first sample is the reference and has error 0.
  double record(EnergySample sample);
  const std::vector<EnergySample>& samples() const { return samples_; }
  const EnergySample& first() const { return samples_.front(); }
  /// The largest error recorded so far.
  double max_error() const { return max_error_; }

 private:
  std::vector<EnergySample> samples_;
  double reference_kinetic_ = 0, max_error_ = 0;
};

}  // namespace dembreak
