#pragma once
// Typed errors: library code throws, the tool mains map them to exit codes (DESIGN §2).
#include <stdexcept>
#include <string>

namespace dembreak {

/// Bad usage or bad input: unreadable or invalid file, a field out of range. Exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The run failed: numerical instability, I/O failure while writing. Exit code 1.
struct RunError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace dembreak
