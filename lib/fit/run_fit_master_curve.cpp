#include "fit/run_fit_master_curve.hpp"

#include <memory>

#include "fit/master_curve_json.hpp"
#include "fit/plot.hpp"
#include "fit/psd_cases.hpp"
#include "io/atomic_file.hpp"
#include "io/provenance.hpp"

namespace dembreak::fit {

MasterCurveReport run_fit_master_curve(const MasterCurveRequest& rq) {
  const PsdInputs in = read_psd_files(rq.inputs, rq.size, rq.impact_number);
  MasterCurveReport report{in.cases.size(),
                           fit_master_curve(in.cases, {in.size, in.impact_number, rq.fixed_psi, rq.joint, rq.solver})};
  Provenance prov = make_provenance("fit-master-curve", rq.command_line, nullptr);
  prov.parameters["inputs"] = rq.inputs;
  const auto doc = master_curve_json(report.fit, in.cases, prov);

  std::vector<std::unique_ptr<AtomicFile>> figures;  // figures and JSON appear only when all succeeded
  for (const auto& plot : rq.plots) {
    figures.push_back(std::make_unique<AtomicFile>(plot));
    const bool svg = plot.size() >= 4 && plot.compare(plot.size() - 4, 4, ".svg") == 0;
    run_gnuplot(std::string("fmt = '") + (svg ? "svg" : "png") + "'\n" +
                master_curve_plot_script(report.fit, in.cases, figures.back()->temp_path()));
    check_figure_complete(figures.back()->temp_path(), plot, svg);
  }
  write_text_atomic(rq.output, doc.dump(2) + "\n");  // NaN/inf (undetermined) are written as null
  for (auto& f : figures) f->commit();
  return report;
}

}  // namespace dembreak::fit
