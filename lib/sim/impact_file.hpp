#pragma once
// impact.h5, the output of `simulate` (docs/file-formats.md), and its ParaView snapshots (VTU per
// state + a PVD collection).
#include <string>
#include <vector>

#include "io/provenance.hpp"
#include "sim/engine.hpp"
#include "sim/impact.hpp"

namespace dembreak {

/// The datasets a run's output shares with every other (impact.h5, test.h5): /particles/*,
/// /initial/position, /bonds/*, /energy/* and /history/* but /history/plate_force
/// (docs/file-formats.md).
void write_run_state(H5Writer& out, const Engine& engine);

/// Writes the final state, bond state, energy and history series, /initial/position and the
/// provenance with time_step, velocity, angle_deg, end_time and steps, and `physics_terms` (the
/// --explain text) as attributes (atomic).
void write_impact(const std::string& path, const Engine& engine, const ImpactSetup& setup, const Provenance& provenance,
                  const std::string& physics_terms);

/// Writes the snapshots of a run as `<stem>_snapshots/state_<k>.vtu` and `<stem>.pvd` beside
/// `impact_path`: particles with radius, velocity, angular velocity and damage ratio; bonds as
/// lines with intact flag, failure mode and stress/strength ratio (max of Eqs 9–13).
class SnapshotWriter {
 public:
  explicit SnapshotWriter(const std::string& impact_path);
  void operator()(const SnapshotView& s);
  /// Writes the PVD collection (call after the run succeeded).
  void finish();
  std::size_t count() const { return steps_.size(); }
  /// The times of the states written so far (a checkpoint keeps them), and back: a restarted run
  /// continues the numbering and the PVD list.
  std::vector<double> times() const;
  void restore(const std::vector<double>& times);

 private:
  std::string dir_, pvd_, dir_name_;
  std::vector<std::pair<double, std::string>> steps_;
};

}  // namespace dembreak
