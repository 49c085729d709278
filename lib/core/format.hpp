#pragma once
// Number formatting for messages and summary lines, written once for every component.
#include <cstdint>
#include <string>

namespace dembreak {
/// 25936 -> "25,936" (summary lines).
std::string thousands(std::int64_t n);
/// Shortest round-trip text of a double ("6e+07", "0.63"), as used in error messages.
std::string num(double x);
/// printf-style text of one number ("%.3f"), for summary lines.
std::string format_number(const char* format, double x);
/// `digits` significant digits ("%.*g": sig(1/3.) = "0.333", sig(0.0149, 2) = "0.015").
std::string sig(double x, int digits = 3);
/// `digits` digits after the point ("%.*f": fixed(0.6294, 3) = "0.629").
std::string fixed(double x, int digits);
/// Scientific with `digits` after the point ("%.*e": scientific(1.2e-5, 1) = "1.2e-05").
std::string scientific(double x, int digits);
}  // namespace dembreak
