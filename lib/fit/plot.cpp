#include "fit/plot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "fit/plot_script.hpp"  // generated from pipelines/plot_master_curve.gp

extern char** environ;

namespace dembreak::fit {
namespace {

std::string gnuplot_string(const std::string& s) {  // a single-quoted gnuplot string
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string with_error(double value, double error, int digits) {
  return fixed(value, digits) + (std::isfinite(error) && error > 0 ? " ± " + fixed(error, digits) : "");
}

}  // namespace

std::string master_curve_plot_script(const MasterCurveFit& fit, std::span<const ImpactCase> cases,
                                     const std::string& png_path) {
  std::map<double, std::vector<const ImpactCase*>, std::greater<>> by_angle;  // 90° first, as Fig. 20
  double v_max = 0;
  for (const auto& c : cases) {
    by_angle[c.angle_deg].push_back(&c);
    v_max = std::max(v_max, equivalent_velocity(c.velocity, c.angle_deg, fit.psi));
  }
  std::ostringstream s;
  s.precision(10);
  s << "out = " << gnuplot_string(png_path) << "\n";
  std::string angles;
  for (const auto& [angle, list] : by_angle) {
    std::ostringstream a;
    a << angle;
    if (!angles.empty()) angles += ' ';
    angles += a.str();
  }
  s << "angles = " << gnuplot_string(angles) << "\n";
  const double f_err = fit.normal.standard_error("f_mat"), w_err = fit.normal.standard_error("w_min");
  const double psi_err = fit.oblique ? fit.oblique->standard_error("psi") : 0.0;
  const std::string text = "f_{Mat} = " + with_error(fit.model.f_mat, f_err, 4) + " kg/(J·m)\n" +
                           "W_{m,min} = " + with_error(fit.model.w_min, w_err, 1) + " J/kg\n" +
                           "|ψ| = " + with_error(fit.psi, psi_err, 3) + (fit.psi_fixed ? " (fixed)" : "") + "\n" +
                           "x = " + fixed(fit.model.size, 3) + " m, k = " + fixed(fit.model.impact_number, 0) + "\n" +
                           "R^2 = " + fixed(fit.r_squared_master, 3) + " (all cases)";
  std::string escaped;  // gnuplot double-quoted string: newlines as \n
  for (char c : text) escaped += c == '\n' ? std::string("\\n") : c == '"' ? std::string("\\\"") : std::string(1, c);
  s << "fit_text = \"" << escaped << "\"\n";
  s << "v_threshold = " << fit.threshold_velocity << "\n";
  s << "$cases << EOD\n";
  bool first = true;
  for (const auto& [angle, list] : by_angle) {
    if (!first) s << "\n\n";
    first = false;
    for (const ImpactCase* c : list)
      s << equivalent_velocity(c->velocity, c->angle_deg, fit.psi) << " " << c->breakage_ratio << "\n";
  }
  s << "EOD\n$curve << EOD\n";
  const double v_end = 1.05 * std::max(v_max, fit.threshold_velocity);
  for (int i = 0; i <= 400; ++i) {
    const double v = v_end * i / 400.0;
    s << v << " " << breakage_probability(fit.model, 0.5 * v * v) << "\n";
  }
  s << "EOD\n" << kPlotMasterCurveScript;
  return s.str();
}

void run_gnuplot(const std::string& script) {
  namespace fs = std::filesystem;
  std::string dir_template = (fs::temp_directory_path() / "dembreak-plot-XXXXXX").string();
  if (!::mkdtemp(dir_template.data())) throw ParameterRunError("plot", "cannot create a temporary folder: " + std::string(std::strerror(errno)));
  const fs::path dir = dir_template;
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{dir};
  const std::string script_path = (dir / "master-curve.gp").string(), log_path = (dir / "gnuplot.log").string();
  {
    std::ofstream f(script_path);
    f << script;
    if (!f) throw ParameterRunError("plot", "cannot write " + script_path);
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::string prog = "gnuplot", arg = script_path;
  char* argv[] = {prog.data(), arg.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw ParameterRunError("plot", "cannot run gnuplot (" + std::string(std::strerror(rc)) +
                   "): install it (Debian: apt-get install gnuplot-nox) and put it on PATH, or ask for no plot");
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw ParameterRunError("plot", "lost the gnuplot process: " + std::string(std::strerror(errno)));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream log(log_path);
    std::stringstream text;
    text << log.rdbuf();
    std::string msg = text.str();
    if (msg.size() > 600) msg = msg.substr(0, 600) + "…";
    throw ParameterRunError("plot", "gnuplot failed (" +
                   (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status)) : std::string("killed")) +
                   "): " + msg);
  }
}

void check_figure_complete(const std::string& path, const std::string& target, bool svg) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  std::string bytes = text.str();
  bool whole = false;
  if (svg) {
    while (!bytes.empty() && std::isspace(static_cast<unsigned char>(bytes.back()))) bytes.pop_back();
    whole = bytes.size() >= 6 && bytes.compare(bytes.size() - 6, 6, "</svg>") == 0;
  } else {
    static const std::string iend("IEND\xae\x42\x60\x82", 8);
    whole = bytes.size() >= 16 && bytes.compare(0, 4, "\x89PNG") == 0 && bytes.compare(bytes.size() - 8, 8, iend) == 0;
  }
  if (whole) return;
  // gnuplot gives no reason; a truncated figure on a (nearly) full file system has this one.
  struct statvfs fs {};
  const auto folder = std::filesystem::path(path).parent_path();
  const bool full = ::statvfs(folder.empty() ? "." : folder.c_str(), &fs) == 0 &&
                    static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize) < 1 << 20;
  throw RunError(target + ": gnuplot wrote an incomplete figure (" + std::to_string(bytes.size()) + " bytes)" +
                 (full ? ": No space left on device" : ""));
}

}  // namespace dembreak::fit
