// Reference data per force law (tests/reference/README.md): one JSON per law with its parameters,
// the inputs of each case, the expected loads and the tolerance `epsilon`. The runner evaluates
// the law through its public API (lib/physics/ebpm.hpp, hertz_mindlin.hpp) and compares every
// value. A case with a `theory` key is also checked, stored values and code alike, against a closed
// form the runner computes itself from the parameters (Timoshenko beam theory for the bond,
// Johnson's Contact Mechanics and the EDEM damping for the contacts), never through the code under
// test: the file is a regression guard whose first values are verified.
//
// Usage: reference_runner FILE.json              compare (exit 0 when all values agree, 1 otherwise)
//        reference_runner FILE.json --regenerate rewrite the expected values from the code (the
//                                                theory checks must still pass; review the diff)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "core/sphere.hpp"
#include "physics/ebpm.hpp"
#include "physics/hertz_mindlin.hpp"

using namespace dembreak;
using nlohmann::json;

namespace {

using Values = std::map<std::string, std::vector<double>>;  // output name -> components

std::vector<double> vec(const json& j) { return j.get<std::vector<double>>(); }
Vec3 vec3(const json& j) {
  const auto v = vec(j);
  return Vec3(v.at(0), v.at(1), v.at(2));
}
std::vector<double> of(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// ---- bond:ebpm ---------------------------------------------------------------------------------

ebpm::Stiffness bond_stiffness(const json& p) {
  return ebpm::make_stiffness(p.at("youngs_modulus"), p.at("poisson_ratio"), p.at("bond_radius"), p.at("length"),
                              p.at("shear_form_factor"));
}

/// The law: F = K Δu from zero load (Eq. 6), the strain energy and the stresses of Eqs 9–13.
Values bond_law(const json& p, const json& c) {
  const auto k = bond_stiffness(p);
  ebpm::Dof12 du{};
  const auto in = vec(c.at("du"));
  for (std::size_t i = 0; i < 12; ++i) du[i] = in.at(i);
  const auto F = ebpm::load_increment(k, du);
  const auto s = ebpm::stresses(k, F);
  return {{"loads", std::vector<double>(F.begin(), F.end())},
          {"strain_energy", {ebpm::strain_energy(k, F)}},
          {"stresses", {s.tension, s.compression, s.shear}}};
}

/// Timoshenko beam theory from E, ν, r_b, L, f_s alone: A = π r², I = π r⁴/4, J = 2I,
/// G = E/(2(1 + ν)), Φ = 12 f_s E I/(G A L²) (Przemieniecki, Theory of Matrix Structural Analysis,
/// §5.6). Each case displaces one end and holds the other fixed.
Values bond_theory(const json& p, const json& c) {
  const double E = p.at("youngs_modulus"), nu = p.at("poisson_ratio"), r = p.at("bond_radius"), L = p.at("length"),
               fs = p.at("shear_form_factor");
  const double A = std::numbers::pi * r * r, I = std::numbers::pi * r * r * r * r / 4, J = 2 * I;
  const double G = E / (2 * (1 + nu)), Phi = 12 * fs * E * I / (G * A * L * L);
  const auto du = vec(c.at("du"));
  const std::string kind = c.at("theory");
  std::vector<double> F(12, 0.0);
  double energy = 0, tension = 0, compression = 0, shear = 0;
  if (kind == "axial") {  // B moved by Δ along the axis: N = E A Δ/L, tension > 0
    const double N = E * A * du[6] / L;
    F[6] = N, F[0] = -N;
    energy = 0.5 * N * du[6];
    tension = N / A, compression = -N / A;
  } else if (kind == "shear") {  // B moved by δ along ŷ, both ends clamped against rotation
    const double V = 12 * E * I * du[7] / (L * L * L * (1 + Phi)), M = 6 * E * I * du[7] / (L * L * (1 + Phi));
    F[7] = V, F[1] = -V, F[5] = -M, F[11] = -M;  // the moments about ẑ that hold the ends
    energy = 0.5 * V * du[7];
    tension = compression = r * M / I;  // the bending stress at the extreme fibre
    shear = 4 * V / (3 * A);            // the peak shear stress of a circular section
  } else if (kind == "rotation") {  // B turned by θ about ẑ, A clamped
    const double th = du[11];
    const double MB = (4 + Phi) * E * I * th / (L * (1 + Phi)), MA = (2 - Phi) * E * I * th / (L * (1 + Phi)),
                 V = 6 * E * I * th / (L * L * (1 + Phi));
    F[11] = MB, F[5] = MA, F[1] = V, F[7] = -V;
    energy = 0.5 * MB * th;
    tension = compression = r * std::max(std::abs(MA), std::abs(MB)) / I;
    shear = 4 * std::abs(V) / (3 * A);
  } else if (kind == "torsion") {  // B twisted by θ about the axis: T = G J θ/L
    const double T = G * J * du[9] / L;
    F[9] = T, F[3] = -T;
    energy = 0.5 * T * du[9];
    shear = std::abs(T) * r / J;  // Eq. 13's |M_x| r/(2I) is the torsional stress T r/J
  } else if (kind == "rigid") {  // a rigid motion of the pair: no load at all
  } else {
    throw std::runtime_error("unknown theory '" + kind + "'");
  }
  Values out{{"loads", F}, {"strain_energy", {energy}}, {"stresses", {tension, compression, shear}}};
  // Zero in theory is zero up to the rounding of terms of the size a deformation of this
  // magnitude produces: those sizes are the floors of the comparison.
  double u = 0, th = 0;
  for (int i : {0, 1, 2, 6, 7, 8}) u = std::max(u, std::abs(du[static_cast<std::size_t>(i)]));
  for (int i : {3, 4, 5, 9, 10, 11}) th = std::max(th, std::abs(du[static_cast<std::size_t>(i)]));
  const double load = E * A * u / L + E * I * th / (L * L) + E * I * th / L;
  out["_floor:loads"] = {load};
  out["_floor:stresses"] = {load / A + load * r / I};
  out["_floor:strain_energy"] = {load * (u + th * L)};
  return out;
}

// ---- contact:hertz-mindlin and plate:hertz-mindlin ------------------------------------------------

/// The pair constants through the law's own API (plate: R₂, m₂ → ∞).
hm::Pair pair_of(const json& p) {
  hm::Pair pair;
  const json& a = p.at("first");
  const json& b = p.at("second");
  pair.E_star = hm::effective_modulus(a.at("youngs_modulus"), a.at("poisson_ratio"), b.at("youngs_modulus"),
                                      b.at("poisson_ratio"));
  pair.G_star = hm::effective_shear_modulus(a.at("youngs_modulus"), a.at("poisson_ratio"), b.at("youngs_modulus"),
                                            b.at("poisson_ratio"));
  const double ra = a.at("radius"), ma = sphere_mass(ra, a.at("density"));
  if (b.contains("radius")) {
    const double rb = b.at("radius"), mb = sphere_mass(rb, b.at("density"));
    pair.R_star = 1 / (1 / ra + 1 / rb);
    pair.m_star = 1 / (1 / ma + 1 / mb);
  } else {
    pair.R_star = ra, pair.m_star = ma;
  }
  pair.beta = hm::damping_ratio(p.at("restitution"));
  pair.static_friction = p.at("static_friction");
  return pair;
}

/// The law at one state: normal force parts, S_n, energy, S_t, and the tangential force with the
/// spring ξ_t after the Coulomb check.
Values contact_law(const json& p, const json& c) {
  const hm::Pair pair = pair_of(p);
  const double delta = c.at("overlap"), vn = c.at("normal_velocity");
  const auto n = hm::normal_force(pair, delta, vn);
  const double st = hm::tangential_stiffness(pair, delta);
  Vec3 xi = vec3(c.at("spring"));
  const auto t = hm::tangential_force(pair, st, xi, vec3(c.at("slip_velocity")), n.total);
  return {{"normal", {n.elastic, n.stiffness, n.damping, n.total}},
          {"normal_energy", {hm::normal_energy(pair, delta)}},
          {"tangential_stiffness", {st}},
          {"tangential_force", of(t.force)},
          {"spring_after", of(xi)},
          {"sliding", {t.sliding ? 1.0 : 0.0}}};
}

/// Johnson, Contact Mechanics (1985): 1/E* = Σ(1 − ν²)/E, 1/R = Σ 1/R_i (§4.2), a = √(R δ),
/// P = 4E* a³/(3R), dP/dδ = 2E* a, ∫P dδ = 2/5 P δ; Mindlin S_t = 8a/Σ(2 − ν_i)/G_i (Eq. 7.42).
/// Damping as the EDEM manual writes it: F_d = −2 √(5/6) β √(S m*) v, β = ln e/√(ln² e + π²).
/// Coulomb: below μ F_n the tangential force is spring plus damping; above, it is μ F_n along it.
Values contact_theory(const json& p, const json& c) {
  const json& a = p.at("first");
  const json& b = p.at("second");
  const double Ea = a.at("youngs_modulus"), na = a.at("poisson_ratio"), Eb = b.at("youngs_modulus"),
               nb = b.at("poisson_ratio");
  const double e_star = 1 / ((1 - na * na) / Ea + (1 - nb * nb) / Eb);
  const double Ga = Ea / (2 * (1 + na)), Gb = Eb / (2 * (1 + nb));
  const double ra = a.at("radius"), ma = 4.0 / 3.0 * std::numbers::pi * std::pow(ra, 3) * double(a.at("density"));
  double R = ra, m = ma;
  if (b.contains("radius")) {
    const double rb = b.at("radius"), mb = 4.0 / 3.0 * std::numbers::pi * std::pow(rb, 3) * double(b.at("density"));
    R = ra * rb / (ra + rb), m = ma * mb / (ma + mb);
  }
  const double e = p.at("restitution"), mu = p.at("static_friction");
  const double beta = std::log(e) / std::sqrt(std::log(e) * std::log(e) + std::numbers::pi * std::numbers::pi);
  const double delta = c.at("overlap"), vn = c.at("normal_velocity");
  const double contact_radius = std::sqrt(R * delta);
  const double P = 4 * e_star * std::pow(contact_radius, 3) / (3 * R), Sn = 2 * e_star * contact_radius;
  const double damping = 2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(Sn * m) * vn;  // −c v with c = −2√(5/6)β√(Sm)
  const double total = P + damping;
  const double St = 8 * contact_radius / ((2 - na) / Ga + (2 - nb) / Gb);
  const Vec3 xi = vec3(c.at("spring")), vs = vec3(c.at("slip_velocity"));
  const Vec3 tang_damping = 2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(St * m) * vs;
  Vec3 force = -St * xi + tang_damping, after = xi;
  const double limit = mu * std::max(total, 0.0);
  const bool sliding = force.norm() > limit;
  if (sliding) {
    force *= limit / force.norm();
    after = -(force - tang_damping) / St;  // the spring that, with the damping, gives the limit
  }
  return {{"normal", {P, Sn, damping, total}},
          {"normal_energy", {0.4 * P * delta}},
          {"tangential_stiffness", {St}},
          {"tangential_force", of(force)},
          {"spring_after", of(after)},
          {"sliding", {sliding ? 1.0 : 0.0}}};
}

struct Law {
  std::function<Values(const json&, const json&)> evaluate, theory;
};
const std::map<std::string, Law>& laws() {
  static const std::map<std::string, Law> table{
      {"bond:ebpm", {bond_law, bond_theory}},
      {"contact:hertz-mindlin", {contact_law, contact_theory}},
      {"plate:hertz-mindlin", {contact_law, contact_theory}},
  };
  return table;
}

/// |got − want| ≤ ε max(|want|_∞, floor) per output: relative to the largest component, so that
/// components that vanish in theory compare at the output's scale; `want` may give the floor of an
/// output `x` as `_floor:x` (for outputs that are zero in theory).
int compare(const std::string& where, const Values& got, const json& want, double epsilon) {
  int bad = 0;
  for (const auto& [name, values] : got) {
    if (name.rfind("_floor:", 0) == 0) continue;
    if (!want.contains(name)) {
      std::fprintf(stderr, "%s: %s: missing from the expected values\n", where.c_str(), name.c_str());
      ++bad;
      continue;
    }
    const auto w = vec(want.at(name));
    if (w.size() != values.size()) {
      std::fprintf(stderr, "%s: %s: %zu values expected, got %zu\n", where.c_str(), name.c_str(), w.size(), values.size());
      ++bad;
      continue;
    }
    double scale = want.contains("_floor:" + name) ? double(want.at("_floor:" + name).at(0)) : 0.0;
    for (double x : w) scale = std::max(scale, std::abs(x));
    for (std::size_t i = 0; i < w.size(); ++i)
      if (!(std::abs(values[i] - w[i]) <= epsilon * scale)) {
        std::fprintf(stderr, "%s: %s[%zu]: expected %.17g, got %.17g (relative %.3g, epsilon %.3g)\n", where.c_str(),
                     name.c_str(), i, w[i], values[i], scale > 0 ? std::abs(values[i] - w[i]) / scale : INFINITY,
                     epsilon);
        ++bad;
      }
  }
  return bad;
}

json to_json(const Values& v) {
  json j = json::object();
  for (const auto& [name, values] : v) j[name] = values;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3 || (argc == 3 && std::string(argv[2]) != "--regenerate")) {
    std::fprintf(stderr, "Usage: reference_runner FILE.json [--regenerate]\n");
    return 2;
  }
  const std::string path = argv[1];
  const bool regenerate = argc == 3;
  json doc;
  try {
    std::ifstream in(path);
    doc = json::parse(in);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: cannot read: %s\n", path.c_str(), e.what());
    return 2;
  }
  const std::string law_name = doc.at("law");
  const auto law = laws().find(law_name);
  if (law == laws().end()) {
    std::fprintf(stderr, "%s: law: unknown '%s'\n", path.c_str(), law_name.c_str());
    return 2;
  }
  const json& params = doc.at("parameters");
  const double epsilon = doc.at("epsilon"), theory_epsilon = doc.at("theory_epsilon");
  int bad = 0, theory_cases = 0, changed = 0;
  for (auto& c : doc.at("cases")) {
    const std::string where = path + ": case " + std::string(c.at("name"));
    const Values got = law->second.evaluate(params, c);
    if (c.contains("theory")) {
      ++theory_cases;
      const json theory = to_json(law->second.theory(params, c));
      bad += compare(where + " (code against theory)", got, theory, theory_epsilon);
      if (!regenerate && c.contains("expected")) {
        Values stored;
        for (const auto& [k, v] : c.at("expected").items()) stored[k] = vec(v);
        bad += compare(where + " (stored values against theory)", stored, theory, theory_epsilon);
      }
    }
    if (regenerate) {
      const json fresh = to_json(got);
      if (!c.contains("expected") || c.at("expected") != fresh) ++changed;
      c["expected"] = fresh;
    } else {
      if (!c.contains("expected")) {
        std::fprintf(stderr, "%s: no expected values (run with --regenerate and review the diff)\n", where.c_str());
        ++bad;
        continue;
      }
      bad += compare(where, got, c.at("expected"), epsilon);
    }
  }
  if (theory_cases == 0) {
    std::fprintf(stderr, "%s: no case is checked against theory\n", path.c_str());
    ++bad;
  }
  if (regenerate) {
    if (bad) {
      std::fprintf(stderr, "%s: not regenerated: %d value(s) disagree with theory\n", path.c_str(), bad);
      return 1;
    }
    const std::string tmp = path + ".tmp";
    std::ofstream(tmp) << doc.dump(2) << "\n";
    std::filesystem::rename(tmp, path);
    std::printf("%s: regenerated, %d case(s) changed; review with git diff\n", path.c_str(), changed);
    return 0;
  }
  std::printf("%s: %s, %zu cases (%d against theory): %s\n", path.c_str(), law_name.c_str(), doc.at("cases").size(),
              theory_cases, bad ? "FAILED" : "all values agree");
  return bad ? 1 : 0;
}
