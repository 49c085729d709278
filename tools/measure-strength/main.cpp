// measure-strength test.h5 -o strength.json: UCS or BTS, peak force, strain at peak and secant
// modulus of a platen test (docs/tools/measure-strength.md).
#include "analysis/runs.hpp"
#include "analysis/strength.hpp"
#include "cli/tool.hpp"
#include "core/format.hpp"

int main(int argc, char** argv) {
  using namespace dembreak;
  cli::Tool tool("measure-strength",
                 "Peak platen force, strength (UCS = F/(pi D^2/4) or BTS = 2F/(pi D t)), strain at peak, secant modulus "
                 "at half the peak and failure modes of a platen test, as strength.json");
  std::string input;
  tool.add_input("test", input, "test.h5 from simulate with a loading scene (/loading/*)");
  tool.add_output_option("strength.json to write");
  return tool.run_summarised(argc, argv, [&] {
    const auto j = run_measure_strength(input, tool.output(), tool.command_line());
    const auto value = [&](const char* key) { return sig(j[key].get<double>()); };
    return j["strength_name"].get<std::string>() + " " + sig(j["strength"].get<double>() / 1e6) + " MPa (peak force " +
           value("peak_force") + " N at strain " + value("strain_at_peak") + ", top/bottom imbalance " +
           value("force_imbalance_at_peak") + ")" +
           (j["peak_reached"] == false
                ? ", stopped by " + j["stop_reason"].get<std::string>() + " before the force dropped: a lower bound"
                : std::string());
  });
}
