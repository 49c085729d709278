#include "cli/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace dembreak::cli {

StderrProgress::StderrProgress(std::string tool, double delay, double plain_interval)
    : tool_(std::move(tool)),
      delay_(delay),
      plain_interval_(plain_interval),
      tty_(::isatty(2) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

StderrProgress::~StderrProgress() {
  if (live_shown_) std::fputs("\n", stderr);
}

void StderrProgress::update(double fraction, const std::string& detail) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < delay_) return;
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 0.25 : plain_interval_)) return;
  last_ = now;
  const double eta = fraction > 1e-6 ? elapsed * (1 - fraction) / fraction : 0.0;
  char line[512];
  std::snprintf(line, sizeof line, "%s: %5.1f%%  %s  elapsed %.0f s, ETA %.0f s", tool_.c_str(), 100 * fraction,
                detail.c_str(), elapsed, eta);
  if (tty_) {
    std::fprintf(stderr, "\r%s\033[K", line);
    live_shown_ = true;
  } else {
    std::fprintf(stderr, "%s\n", line);
  }
  std::fflush(stderr);
}

}  // namespace dembreak::cli
