#include "analysis/runs.hpp"
#include "cli/tool.hpp"
#include "core/format.hpp"

int main(int argc, char** argv) {
  using namespace dembreak;
  cli::Tool tool("fit-ellipsoid",
                 "Semi-axes a >= b >= c of each fragment's equivalent ellipsoid and its sizes D1, D2 (Eq. 18), "
                 "and l0 = D2 of the intact body at t = 0");
  FitRequest rq;
  tool.add_input("impact", rq.impact, "impact.h5 from simulate");
  tool.add_input("fragments", rq.fragments, "fragments.h5 from label-fragments");
  tool.add_output_option("sizes.h5 to write");
  tool.app().add_option("--alpha", rq.alpha,
                        "alpha of Eq. 18, in (0, 1] (default: the scene's analysis.alpha, else 0.9)");
  tool.app()
      .add_option("--method", rq.method,
                  "moments: mass-moment ellipsoid; surface: least-squares quadric through the convex hull of the "
                  "sphere surfaces, moments below 10 particles (default: analysis.ellipsoid_method, else moments)")
      ->check(CLI::IsMember({"moments", "surface"}));
  tool.add_override_option(rq.overrides, "Override an analysis.* or master_curve.* key of the impact file's scene");
  return tool.run_summarised(argc, argv, [&] {
    rq.command_line = tool.command_line();
    rq.output = tool.output();
    const auto r = run_fit_ellipsoid(rq);
    std::string text = thousands(static_cast<std::int64_t>(r.fragments)) + " fragments, method " + r.method;
    if (r.method == "surface")
      text += " (" + thousands(static_cast<std::int64_t>(r.surface)) + " surface fits; moments for " +
              thousands(static_cast<std::int64_t>(r.too_few)) + " below 10 particles, " +
              thousands(static_cast<std::int64_t>(r.not_ellipsoid)) + " non-ellipsoid quadrics, " +
              thousands(static_cast<std::int64_t>(r.implausible)) + " implausible fits)";
    return text + ", alpha " + sig(r.alpha) + ", l0 " + sig(r.l0) + " m (" + r.l0_method + ")";
  });
}
