#pragma once
#include <cstdint>
#include <string>

namespace dembreak {
/// 25936 -> "25,936" (summary lines).
std::string thousands(std::int64_t n);
/// Shortest round-trip text of a double ("6e+07", "0.63"), as used in error messages.
std::string num(double x);
/// printf-style text of one number ("%.3f"), for summary lines.
std::string format_number(const char* format, double x);
}  // namespace dembreak
