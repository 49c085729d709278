#include "cli/tool.hpp"

#include <cctype>
#include <cstdio>
#include <iostream>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "dembreak/version.hpp"
#include "io/atomic_file.hpp"

namespace dembreak::cli {

Tool::Tool(std::string name, std::string description) : name_(std::move(name)), app_(std::move(description), name_) {
  app_.set_version_flag("--version", std::string("dembreak ") + version + " (" + git_commit() + ")");
  app_.add_flag("--debug", debug_, "Re-throw errors instead of mapping them to exit codes (for a debugger)");
  app_.footer(
      "Units: SI (m, kg, s, Pa, m/s); angles in degrees.\n"
      "Exit codes: 0 success; 1 the run failed (numerical instability, I/O error);\n"
      "            2 bad usage or bad input (unreadable or invalid file, a field out of range).");
  app_.get_formatter()->column_width(34);
}

void Tool::add_scene_options() {
  app_.add_option("scene", scene_path_, "Scene file (JSON, see docs/scene.md)")->required()->type_name("SCENE");
  add_override_option(overrides_,
                      "Override a scene key, e.g. --set numerics.time_step_factor=0.1 (repeatable; validated like "
                      "the file and recorded in the output's provenance)");
}

void Tool::add_input(const std::string& name, std::string& path, std::string what) {
  std::string upper = name;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  app_.add_option(name, path, std::move(what))->required()->type_name(upper);
}

void Tool::add_override_option(std::vector<std::string>& overrides, std::string what) {
  app_.add_option("--set", overrides, std::move(what))->type_name("KEY=VALUE")->take_all()->allow_extra_args(false);
}

void Tool::add_output_option(std::string what) {
  app_.add_option("-o,--output", output_, std::move(what))->required()->type_name("FILE");
}

void Tool::also_writes(std::function<std::vector<std::string>()> paths) { extra_outputs_.push_back(std::move(paths)); }

void Tool::also_creates_folder(std::function<std::string()> folder) { extra_folders_.push_back(std::move(folder)); }

void Tool::check_outputs() const {
  if (!output_.empty()) check_output_path(output_);
  for (const auto& paths : extra_outputs_)
    for (const auto& p : paths())
      if (!p.empty()) check_output_path(p);
  for (const auto& folder : extra_folders_)
    if (const auto f = folder(); !f.empty()) check_output_folder(f);
}

Scene Tool::load_scene() const { return dembreak::load_scene(scene_path_, overrides_); }

void Tool::name_parameter(const std::string& parameter, const std::string& option) {
  parameter_options_.emplace_back(parameter, option);
}

std::string Tool::describe(const std::exception& e) const {
  const auto* p = dynamic_cast<const ParameterInfo*>(&e);
  if (!p) return e.what();
  for (const auto& [parameter, option] : parameter_options_)
    if (parameter == p->parameter) return option + ": " + p->message;
  std::string option = "--" + p->parameter;
  for (char& c : option)
    if (c == '_') c = '-';
  if (app_.get_option_no_throw(option)) return option + ": " + p->message;
  return e.what();
}

int Tool::run(int argc, char** argv, const std::function<void()>& body) {
  for (int i = 0; i < argc; ++i) {
    if (i) command_line_ += ' ';
    command_line_ += argv[i];
  }
  try {
    app_.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app_.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app_.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << name_ << ": error: " << e.what() << "\n" << "Usage: see '" << name_ << " --help'\n";
    return 2;
  }
  if (debug_) {
    check_outputs();
    body();
    return 0;
  }
  try {
    check_outputs();
    body();
    return 0;
  } catch (const InputError& e) {
    std::cerr << name_ << ": error: " << describe(e) << "\n";
    return 2;
  } catch (const RunError& e) {
    std::cerr << name_ << ": error: " << describe(e) << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << name_ << ": error: " << e.what() << "\n";
    return 1;
  }
}

int Tool::run_summarised(int argc, char** argv, const std::function<std::string()>& body) {
  return run(argc, argv, [&] {
    const auto start = std::chrono::steady_clock::now();
    const std::string text = body();
    summary(name_, text + ", " + sig(seconds_since(start)) + " s");
  });
}

void summary(const std::string& tool, const std::string& text) {
  std::cout << tool << ": " << text << std::endl;
}

double seconds_since(const std::chrono::steady_clock::time_point& start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace dembreak::cli
