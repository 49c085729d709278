// Engine::save_state and load_state: the dynamic state of a run as HDF5 datasets (doubles as
// IEEE binary64, so a restored run continues bit for bit). The static set-up (radii, masses,
// stiffness, strengths, adjacency) is rebuilt from the scene and the assembly, and checked
// against the checkpoint's counts.
#include <string>

#include "core/errors.hpp"
#include "sim/engine.hpp"

namespace dembreak {
namespace {
std::vector<double> field(const std::vector<EnergySample>& s, double EnergySample::*m) {
  std::vector<double> out;
  for (const auto& e : s) out.push_back(e.*m);
  return out;
}
template <class T>
std::vector<std::int64_t> as_i64(const std::vector<T>& v) {
  return {v.begin(), v.end()};
}
template <class T>
std::vector<T> from_i64(const std::vector<std::int64_t>& v) {
  std::vector<T> out;
  out.reserve(v.size());
  for (auto x : v) out.push_back(static_cast<T>(x));
  return out;
}
/// The per-bond state columns of a checkpoint and the datasets that hold them, one list for
/// writing (const) and reading (/bonds/break_time, by bond, is written beside them).
template <class State>
auto bond_datasets(State& B) {
  using Ptr = decltype(&B.fx0);
  return std::vector<std::pair<const char*, Ptr>>{
      {"frame_x0", &B.fx0}, {"frame_x1", &B.fx1}, {"frame_x2", &B.fx2}, {"frame_y0", &B.fy0}, {"frame_y1", &B.fy1},
      {"frame_y2", &B.fy2}, {"load_fa0", &B.fa0}, {"load_fa1", &B.fa1}, {"load_fa2", &B.fa2}, {"load_ma0", &B.ma0},
      {"load_ma1", &B.ma1}, {"load_ma2", &B.ma2}, {"load_mb1", &B.mb1}, {"load_mb2", &B.mb2}, {"ratio", &B.ratio},
      {"half_work", &B.half_work}, {"spin", &B.spin}};
}
}  // namespace

void Engine::save_state(H5Writer& out, const std::string& g) const {
  BondState by_bond = bonds_;  // in bond order, whatever compact_bonds has done to the slots
  permute_bonds(by_bond, bond_slot_);
  const BondState& B = by_bond;
  out.attr("step", step_);
  out.attr("time", time_);
  out.attr("time_step", dt_);
  out.attr("steps_planned", steps_planned_);
  out.attr("particles", static_cast<std::int64_t>(x_.size()));
  out.attr("bonds", static_cast<std::int64_t>(B.size()));
  out.attr("walls", static_cast<std::int64_t>(walls_.size()));
  out.write_f64(g + "/scalars", {time_, force_time_, static_cast<double>(step_), static_cast<double>(rebuilds_),
                                 dissipated_bank_, mean_ref_[0], mean_ref_[1], mean_ref_[2], next_sample_,
                                 static_cast<double>(next_snapshot_), ledger_.max_error()});
  out.write_i64(g + "/broken", {broken_[0], broken_[1], broken_[2], broken_[3]});
  // Particles.
  for (auto [name, v] : {std::pair{"position", &x_}, {"velocity", &v_}, {"angular_velocity", &w_}, {"force", &f_},
                         {"torque", &t_}, {"initial_position", &x0_}, {"verlet_reference", &x_ref_}})
    out.write_vec3(g + "/particles/" + name, *v);
  out.write_f64(g + "/particles/dissipated", dissipated_);
  out.write_f64(g + "/particles/wall_work", wall_work_);
  // Bonds.
  for (const auto& [name, column] : bond_datasets(B)) out.write_f64(g + "/bonds/" + name, column->values());
  out.write_f64(g + "/bonds/break_time", break_time_);
  out.write_u8(g + "/bonds/intact", B.intact);
  out.write_i8(g + "/bonds/failure_mode", mode_);
  // Particle–particle contacts with their tangential history.
  out.write_i64(g + "/contacts/i", as_i64(ci_));
  out.write_i64(g + "/contacts/j", as_i64(cj_));
  out.write_vec3(g + "/contacts/xi", xi_);
  out.write_f64(g + "/contacts/stiffness", st_prev_);
  out.write_f64(g + "/contacts/power", power_prev_);
  // Walls: per wall and particle.
  out.write_u8(g + "/walls/near", near_wall_);
  out.write_f64(g + "/walls/reference", wall_ref_);
  out.write_vec3(g + "/walls/xi", wall_xi_);
  out.write_f64(g + "/walls/stiffness", wall_st_prev_);
  out.write_f64(g + "/walls/power", wall_power_prev_);
  out.write_f64(g + "/walls/energy", wall_energy_);
  out.write_f64(g + "/walls/normal_force", wall_normal_force_);
  out.write_f64(g + "/walls/work_power", wall_work_power_prev_);
  // The ledger and the history so far.
  const auto& e = ledger_.samples();
  for (auto [name, m] : {std::pair{"time", &EnergySample::time}, {"kinetic", &EnergySample::kinetic},
                         {"bond", &EnergySample::bond}, {"contact", &EnergySample::contact},
                         {"dissipated", &EnergySample::dissipated}, {"work", &EnergySample::work},
                         {"total", &EnergySample::total}})
    out.write_f64(g + "/energy/" + name, field(e, m));
  std::vector<double> ht, hf;
  std::vector<std::int64_t> hb;
  for (const auto& h : history_) {
    ht.push_back(h.time);
    hf.push_back(h.plate_force);
    hb.insert(hb.end(), {h.broken_tension, h.broken_compression, h.broken_shear, h.contacts});
  }
  out.write_f64(g + "/history/time", ht);
  out.write_f64(g + "/history/plate_force", hf);
  out.write_i64(g + "/history/counts", hb, 4);
}

void Engine::load_state(const H5Reader& in, const std::string& g) {
  const std::string file = in.path();
  auto expect = [&](const char* name, std::int64_t want) {
    const auto got = in.attr_int(name);
    if (!got || *got != want)
      throw InputError(file + ": attribute " + name + ": this run has " + std::to_string(want) + ", the checkpoint " +
                       (got ? std::to_string(*got) : std::string("none")) + " (not a checkpoint of this run)");
  };
  expect("particles", static_cast<std::int64_t>(x_.size()));
  expect("bonds", static_cast<std::int64_t>(bonds_.size()));
  expect("walls", static_cast<std::int64_t>(walls_.size()));
  expect("steps_planned", steps_planned_);
  const auto dt = in.attr_f64("time_step");
  if (!dt || *dt != dt_)
    throw InputError(file + ": attribute time_step: this run has " + std::to_string(dt_) +
                     " s (not a checkpoint of this run: another scene, time-step factor or assembly)");
  const auto n = static_cast<std::int64_t>(x_.size()), m = static_cast<std::int64_t>(bonds_.size());
  const auto nw = static_cast<std::int64_t>(near_wall_.size());
  const auto sc = in.read_f64(g + "/scalars", 11);
  time_ = sc[0];
  force_time_ = sc[1];
  step_ = static_cast<std::int64_t>(sc[2]);
  rebuilds_ = static_cast<std::int64_t>(sc[3]);
  dissipated_bank_ = sc[4];
  mean_ref_ = Vec3(sc[5], sc[6], sc[7]);
  next_sample_ = sc[8];
  next_snapshot_ = static_cast<int>(sc[9]);
  const double max_error = sc[10];
  const auto br = in.read_int(g + "/broken", 4);
  for (int k = 0; k < 4; ++k) broken_[k] = br[static_cast<std::size_t>(k)];
  for (auto [name, v] : {std::pair{"position", &x_}, {"velocity", &v_}, {"angular_velocity", &w_}, {"force", &f_},
                         {"torque", &t_}, {"initial_position", &x0_}, {"verlet_reference", &x_ref_}})
    *v = in.read_vec3(g + "/particles/" + name, n);
  dissipated_ = in.read_f64(g + "/particles/dissipated", n);
  wall_work_ = in.read_f64(g + "/particles/wall_work", n);
  restore_bond_order();
  BondState& B = bonds_;
  for (const auto& [name, column] : bond_datasets(B)) column->assign(in.read_f64(g + "/bonds/" + name, m));
  break_time_ = in.read_f64(g + "/bonds/break_time", m);
  B.intact = from_i64<std::uint8_t>(in.read_int(g + "/bonds/intact", m));
  intact_ = B.intact;
  for (std::size_t b = 0; b < B.size(); ++b) {
    B.alive[b] = B.intact[b] ? 1.0 : 0.0;
    dead_in_live_ += B.intact[b] ? 0 : 1;
  }
  mode_ = from_i64<std::int8_t>(in.read_int(g + "/bonds/failure_mode", m));
  ci_ = from_i64<std::uint32_t>(in.read_int(g + "/contacts/i"));
  const auto c = static_cast<std::int64_t>(ci_.size());
  cj_ = from_i64<std::uint32_t>(in.read_int(g + "/contacts/j", c));
  for (std::size_t k = 0; k < ci_.size(); ++k)
    if (ci_[k] >= x_.size() || cj_[k] >= x_.size())
      throw InputError(file + ": dataset " + g + "/contacts: particle index out of range at entry " + std::to_string(k));
  xi_ = in.read_vec3(g + "/contacts/xi", c);
  st_prev_ = in.read_f64(g + "/contacts/stiffness", c);
  power_prev_ = in.read_f64(g + "/contacts/power", c);
  rebuild_contact_adjacency();
  near_wall_ = from_i64<std::uint8_t>(in.read_int(g + "/walls/near", nw));
  wall_ref_ = in.read_f64(g + "/walls/reference", nw);
  wall_xi_ = in.read_vec3(g + "/walls/xi", nw);
  wall_st_prev_ = in.read_f64(g + "/walls/stiffness", nw);
  wall_power_prev_ = in.read_f64(g + "/walls/power", nw);
  wall_energy_ = in.read_f64(g + "/walls/energy", nw);
  wall_normal_force_ = in.read_f64(g + "/walls/normal_force", nw);
  wall_work_power_prev_ = in.read_f64(g + "/walls/work_power", nw);
  std::vector<EnergySample> e(in.read_f64(g + "/energy/time").size());
  const auto ne = static_cast<std::int64_t>(e.size());
  for (auto [name, mem] : {std::pair{"time", &EnergySample::time}, {"kinetic", &EnergySample::kinetic},
                           {"bond", &EnergySample::bond}, {"contact", &EnergySample::contact},
                           {"dissipated", &EnergySample::dissipated}, {"work", &EnergySample::work},
                           {"total", &EnergySample::total}}) {
    const auto col = in.read_f64(g + "/energy/" + name, ne);
    for (std::size_t k = 0; k < e.size(); ++k) e[k].*mem = col[k];
  }
  if (e.empty()) throw InputError(file + ": dataset " + g + "/energy/time: empty (a checkpoint has the t = 0 sample)");
  ledger_.restore(std::move(e), max_error);
  const auto ht = in.read_f64(g + "/history/time");
  const auto nh = static_cast<std::int64_t>(ht.size());
  const auto hf = in.read_f64(g + "/history/plate_force", nh);
  const auto hb = in.read_int(g + "/history/counts", nh, 4);
  history_.clear();
  for (std::size_t k = 0; k < ht.size(); ++k)
    history_.push_back({ht[k], hb[4 * k], hb[4 * k + 1], hb[4 * k + 2], hb[4 * k + 3], hf[k]});
  nonfinite_ = false;
}

}  // namespace dembreak
