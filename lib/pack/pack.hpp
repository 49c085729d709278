#pragma once
// Random dense packing of spheres in the assembly's container, a sphere or a z-axis cylinder
// (docs/scene.md `assembly.shape`; lib/pack/container.hpp) (paper §2.3 / Table 1):
// radii uniform in [r_min, r_max] drawn first, N from the target solid fraction, then soft-sphere
// growth with agitation (Lubachevsky–Stillinger style) and a final FIRE overlap minimisation.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "core/rng.hpp"
#include "core/scene.hpp"
#include "core/vec.hpp"

namespace dembreak {

/// Above this solid fraction no random packing of the scene's spheres is attempted (random close
/// packing of this size distribution is ≈ 0.65 in the bulk and less inside a wall).
inline constexpr double max_random_solid_fraction = 0.66;

struct PackStats {
  std::int64_t count = 0;
  double solid_fraction = 0;     // Σ 4/3 π r³ / container volume (4/3 π R³ or π (D/2)² H)
  double max_overlap = 0;        // m: largest rA + rB − |xA − xB| over all pairs (0 if none)
  double max_overlap_ratio = 0;  // max_overlap / r_min
  std::int64_t iterations = 0;   // relaxation steps (FIRE) over all stages
  std::int64_t neighbour_rebuilds = 0;
  int attempts = 0;              // compressions run (1 unless the first jammed)
};

struct Packing {
  Vec3Array position;          // m, centre of the assembly at the origin
  std::vector<double> radius;  // m
  PackStats stats;
};

/// Knobs of the algorithm (not scene keys: they change how, not what, is packed).
struct PackOptions {
  double start_fraction = 0.30;   // solid fraction the growth starts from
  int growth_stages = 30;         // FIRE-relaxed radius increments up to anneal_from
  int stage_iterations = 100;     // FIRE steps per stage (fewer when it relaxes earlier)
  double anneal_from = 0.58;      // solid fraction where the thermostatted compression starts
  std::int64_t anneal_steps = 6000;  // MD steps of that compression (doubled on each retry)
  double temperature = 1e-3;      // kinetic temperature (unit mass and stiffness, mean radius 1)
  double md_dt = 0.3;             // MD time step (contact period ≈ 4.4)
  int max_attempts = 3;           // compressions tried while the result jams above overlap_aim
  std::int64_t final_iterations = 20000;  // FIRE budget of each final minimisation
  double overlap_goal = 1e-6;     // FIRE stops once the largest overlap is below this × r_min
  double overlap_aim = 1e-4;      // a result above this × r_min is compressed again
  double overlap_limit = 1e-2;    // RunError when the final largest overlap exceeds this × r_min
};

/// N with N·E[4/3 π r³] = φ·V (V the container volume) for radii uniform in [r_min, r_max]
/// (rounded, at least 1).
std::int64_t particle_count(const AssemblyParams& a);

/// `n` radii uniform in [r_min, r_max] from `rng`.
std::vector<double> draw_radii(const AssemblyParams& a, std::int64_t n, Rng& rng);

/// Throws InputError (naming `origin` and the key) when the assembly cannot be packed: solid
/// fraction above max_random_solid_fraction, or no sphere fits (R < r_max; D or H < 2 r_max).
void check_packable(const AssemblyParams& a, const std::string& origin);

/// The packing for `seed`: deterministic (bitwise identical for a seed on one build), every sphere
/// inside the container (|x| + r ≤ R; x² + y² ≤ (D/2 − r)², |z| + r ≤ H/2), sorted along a Morton curve. Throws InputError via
/// check_packable, RunError when the spheres jam with overlaps above overlap_limit.
Packing pack_spheres(const AssemblyParams& a, std::uint64_t seed, const ProgressFn& progress = {},
                     const std::string& origin = "scene", const PackOptions& options = {});

/// Permutation that orders points along a Morton (Z-order) curve over [-half_width, half_width]³
/// (21 bits per axis); ties by index.
std::vector<std::size_t> morton_order(const Vec3Array& x, double half_width);

/// Largest rA + rB − |xA − xB| over all pairs (cell list), 0 when no two spheres overlap.
double max_pair_overlap(const Vec3Array& x, const std::vector<double>& r, double half_width);

/// What `pack` is asked to do (docs/tools/pack.md).
struct PackRequest {
  std::string output, command_line;
  std::optional<std::uint64_t> seed;  // replaces assembly.seed (and is recorded in the resolved scene)
};
struct PackReport {
  PackStats stats;
  double mean_coordination = 0;  // 2M/N of the pairs within η (rA + rB), η = bond.contact_radius_multiplier
};
/// The pack tool as a library call: packs the scene's assembly and writes packing.h5
/// (/particles/{position,radius,mass}) atomically with provenance. The output is opened first, so
/// that a missing output folder fails before the packing is computed.
PackReport run_pack(Scene scene, const PackRequest& request, const ProgressFn& progress = {});

}  // namespace dembreak
