#pragma once
// The scene file (docs/scene.md): assembly, materials (paper Tables 1–3), impact sweep, numerics,
// analysis and master-curve settings. One reader validates every key; docs/scene.md lists them.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/vec.hpp"

namespace dembreak {

struct AssemblyParams {
  std::string shape;                // "sphere" | "cylinder" (axis z, centre at the origin)
  double radius = 0;                // m, assembly sphere radius R (sphere)
  double diameter = 0;              // m, cylinder diameter D (cylinder)
  double height = 0;                // m, cylinder height H along z (cylinder)
  std::string radius_distribution;  // "uniform" (in radius)
  double particle_radius_min = 0;   // m
  double particle_radius_max = 0;   // m
  double solid_fraction = 0;        // target sphere volume / assembly volume
  std::uint64_t seed = 1;
};

struct ParticleMaterial {
  double density = 0;         // kg/m³
  double youngs_modulus = 0;  // Pa
  double poisson_ratio = 0;
};

struct PlateParams {
  double youngs_modulus = 0;  // Pa
  double poisson_ratio = 0;
};

struct BondParams {
  double youngs_modulus = 0;        // E_b, Pa
  double poisson_ratio = 0;         // ν_b
  double compressive_strength = 0;  // S_C, Pa
  double tensile_strength = 0;      // S_T, Pa
  double shear_strength = 0;        // S_S, Pa
  double strength_cov = 0;          // coefficient of variation of the strengths
  double contact_radius_multiplier = 0;  // η: bond when |xA − xB| ≤ η (rA + rB)
  double radius_multiplier = 0;          // λ: r_b = λ min(rA, rB)
  double shear_form_factor = 10.0 / 9.0; // f_s of the Timoshenko shear term φ
  /// bond.tensile_stress: "eq11" (σ_T = F_βx/A + r_b|M⊥|/I, the paper's Eq. 11), "minus_bending"
  /// (F_βx/A − r_b|M⊥|/I) or "half_bending" (F_βx/A + r_b|M⊥|/(2I)); docs/physics.md.
  std::string tensile_stress = "eq11";
  /// c of σ_T = F_βx/A + c r_b|M⊥|/I for tensile_stress: 1, −1 or ½.
  double tension_bending() const {
    return tensile_stress == "minus_bending" ? -1.0 : tensile_stress == "half_bending" ? 0.5 : 1.0;
  }
};

struct ContactParams {
  double restitution = 0;      // e
  double static_friction = 0;  // μ_s
  double rolling_friction = 0; // μ_r
  bool clip_normal_force = false;  // clip F_n at zero (EDEM does not; docs/physics.md)
};

struct ImpactParams {
  std::vector<double> velocities;  // m/s
  std::vector<double> angles_deg;  // degrees from the plate, (0, 90]
  Vec3 gravity = Vec3::Zero();     // m/s²
};

/// A platen test of a cylinder (docs/scene.md `loading`): two rigid platens approach each other,
/// each at `platen_speed` once ramped up over `ramp_time` (displacement control, no gravity).
struct LoadingParams {
  std::string type;                // "uniaxial" (platens on the end faces) | "brazilian" (on the curved surface)
  double platen_speed = 0;         // m/s, each platen's speed (the approach rate is twice this)
  double ramp_time = 0;            // s, linear rise of the speed from 0
  double stop_force_fraction = 0.5;  // stop once the platen force has dropped below this × its peak
  double max_strain = 0;           // stop at this approach / initial platen gap
  double output_interval = 0;      // s between /loading samples
};

struct NumericsParams {
  double time_step_factor = 0.05;  // ξ of Eq. 16
  double end_time = 0.002;         // s after first contact (a loading scene: infinity unless given)
  double energy_interval = 1e-5;   // s between energy samples
  double energy_tolerance = 0.05;  // relative energy-balance error that aborts the run
};

struct AnalysisParams {
  double alpha = 0.9;       // α of Eq. 18
  double debris_cut = 0.1;  // D2/l0 below which a fragment is debris
  std::string ellipsoid_method = "moments";  // "moments" | "surface"
};

struct MasterCurveParams {
  double size = 0.05;     // x of Eq. 26, m
  int impact_number = 1;  // k of Eq. 26
};

struct Scene {
  std::string name;
  std::string description;
  AssemblyParams assembly;
  ParticleMaterial particle;
  std::optional<PlateParams> plate;  // null: no plate (verification scenes)
  BondParams bond;
  ContactParams particle_particle;
  ContactParams particle_plate;
  ImpactParams impact;               // empty velocities and angles in a loading scene
  std::optional<LoadingParams> loading;  // set: a platen test, no impact sweep
  NumericsParams numerics;
  AnalysisParams analysis;
  MasterCurveParams master_curve;

  nlohmann::json resolved;  // the scene after --set overrides and defaults: stored in outputs
  std::string source;       // file path the scene came from
  std::string sha256;       // SHA-256 of the file's bytes (before overrides)
  std::vector<std::string> overrides;  // the --set KEY=VALUE strings, in order
};

/// Applies one `KEY=VALUE` override (KEY a dotted path, VALUE JSON or a bare string) to `j`.
/// Throws InputError naming the override when it is malformed.
void apply_override(nlohmann::json& j, const std::string& key_value);

/// Validates `j` as a scene. `origin` (a file name) prefixes every error message.
Scene parse_scene(const nlohmann::json& j, const std::string& origin);

/// Reads, overrides and validates a scene file. Throws InputError naming the file and key path.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

/// The `analysis` and `master_curve` sections of a resolved scene (the root attribute `scene` of
/// impact.h5); documented defaults for absent sections or keys.
AnalysisParams parse_analysis(const nlohmann::json& scene, const std::string& origin);
MasterCurveParams parse_master_curve(const nlohmann::json& scene, const std::string& origin);

}  // namespace dembreak
