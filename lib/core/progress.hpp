#pragma once
// Long-running library functions report progress through this callback; they never print.
#include <functional>
#include <string>

namespace dembreak {
/// fraction in [0, 1]; `detail` is a short status ("t = 1.2e-3 s, 3.1e4 steps/s").
using ProgressFn = std::function<void(double fraction, const std::string& detail)>;
}  // namespace dembreak
