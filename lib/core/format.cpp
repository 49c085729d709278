#include "core/format.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace dembreak {

std::string thousands(std::int64_t n) {
  std::string digits = std::to_string(n < 0 ? -n : n);
  std::string out;
  const int len = static_cast<int>(digits.size());
  for (int i = 0; i < len; ++i) {
    if (i > 0 && (len - i) % 3 == 0) out += ',';
    out += digits[static_cast<std::size_t>(i)];
  }
  return n < 0 ? "-" + out : out;
}

std::string num(double x) {
  char buf[40];
  // Shortest text that reads back as x; plain digits below 1e6 (90, not 9e+01), %g style above.
  const double a = std::fabs(x);
  const int start = (a >= 1 && a < 1e6) ? static_cast<int>(std::floor(std::log10(a))) + 1 : 1;
  for (int precision = start; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

std::string format_number(const char* format, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

namespace {
std::string with_precision(const char* format, int digits, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, digits, x);
  return buf;
}
}  // namespace

std::string sig(double x, int digits) { return with_precision("%.*g", digits, x); }
std::string fixed(double x, int digits) { return with_precision("%.*f", digits, x); }
std::string scientific(double x, int digits) { return with_precision("%.*e", digits, x); }

}  // namespace dembreak
