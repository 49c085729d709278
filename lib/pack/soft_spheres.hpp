#pragma once
// Soft-sphere relaxation engine of the packer: harmonic overlap energy
//   U = Σ_pairs ½ max(0, s(ri + rj) − |xi − xj|)² + Σ_i Σ_walls ½ max(0, out_i)²
// (out_i the distance sphere i of radius s ri crosses a wall of the container, e.g. |xi| + s ri − R
// for the sphere; unit stiffness and mass, lengths in mean radii), minimised with FIRE (Bitzek et al. 2006,
// PRL 97, 170201) over a Verlet neighbour list built from a cell list.
#include <cstdint>
#include <functional>
#include <vector>

#include "core/rng.hpp"
#include "core/vec.hpp"
#include "pack/container.hpp"

namespace dembreak {

class SoftSpheres {
 public:
  /// `container` in the same units as x and r (it must outlive the engine).
  SoftSpheres(Vec3Array x, std::vector<double> r, const Container& container);

  /// Radii are s·r (s ≤ 1 during growth).
  void set_scale(double s);
  /// Up to `max_steps` FIRE steps, stopping once the largest overlap (pair or wall) is ≤ goal.
  /// Returns the largest overlap at the last force evaluation.
  double relax(std::int64_t max_steps, double goal);
  /// `steps` of thermostatted molecular dynamics (velocity Verlet, velocities rescaled to the
  /// kinetic temperature `temperature` every step) while the scale grows linearly to `s_end`:
  /// the Lubachevsky–Stillinger compression (J. Stat. Phys. 60, 561, 1990) with soft spheres.
  /// `tick(fraction done)` is called every 500 steps (progress reports; no effect on the run).
  void anneal(Rng& rng, std::int64_t steps, double temperature, double s_end, double dt,
              const std::function<void(double)>& tick = {});
  /// Which input sphere each slot holds now (the engine keeps them in Morton order).
  const std::vector<std::int32_t>& radius_ids() const { return id_; }
  /// Moves every sphere that crosses a wall inside it (along the wall normal).
  void confine();

  double max_overlap() const { return max_overlap_; }
  const Vec3Array& positions() const { return x_; }
  std::int64_t iterations() const { return steps_; }
  std::int64_t rebuilds() const { return rebuilds_; }

 private:
  void ensure_neighbours();
  void build_neighbours();
  double forces();  // fills f_, returns the largest overlap

  Vec3Array x_, v_, f_;
  std::vector<double> r_;
  std::vector<std::int32_t> id_;
  const Container* container_;
  double half_width_;  // of the cube that holds the container (cell lists, Morton order)
  double s_ = 1;
  double r_max_ = 0;
  double skin_;
  // Verlet list: pairs within s(ri + rj) + skin at the last build.
  std::vector<std::int32_t> pair_i_, pair_j_;
  Vec3Array x_built_;
  double s_built_ = -1;
  double max_overlap_ = 0;

  std::int64_t steps_ = 0, rebuilds_ = 0;
};

}  // namespace dembreak
