#pragma once
// The DEM engine (docs/physics.md; docs/architecture.md "Components"): EBPM bonds (Eqs 4–13),
// Hertz–Mindlin contacts between particles and with rigid planar walls, velocity Verlet, energy
// bookkeeping and stability checks. What a run starts from (particles, bonds, walls, time step) is
// built outside it (sim/model.hpp, sim/impact.hpp); the engine holds the state and the kernels.
//
// One step (t → t + Δt):
//   1. kick and drift: v ← v + ½Δt F/m, ω ← ω + ½Δt T/I (now the half-step values),
//      x ← x + Δt v;
//   2. Verlet list rebuilt when a sphere has moved more than half the skin relative to the body's
//      mean displacement; a wall's list when a sphere has come more than half the skin closer;
//   3. bonds: increments Δd = Δt v(t+½Δt), Δθ = Δt ω(t+½Δt) in the mid-step frame, F += K Δu,
//      failure check; broken pairs join the contact list in the same step;
//   4. contacts and walls: Hertz–Mindlin with damping evaluated at the predicted velocity
//      v(t+Δt) ≈ v(t+½Δt) + ½Δt F(t)/m (second order; the true v(t+Δt) needs F(t+Δt));
//   5. gather in a fixed order per particle (bonds, then contacts, then walls, then gravity) and
//      kick: v ← v + ½Δt F/m, ω likewise. No floating-point sum crosses threads, so every
//      dataset is bitwise identical for any thread count (docs/architecture.md "Conventions").
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "physics/ebpm.hpp"
#include "physics/hertz_mindlin.hpp"
#include "physics/time_step.hpp"
#include "sim/energy_ledger.hpp"
#include "sim/abort_policy.hpp"
#include "sim/bond_kernel.hpp"
#include "sim/model.hpp"
#include "geometry/cell_list.hpp"
#include "sim/wall.hpp"
#include "io/hdf5.hpp"

namespace dembreak {

/// How a run is driven (not physics): its length, threads and output cadence.
struct RunOptions {
  double end_time = 0;   // s (an impact's clock starts at first contact)
  int threads = 1;
  int snapshots = 0;     // states written for animation, evenly in time (0: none)
  double neighbor_skin = 0.25;  // Verlet skin as a fraction of the smallest radius
  std::ptrdiff_t parallel_min = 512;  // loops shorter than this run on one thread (a parallel
                                      // region costs more than it saves); results do not depend on it
  bool compact_bonds = true;  // move broken bonds out of the bond kernel's range (Engine::compact_bonds);
                              // results do not depend on it (off: for the test that says so)
};

/// The numbers the engine needs, copied from the scene (engine_config) so that an Engine never
/// refers back to a Scene.
struct EngineConfig {
  hm::Pair particle_contact;  // E*, G*, β, μ_s, μ_r of particle pairs (R*, m* filled per pair)
  hm::Pair wall_contact;      // the same for particle–wall contacts (R* = r, m* = m)
  Vec3 gravity = Vec3::Zero();
  double time_step_factor = 0.05;  // ξ of Eq. 16
  double energy_interval = 1e-5;   // s between energy samples
  double energy_tolerance = 0.05;  // relative energy error that aborts the run
  double strength_cov = 0;         // bond strength scatter (reported in terms(), drawn in make_bonds)
  RunOptions run;
};

/// The scene's contact constants and numerics. The wall constants use the scene's plate material
/// and contact.particle_plate (steel for the impact plate and for platens); none without a plate.
EngineConfig engine_config(const Scene& scene, const RunOptions& run);

struct HistorySample {
  double time = 0;
  std::int64_t broken_tension = 0, broken_compression = 0, broken_shear = 0;
  std::int64_t contacts = 0;  // particle–particle contacts with overlap
  double plate_force = 0;     // total normal force on the first wall (N)
};

/// What a run switches on (docs/physics.md "Model only what the scene requires").
struct PhysicsTerms {
  bool walls = false, gravity = false, bonds = false;
  bool pp_friction = false, pp_rolling = false, pw_friction = false, pw_rolling = false;
  bool strength_scatter = false;
};

/// Wall-clock seconds spent in each part of Engine::step() since the Engine was built, as
/// LAMMPS's end-of-run breakdown reports them (simulate --timings). A diagnostic: not physics,
/// not in any output file (wall times differ from run to run).
struct StepTimes {
  double kick_drift = 0;  // step 1: the first half kick and the drift
  double neighbor = 0;    // step 2: the displacement check and any Verlet / wall list rebuild
  double bonds = 0;       // step 3: the bond kernel (lanes, end-load sums, deferred ends)
  double breaks = 0;      // step 3: the serial break booking, scalar-path bonds, slot compaction
  double contacts = 0;    // step 4: the particle–particle contact kernel
  double gather = 0;      // step 5: the per-particle gather, wall contacts and the second half kick
  double sample = 0;      // energy and history samples
  double total() const { return kick_drift + neighbor + bonds + breaks + contacts + gather + sample; }
};

/// The breakdown as a table, one line per part: seconds, share of the stepping time and µs per
/// step (`steps` steps), e.g. for simulate --timings.
std::string step_times_table(const StepTimes& times, std::int64_t steps);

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
  /// Δt = ξ · bounds.critical(). The particles' positions at t = 0 are /initial/position.
  Engine(const EngineConfig& config, const TimeStepBounds& bounds, Particles particles, BondSet bonds,
         std::vector<PlanarWall> walls);

  /// Runs to the end time. Throws RunError on instability (non-finite state or energy drift).
  void run(const ProgressFn& progress = {}, const std::function<void(const SnapshotView&)>& snapshot = {});
  /// One step t → t + Δt (samples energy and history when a sample is due). For tests and
  /// drivers that decide themselves when to stop (e.g. a platen test).
  void step();

  double time_step() const { return dt_; }
  const TimeStepBounds& time_step_bounds() const { return bounds_; }
  std::int64_t steps() const { return step_; }
  std::int64_t steps_planned() const { return steps_planned_; }
  double time() const { return time_; }
  const PhysicsTerms& terms() const { return terms_; }
  SnapshotView snapshot_view() const;

  /// The whole dynamic state (particles, bonds with frames and loads, contact and wall lists with
  /// their histories, the energy ledger, the history, the step counter) under `group` of `out`,
  /// and back (sim/checkpoint.cpp). A run restored into an Engine set up from the same scene and
  /// assembly continues bit for bit as if it had not stopped (tests/verification/checkpoint.cpp).
  void save_state(H5Writer& out, const std::string& group) const;
  /// InputError naming the file and dataset when the checkpoint does not fit this engine.
  void load_state(const H5Reader& in, const std::string& group);
  /// Runs until the end time or until `stop()` says so after a step (a checkpoint driver).
  void run_until(const ProgressFn& progress, const std::function<void(const SnapshotView&)>& snapshot,
                 const std::function<bool()>& stop);

  // Walls.
  std::size_t wall_count() const { return walls_.size(); }
  const PlanarWall& wall(std::size_t k) const { return walls_[k]; }
  /// Normal force the particles exert on wall k now (N, > 0 when they push it).
  double wall_force(std::size_t k) const;
  /// Wall k's displacement along its normal since t = 0 (m).
  double wall_travel(std::size_t k) const { return walls_[k].travel(time_); }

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
  const std::vector<double>& stress_ratio() const;
  const std::vector<EnergySample>& energy() const { return ledger_.samples(); }
  const std::vector<HistorySample>& history() const { return history_; }
  std::int64_t broken(FailureMode mode) const { return broken_[static_cast<int>(mode)]; }
  /// |E_total − E_total(0)| / max(E_kin(0) + |work|, 1e-30 J), largest over the samples.
  double max_energy_error() const { return ledger_.max_error(); }
  std::int64_t neighbor_rebuilds() const { return rebuilds_; }
  /// The Verlet pair list (first particles, second particles; for tests) and its skin (m).
  const std::vector<std::uint32_t>& contact_first() const { return ci_; }
  const std::vector<std::uint32_t>& contact_second() const { return cj_; }
  double neighbor_skin() const { return skin_; }
  /// Bond-steps done by the scalar path since this Engine was built (a spin beyond the lanes'
  /// series, kLaneSpinLimit; a diagnostic, not in a checkpoint).
  std::int64_t scalar_bond_steps() const { return scalar_bond_steps_; }
  /// Where the steps' wall time went (StepTimes).
  const StepTimes& step_times() const { return times_; }
  /// The bonds the bond kernel still runs over: all of them less those moved out broken (a
  /// diagnostic of compact_bonds, not in a checkpoint).
  std::size_t kernel_bonds() const { return live_bonds_; }
  /// The bond's end loads F = K u in local components (Eq. 6), for tests.
  ebpm::Dof12 bond_load(std::size_t b) const { return bonds_.load(bond_slot_[b]); }
  const ebpm::Stiffness& bond_stiffness(std::size_t b) const { return bonds_.stiffness[bond_slot_[b]]; }
  /// Total force and torque on each particle at the current time.
  const Vec3Array& force() const { return f_; }
  const Vec3Array& torque() const { return t_; }

 private:
  /// The first half kick and the drift, then whether the neighbour lists need rebuilding (the
  /// largest displacement from the body's mean, the largest approach to a wall; `t`: the time the
  /// new positions belong to), in one parallel region. `drifted`: when the drift ended (omp_get_wtime).
  void kick_drift(double t, bool& rebuild_pairs_now, bool& rebuild_walls_now, double& drifted);
  /// v_pred_, w_pred_ from the current v, ω, F, T, without kick or drift (the set-up's forces;
  /// kick_drift makes them with the kick).
  void predict_velocities();
  /// Rebuilds the pair list and/or the wall lists; `t`: the time the current positions belong to
  /// (the walls' positions then).
  void rebuild_lists(bool pairs, bool walls, double t);
  void rebuild_pairs();
  void rebuild_wall_lists(double t);
  void rebuild_contact_adjacency();
  /// The first slot of bond range r (r = bond_ranges_: the end): equal shares, each begun at a
  /// tile of the bond state (BondState::tile) so that the kernel's blocks are whole tiles.
  std::size_t bond_range_begin(std::size_t r) const {
    return r == bond_ranges_ ? live_bonds_ : live_bonds_ * r / bond_ranges_ / kBondTile * kBondTile;
  }
  /// The first sphere of share k of `shares` in every per-sphere loop (kick_drift and its
  /// neighbour check, gather_kick): equal shares, the same in each loop, so that a thread's
  /// second loop reads what its first wrote. (Shares that start at the α particles of the bond
  /// ranges' first bonds were tried: no faster, bench/README.md session 10.)
  std::size_t sphere_begin(std::size_t k, std::size_t shares) const;
  /// The per-particle bond lists and the thread ranges over the kernel's slots [0, live_bonds_).
  void layout_bonds();
  /// Moves the broken bonds behind the live ones (a stable partition of the slots), so that the
  /// kernel no longer runs over them. Changes no result: every sum over a particle's bonds, the
  /// break order and the energy keep the bond order.
  void compact_bonds();
  /// The slots back in bond order (before a checkpoint is read into them).
  void restore_bond_order();
  /// New slot k ← old slot order[k] in the bond state and the slot ↔ bond maps; then the lists.
  void reslot(const std::vector<std::uint32_t>& order);
  void bond_kernel();
  void process_breaks();
  /// The contacts from old_count on (broken bonds' pairs) into the per-contact arrays and the
  /// adjacency, each particle's after its old ones.
  void append_contacts(std::size_t old_count);
  /// The per-contact result columns sized to the contact list; the first `keep` entries kept.
  void size_contact_results(std::size_t keep);
  /// The bond sums of particle p from scratch, from every bond's end loads in bond order (after a
  /// bond went the scalar way).
  void resum_bond_loads(std::uint32_t p);
  template <bool Friction, bool Rolling>
  /// The contacts of share `me` of `shares` (called by each thread of compute_forces' region).
  void contact_kernel(double increment_dt, std::size_t me, std::size_t shares);
  /// The sums, the second half kick (when `kick`) and the finiteness check of the spheres of share
  /// `me` of `shares` (called by each thread of compute_forces' region); true if one is not finite.
  bool gather_kick(bool kick, double increment_dt, std::size_t me, std::size_t shares);
  template <bool Friction, bool Rolling>
  void wall_contact(std::size_t w, std::size_t p, double increment_dt, Vec3& f, Vec3& t, double& roll);
  double wall_distance(std::size_t w, std::size_t p, double t) const;
  void compute_forces(double increment_dt, bool kick);
  void sample(bool check);

  RunOptions run_;
  AbortPolicy abort_;
  PhysicsTerms terms_;
  double dt_ = 0;
  TimeStepBounds bounds_;
  double time_ = 0;
  double force_time_ = 0;  // the time the forces being computed belong to (t + Δt within a step)
  double energy_interval_ = 0;
  std::int64_t step_ = 0, steps_planned_ = 0;

  // Particles (structure of arrays).
  Vec3Array x_, v_, w_, f_, t_, x0_;
  std::vector<double> r_, m_, inv_m_, inertia_, inv_inertia_;
  std::vector<double> kick_v_, kick_w_;  // per component (3n): ½Δt/m and ½Δt/I, the half kicks' factors
  // The predicted v(t+Δt) ≈ v(t+½Δt) + (½Δt/m) F(t) and ω(t+Δt) likewise, which every contact of the
  // step damps with (made once per sphere by kick_drift, not once per contact end).
  Vec3Array v_pred_, w_pred_;
  std::vector<double> dissipated_;  // per-particle share of contact and wall dissipation (J)
  double r_min_ = 0, r_max_ = 0;
  Vec3 gravity_ = Vec3::Zero();
  bool nonfinite_ = false;

  // Bonds: the kernel's structure of arrays (sim/bond_kernel.hpp) in slots. The slots are the
  // bonds in bond order until compact_bonds moves the broken ones behind the live ones (the
  // relative order of the live ones kept); bond_id_ maps a slot to its bond, bond_slot_ back.
  // Everything public and everything written is by bond.
  BondState bonds_;
  std::vector<std::uint32_t> bond_id_, bond_slot_;
  std::size_t live_bonds_ = 0;   // the kernel runs over slots [0, live_bonds_); the rest are broken
  std::size_t dead_in_live_ = 0;  // broken bonds in [0, live_bonds_)
  std::vector<std::uint8_t> intact_;  // by bond (/bonds/intact)
  mutable std::vector<double> ratio_by_bond_;  // bonds_.ratio by bond, made when asked for
  std::vector<std::int64_t> bond_pairs_;
  std::vector<double> bond_radius_, bond_length_;
  std::vector<std::int8_t> mode_;     // by bond
  std::vector<double> break_time_;    // by bond
  std::vector<std::uint32_t> bond_adj_start_, bond_adj_;  // per particle: slot × 2 + side, slots < live_bonds_
  // The bonds' end loads summed per particle by the bond kernel (bond order), read and cleared by
  // the gather. The bonds are split into bond_ranges_ contiguous ranges (one per thread): an
  // end whose particle's first bond is in the same range is added there (bond_direct_), the others
  // are deferred per range and added after, in range order, so that every particle's sum keeps the
  // bond order for any thread count.
  Vec3Array bond_force_, bond_torque_;
  std::size_t bond_ranges_ = 1;
  std::vector<std::uint8_t> bond_direct_;
  std::vector<std::vector<DeferredLoad>> deferred_;
  std::vector<std::vector<std::uint32_t>> break_candidates_;
  std::int64_t broken_[failure_mode_count] = {0, 0, 0, 0};
  double dissipated_bank_ = 0;  // energy of broken bonds minus their contacts' initial energy

  // Particle–particle contacts: Verlet pairs with their tangential history.
  hm::Pair pp_;  // E*, G*, β, μ (R*, m* filled per pair)
  std::vector<std::uint32_t> ci_, cj_;
  std::vector<Vec3> xi_;
  std::vector<double> st_prev_, power_prev_, energy_c_, diss_c_;
  std::vector<Vec3> cf_, cti_, ctj_;  // force on j, torques on i and j
  std::vector<double> crolli_, crollj_;  // rolling friction's c (torque −c ω, hm::rolling_coefficient) on i, j
  std::vector<std::uint32_t> c_adj_start_, c_adj_;
  CellList cells_;
  Vec3Array x_ref_;
  Vec3 mean_ref_ = Vec3::Zero();
  std::vector<Vec3> mean_chunks_;  // the chunk sums of the positions' mean (team_deterministic_sum)
  double skin_ = 0;
  std::int64_t rebuilds_ = 0;
  std::int64_t scalar_bond_steps_ = 0;
  StepTimes times_;

  // Walls: per wall w and particle i, entry w·n + i.
  hm::Pair pw_;
  std::vector<PlanarWall> walls_;
  bool moving_walls_ = false;
  std::vector<int> wall_axis_;  // the coordinate axis a wall is normal to, or −1
  std::vector<std::uint8_t> near_wall_;
  std::vector<double> wall_ref_;  // distance to the wall at the last list rebuild
  std::vector<Vec3> wall_xi_;
  std::vector<double> wall_st_prev_, wall_power_prev_, wall_energy_, wall_normal_force_;
  std::vector<double> wall_work_power_prev_;  // F_on_particle · u_wall at the last step
  std::vector<double> wall_work_;             // per particle: work done on it by moving walls (J)

  EnergyLedger ledger_;
  std::vector<HistorySample> history_;
  double next_sample_ = 0;
  int next_snapshot_ = 0;  // the snapshots already emitted by run()
};

}  // namespace dembreak
