#pragma once
// Readers of the analysis tools' inputs (impact.h5, fragments.h5, sizes.h5; docs/file-formats.md)
// with the validation and cross-file consistency checks they share. Every error is an InputError naming
// the file, the dataset or attribute, and the offending value.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scene.hpp"
#include "core/vec.hpp"
#include "io/hdf5.hpp"

namespace dembreak {

/// What every analysis tool reads from impact.h5: the final particles and the bond state.
struct ImpactState {
  std::string path;
  Vec3Array position;                // /particles/position (final)
  std::vector<double> radius, mass;  // /particles/{radius,mass}: finite, > 0
  std::vector<std::int64_t> pairs;   // /bonds/particles, M×2 flattened, indices in [0, N)
  std::vector<std::uint8_t> intact;  // /bonds/intact, 0 or 1
  /// SHA-256 over N, M and the arrays above: recorded by each tool as `impact_digest` and checked
  /// downstream, so a fragments.h5 or sizes.h5 from a different impact file is rejected.
  std::string digest;
  std::size_t particle_count() const { return radius.size(); }
  std::size_t bond_count() const { return intact.size(); }
};
ImpactState read_impact_state(const H5Reader& in);

/// /initial/position (N×3, finite): the intact body at t = 0, for l0.
Vec3Array read_initial_position(const H5Reader& in, std::size_t n);
/// /bonds/failure_mode (M, any integer type, 0..3).
std::vector<std::int8_t> read_failure_mode(const H5Reader& in, std::size_t m);

/// The impact case as recorded by simulate: root attributes `velocity`, `angle_deg`, `end_time`
/// (absent in a hand-written file).
struct ImpactCase {
  std::optional<double> velocity, angle_deg, end_time;
};
ImpactCase read_impact_case(const H5Reader& in);

/// The resolved scene of the root attribute `scene` with `--set` overrides applied (only
/// `analysis.*` and `master_curve.*` keys are allowed: nothing else shapes the analysis); an
/// empty object when the attribute is absent.
nlohmann::json analysis_scene(const H5Reader& in, const std::vector<std::string>& overrides);

/// fragments.h5 as label-fragments writes it, checked against the impact file it claims to come from.
struct FragmentsData {
  std::string path;
  std::vector<std::int64_t> fragment;  // per particle
  std::vector<double> mass;            // per fragment
  std::vector<std::int64_t> particle_count;
  std::string digest;  // fragments_digest() of `fragment`
  std::size_t count() const { return mass.size(); }
};
FragmentsData read_fragments(const H5Reader& in, const ImpactState& impact);

/// SHA-256 over the per-particle fragment ids (recorded in sizes.h5 as `fragments_digest`).
std::string fragments_digest(const std::vector<std::int64_t>& fragment);

/// sizes.h5 as fit-ellipsoid writes it, checked against fragments.h5 and the impact file.
struct SizesData {
  std::string path;
  Vec3Array semi_axes;
  std::vector<double> d1, d2, mass;
  double alpha = 0, l0 = 0;
  std::string method;  // requested method (root attribute `method`, "" when absent)
};
SizesData read_sizes(const H5Reader& in, const FragmentsData& fragments, const ImpactState& impact);

}  // namespace dembreak
