#include "sim/bond_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>

#include "sim/simd_rows.hpp"

namespace dembreak {

using ebpm::Dof12;

std::vector<double> BondColumn::values() const {
  std::vector<double> v(size_);
  for (std::size_t k = 0; k < size_; ++k) v[k] = (*this)[k];
  return v;
}

void BondColumn::assign(const std::vector<double>& v) {
  assert(v.size() == size_);
  for (std::size_t k = 0; k < size_; ++k) (*this)[k] = v[k];
}

std::array<BondColumn*, BondState::kColumns> BondState::columns() {
  // In the order of BondState::Column.
  return {&fx0, &fx1, &fx2, &fy0, &fy1, &fy2, &fa0, &fa1, &fa2, &ma0, &ma1, &ma2, &mb1, &mb2, &ratio, &half_work,
          &spin, &inv_area, &radius_over_inertia, &axial, &torsional, &kb_a, &kb_b, &kb_c, &kb_d, &inv_tensile,
          &inv_compressive, &inv_shear, &alive};
}

void BondState::bind() {
  // The first 64-byte boundary in store_ (which holds 7 doubles more than the tiles).
  const auto raw = reinterpret_cast<std::uintptr_t>(store_.data());
  base_ = store_.empty() ? nullptr : store_.data() + ((64 - raw % 64) % 64) / sizeof(double);
  const std::array<BondColumn*, kColumns> c = columns();
  for (std::size_t q = 0; q < c.size(); ++q) {
    c[q]->base_ = base_ ? base_ + q * kBondTile : nullptr;
    c[q]->size_ = a.size();
  }
}

void BondState::resize(std::size_t m) {
  a.assign(m, 0);
  b.assign(m, 0);
  intact.assign(m, 1);
  stiffness.assign(m, ebpm::Stiffness{});
  s_tensile.assign(m, 0.0);
  s_compressive.assign(m, 0.0);
  s_shear.assign(m, 0.0);
  tiles_ = (m + kBondTile - 1) / kBondTile;
  store_.assign(tiles_ * BondColumn::kStride + 7, 0.0);
  bind();
}

BondState::BondState(const BondState& o)
    : a(o.a),
      b(o.b),
      s_tensile(o.s_tensile),
      s_compressive(o.s_compressive),
      s_shear(o.s_shear),
      tension_bending(o.tension_bending),
      intact(o.intact),
      stiffness(o.stiffness),
      store_(o.store_.size(), 0.0),
      tiles_(o.tiles_) {
  bind();  // this copy's boundary may sit elsewhere in its store than o's: copy the tiles themselves
  if (tiles_ > 0) std::copy(o.base_, o.base_ + tiles_ * BondColumn::kStride, base_);
}

BondState::BondState(BondState&& o) noexcept
    : a(std::move(o.a)),
      b(std::move(o.b)),
      s_tensile(std::move(o.s_tensile)),
      s_compressive(std::move(o.s_compressive)),
      s_shear(std::move(o.s_shear)),
      tension_bending(o.tension_bending),
      intact(std::move(o.intact)),
      stiffness(std::move(o.stiffness)),
      store_(std::move(o.store_)),
      tiles_(o.tiles_) {
  bind();  // a moved vector keeps its buffer, so the boundary stays where it was
  o.tiles_ = 0;
  o.bind();
}

BondState& BondState::operator=(const BondState& o) {
  if (this != &o) *this = BondState(o);
  return *this;
}

BondState& BondState::operator=(BondState&& o) noexcept {
  if (this == &o) return *this;
  a = std::move(o.a);
  b = std::move(o.b);
  s_tensile = std::move(o.s_tensile);
  s_compressive = std::move(o.s_compressive);
  s_shear = std::move(o.s_shear);
  tension_bending = o.tension_bending;
  intact = std::move(o.intact);
  stiffness = std::move(o.stiffness);
  store_ = std::move(o.store_);
  tiles_ = o.tiles_;
  bind();
  o.tiles_ = 0;
  o.bind();
  return *this;
}

ebpm::Dof12 BondState::load(std::size_t k) const {
  return {fa0[k], fa1[k], fa2[k], ma0[k], ma1[k], ma2[k], -fa0[k], -fa1[k], -fa2[k], -ma0[k], mb1[k], mb2[k]};
}

void BondState::set_frame(std::size_t k, const ebpm::Frame& f) {
  fx0[k] = f.x[0];
  fx1[k] = f.x[1];
  fx2[k] = f.x[2];
  fy0[k] = f.y[0];
  fy1[k] = f.y[1];
  fy2[k] = f.y[2];
}

void BondState::set_load(std::size_t k, const Dof12& F) {
  fa0[k] = F[0];
  fa1[k] = F[1];
  fa2[k] = F[2];
  ma0[k] = F[3];
  ma1[k] = F[4];
  ma2[k] = F[5];
  mb1[k] = F[10];
  mb2[k] = F[11];
}

namespace {
template <class T>
void reorder(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}
}  // namespace

void permute_bonds(BondState& s, const std::vector<std::uint32_t>& order) {
  // Column by column through one array of m doubles: a second set of tiles would be a fresh
  // allocation of the whole state, whose first-touch page faults cost more than the copy (66 ms
  // for 56,979 bonds on the VM of bench/README.md, session 11).
  std::vector<double> column(order.size());
  for (BondColumn* c : s.columns()) {
    for (std::size_t k = 0; k < order.size(); ++k) column[k] = (*c)[order[k]];
    for (std::size_t k = 0; k < order.size(); ++k) (*c)[k] = column[k];
  }
  reorder(s.a, order);
  reorder(s.b, order);
  reorder(s.intact, order);
  reorder(s.stiffness, order);
  reorder(s.s_tensile, order);
  reorder(s.s_compressive, order);
  reorder(s.s_shear, order);
}

BondState make_bond_state(const BondSet& bonds) {
  const std::size_t m = bonds.size();
  BondState s;
  s.resize(m);
  s.a = bonds.a;
  s.b = bonds.b;
  s.stiffness = bonds.stiffness;
  s.tension_bending = bonds.tension_bending;
  for (std::size_t k = 0; k < m; ++k) {
    s.alive[k] = 1.0;
    const ebpm::Stiffness& K = bonds.stiffness[k];
    s.inv_area[k] = K.inv_area;
    s.radius_over_inertia[k] = K.radius_over_inertia;
    s.axial[k] = K.axial;
    s.torsional[k] = K.torsional;
    // The bending entries exactly as ebpm::load_increment forms them.
    const double L = K.length, phi = K.phi, sb = K.bend;
    s.kb_a[k] = 12 * sb;
    s.kb_b[k] = 6 * sb * L;
    s.kb_c[k] = (4 + phi) * sb * L * L;
    s.kb_d[k] = (2 - phi) * sb * L * L;
    s.s_tensile[k] = bonds.strength[k].tensile;
    s.s_compressive[k] = bonds.strength[k].compressive;
    s.s_shear[k] = bonds.strength[k].shear;
    s.inv_tensile[k] = 1 / s.s_tensile[k];
    s.inv_compressive[k] = 1 / s.s_compressive[k];
    s.inv_shear[k] = 1 / s.s_shear[k];
    s.set_frame(k, bonds.frame[k]);
  }
  return s;
}

namespace {
// Eigen's order for a 3-vector dot product or squared norm, (a0 b0 + a1 b1) + a2 b2 (one packet
// of two, then the third term), which the scalar EBPM code gets through Eigen.
inline double dot3(double a0, double a1, double a2, double b0, double b1, double b2) {
  return (a0 * b0 + a1 * b1) + a2 * b2;
}

/// ebpm::carry on components, with the series for cos and sin (the caller has checked
/// |spin| < 1e-2 or flagged the bond): y carried from axis a to axis b and spun by `spin`.
inline void carry3(double y0, double y1, double y2, double a0, double a1, double a2, double b0, double b1, double b2,
                   double spin, double& o0, double& o1, double& o2) {
  const double q = dot3(b0, b1, b2, y0, y1, y2) / (1 + dot3(a0, a1, a2, b0, b1, b2));
  double r0 = y0 - q * (a0 + b0), r1 = y1 - q * (a1 + b1), r2 = y2 - q * (a2 + b2);
  const double s2 = spin * spin;
  const double c = 1 - s2 / 2 + s2 * s2 / 24;
  const double sn = spin * (1 - s2 / 6 + s2 * s2 / 120);
  const double c0 = b1 * r2 - b2 * r1, c1 = b2 * r0 - b0 * r2, c2 = b0 * r1 - b1 * r0;  // b × r
  const bool spun = spin != 0;
  r0 = spun ? c * r0 + sn * c0 : r0;
  r1 = spun ? c * r1 + sn * c1 : r1;
  r2 = spun ? c * r2 + sn * c2 : r2;
  const double rb = dot3(r0, r1, r2, b0, b1, b2);
  r0 -= rb * b0;
  r1 -= rb * b1;
  r2 -= rb * b2;
  const double n2 = dot3(r0, r1, r2, r0, r1, r2), inv = 1 / std::sqrt(n2);
  const double q0 = r0 * inv, q1 = r1 * inv, q2 = r2 * inv;  // ebpm::unit, computed always: no branch in the lanes
  o0 = n2 > 0 ? q0 : r0;
  o1 = n2 > 0 ? q1 : r1;
  o2 = n2 > 0 ? q2 : r2;
}

/// ebpm::end_loads on components: in the frame x̂ = n, ŷ = e, ẑ = n × e, the global force on α
/// g = −(F0 x̂ + F1 ŷ + F2 ẑ), its moment h = −(F3 x̂ + F4 ŷ + F5 ẑ), and β's moment
/// q = −(−F3 x̂ + F10 ŷ + F11 ẑ) (β's force is −g).
inline void end_loads9(double F0, double F1, double F2, double F3, double F4, double F5, double F10, double F11,
                       double n0, double n1, double n2, double e0, double e1, double e2, double (&g)[3],
                       double (&h)[3], double (&q)[3]) {
  const double c0 = n1 * e2 - n2 * e1, c1 = n2 * e0 - n0 * e2, c2 = n0 * e1 - n1 * e0;
  g[0] = -((F0 * n0 + F1 * e0) + F2 * c0);
  g[1] = -((F0 * n1 + F1 * e1) + F2 * c1);
  g[2] = -((F0 * n2 + F1 * e2) + F2 * c2);
  h[0] = -((F3 * n0 + F4 * e0) + F5 * c0);
  h[1] = -((F3 * n1 + F4 * e1) + F5 * c1);
  h[2] = -((F3 * n2 + F4 * e2) + F5 * c2);
  q[0] = -((-F3 * n0 + F10 * e0) + F11 * c0);
  q[1] = -((-F3 * n1 + F10 * e1) + F11 * c1);
  q[2] = -((-F3 * n2 + F10 * e2) + F11 * c2);
}
}  // namespace

ebpm::EndLoads bond_end_loads(const BondState& s, std::size_t k) {
  if (s.alive[k] == 0.0) return {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  double g[3], h[3], q[3];
  end_loads9(s.fa0[k], s.fa1[k], s.fa2[k], s.ma0[k], s.ma1[k], s.ma2[k], s.mb1[k], s.mb2[k], s.fx0[k], s.fx1[k],
             s.fx2[k], s.fy0[k], s.fy1[k], s.fy2[k], g, h, q);
  return {Vec3(g[0], g[1], g[2]), Vec3(h[0], h[1], h[2]), Vec3(-g[0], -g[1], -g[2]), Vec3(q[0], q[1], q[2])};
}

// One bond per lane; every store is a select, so the loops have no branch. See the header for why
// the result equals advance_bond_scalar bit for bit. A block of bonds goes through four loops:
// a scalar one that gathers the particle data into contiguous scratch (the lanes then load
// vectors: no gather instructions, slow or missing on many CPUs), then three lane-parallel
// passes, split where few values cross, so that the vector registers suffice (one pass spilled
// a third of its instructions to the stack with AVX2's 16 registers).
namespace {
constexpr std::size_t kBlock = 128;

// Software prefetch, for bodies whose bond state (232 B per bond in the tiles) and particle data
// outgrow the caches: from 20,000 bonds on (bench/README.md, session 9: 13–19 % off the step from
// 1e5 bonds, 2–4 % dearer below 1e4; session 11: with the state in tiles, 3–5 % at 1e6 bonds). Two
// kinds of stream stall the kernel there: the bond state, whose lines each pass reads only some
// of (pass 1 seven of a tile's 29), and the β particles, which the Morton order puts up to n/2
// entries away from α (10 % of the bonds more than 2,000 particles). Prefetches change no result.
// The threshold is kPrefetchFromBonds (bond_kernel.hpp).
constexpr std::size_t kColumnLead = 2 * kBlock;  // the tiles of the block after next
constexpr std::size_t kParticleLead = 32;        // the β particle of the bond 32 on

/// What gather_block reads: the particles' x, v, ω (3 doubles each) and the bonds' ends.
struct GatherInput {
  const double* x;
  const double* v;
  const double* w;
  const std::uint32_t* ia;
  const std::uint32_t* ib;
};

/// The large-body prefetch, issued by the gather a group of four bonds at a time: a share of the
/// tiles of the block after next (kBlock / kBondTile tiles of kColumns lines, the block's share of
/// the one stream the state is; 15 lines per group), the ends' indices and ownership flags of the
/// block after next (the last group), and the x, v, ω and load sums of the β particles
/// kParticleLead bonds on (both lines of a row that crosses one). Addresses are formed as
/// integers: lines past the last tile or the end of a narrow array may be named, which a prefetch
/// may do and a pointer may not.
class Prefetch {
 public:
  Prefetch(const BondState& s, const std::uint8_t* direct, const double* force, const double* torque)
      : s_(s), direct_(direct), force_(force), torque_(torque) {}
  /// For the group of bonds first + l … first + l + 3 (l a multiple of 4) of a range ending at end.
  void fetch_group(const GatherInput& in, std::size_t first, std::size_t l, std::size_t end) const {
    const std::size_t ahead = first + kColumnLead;
    if (ahead < end) {
      constexpr std::size_t kLinesPerGroup = (kBlock / kBondTile * BondState::kColumns + kBlock / 4 - 2) / (kBlock / 4 - 1);
      static_assert(kLinesPerGroup * (kBlock / 4 - 1) >= kBlock / kBondTile * BondState::kColumns);
      const std::size_t group = l >> 2;
      if (group + 1 < kBlock / 4) {
        const auto p = reinterpret_cast<std::uintptr_t>(s_.tile(ahead)) + group * kLinesPerGroup * 64;
        const auto stop = reinterpret_cast<std::uintptr_t>(s_.tiles_end());
        for (std::uintptr_t o = p; o < std::min(p + kLinesPerGroup * 64, stop); o += 64)
          __builtin_prefetch(reinterpret_cast<const void*>(o), 1, 3);
      } else {
        for (std::uintptr_t o = 0; o < kBlock * sizeof(std::uint32_t); o += 64) {
          __builtin_prefetch(reinterpret_cast<const void*>(reinterpret_cast<std::uintptr_t>(in.ia + ahead) + o), 0, 3);
          __builtin_prefetch(reinterpret_cast<const void*>(reinterpret_cast<std::uintptr_t>(in.ib + ahead) + o), 0, 3);
        }
        for (std::uintptr_t o = 0; o < kBlock; o += 64)
          __builtin_prefetch(reinterpret_cast<const void*>(reinterpret_cast<std::uintptr_t>(direct_ + ahead) + o), 0, 3);
      }
    }
    for (std::size_t k = first + l + kParticleLead; k < std::min(first + l + 4 + kParticleLead, end); ++k) {
      const std::size_t j = 3 * static_cast<std::size_t>(in.ib[k]);
      __builtin_prefetch(in.x + j, 0, 3);
      __builtin_prefetch(in.v + j, 0, 3);
      __builtin_prefetch(in.w + j, 0, 3);
      __builtin_prefetch(force_ + j, 1, 3);
      __builtin_prefetch(torque_ + j, 1, 3);
      // A row's last double: a quarter of the 24-byte rows end on the next line (session 11:
      // −7.5 % of the kernel at 10⁶ bonds).
      __builtin_prefetch(in.x + j + 2, 0, 3);
      __builtin_prefetch(in.v + j + 2, 0, 3);
      __builtin_prefetch(in.w + j + 2, 0, 3);
      __builtin_prefetch(force_ + j + 2, 1, 3);
      __builtin_prefetch(torque_ + j + 2, 1, 3);
    }
  }

 private:
  const BondState& s_;
  const std::uint8_t* direct_;
  const double* force_;
  const double* torque_;
};

struct Scratch {
  double d0[kBlock], d1[kBlock], d2[kBlock];  // x_β − x_α
  double va0[kBlock], va1[kBlock], va2[kBlock], vb0[kBlock], vb1[kBlock], vb2[kBlock];
  double wa0[kBlock], wa1[kBlock], wa2[kBlock], wb0[kBlock], wb1[kBlock], wb2[kBlock];
  double n0[kBlock], n1[kBlock], n2[kBlock];  // the new axis
  double m0[kBlock], m1[kBlock], m2[kBlock];  // the mid-step axis
  double y0[kBlock], y1[kBlock], y2[kBlock];  // ŷ at mid-step
  double u[12][kBlock];                       // Δu in the mid-step frame
  double o[9][kBlock];                        // the global end loads: force on α, moments on α, β
  double loads[kBlock];                       // 1: the bond applies them (live, not breaking)
};

/// Two doubles that the vector unit adds as one (GCC's vector extension: SSE2 or AVX, per clone).
typedef double Pair __attribute__((vector_size(16)));

/// p[0] += a[0], p[1] += a[1]: the sums of a particle's x and y components in one instruction.
inline void add_pair(double* p, Pair a) {
  Pair s;
  std::memcpy(&s, p, sizeof s);
  s += a;
  std::memcpy(p, &s, sizeof s);
}

/// p[0] −= a[0], p[1] −= a[1].
inline void subtract_pair(double* p, Pair a) {
  Pair s;
  std::memcpy(&s, p, sizeof s);
  s -= a;
  std::memcpy(p, &s, sizeof s);
}

/// Scratch rows d = x_β − x_α, v and ω of both ends for bonds first … first + l_end − 1, from l_begin.
inline void gather_bonds(const GatherInput& in, std::size_t first, std::size_t l_begin, std::size_t l_end,
                         Scratch& g) {
  for (std::size_t l = l_begin; l < l_end; ++l) {
    const std::size_t i = 3 * static_cast<std::size_t>(in.ia[first + l]);
    const std::size_t j = 3 * static_cast<std::size_t>(in.ib[first + l]);
    g.d0[l] = in.x[j] - in.x[i];
    g.d1[l] = in.x[j + 1] - in.x[i + 1];
    g.d2[l] = in.x[j + 2] - in.x[i + 2];
    g.va0[l] = in.v[i];
    g.va1[l] = in.v[i + 1];
    g.va2[l] = in.v[i + 2];
    g.vb0[l] = in.v[j];
    g.vb1[l] = in.v[j + 1];
    g.vb2[l] = in.v[j + 2];
    g.wa0[l] = in.w[i];
    g.wa1[l] = in.w[i + 1];
    g.wa2[l] = in.w[i + 2];
    g.wb0[l] = in.w[j];
    g.wb1[l] = in.w[j + 1];
    g.wb2[l] = in.w[j + 2];
  }
}

/// The gather of a block (count ≤ kBlock bonds from `first`), in groups of four bonds so that the
/// large-body prefetch (Prefetch) is tested once per group. Function multiversioning picks the version for the CPU at load time; both copy the
/// same doubles (the only arithmetic, x_β − x_α, is one subtraction per component in either).
__attribute__((target("default"))) void gather_block(const GatherInput& in, std::size_t first, std::size_t count,
                                                      std::size_t end, const Prefetch* prefetch, Scratch& g) {
  for (std::size_t l = 0; l < count; l += 4) {
    if (prefetch) prefetch->fetch_group(in, first, l, end);
    gather_bonds(in, first, l, std::min(l + 4, count), g);
  }
}

#if defined(__x86_64__)
using simd_rows::copy_columns;
using simd_rows::load_columns;

/// AVX2: four bonds at a time, their particles' rows transposed to the scratch's columns in
/// registers, the columns stored whole: about half the scalar gather's instructions.
__attribute__((target("avx2"))) void gather_block(const GatherInput& in, std::size_t first, std::size_t count,
                                                   std::size_t end, const Prefetch* prefetch, Scratch& g) {
  std::size_t l = 0;
  for (; l + 4 <= count; l += 4) {
    if (prefetch) prefetch->fetch_group(in, first, l, end);
    const std::uint32_t* a = in.ia + first + l;
    const std::uint32_t* b = in.ib + first + l;
    const std::size_t i0 = 3 * std::size_t{a[0]}, i1 = 3 * std::size_t{a[1]}, i2 = 3 * std::size_t{a[2]},
                      i3 = 3 * std::size_t{a[3]};
    const std::size_t j0 = 3 * std::size_t{b[0]}, j1 = 3 * std::size_t{b[1]}, j2 = 3 * std::size_t{b[2]},
                      j3 = 3 * std::size_t{b[3]};
    __m256d xa0, xa1, xa2, xb0, xb1, xb2;
    load_columns(in.x, i0, i1, i2, i3, xa0, xa1, xa2);
    load_columns(in.x, j0, j1, j2, j3, xb0, xb1, xb2);
    _mm256_storeu_pd(g.d0 + l, _mm256_sub_pd(xb0, xa0));
    _mm256_storeu_pd(g.d1 + l, _mm256_sub_pd(xb1, xa1));
    _mm256_storeu_pd(g.d2 + l, _mm256_sub_pd(xb2, xa2));
    copy_columns(in.v, i0, i1, i2, i3, g.va0, g.va1, g.va2, l);
    copy_columns(in.v, j0, j1, j2, j3, g.vb0, g.vb1, g.vb2, l);
    copy_columns(in.w, i0, i1, i2, i3, g.wa0, g.wa1, g.wa2, l);
    copy_columns(in.w, j0, j1, j2, j3, g.wb0, g.wb1, g.wb2, l);
  }
  if (l < count) {
    if (prefetch) prefetch->fetch_group(in, first, l, end);
    gather_bonds(in, first, l, count, g);
  }
}
#endif
}  // namespace

__attribute__((target_clones("avx512f", "avx2", "default"))) void advance_bonds(
    BondState& s, std::size_t begin, std::size_t end, const Vec3Array& x, const Vec3Array& v, const Vec3Array& w,
    double dt, const BondLoadSums& out) {
  const double* __restrict X = x.data()->data();
  const double* __restrict V = v.data()->data();
  const double* __restrict W = w.data()->data();
  const std::uint32_t* __restrict ia = s.a.data();
  const std::uint32_t* __restrict ib = s.b.data();
  double* __restrict SF = out.force;
  double* __restrict ST = out.torque;
  const std::uint8_t* __restrict direct = out.direct;
  const double c_bend = s.tension_bending;
  Scratch g;

  // Software prefetch for a body whose state outgrows the caches (see Prefetch).
  const Prefetch tiles(s, direct, SF, ST);
  const Prefetch* prefetch = s.size() >= kPrefetchFromBonds ? &tiles : nullptr;
  const GatherInput in{X, V, W, ia, ib};

  for (std::size_t block = begin; block < end; block += kBlock) {
    const std::size_t count = std::min(kBlock, end - block);
    double* __restrict u[12];
    for (int q = 0; q < 12; ++q) u[q] = g.u[q];
    gather_block(in, block, count, end, prefetch, g);

    // Each pass walks the block's tiles, with the columns it uses as restrict pointers into the
    // tile and a SIMD loop over the tile's bonds (l indexes the block's scratch, j the tile). One
    // walk running all three passes per tile was 23–25 % slower (session 11): two vector iterations
    // per loop leave the prologues and epilogues a large share.
    // Pass 1 (ebpm::advance, first half): the new axis x̂ = normalise(x_β − x_α), the mid-step
    // axis, the half spin, ŷ carried to mid-step, ẑ_mid, and Δu = (Δd, Δθ) of both ends
    // (Δd = Δt v, Δθ = Δt ω at half-step) in that frame.
    for (std::size_t l0 = 0, n = 0; l0 < count; l0 += n) {  // the block's tiles (or parts of them)
      n = std::min(kBondTile - (block + l0) % kBondTile, count - l0);  // to the tile's end
      double* T = s.lane(block + l0);
      double* __restrict fx0 = T + BondState::kFx0 * kBondTile;
      double* __restrict fx1 = T + BondState::kFx1 * kBondTile;
      double* __restrict fx2 = T + BondState::kFx2 * kBondTile;
      double* __restrict fy0 = T + BondState::kFy0 * kBondTile;
      double* __restrict fy1 = T + BondState::kFy1 * kBondTile;
      double* __restrict fy2 = T + BondState::kFy2 * kBondTile;
      double* __restrict spin = T + BondState::kSpin * kBondTile;
#pragma omp simd
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t l = l0 + j;
        const double d0 = g.d0[l], d1 = g.d1[l], d2 = g.d2[l];
        const double dn2 = dot3(d0, d1, d2, d0, d1, d2), dinv = 1 / std::sqrt(dn2);
        const double dq0 = d0 * dinv, dq1 = d1 * dinv, dq2 = d2 * dinv;
        const double n0 = dn2 > 0 ? dq0 : d0, n1 = dn2 > 0 ? dq1 : d1, n2 = dn2 > 0 ? dq2 : d2;
        const double x0 = fx0[j], x1 = fx1[j], x2 = fx2[j];
        const double s0 = x0 + n0, s1 = x1 + n1, s2 = x2 + n2;
        const double sn2 = dot3(s0, s1, s2, s0, s1, s2), sinv = 1 / std::sqrt(sn2);
        const double sq0 = s0 * sinv, sq1 = s1 * sinv, sq2 = s2 * sinv;
        const double m0 = sn2 > 0 ? sq0 : s0, m1 = sn2 > 0 ? sq1 : s1, m2 = sn2 > 0 ? sq2 : s2;
        const double ta0 = dt * g.wa0[l], ta1 = dt * g.wa1[l], ta2 = dt * g.wa2[l];
        const double tb0 = dt * g.wb0[l], tb1 = dt * g.wb1[l], tb2 = dt * g.wb2[l];
        const double half = 0.5 * (0.5 * dot3(ta0 + tb0, ta1 + tb1, ta2 + tb2, m0, m1, m2));
        double y0, y1, y2;
        carry3(fy0[j], fy1[j], fy2[j], x0, x1, x2, m0, m1, m2, half, y0, y1, y2);
        const double z0 = m1 * y2 - m2 * y1, z1 = m2 * y0 - m0 * y2, z2 = m0 * y1 - m1 * y0;
        const double pa0 = dt * g.va0[l], pa1 = dt * g.va1[l], pa2 = dt * g.va2[l];
        const double pb0 = dt * g.vb0[l], pb1 = dt * g.vb1[l], pb2 = dt * g.vb2[l];
        u[0][l] = dot3(pa0, pa1, pa2, m0, m1, m2);
        u[1][l] = dot3(pa0, pa1, pa2, y0, y1, y2);
        u[2][l] = dot3(pa0, pa1, pa2, z0, z1, z2);
        u[3][l] = dot3(ta0, ta1, ta2, m0, m1, m2);
        u[4][l] = dot3(ta0, ta1, ta2, y0, y1, y2);
        u[5][l] = dot3(ta0, ta1, ta2, z0, z1, z2);
        u[6][l] = dot3(pb0, pb1, pb2, m0, m1, m2);
        u[7][l] = dot3(pb0, pb1, pb2, y0, y1, y2);
        u[8][l] = dot3(pb0, pb1, pb2, z0, z1, z2);
        u[9][l] = dot3(tb0, tb1, tb2, m0, m1, m2);
        u[10][l] = dot3(tb0, tb1, tb2, y0, y1, y2);
        u[11][l] = dot3(tb0, tb1, tb2, z0, z1, z2);
        g.n0[l] = n0;
        g.n1[l] = n1;
        g.n2[l] = n2;
        g.m0[l] = m0;
        g.m1[l] = m1;
        g.m2[l] = m2;
        g.y0[l] = y0;
        g.y1[l] = y1;
        g.y2[l] = y2;
        spin[j] = half;
      }
    }

    // Pass 2 (ebpm::advance, second half): F += K Δu (Eq. 6, ebpm::load_increment), Σ F·Δu in
    // ebpm's component order, and the frame carried on to the new axis with the other half of
    // the spin. Written for a live bond whose spin the series covers; the others keep theirs.
    for (std::size_t l0 = 0, n = 0; l0 < count; l0 += n) {  // the block's tiles (or parts of them)
      n = std::min(kBondTile - (block + l0) % kBondTile, count - l0);  // to the tile's end
      double* T = s.lane(block + l0);
      const double* __restrict axial = T + BondState::kAxial * kBondTile;
      const double* __restrict torsional = T + BondState::kTorsional * kBondTile;
      const double* __restrict ka = T + BondState::kKbA * kBondTile;
      const double* __restrict kb = T + BondState::kKbB * kBondTile;
      const double* __restrict kc = T + BondState::kKbC * kBondTile;
      const double* __restrict kd = T + BondState::kKbD * kBondTile;
      const double* __restrict alive = T + BondState::kAlive * kBondTile;
      double* __restrict fx0 = T + BondState::kFx0 * kBondTile;
      double* __restrict fx1 = T + BondState::kFx1 * kBondTile;
      double* __restrict fx2 = T + BondState::kFx2 * kBondTile;
      double* __restrict fy0 = T + BondState::kFy0 * kBondTile;
      double* __restrict fy1 = T + BondState::kFy1 * kBondTile;
      double* __restrict fy2 = T + BondState::kFy2 * kBondTile;
      double* __restrict FA0 = T + BondState::kFa0 * kBondTile;
      double* __restrict FA1 = T + BondState::kFa1 * kBondTile;
      double* __restrict FA2 = T + BondState::kFa2 * kBondTile;
      double* __restrict MA0 = T + BondState::kMa0 * kBondTile;
      double* __restrict MA1 = T + BondState::kMa1 * kBondTile;
      double* __restrict MA2 = T + BondState::kMa2 * kBondTile;
      double* __restrict MB1 = T + BondState::kMb1 * kBondTile;
      double* __restrict MB2 = T + BondState::kMb2 * kBondTile;
      double* __restrict half_work = T + BondState::kHalfWork * kBondTile;
      double* __restrict spin = T + BondState::kSpin * kBondTile;
#pragma omp simd
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t l = l0 + j;
        const double half = spin[j];
        const bool adv = (alive[j] != 0.0) & (std::abs(half) < kLaneSpinLimit);  // & not &&: lane masks
        const double u0 = u[0][l], u1 = u[1][l], u2 = u[2][l], u3 = u[3][l], u4 = u[4][l], u5 = u[5][l];
        const double u6 = u[6][l], u7 = u[7][l], u8 = u[8][l], u9 = u[9][l], u10 = u[10][l], u11 = u[11][l];
        const double fx = axial[j] * (u0 - u6), mx = torsional[j] * (u3 - u9);
        const double dy = u1 - u7, dz = u2 - u8;
        const double fy = ka[j] * dy + kb[j] * (u5 + u11), fz = ka[j] * dz - kb[j] * (u4 + u10);
        const double oF0 = FA0[j], oF1 = FA1[j], oF2 = FA2[j], oF3 = MA0[j], oF4 = MA1[j], oF5 = MA2[j],
                     oF10 = MB1[j], oF11 = MB2[j];
        const double F0 = oF0 + fx, F1 = oF1 + fy, F2 = oF2 + fz, F3 = oF3 + mx;
        const double F4 = oF4 + (-kb[j] * dz + kc[j] * u4 + kd[j] * u10);
        const double F5 = oF5 + (kb[j] * dy + kc[j] * u5 + kd[j] * u11);
        const double F10 = oF10 + (-kb[j] * dz + kd[j] * u4 + kc[j] * u10);
        const double F11 = oF11 + (kb[j] * dy + kd[j] * u5 + kc[j] * u11);
        double hw = 0;
        hw += F0 * u0;
        hw += F1 * u1;
        hw += F2 * u2;
        hw += F3 * u3;
        hw += F4 * u4;
        hw += F5 * u5;
        hw += -F0 * u6;
        hw += -F1 * u7;
        hw += -F2 * u8;
        hw += -F3 * u9;
        hw += F10 * u10;
        hw += F11 * u11;
        double e0, e1, e2;
        carry3(g.y0[l], g.y1[l], g.y2[l], g.m0[l], g.m1[l], g.m2[l], g.n0[l], g.n1[l], g.n2[l], half, e0, e1, e2);
        const double ohw = half_work[j], ox0 = fx0[j], ox1 = fx1[j], ox2 = fx2[j], oy0 = fy0[j], oy1 = fy1[j],
                     oy2 = fy2[j];
        FA0[j] = adv ? F0 : oF0;
        FA1[j] = adv ? F1 : oF1;
        FA2[j] = adv ? F2 : oF2;
        MA0[j] = adv ? F3 : oF3;
        MA1[j] = adv ? F4 : oF4;
        MA2[j] = adv ? F5 : oF5;
        MB1[j] = adv ? F10 : oF10;
        MB2[j] = adv ? F11 : oF11;
        half_work[j] = adv ? hw : ohw;
        fx0[j] = adv ? g.n0[l] : ox0;
        fx1[j] = adv ? g.n1[l] : ox1;
        fx2[j] = adv ? g.n2[l] : ox2;
        fy0[j] = adv ? e0 : oy0;
        fy1[j] = adv ? e1 : oy1;
        fy2[j] = adv ? e2 : oy2;
      }
    }

    // Pass 3: stresses (Eqs 9–13, ebpm::stresses), the failure check (ebpm::failure) on
    // F(t+Δt), and the global end loads (ebpm::end_loads) in the new frame x̂, ŷ, ẑ = x̂ × ŷ.
    // A bond left for the scalar path gets ratio +inf, so that one test (ratio ≥ 1) finds both
    // it and a breaking bond; a broken bond holds no load.
    for (std::size_t l0 = 0, n = 0; l0 < count; l0 += n) {  // the block's tiles (or parts of them)
      n = std::min(kBondTile - (block + l0) % kBondTile, count - l0);  // to the tile's end
      double* T = s.lane(block + l0);
      const double* __restrict inv_area = T + BondState::kInvArea * kBondTile;
      const double* __restrict r_over_i = T + BondState::kRadiusOverInertia * kBondTile;
      const double* __restrict inv_st = T + BondState::kInvTensile * kBondTile;
      const double* __restrict inv_sc = T + BondState::kInvCompressive * kBondTile;
      const double* __restrict inv_ss = T + BondState::kInvShear * kBondTile;
      const double* __restrict alive = T + BondState::kAlive * kBondTile;
      double* __restrict fx0 = T + BondState::kFx0 * kBondTile;
      double* __restrict fx1 = T + BondState::kFx1 * kBondTile;
      double* __restrict fx2 = T + BondState::kFx2 * kBondTile;
      double* __restrict fy0 = T + BondState::kFy0 * kBondTile;
      double* __restrict fy1 = T + BondState::kFy1 * kBondTile;
      double* __restrict fy2 = T + BondState::kFy2 * kBondTile;
      double* __restrict FA0 = T + BondState::kFa0 * kBondTile;
      double* __restrict FA1 = T + BondState::kFa1 * kBondTile;
      double* __restrict FA2 = T + BondState::kFa2 * kBondTile;
      double* __restrict MA0 = T + BondState::kMa0 * kBondTile;
      double* __restrict MA1 = T + BondState::kMa1 * kBondTile;
      double* __restrict MA2 = T + BondState::kMa2 * kBondTile;
      double* __restrict MB1 = T + BondState::kMb1 * kBondTile;
      double* __restrict MB2 = T + BondState::kMb2 * kBondTile;
      double* __restrict ratio = T + BondState::kRatio * kBondTile;
      double* __restrict spin = T + BondState::kSpin * kBondTile;
#pragma omp simd
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t l = l0 + j;
        const bool live = alive[j] != 0.0;
        const bool flagged = live & !(std::abs(spin[j]) < kLaneSpinLimit);
        const bool adv = live & !flagged;
        const double F0 = FA0[j], F1 = FA1[j], F2 = FA2[j], F3 = MA0[j], F4 = MA1[j], F5 = MA2[j], F10 = MB1[j],
                     F11 = MB2[j];
        const double ax = -F0 * inv_area[j];
        const double ma2 = F4 * F4 + F5 * F5, mb2 = F10 * F10 + F11 * F11;
        const double bend = r_over_i[j] * std::sqrt(ma2 < mb2 ? mb2 : ma2);
        const double tension = ax + c_bend * bend, compression = bend - ax;
        const double shear = std::abs(F3) * (0.5 * r_over_i[j]) + std::sqrt(F1 * F1 + F2 * F2) * (4.0 / 3.0 * inv_area[j]);
        const double rt = tension * inv_st[j], rc = compression * inv_sc[j], rs = shear * inv_ss[j];
        double worst = rt;
        worst = worst < rc ? rc : worst;
        worst = worst < rs ? rs : worst;
        const bool loads = adv & !(worst >= 1);
        double G[3], H[3], Q[3];
        end_loads9(F0, F1, F2, F3, F4, F5, F10, F11, fx0[j], fx1[j], fx2[j], fy0[j], fy1[j], fy2[j], G, H, Q);
        const double ora = ratio[j];
        ratio[j] = adv ? worst : flagged ? std::numeric_limits<double>::infinity() : ora;
        g.o[0][l] = loads ? G[0] : 0.0;
        g.o[1][l] = loads ? G[1] : 0.0;
        g.o[2][l] = loads ? G[2] : 0.0;
        g.o[3][l] = loads ? H[0] : 0.0;
        g.o[4][l] = loads ? H[1] : 0.0;
        g.o[5][l] = loads ? H[2] : 0.0;
        g.o[6][l] = loads ? Q[0] : 0.0;
        g.o[7][l] = loads ? Q[1] : 0.0;
        g.o[8][l] = loads ? Q[2] : 0.0;
        g.loads[l] = loads ? 1.0 : 0.0;
      }
    }

    // The scatter, serial in bond order: each end load added to its particle's sums (or deferred
    // to the caller when an earlier range owns that particle), and the bonds the break scan needs.
    // A bond that applies no load adds nothing (a sum that starts at +0 is never −0, so adding +0
    // would not change it). A block whose bonds' ends all belong to this range (all of them with
    // one thread) takes a copy of the loop without the ownership tests and the deferral.
    unsigned owned = 3;
    for (std::size_t l = 0; l < count; ++l) owned &= direct[block + l];
    if (owned == 3) {
      for (std::size_t l = 0; l < count; ++l) {
        const std::size_t k = block + l;
        if (g.loads[l] == 0.0) {
          if (s.alive[k] != 0.0) out.candidates->push_back(static_cast<std::uint32_t>(k));
          continue;
        }
        double* Fa = SF + 3 * static_cast<std::size_t>(ia[k]);
        double* Ta = ST + 3 * static_cast<std::size_t>(ia[k]);
        double* Fb = SF + 3 * static_cast<std::size_t>(ib[k]);
        double* Tb = ST + 3 * static_cast<std::size_t>(ib[k]);
        const Pair f01 = {g.o[0][l], g.o[1][l]};
        const double f2 = g.o[2][l];
        add_pair(Fa, f01);
        Fa[2] += f2;
        add_pair(Ta, Pair{g.o[3][l], g.o[4][l]});
        Ta[2] += g.o[5][l];
        subtract_pair(Fb, f01);
        Fb[2] -= f2;
        add_pair(Tb, Pair{g.o[6][l], g.o[7][l]});
        Tb[2] += g.o[8][l];
      }
      continue;
    }
    for (std::size_t l = 0; l < count; ++l) {
      const std::size_t k = block + l;
      if (g.loads[l] == 0.0) {  // a live bond that applies no load has ratio ≥ 1: breaking, or flagged
        if (s.alive[k] != 0.0) out.candidates->push_back(static_cast<std::uint32_t>(k));
        continue;
      }
      const std::uint32_t pa = ia[k], pb = ib[k];
      const double o0 = g.o[0][l], o1 = g.o[1][l], o2 = g.o[2][l];
      if (direct[k] & 1) {
        double* F = SF + 3 * static_cast<std::size_t>(pa);
        double* T = ST + 3 * static_cast<std::size_t>(pa);
        F[0] += o0;
        F[1] += o1;
        F[2] += o2;
        T[0] += g.o[3][l];
        T[1] += g.o[4][l];
        T[2] += g.o[5][l];
      } else {
        out.deferred->push_back({pa, {o0, o1, o2}, {g.o[3][l], g.o[4][l], g.o[5][l]}});
      }
      if (direct[k] & 2) {
        double* F = SF + 3 * static_cast<std::size_t>(pb);
        double* T = ST + 3 * static_cast<std::size_t>(pb);
        F[0] -= o0;
        F[1] -= o1;
        F[2] -= o2;
        T[0] += g.o[6][l];
        T[1] += g.o[7][l];
        T[2] += g.o[8][l];
      } else {
        out.deferred->push_back({pb, {-o0, -o1, -o2}, {g.o[6][l], g.o[7][l], g.o[8][l]}});
      }
    }
  }
}

ebpm::EndLoads advance_bond_scalar(BondState& s, std::size_t k, const Vec3Array& x, const Vec3Array& v,
                                   const Vec3Array& w, double dt) {
  if (!s.alive[k]) return {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  const std::uint32_t i = s.a[k], j = s.b[k];
  ebpm::Frame frame = s.frame(k);
  Dof12 F = s.load(k);
  const Dof12 du =
      ebpm::advance(s.stiffness[k], frame, F, ebpm::unit(x[j] - x[i]), dt * v[i], dt * v[j], dt * w[i], dt * w[j]);
  s.set_frame(k, frame);
  s.set_load(k, F);
  double ratio = 0;
  const FailureMode mode = ebpm::failure(ebpm::stresses(s.stiffness[k], F, s.tension_bending), s.strength(k), &ratio);
  s.ratio[k] = ratio;
  double hw = 0;
  for (std::size_t q = 0; q < 12; ++q) hw += F[q] * du[q];
  s.half_work[k] = hw;
  // A broken bond holds no load.
  if (mode != FailureMode::intact) return {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  return ebpm::end_loads(frame, F);
}

}  // namespace dembreak
