#pragma once
// The oblique-impact engine (DESIGN §4, §5): EBPM bonds (Eqs 4–13), Hertz–Mindlin contacts,
// a rigid plate z = 0, velocity Verlet, energy bookkeeping and stability checks.
//
// One step (t → t + Δt):
//   1. kick and drift: v ← v + ½Δt F/m, ω ← ω + ½Δt T/I (now the half-step values),
//      x ← x + Δt v;
//   2. Verlet list rebuilt when a sphere has moved more than half the skin relative to the body's
//      mean displacement; the plate list when one has dropped more than half the skin;
//   3. bonds: increments Δd = Δt v(t+½Δt), Δθ = Δt ω(t+½Δt) in the mid-step frame, F += K Δu,
//      failure check; broken pairs join the contact list in the same step;
//   4. contacts and plate: Hertz–Mindlin with damping evaluated at the predicted velocity
//      v(t+Δt) ≈ v(t+½Δt) + ½Δt F(t)/m (second order; the true v(t+Δt) needs F(t+Δt));
//   5. gather in a fixed order per particle (bonds, then contacts, then plate, then gravity) and
//      kick: v ← v + ½Δt F/m, ω likewise. No floating-point sum crosses threads, so every
//      dataset is bitwise identical for any thread count.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "core/scene.hpp"
#include "physics/ebpm.hpp"
#include "physics/hertz_mindlin.hpp"
#include "physics/time_step.hpp"
#include "sim/assembly.hpp"
#include "sim/neighbors.hpp"

namespace dembreak {

struct ImpactSetup {
  double velocity = 0;   // m/s, along (cos θ, 0, −sin θ)
  double angle_deg = 90; // θ, from the plate
  double end_time = 0;   // s (the clock starts at first contact)
  int threads = 1;
  int snapshots = 0;     // states written for animation, evenly in time (0: none)
  double neighbor_skin = 0.25;  // Verlet skin as a fraction of the smallest radius
  std::ptrdiff_t parallel_min = 512;  // loops shorter than this run on one thread (a parallel
                                      // region costs more than it saves); results do not depend on it
};

struct EnergySample {
  double time = 0, kinetic = 0, bond = 0, contact = 0, dissipated = 0, work = 0, total = 0;
};

struct HistorySample {
  double time = 0;
  std::int64_t broken_tension = 0, broken_compression = 0, broken_shear = 0;
  std::int64_t contacts = 0;  // particle–particle contacts with overlap
  double plate_force = 0;     // total normal force on the plate (N)
};

/// What the scene switches on (DESIGN §4 "model only what the scene requires").
struct PhysicsTerms {
  bool plate = false, gravity = false, bonds = false;
  bool pp_friction = false, pp_rolling = false, pw_friction = false, pw_rolling = false;
  bool strength_scatter = false;
};

/// The state of the run handed to a snapshot writer.
struct SnapshotView {
  double time;
  std::int64_t step;
  const Vec3Array& position;
  const Vec3Array& velocity;
  const Vec3Array& angular_velocity;
  const std::vector<double>& radius;
  const std::vector<std::int64_t>& bond_pairs;
  const std::vector<std::uint8_t>& intact;
  const std::vector<std::int8_t>& failure_mode;
  const std::vector<double>& stress_ratio;
};

class Engine {
 public:
  Engine(const Scene& scene, const Assembly& assembly, const ImpactSetup& setup);

  /// Runs to the end time. Throws RunError on instability (non-finite state or energy drift).
  void run(const ProgressFn& progress = {}, const std::function<void(const SnapshotView&)>& snapshot = {});
  /// One step t → t + Δt (samples energy and history when a sample is due). For tests and
  /// drivers that inspect the state between steps.
  void step();

  double time_step() const { return dt_; }
  const TimeStepBounds& time_step_bounds() const { return bounds_; }
  std::int64_t steps() const { return step_; }
  std::int64_t steps_planned() const { return steps_planned_; }
  double time() const { return time_; }
  const PhysicsTerms& terms() const { return terms_; }
  /// Which physics terms the scene switches on, with the scene key and value that decide each.
  std::string explain() const;

  // Results.
  const Vec3Array& position() const { return x_; }
  const Vec3Array& initial_position() const { return x0_; }
  const Vec3Array& velocity() const { return v_; }
  const Vec3Array& angular_velocity() const { return w_; }
  const std::vector<double>& radius() const { return r_; }
  const std::vector<double>& mass() const { return m_; }
  const std::vector<std::int64_t>& bond_pairs() const { return bond_pairs_; }
  const std::vector<double>& bond_radius() const { return bond_radius_; }
  const std::vector<double>& bond_length() const { return bond_length_; }
  const std::vector<std::uint8_t>& intact() const { return intact_; }
  const std::vector<std::int8_t>& failure_mode() const { return mode_; }
  const std::vector<double>& break_time() const { return break_time_; }
  const std::vector<double>& stress_ratio() const { return ratio_; }
  const std::vector<EnergySample>& energy() const { return energy_; }
  const std::vector<HistorySample>& history() const { return history_; }
  std::int64_t broken(ebpm::FailureMode mode) const { return broken_[static_cast<int>(mode)]; }
  /// |E_total − E_total(0)| / max(E_kin(0) + |work|, 1e-30 J), largest over the samples.
  double max_energy_error() const { return max_energy_error_; }
  std::int64_t neighbor_rebuilds() const { return rebuilds_; }
  /// The bond's end loads F = K u in local components (Eq. 6), for tests.
  const ebpm::Dof12& bond_load(std::size_t b) const { return load_[b]; }
  const ebpm::Stiffness& bond_stiffness(std::size_t b) const { return stiffness_[b]; }
  /// Total force and torque on each particle at the current time.
  const Vec3Array& force() const { return f_; }
  const Vec3Array& torque() const { return t_; }

 private:
  void setup_particles(const Assembly& a, const ImpactSetup& s);
  void setup_bonds(const Assembly& a);
  void compute_time_step();
  void kick_drift();
  void update_neighbor_lists(bool force);
  void rebuild_pairs();
  void rebuild_plate_list();
  void rebuild_contact_adjacency();
  void bond_kernel();
  void process_breaks();
  template <bool Friction, bool Rolling>
  void contact_kernel(double increment_dt);
  void gather_kick(bool kick, double increment_dt);
  template <bool Friction, bool Rolling>
  void plate_contact(std::size_t p, double increment_dt, Vec3& f, Vec3& t);
  void compute_forces(double increment_dt, bool kick);
  void sample(bool check);
  void check_finite() const;

  const Scene& scene_;
  ImpactSetup setup_;
  PhysicsTerms terms_;
  double dt_ = 0;
  TimeStepBounds bounds_;
  double time_ = 0;
  std::int64_t step_ = 0, steps_planned_ = 0;

  // Particles (structure of arrays).
  Vec3Array x_, v_, w_, f_, t_, x0_;
  std::vector<double> r_, m_, inv_m_, inertia_, inv_inertia_;
  std::vector<double> dissipated_;  // per-particle share of contact and plate dissipation (J)
  double r_min_ = 0, r_max_ = 0;
  Vec3 gravity_ = Vec3::Zero();
  bool nonfinite_ = false;

  // Bonds.
  std::vector<std::int64_t> bond_pairs_;
  std::vector<double> bond_radius_, bond_length_;
  std::vector<std::uint32_t> ba_, bb_;
  std::vector<ebpm::Stiffness> stiffness_;
  std::vector<ebpm::Strengths> strength_;
  std::vector<Vec3> frame_x_, frame_y_;
  std::vector<ebpm::Dof12> load_;  // F = K u in local components
  std::vector<Vec3> fa_, ma_, fb_, mb_;  // global loads on A and B this step
  std::vector<std::uint8_t> intact_;
  std::vector<std::int8_t> mode_;
  std::vector<std::uint8_t> broke_now_;
  std::vector<double> break_time_, ratio_, break_energy_;
  std::vector<std::uint32_t> bond_adj_start_, bond_adj_;  // per particle: bond index × 2 + side
  std::int64_t broken_[4] = {0, 0, 0, 0};
  double dissipated_bank_ = 0;  // energy of broken bonds minus their contacts' initial energy

  // Particle–particle contacts: Verlet pairs with their tangential history.
  hm::Pair pp_;  // E*, G*, β, μ (R*, m* filled per pair)
  std::vector<std::uint32_t> ci_, cj_;
  std::vector<Vec3> xi_;
  std::vector<double> st_prev_, power_prev_, energy_c_, diss_c_;
  std::vector<Vec3> cf_, cti_, ctj_;  // force on j, torques on i and j
  std::vector<std::uint32_t> c_adj_start_, c_adj_;
  CellList cells_;
  Vec3Array x_ref_;
  Vec3 mean_ref_ = Vec3::Zero();
  double skin_ = 0;
  std::int64_t rebuilds_ = 0;
  std::vector<std::uint32_t> scratch_;

  // Plate.
  hm::Pair pw_;
  std::vector<std::uint8_t> near_plate_;
  std::vector<double> z_plate_ref_;
  std::vector<Vec3> plate_xi_;
  std::vector<double> plate_st_prev_, plate_power_prev_, plate_energy_, plate_force_;

  std::vector<EnergySample> energy_;
  std::vector<HistorySample> history_;
  double energy_reference_ = 0, max_energy_error_ = 0, next_sample_ = 0;
};

}  // namespace dembreak
