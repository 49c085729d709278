#pragma once
#include <chrono>
#include <string>

#include "core/progress.hpp"

namespace dembreak::cli {

/// Progress on stderr (docs/architecture.md, "Conventions"): a live line with percentage and ETA on a terminal, a plain
/// line every `plain_interval` seconds otherwise. Silent for runs shorter than `delay` seconds.
class StderrProgress {
 public:
  explicit StderrProgress(std::string tool, double delay = 2.0, double plain_interval = 10.0);
  ~StderrProgress();  // ends a live line
  void update(double fraction, const std::string& detail);
  ProgressFn callback() {
    return [this](double f, const std::string& d) { update(f, d); };
  }

 private:
  std::string tool_;
  double delay_, plain_interval_;
  bool tty_;
  bool live_shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace dembreak::cli
