#pragma once
// Typed errors: library code throws, the tool mains map them to exit codes (docs/architecture.md,
// "Conventions").
#include <stdexcept>
#include <string>
#include <utility>

namespace dembreak {

/// Bad usage or bad input: unreadable or invalid file, a field out of range. Exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The run failed: numerical instability, I/O failure while writing. Exit code 1.
struct RunError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// What an error about a caller-supplied parameter carries besides its text: the parameter's
/// library name (a request field such as "alpha" or "debris_cut") and the message without it.
/// The library never names a command-line option; the tool layer (cli::Tool) puts the option
/// that set the parameter in front of `message` ("--debris-cut: must be > 0, got -1").
struct ParameterInfo {
  ParameterInfo(std::string parameter_name, std::string text)
      : parameter(std::move(parameter_name)), message(std::move(text)) {}
  virtual ~ParameterInfo() = default;
  std::string parameter, message;
};

/// A bad parameter value: `<parameter>: <message>`. Exit code 2.
struct ParameterError : InputError, ParameterInfo {
  ParameterError(const std::string& parameter_name, const std::string& text)
      : InputError(parameter_name + ": " + text), ParameterInfo(parameter_name, text) {}
};

/// A run that failed on what a parameter asked for (e.g. the plot a `plot` file asked for). Exit code 1.
struct ParameterRunError : RunError, ParameterInfo {
  ParameterRunError(const std::string& parameter_name, const std::string& text)
      : RunError(parameter_name + ": " + text), ParameterInfo(parameter_name, text) {}
};

}  // namespace dembreak
