#pragma once
// What every tool main shares (docs/architecture.md, "Conventions"): CLI11 parsing with --help,
// --version and --debug, the scene options (--set), and one top-level catch that prints
// `<tool>: error: <message>` and maps InputError → 2, RunError and anything else → 1. An error
// about a library parameter (core/errors.hpp: ParameterInfo) is shown under the option that set it.
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/scene.hpp"

namespace dembreak::cli {

class Tool {
 public:
  Tool(std::string name, std::string description);

  CLI::App& app() { return app_; }
  const std::string& name() const { return name_; }

  /// Adds the positional SCENE argument and `--set KEY=VALUE` (repeatable).
  void add_scene_options();
  /// Adds a required positional input file `name` (shown as NAME in --help).
  void add_input(const std::string& name, std::string& path, std::string what);
  /// Adds `--set KEY=VALUE` (repeatable) collecting into `overrides`.
  void add_override_option(std::vector<std::string>& overrides, std::string what);
  /// Adds `-o,--output FILE` (required).
  void add_output_option(std::string what);
  /// Further files the tool writes (asked for after parsing; empty strings are skipped).
  void also_writes(std::function<std::vector<std::string>()> paths);
  /// A folder the tool creates or writes into (asked for after parsing; "" for none).
  void also_creates_folder(std::function<std::string()> folder);
  /// Loads the scene named on the command line with its overrides (after parsing).
  Scene load_scene() const;

  const std::string& output() const { return output_; }
  const std::string& command_line() const { return command_line_; }

  /// Names the option that sets the library parameter `parameter` when it is not the parameter's
  /// own name in kebab case (fixed_psi → --fix-psi; debris_cut → --debris-cut needs no call).
  void name_parameter(const std::string& parameter, const std::string& option);
  /// The text of `e` as the user should read it: a ParameterInfo error as `<option>: <message>`.
  std::string describe(const std::exception& e) const;

  /// Parses argv, checks that every output (the -o file, also_writes, also_creates_folder) can be
  /// written (exit 2 naming the path when not: a mistyped folder is found before the work, not
  /// after it), then runs `body`; returns the exit code. Exit codes are listed in --help.
  int run(int argc, char** argv, const std::function<void()>& body);
  /// `run` for a tool whose body returns its one-line summary: prints `<tool>: <summary>, <t> s`
  /// on stdout, t the body's wall time.
  int run_summarised(int argc, char** argv, const std::function<std::string()>& body);

 private:
  std::string name_;
  CLI::App app_;
  std::string scene_path_;
  std::vector<std::string> overrides_;
  std::string output_;
  std::string command_line_;
  std::vector<std::function<std::vector<std::string>()>> extra_outputs_;
  std::vector<std::function<std::string()>> extra_folders_;
  bool debug_ = false;
  void check_outputs() const;
  std::vector<std::pair<std::string, std::string>> parameter_options_;
};

/// Prints the one-line success summary on stdout (`pack: 25,936 spheres, …`).
void summary(const std::string& tool, const std::string& text);
/// Seconds since `start` (steady clock), for summaries.
double seconds_since(const std::chrono::steady_clock::time_point& start);

}  // namespace dembreak::cli
