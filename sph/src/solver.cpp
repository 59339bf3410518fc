#include "wavestrike/sph/solver.hpp"

#include "wavestrike/sph/execution.hpp"
#include "wavestrike/sph/neighbour_gather.hpp"
#include "wavestrike/sph/physics/pair_terms.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

namespace wavestrike::sph {

namespace {
template <int D>
std::string format_position(const Vec<D>& x) {
  std::ostringstream s;
  s << "(";
  for (int d = 0; d < D; ++d) s << (d ? ", " : "") << x[d];
  s << ") m";
  return s.str();
}
template <int D>
Vec<D> to_vec(const std::array<Real, 3>& a) {
  Vec<D> v;
  for (int d = 0; d < D; ++d) v[d] = a[d];
  return v;
}
}  // namespace

namespace {
/// Lattice points of the walls, each once (a point that two wall regions claim keeps the first region's
/// particle), with the index of the region (into c.walls) it belongs to, in creation order.
struct WallLattice {
  std::vector<std::array<Real, 3>> points;
  std::vector<int> region;
};
std::array<long, 3> lattice_key(const std::array<Real, 3>& q, int dim, Real dp) {
  std::array<long, 3> k{0, 0, 0};
  for (int d = 0; d < dim; ++d) k[d] = std::lround(q[d] / dp - 0.5);
  return k;
}
WallLattice wall_lattice(const SphCase& c, int dim, std::map<std::array<long, 3>, int>& occupied) {
  WallLattice w;
  for (std::size_t r = 0; r < c.walls.size(); ++r)
    for (const auto& q : fill_lattice(c.walls[r].shape, dim, c.dp))
      if (occupied.emplace(lattice_key(q, dim, c.dp), 1).second) {
        w.points.push_back(q);
        w.region.push_back(static_cast<int>(r));
      }
  return w;
}
}  // namespace

std::vector<int> wall_regions(const SphCase& c) {
  std::map<std::array<long, 3>, int> occupied;
  return wall_lattice(c, c.dim, occupied).region;
}

template <int D>
ParticleSet<D> build_particles(const SphCase& c) {
  const TaitEquationOfState eos(c.rho0, c.c0, c.gamma);
  const Real g = c.gravity_magnitude();
  const Real volume = std::pow(c.dp, D);

  // Walls first: a lattice point that is both wall and fluid is a wall.
  auto key = [&](const std::array<Real, 3>& q) { return lattice_key(q, D, c.dp); };
  std::map<std::array<long, 3>, int> occupied;
  const WallLattice walls = wall_lattice(c, D, occupied);
  const std::vector<std::array<Real, 3>>& wall_points = walls.points;
  std::vector<std::array<Real, 3>> fluid_points;
  for (const Shape& s : c.fluid)
    for (const auto& q : fill_lattice(s, D, c.dp))
      if (occupied.emplace(key(q), 0).second) fluid_points.push_back(q);

  // Hydrostatic depth: the free surface of a particle's lattice column is the top of the highest fluid
  // particle in that column (dp/2 above its centre). The gravity direction is the last axis.
  std::map<std::array<long, 3>, Real> column_top;
  for (const auto& q : fluid_points) {
    auto k = key(q);
    k[D - 1] = 0;
    auto it = column_top.find(k);
    const Real top = q[D - 1] + 0.5 * c.dp;
    if (it == column_top.end())
      column_top.emplace(k, top);
    else
      it->second = std::max(it->second, top);
  }

  ParticleSet<D> p;
  p.resize(fluid_points.size() + wall_points.size());
  std::size_t n = 0;
  for (const auto& q : fluid_points) {
    auto k = key(q);
    k[D - 1] = 0;
    const Real depth = column_top[k] - q[D - 1];
    p.x[n] = to_vec<D>(q);
    p.x0[n] = p.x[n];
    p.rho[n] = g > 0 ? eos.hydrostatic_density(depth, g) : c.rho0;
    p.mass[n] = p.rho[n] * volume;
    p.kind[n] = static_cast<std::uint8_t>(ParticleKind::fluid);
    p.id[n] = static_cast<std::int64_t>(n);
    ++n;
  }
  for (std::size_t i = 0; i < wall_points.size(); ++i) {
    p.x[n] = to_vec<D>(wall_points[i]);
    p.x0[n] = p.x[n];
    p.rho[n] = c.rho0;
    p.mass[n] = c.rho0 * volume;
    p.kind[n] = static_cast<std::uint8_t>(ParticleKind::wall);
    p.motion[n] = static_cast<std::uint16_t>(c.walls[walls.region[i]].motion);
    p.id[n] = static_cast<std::int64_t>(n);
    ++n;
  }
  for (std::size_t i = 0; i < p.size(); ++i) p.p[i] = eos.pressure(p.rho[i]);
  return p;
}

template <int D>
Solver<D>::Solver(const SphCase& c, ParticleSet<D> particles, bool restored)
    : Solver(c, std::move(particles), restored, nullptr) {}

template <int D>
Solver<D>::Solver(const SphCase& c, ParticleSet<D> particles, bool restored, RankLink* link)
    : c_(c), eos_(c.rho0, c.c0, c.gamma), p_(std::move(particles)), link_(link) {
  h_ = c_.h();
  volume_ = std::pow(c_.dp, D);
  g_ = to_vec<D>(c_.gravity);
  for (std::size_t i = 0; i < p_.size(); ++i) n_fluid_ += p_.is_fluid(i);
  if (n_fluid_ == 0) throw std::invalid_argument(c_.file + ": the case has no fluid particles");

  // Domain: given, or the particles' bounding box with room for the fluid to move (the fluid may not
  // leave it: a particle outside stops the run).
  Vec<D> lo, hi;
  if (c_.domain_given) {
    lo = to_vec<D>(c_.domain_min);
    hi = to_vec<D>(c_.domain_max);
  } else {
    lo = p_.x[0];
    hi = p_.x[0];
    for (const auto& x : p_.x) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    const Vec<D> span = hi - lo;
    lo -= 0.1 * span + Vec<D>::Constant(4 * h_);
    hi += 0.1 * span + Vec<D>::Constant(4 * h_);
    hi[D - 1] += span[D - 1];  // splashes go up
  }
  // Mirror walls: the ghosts lie within the support beyond each plane; the grid holds them.
  mirror_ = MirrorPlanes<D>(c_.symmetry_planes, 2.0 * h_);
  if (!mirror_.empty() && link_)
    throw std::invalid_argument(c_.file + ": geometry.symmetry_planes (the mirror wall) is not decomposed over MPI ranks; "
                                "run with --sph-ranks 1");
  mirror_.widen_domain(lo, hi, h_);
  cells_.setup(lo, hi, 2.0 * h_);
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (!cells_.inside(p_.x[i]))
      throw SphFailure("particle starts outside the domain (geometry.domain)", p_.id[i], format_position<D>(p_.x[i]),
                       0.0, 0);
  if (link_) decompose(restored);
  if (!restored)
    compute_rates();
  else
    sort_by_cell();  // builds the cell list for queries (probes); a restart holds sorted particles: the order stays
  check_state_and_update_dt();
  initial_dt_ = stable_dt_;
}

template <int D>
template <class T>
void Solver<D>::permute(std::vector<T>& a) {
  const std::size_t n = a.size();
  if (scratch_.size() < n * sizeof(T)) scratch_.resize(n * sizeof(T));
  T* tmp = reinterpret_cast<T*>(scratch_.data());
  T* dst = a.data();
  const std::uint32_t* order = order_.data();
  // Gather and copy back in one parallel region: a serial copy back of every array was the largest
  // serial part of a step (Amdahl) at 1e5 particles.
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < n; ++k) tmp[k] = dst[order[k]];
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < n; ++k) dst[k] = tmp[k];
  }
}

template <int D>
void Solver<D>::sort_by_cell() {
  cells_.build(p_.x, p_.kind, order_);
  if (link_) {
    // Within each cell, the global order of the previous step (decomposition.hpp): received particles
    // were appended, and a particle's place among its cell's must not depend on where it came from.
    for (int b = 0; b < CellList<D>::kBlocks; ++b) {
      const auto& occ = cells_.occupied_cells(b);
#pragma omp parallel for schedule(dynamic, 64)
      for (std::size_t ci = 0; ci < occ.size(); ++ci)
        std::sort(order_.begin() + cells_.begin(b, occ[ci]), order_.begin() + cells_.end(b, occ[ci]),
                  [&](std::uint32_t l, std::uint32_t r) { return key_[l] < key_[r]; });
    }
    permute(key_);
  }
  permute(p_.x);
  permute(p_.v);
  permute(p_.a);
  permute(p_.x0);
  permute(p_.v_prev);
  permute(p_.rho_prev);
  permute(p_.rho);
  permute(p_.drho);
  permute(p_.mass);
  permute(p_.kind);
  permute(p_.motion);
  permute(p_.id);
  if (contact_p_.size() == p_.size()) permute(contact_p_);
  // p is recomputed from rho after every sort, so it needs no permutation.
  if (!layout_.nodes.empty()) map_boundary_indices();
  if (!link_) return;
  // The new global order key of each particle, whether it is owned, and the cells whose rates are computed
  // here: the fluid's in owned cells, the walls' pressure also in the first halo layer (the fluid of the
  // second halo layer completes their sums).
  owned_.resize(p_.size());
  for (int b = 0; b < CellList<D>::kBlocks; ++b) {
    const auto& occ = cells_.occupied_cells(b);
    active_cells_[b].clear();
    const int margin = b == 0 ? 0 : 1;
    for (const std::uint32_t c : occ) {
      const int layer = layer_of_cell(c);
      const bool own = layer >= split_.lo() && layer < split_.hi();
      if (layer >= split_.lo() - margin && layer < split_.hi() + margin) active_cells_[b].push_back(c);
      const std::uint32_t first = cells_.begin(b, c), last = cells_.end(b, c);
      if (last - first >= (1u << 24)) throw std::runtime_error("cell list: more than 2^24 particles in one cell");
      const std::uint64_t cell_key = (static_cast<std::uint64_t>(b) * cells_.cells() + c) << 24;
      for (std::uint32_t k = first; k < last; ++k) {
        key_[k] = cell_key | (k - first);
        owned_[k] = own;
      }
    }
  }
}

namespace {
// One particle as a message record (decomposition.hpp): every array of the set, the integers as their bits.
template <int D>
constexpr std::size_t kRecordReals = 5 * D + 8;
template <int D>
void pack_particle(std::vector<char>& buf, const ParticleSet<D>& p, const std::vector<std::uint64_t>& key,
                   std::size_t i) {
  double rec[kRecordReals<D>];
  int k = 0;
  for (const auto* a : {&p.x, &p.v, &p.a, &p.x0, &p.v_prev})
    for (int d = 0; d < D; ++d) rec[k++] = (*a)[i][d];
  rec[k++] = p.rho[i];
  rec[k++] = p.drho[i];
  rec[k++] = p.rho_prev[i];
  rec[k++] = p.p[i];
  rec[k++] = p.mass[i];
  const std::int64_t tag = static_cast<std::int64_t>(p.kind[i]) | (static_cast<std::int64_t>(p.motion[i]) << 8);
  std::memcpy(&rec[k++], &p.id[i], 8);
  std::memcpy(&rec[k++], &key[i], 8);
  std::memcpy(&rec[k++], &tag, 8);
  const std::size_t at = buf.size();
  buf.resize(at + sizeof rec);
  std::memcpy(buf.data() + at, rec, sizeof rec);
}
template <int D>
void unpack_particles(const std::vector<char>& buf, ParticleSet<D>& p, std::vector<std::uint64_t>& key) {
  constexpr std::size_t bytes = kRecordReals<D> * sizeof(double);
  const std::size_t m = buf.size() / bytes, n0 = p.size();
  p.resize(n0 + m);
  key.resize(n0 + m);
  for (std::size_t q = 0; q < m; ++q) {
    double rec[kRecordReals<D>];
    std::memcpy(rec, buf.data() + q * bytes, bytes);
    const std::size_t i = n0 + q;
    int k = 0;
    for (auto* a : {&p.x, &p.v, &p.a, &p.x0, &p.v_prev})
      for (int d = 0; d < D; ++d) (*a)[i][d] = rec[k++];
    p.rho[i] = rec[k++];
    p.drho[i] = rec[k++];
    p.rho_prev[i] = rec[k++];
    p.p[i] = rec[k++];
    p.mass[i] = rec[k++];
    std::int64_t tag = 0;
    std::memcpy(&p.id[i], &rec[k++], 8);
    std::memcpy(&key[i], &rec[k++], 8);
    std::memcpy(&tag, &rec[k++], 8);
    p.kind[i] = static_cast<std::uint8_t>(tag & 0xff);
    p.motion[i] = static_cast<std::uint16_t>(tag >> 8);
  }
}
template <int D>
void move_particle(ParticleSet<D>& p, std::size_t to, std::size_t from) {
  p.x[to] = p.x[from];
  p.v[to] = p.v[from];
  p.a[to] = p.a[from];
  p.x0[to] = p.x0[from];
  p.v_prev[to] = p.v_prev[from];
  p.rho[to] = p.rho[from];
  p.drho[to] = p.drho[from];
  p.rho_prev[to] = p.rho_prev[from];
  p.p[to] = p.p[from];
  p.mass[to] = p.mass[from];
  p.kind[to] = p.kind[from];
  p.motion[to] = p.motion[from];
  p.id[to] = p.id[from];
}
}  // namespace

namespace {
// Sums of interface terms (decomposed coupled runs, issue 15): one compiled copy each (noinline), used by
// one process and by rank 0 of a decomposed run alike, over terms stored in memory in the global order,
// so that the two sum the same rounded values in the same order (no fused multiply-add differs).
template <int D>
[[gnu::noinline]] Vec<D> subtract_terms(const Vec<D>* f, std::size_t n) {
  Vec<D> s = Vec<D>::Zero();
  for (std::size_t k = 0; k < n; ++k) s -= f[k];
  return s;
}
template <class Term>
[[gnu::noinline]] auto add_term_forces(const Term* t, std::size_t n) {
  decltype(t->f) s = decltype(t->f)::Zero();
  for (std::size_t k = 0; k < n; ++k) s += t[k].f;
  return s;
}
[[gnu::noinline]] double add_values(const double* w, std::size_t n) {
  double s = 0;
  for (std::size_t k = 0; k < n; ++k) s += w[k];
  return s;
}
}  // namespace

template <int D>
std::vector<typename Solver<D>::InterfaceTerm> Solver<D>::gather_terms(const std::vector<InterfaceTerm>& mine) {
  const double t0 = omp_get_wtime();
  constexpr std::size_t rec = sizeof(std::uint32_t) + sizeof(std::uint64_t) + D * sizeof(double);
  std::vector<char> buf(mine.size() * rec), all;
  for (std::size_t k = 0; k < mine.size(); ++k) {
    char* at = buf.data() + k * rec;
    std::memcpy(at, &mine[k].target, 4);
    std::memcpy(at + 4, &mine[k].key, 8);
    for (int d = 0; d < D; ++d) std::memcpy(at + 12 + 8 * d, &mine[k].f[d], 8);
  }
  link_->gather_to_root(buf, all);
  interface_terms_sent_ += static_cast<long long>(mine.size());
  std::vector<InterfaceTerm> out(all.size() / rec);
  for (std::size_t k = 0; k < out.size(); ++k) {
    const char* at = all.data() + k * rec;
    std::memcpy(&out[k].target, at, 4);
    std::memcpy(&out[k].key, at + 4, 8);
    for (int d = 0; d < D; ++d) std::memcpy(&out[k].f[d], at + 12 + 8 * d, 8);
  }
  // (target, key) is unique for the forces and the work (a particle contributes once to each node or
  // boundary particle); the gap's pairs (target 0) are sorted again by (key, distance) by their caller.
  std::sort(out.begin(), out.end(), [](const InterfaceTerm& a, const InterfaceTerm& b) {
    return a.target != b.target ? a.target < b.target : a.key < b.key;
  });
  interface_s_ += omp_get_wtime() - t0;
  return out;
}

template <int D>
int Solver<D>::layer_of_cell(std::uint32_t cell) const {
  std::uint32_t stride = 1;
  for (int d = 0; d < split_.axis; ++d) stride *= static_cast<std::uint32_t>(cells_.dims(d));
  return static_cast<int>((cell / stride) % static_cast<std::uint32_t>(cells_.dims(split_.axis)));
}

template <int D>
void Solver<D>::decompose(bool restored) {
  // The longest axis of the grid, split by the particles' cost: a fluid particle gathers two neighbour
  // blocks and runs the full pair sum; a wall particle gathers one block for a short sum. The weight of a
  // wall particle, 0.35 of a fluid one, is the ratio of the CPU time of the two ranks of cases/dambreak_3d
  // on 2 ranks, solved for the two unknowns (docs/notes/issue-15.md, session 4).
  int axis = 0;
  for (int d = 1; d < D; ++d)
    if (cells_.dims(d) > cells_.dims(axis)) axis = d;
  split_.axis = axis;  // layer_of_cell reads it
  std::vector<double> weight(static_cast<std::size_t>(cells_.dims(axis)), 0.0);
  for (std::size_t i = 0; i < p_.size(); ++i)
    weight[static_cast<std::size_t>(layer_of_cell(cells_.cell_of(p_.x[i])))] += p_.is_fluid(i) ? 1.0 : 0.35;
  split_ = split_slabs(weight, link_->size(), link_->rank(), axis);
  // Keep the slab's particles and those of the halo layers, in their global order (key = index). Moving
  // walls (a wave paddle: few particles, prescribed motion) are kept on every rank, each moving its copy:
  // wherever they go, every cell holds all of its wall particles.
  key_.resize(p_.size());
  std::size_t w = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const bool moving_wall = !p_.is_fluid(i) && p_.motion[i] != 0;
    if (!moving_wall && !split_.held(layer_of_cell(cells_.cell_of(p_.x[i])))) continue;
    move_particle(p_, w, i);
    key_[w] = i;
    ++w;
  }
  p_.resize(w);
  key_.resize(w);
  owned_.assign(w, 0);
  n_fluid_ = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) n_fluid_ += p_.is_fluid(i);
  (void)restored;
}

// Migration and halo exchange, at every step after the positions moved and before the cell list is
// rebuilt (decomposition.hpp). The old ghosts are dropped; an owned particle that left the slab goes to
// its new owner and stays here as a ghost (it lies in the first halo layer); owned particles in the two
// layers next to a face go to that neighbour as ghosts. Walls are static and stay.
template <int D>
void Solver<D>::exchange() {
  const int r = split_.rank, nr = split_.ranks();
  const int halo = SlabSplit::kHaloLayers;
  send_[0].clear();
  send_[1].clear();
  std::size_t w = 0;
  const std::size_t n = p_.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.is_fluid(i)) {
      if (!owned_[i]) continue;
      const int layer = layer_of_cell(cells_.cell_of(p_.x[i]));
      const int dest = split_.owner(layer);
      if (dest < r - 1 || dest > r + 1)
        throw SphFailure("particle crossed more than one rank's slab in one step", p_.id[i],
                         format_position<D>(p_.x[i]), clock_.time(), clock_.step());
      if (dest == r) {
        if (r > 0 && layer < split_.lo() + halo) {
          pack_particle<D>(send_[0], p_, key_, i);
          ++ghosts_sent_;
        }
        if (r < nr - 1 && layer >= split_.hi() - halo) {
          pack_particle<D>(send_[1], p_, key_, i);
          ++ghosts_sent_;
        }
      } else {
        pack_particle<D>(send_[dest < r ? 0 : 1], p_, key_, i);
        ++migrated_;
      }
    }
    if (w != i) {
      move_particle(p_, w, i);
      key_[w] = key_[i];
    }
    ++w;
  }
  p_.resize(w);
  key_.resize(w);
  link_->exchange_neighbours(send_, recv_);
  unpack_particles<D>(recv_[0], p_, key_);
  unpack_particles<D>(recv_[1], p_, key_);
}

template <int D>
ParticleSet<D> Solver<D>::gather_owned() const {
  std::vector<char> mine, all;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (owned_[i]) pack_particle<D>(mine, p_, key_, i);
  link_->gather_to_root(mine, all);
  ParticleSet<D> p, out;
  std::vector<std::uint64_t> key;
  unpack_particles<D>(all, p, key);
  std::vector<std::uint32_t> order(p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  std::sort(order.begin(), order.end(), [&](std::uint32_t l, std::uint32_t r) { return key[l] < key[r]; });
  out.resize(p.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    out.x[k] = p.x[i];
    out.v[k] = p.v[i];
    out.a[k] = p.a[i];
    out.x0[k] = p.x0[i];
    out.v_prev[k] = p.v_prev[i];
    out.rho[k] = p.rho[i];
    out.drho[k] = p.drho[i];
    out.rho_prev[k] = p.rho_prev[i];
    out.p[k] = p.p[i];
    out.mass[k] = p.mass[i];
    out.kind[k] = p.kind[i];
    out.motion[k] = p.motion[i];
    out.id[k] = p.id[i];
  }
  return out;
}

template <int D>
std::size_t Solver<D>::owned_fluid_count() const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) n += p_.is_fluid(i) && owned(i);
  return n;
}

template <int D>
void Solver<D>::adopt_state(ParticleSet<D>&& p, std::int64_t ticks, std::int64_t step, Real dt_prev) {
  p_ = std::move(p);
  clock_.set(ticks, step);
  dt_prev_ = dt_prev;
  sort_by_cell();  // the global order is sorted by cell already: the stable sort keeps it
  try {
    check_state_and_update_dt();
  } catch (const SphFailure&) {
    // The state of a failed step (gathered to write failed_state.h5): the ranks reported the failure.
  }
}

template <int D>
void Solver<D>::map_boundary_indices() {
  boundary_index_.resize(layout_.size());
  // Decomposed: the fluid count of this rank changes with the exchange (n_fluid_ is the start's).
  for (std::size_t i = link_ ? 0 : n_fluid_; i < p_.size(); ++i)
    if (p_.motion[i] == kInterfaceMotion) boundary_index_[static_cast<std::size_t>(p_.id[i] - boundary_id0_)] = static_cast<std::uint32_t>(i);
}

template <int D>
void Solver<D>::update_walls(Real t) {
  if (c_.motions.size() <= 1) return;
  // Per-motion displacement, velocity and acceleration at t, in member scratch (no allocation per step).
  auto& disp = motion_disp_;
  auto& vel = motion_vel_;
  auto& acc = motion_acc_;
  disp.resize(c_.motions.size());
  vel.resize(c_.motions.size());
  acc.resize(c_.motions.size());
  // A dynamic relaxation (damping_ > 0) settles the fluid at rest: the prescribed walls (a wave paddle)
  // wait at their start and begin with the transient's clock (issue 13: a moored body's relaxation).
  const bool relaxing = damping_ > 0;
  for (std::size_t m = 0; m < c_.motions.size(); ++m) {
    disp[m] = to_vec<D>(c_.motions[m].displacement(relaxing ? Real(0) : t));
    vel[m] = relaxing ? Vec<D>::Zero() : to_vec<D>(c_.motions[m].velocity_at(t));
    acc[m] = relaxing ? Vec<D>::Zero() : to_vec<D>(c_.motions[m].acceleration_at(t));
  }
  execution::particle_for(execution::openmp_static, p_.size(), [&](std::size_t i) WAVESTRIKE_PARTICLE_BODY {
    if (p_.is_fluid(i) || p_.motion[i] == 0 || p_.motion[i] == kInterfaceMotion) return;
    const int m = p_.motion[i];
    p_.x[i] = p_.x0[i] + disp[m];
    p_.v[i] = vel[m];
    p_.a[i] = acc[m];
  });
}

template <int D>
void Solver<D>::compute_rates() {
  const bool mirrored = !mirror_.empty();
  // Mirror ghosts join the set for the fluid sums only (mirror.hpp); the sort interleaves them with the
  // real particles, whose order among themselves is what it would be without them (a stable sort).
  if (mirrored) mirror_.append_ghosts(p_, &contact_p_);
  sort_by_cell();
  const std::size_t n = p_.size();
  for (int d = 0; d < D; ++d) {
    pos_[d].resize(n);
    vel_[d].resize(n);
  }
  p_over_rho2_.resize(n);
  volume_of_.resize(n);
  // The interaction view and the equation of state of the fluid.
  execution::particle_for(execution::openmp_static, n, [&](std::size_t i) WAVESTRIKE_PARTICLE_BODY {
    for (int d = 0; d < D; ++d) {
      pos_[d][i] = p_.x[i][d];
      vel_[d][i] = p_.v[i][d];
    }
    if (!p_.is_fluid(i)) return;
    p_.p[i] = eos_.pressure(p_.rho[i]);
    p_over_rho2_[i] = p_.p[i] / (p_.rho[i] * p_.rho[i]);
    volume_of_[i] = p_.mass[i] / p_.rho[i];
  });
  neighbours_.ensure_slots(execution::max_slots());
  with_kernel<D>(c_.kernel, h_, [&](const auto& k) {
    wall_pressure_pass(k);
    if (mirrored) copy_ghost_wall_pressure();
    fluid_rate_pass(k);
  });
  if (mirrored) drop_mirror_ghosts();
  with_kernel<D>(c_.kernel, h_, [&](const auto& k) {
    contact_added_.clear();
    contact_r_.clear();
    if (!layout_.nodes.empty()) boundary_force_pass(k);
    // Decomposed: the node forces of a step's rates are not sent (update_contact() makes the sent
    // ones): no gather here.
    if (nodes_ && c_.contact.enabled && !boundary_model()) contact_pass(k, link_ == nullptr);
  });
}

template <int D>
void Solver<D>::copy_ghost_wall_pressure() {
  const std::size_t n = p_.size();
  std::int64_t max_id = 0;
  for (std::size_t i = 0; i < n; ++i) max_id = std::max(max_id, p_.id[i]);
  if (index_of_id_.size() < static_cast<std::size_t>(max_id) + 1) index_of_id_.resize(static_cast<std::size_t>(max_id) + 1);
  for (std::size_t i = 0; i < n; ++i)
    if (p_.motion[i] != kMirrorGhostMotion) index_of_id_[static_cast<std::size_t>(p_.id[i])] = static_cast<std::uint32_t>(i);
  execution::particle_for(execution::openmp_static, n, [&](std::size_t i) WAVESTRIKE_PARTICLE_BODY {
    if (p_.is_fluid(i) || p_.motion[i] != kMirrorGhostMotion) return;
    const std::size_t s = index_of_id_[static_cast<std::size_t>(p_.id[i])];
    p_.p[i] = p_.p[s];
    p_.rho[i] = p_.rho[s];
    p_.mass[i] = p_.mass[s];
    p_over_rho2_[i] = p_over_rho2_[s];
    volume_of_[i] = volume_of_[s];
  });
}

template <int D>
void Solver<D>::drop_mirror_ghosts() {
  std::array<std::vector<Real>*, 3 + 2 * D> extra;
  int k = 0;
  extra[k++] = &contact_p_;
  extra[k++] = &p_over_rho2_;
  extra[k++] = &volume_of_;
  for (int d = 0; d < D; ++d) {
    extra[k++] = &pos_[d];
    extra[k++] = &vel_[d];
  }
  mirror_.remove_ghosts(p_, extra.data(), k);
  // The real particles are still sorted by cell: the stable counting sort gives them their own order.
  cells_.build(p_.x, p_.kind, order_);
}

// Particle-node contact (contact.hpp). A serial loop over the nodes, in node order: the few hundred
// interface nodes cost little, and the sums stay independent of the thread count.
template <int D>
template <class K>
void Solver<D>::contact_pass(const K& kernel, bool sum_forces) {
  InterfaceNodes<D>& nodes = *nodes_;
  nodes.force.assign(nodes.size(), Vec<D>::Zero());
  contact_f_.clear();
  contact_node_.clear();
  const std::uint8_t* own = link_ ? owned_.data() : nullptr;  // decomposed: the owned particles' terms only
  const Real support2 = kernel.support() * kernel.support();
  const Real n = c_.contact.exponent;
  const Real w_ref = kernel.value(c_.contact.dp_avg);
  const physics::ContactPotential potential{c_.contact.stiffness * n / std::pow(w_ref, n), n};
  const bool scaled = c_.contact.scale_with_pressure;
  if (scaled && contact_p_.size() != p_.size()) contact_p_ = p_.p;  // the filter starts from the pressure now
  for (std::size_t j = 0; j < nodes.size(); ++j) {
    // The node and, near a symmetry plane, its mirror images (mirror.hpp): a particle feels the nodes of
    // both halves; the node takes the reaction of each image reflected back (the force the full model's
    // node gets from the mirrored particles). A node on the plane is its own image and counts twice.
    // Each entry keeps the reflected reaction, so the node's force is the entries' sum in their order.
    const unsigned near = mirror_.near_mask(nodes.x[j]);
    for (unsigned s = near;; s = (s - 1) & near) {
      const Vec<D> xj = mirror_.reflect(nodes.x[j], s);
      if (cells_.inside(xj))  // no fluid can be within 2h of a node outside the domain
        for (const auto& [b, e] : cells_.neighbour_ranges(0, cells_.cell_of(xj)))
          for (std::uint32_t i = b; i < e; ++i) {
            if (own && !own[i]) continue;
            const Vec<D> dx = p_.x[i] - xj;
            const Real r2 = dx.squaredNorm();
            if (r2 >= support2 || r2 <= 0) continue;
            const Real r = std::sqrt(r2);
            const Real w = kernel.value(r);
            // -grad_i W = -F dx points away from the node (F < 0).
            const Vec<D> fi = (potential(volume_of_[i], nodes.volume[j], w, kernel.grad_factor(r)) *
                               c_.contact.stiffness_factor(scaled ? contact_p_[i] : Real(0), r)) * dx;
            const Vec<D> da = fi / p_.mass[i];
            p_.a[i] += da;
            contact_added_.emplace_back(i, da);
            contact_r_.push_back(static_cast<Real>(r));
            contact_f_.push_back(s == 0 ? fi : mirror_.reflect_vector(fi, s));
            contact_node_.push_back(static_cast<std::uint32_t>(j));
          }
      if (s == 0) break;
    }
  }
  if (sum_forces) sum_contact_forces();
}

// The force on each node: minus the sum of its entries' particle forces, in node order and, per node, in
// the order of the particles (the neighbour ranges are increasing index ranges, so one process's entries
// are in global order; a decomposed run sorts the gathered entries by the particles' order keys).
template <int D>
void Solver<D>::sum_contact_forces() {
  InterfaceNodes<D>& nodes = *nodes_;
  nodes.force.assign(nodes.size(), Vec<D>::Zero());
  if (!link_) {
    for (std::size_t k = 0; k < contact_f_.size();) {
      std::size_t e = k;
      while (e < contact_f_.size() && contact_node_[e] == contact_node_[k]) ++e;
      nodes.force[contact_node_[k]] = subtract_terms<D>(contact_f_.data() + k, e - k);
      k = e;
    }
    return;
  }
  std::vector<InterfaceTerm> mine(contact_f_.size());
  for (std::size_t k = 0; k < mine.size(); ++k) mine[k] = {contact_node_[k], key_[contact_added_[k].first], contact_f_[k]};
  const auto all = gather_terms(mine);
  std::vector<Vec<D>> f(all.size());
  for (std::size_t k = 0; k < all.size(); ++k) f[k] = all[k].f;
  for (std::size_t k = 0; k < all.size();) {
    std::size_t e = k;
    while (e < all.size() && all[e].target == all[k].target) ++e;
    nodes.force[all[k].target] = subtract_terms<D>(f.data() + k, e - k);
    k = e;
  }
}

template <int D>
double Solver<D>::contact_work(Real dt) {
  // Per entry, then summed in the entries' global order (node, particle): one process and rank 0 of a
  // decomposed run add the same terms in the same order.
  work_terms_.resize(contact_added_.size());
  for (std::size_t k = 0; k < contact_added_.size(); ++k) {
    const auto& [i, da] = contact_added_[k];
    work_terms_[k] = p_.mass[i] * da.dot(dt * p_.v[i] + 0.5 * dt * dt * p_.a[i]);
  }
  if (!link_) return add_values(work_terms_.data(), work_terms_.size());
  std::vector<InterfaceTerm> mine(work_terms_.size());
  for (std::size_t k = 0; k < mine.size(); ++k) {
    mine[k] = {contact_node_[k], key_[contact_added_[k].first], Vec<D>::Zero()};
    mine[k].f[0] = work_terms_[k];
  }
  const auto all = gather_terms(mine);
  std::vector<double> w(all.size());
  for (std::size_t k = 0; k < all.size(); ++k) w[k] = all[k].f[0];
  return add_values(w.data(), w.size());
}

template <int D>
typename Solver<D>::ContactGapStatistics Solver<D>::contact_gap_statistics() {
  // Nearest node per particle: sort the pairs by particle (its order key where decomposed: the pairs of
  // every rank on rank 0), keep each particle's smallest distance.
  std::vector<std::pair<std::uint64_t, Real>> pairs(contact_added_.size());
  for (std::size_t k = 0; k < pairs.size(); ++k)
    pairs[k] = {link_ ? key_[contact_added_[k].first] : contact_added_[k].first, contact_r_[k]};
  if (link_) {
    std::vector<InterfaceTerm> mine(pairs.size());
    for (std::size_t k = 0; k < mine.size(); ++k) {
      mine[k] = {0, pairs[k].first, Vec<D>::Zero()};
      mine[k].f[0] = pairs[k].second;
    }
    const auto all = gather_terms(mine);
    pairs.resize(all.size());
    for (std::size_t k = 0; k < all.size(); ++k) pairs[k] = {all[k].key, all[k].f[0]};
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<Real> gaps;
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if ((k == 0 || pairs[k].first != pairs[k - 1].first) && pairs[k].second < ContactGapStatistics::kFirstLayer * c_.dp)
      gaps.push_back(pairs[k].second / c_.dp);
  ContactGapStatistics g;
  g.particles = gaps.size();
  if (gaps.empty()) return g;
  std::sort(gaps.begin(), gaps.end());
  auto quantile = [&](Real q) { return gaps[static_cast<std::size_t>(std::lround(q * static_cast<Real>(gaps.size() - 1)))]; };
  g.min = gaps.front();
  g.p05 = quantile(0.05);
  g.median = quantile(0.5);
  g.p95 = quantile(0.95);
  g.max = gaps.back();
  return g;
}

template <int D>
void Solver<D>::update_contact() {
  // The particles have not moved since the rates were computed (the cell order still holds): take the
  // old contact accelerations out and add those of the nodes' new positions.
  if (boundary_model()) {
    try {
      update_boundary_particles();
    } catch (const std::invalid_argument& e) {
      throw SphFailure(e.what(), -1, "", clock_.time(), clock_.step());
    }
    check_state_and_update_dt();
    return;
  }
  for (const auto& [i, da] : contact_added_) p_.a[i] -= da;
  contact_added_.clear();
  contact_r_.clear();
  if (nodes_ && c_.contact.enabled) with_kernel<D>(c_.kernel, h_, [&](const auto& k) { contact_pass(k, true); });
  check_state_and_update_dt();
}

template <int D>
void Solver<D>::update_boundary_particles() {
  if (!nodes_) return;
  InterfaceNodes<D>& nodes = *nodes_;
  auto place = [&](std::size_t k, Vec<D>& x, Vec<D>& v) {
    x.setZero();
    v.setZero();
    for (int m = 0; m < 3; ++m) {
      x += layout_.weights[k][m] * nodes.x[layout_.nodes[k][m]];
      v += layout_.weights[k][m] * nodes.v[layout_.nodes[k][m]];
    }
  };
  if (layout_.nodes.empty()) {
    // The first window: build the particles on the nodes and compute the rates with them in the sums.
    layout_ = boundary_particle_layout<D>(nodes.x, c_.dp, c_.default_wall_layers());
    if (layout_.nodes.empty()) throw std::invalid_argument("interface: boundary_particles: no boundary particle fits the body");
    const std::size_t n0 = p_.size();
    boundary_id0_ = 0;
    for (std::size_t i = 0; i < n0; ++i) boundary_id0_ = std::max(boundary_id0_, p_.id[i] + 1);
    if (link_) {
      // Decomposed: every rank holds every boundary particle (as the moving walls); the ids follow the
      // whole set's, and the order keys follow every key (one process appends them: within a cell they
      // come after its other walls, in layout order).
      double id0 = static_cast<double>(boundary_id0_);
      link_->max_all(&id0, 1);
      boundary_id0_ = static_cast<std::int64_t>(id0);
      const std::uint64_t after_all = static_cast<std::uint64_t>(CellList<D>::kBlocks) * cells_.cells() << 24;
      key_.resize(n0 + layout_.size());
      owned_.resize(n0 + layout_.size(), 0);
      for (std::size_t k = 0; k < layout_.size(); ++k) key_[n0 + k] = after_all + k;
    }
    p_.resize(n0 + layout_.size());
    boundary_v_last_.assign(layout_.size(), Vec<D>::Zero());
    body_force_.assign(layout_.size(), Vec<D>::Zero());
    for (std::size_t k = 0; k < layout_.size(); ++k) {
      const std::size_t i = n0 + k;
      place(k, p_.x[i], p_.v[i]);
      p_.x0[i] = p_.x[i];
      p_.kind[i] = static_cast<std::uint8_t>(ParticleKind::wall);
      p_.motion[i] = kInterfaceMotion;
      p_.rho[i] = p_.rho_prev[i] = c_.rho0;
      p_.mass[i] = c_.rho0 * volume_;
      p_.id[i] = boundary_id0_ + static_cast<std::int64_t>(k);
      boundary_v_last_[k] = p_.v[i];
      if (!cells_.inside(p_.x[i]))
        throw SphFailure("boundary particle outside the domain (geometry.domain)", p_.id[i], format_position<D>(p_.x[i]),
                         clock_.time(), clock_.step());
    }
    boundary_v_last_valid_ = true;
    compute_rates();
  } else {
    // The nodes at the window's start: the particles' state of now. The rates of now were computed in
    // the last step with the predicted positions (predict_boundary_particles), an O(dt^3) difference;
    // the force sent below is the one the fluid received from those same pairs.
    const Real dt = dt_prev_;
    for (std::size_t k = 0; k < layout_.size(); ++k) {
      const std::size_t i = boundary_index_[k];
      place(k, p_.x[i], p_.v[i]);
      // The body's acceleration, for the Adami extrapolation (the nodes send no acceleration).
      p_.a[i] = boundary_v_last_valid_ && dt > 0 ? Vec<D>((p_.v[i] - boundary_v_last_[k]) / dt) : Vec<D>::Zero();
      boundary_v_last_[k] = p_.v[i];
    }
    boundary_v_last_valid_ = true;
  }
  // The fluid's force on each particle to its three nodes, w F: the same total force and moment.
  nodes.force.assign(nodes.size(), Vec<D>::Zero());
  for (std::size_t k = 0; k < layout_.size(); ++k)
    for (int m = 0; m < 3; ++m) nodes.force[layout_.nodes[k][m]] += layout_.weights[k][m] * body_force_[k];
}

template <int D>
void Solver<D>::predict_boundary_particles(Real dt) {
  const std::size_t nb = layout_.size();
  execution::particle_for(execution::openmp_static, nb, [&](std::size_t k) WAVESTRIKE_PARTICLE_BODY {
    const std::size_t i = boundary_index_[k];
    p_.x[i] += dt * p_.v[i] + 0.5 * dt * dt * p_.a[i];
    p_.v[i] += dt * p_.a[i];
  });
}

// Wall (dummy) particles take the pressure extrapolated from the fluid (physics::AdamiWallPressure), and
// the density of that pressure from the EOS; their mass is rho_w dp^D (a fixed volume).
template <int D>
template <class K>
void Solver<D>::wall_pressure_pass(const K& kernel) {
  const auto& occupied = active_cells(1);
  const Real support2 = kernel.support() * kernel.support();
  std::array<const Real*, D> X;
  for (int d = 0; d < D; ++d) X[d] = pos_[d].data();
  const Real* rho = p_.rho.data();
  const Real* pr = p_.p.data();
  const std::size_t nc = occupied.size();
  // The pair passes keep the OpenMP loop in their own body (the policy of execution::openmp_dynamic): GCC 12
  // does not vectorise an `omp simd` loop inside a lambda inlined into particle_for's parallel region
  // (checked with -fopt-info-vec and the assembly: scalar pair loops, no gathers), and these loops are the step.
#pragma omp parallel for schedule(dynamic, 16)
  for (std::size_t ci = 0; ci < nc; ++ci) {
    std::vector<std::uint32_t>& buf = neighbours_.slot(execution::thread_slot());
    const std::uint32_t c = occupied[ci];
    const auto ranges = cells_.neighbour_ranges(0, c);
    for (std::uint32_t i = cells_.begin(1, c); i < cells_.end(1, c); ++i) {
      if (p_.motion[i] == kMirrorGhostMotion) continue;  // takes its source's pressure (copy_ghost_wall_pressure)
      Real xi[D];
      for (int d = 0; d < D; ++d) xi[d] = X[d][i];
      const std::size_t cnt = gather_neighbours<D>(ranges, X, xi, i, support2, buf);
      Real pw = 0;
      if (cnt > 0) {
        const std::uint32_t* nb = buf.data();
        Real sum_w = 0, sum_pw = 0, srx = 0, sry = 0, srz = 0;
#pragma omp simd reduction(+ : sum_w, sum_pw, srx, sry, srz)
        for (std::size_t k = 0; k < cnt; ++k) {
          const std::uint32_t j = nb[k];
          Real dx[D], r2 = 0;
          for (int d = 0; d < D; ++d) {
            dx[d] = xi[d] - X[d][j];
            r2 += dx[d] * dx[d];
          }
          const Real w = kernel.value_in_support(std::sqrt(r2));
          const Real rw = rho[j] * w;
          sum_w += w;
          sum_pw += pr[j] * w;
          srx += rw * dx[0];
          sry += rw * dx[1];
          if constexpr (D == 3) srz += rw * dx[D - 1];
        }
        const Vec<D> ga = g_ - p_.a[i];
        Real hydro = ga[0] * srx + ga[1] * sry;
        if constexpr (D == 3) hydro += ga[D - 1] * srz;
        pw = physics::AdamiWallPressure::extrapolate(sum_w, sum_pw, hydro);
      }
      pw = physics::AdamiWallPressure::clip(pw);
      p_.p[i] = pw;
      p_.rho[i] = pw > 0 ? eos_.density(pw) : c_.rho0;
      p_.mass[i] = p_.rho[i] * volume_;
      p_over_rho2_[i] = pw / (p_.rho[i] * p_.rho[i]);
      volume_of_[i] = volume_;
    }
  }
}

// The rates of the fluid particles (solver.hpp): continuity, momentum with artificial viscosity, density
// diffusion, gravity. Per occupied fluid cell, per particle: the fluid neighbours, then the wall ones.
template <int D>
template <class K>
void Solver<D>::fluid_rate_pass(const K& kernel) {
  const auto& occupied = active_cells(0);
  const Real support2 = kernel.support() * kernel.support();
  std::array<const Real*, D> X, V;
  for (int d = 0; d < D; ++d) {
    X[d] = pos_[d].data();
    V[d] = vel_[d].data();
  }
  const Real* rho = p_.rho.data();
  const Real* mass = p_.mass.data();
  const Real* pr2 = p_over_rho2_.data();
  const Real* vol = volume_of_.data();
  const Real eta2 = 0.01 * h_ * h_;
  const Real visc_fluid = c_.alpha * h_ * c_.c0;           // fluid-fluid pairs
  const Real visc_wall = visc_fluid * c_.wall_viscosity;  // fluid-wall pairs (0: free slip)
  const physics::DensityDiffusion diffusion{2.0 * c_.delta * h_ * c_.c0};
  Real gh[D];  // rho0 g / c0^2: gh . dx = -rho^H_ji (physics::DensityDiffusion)
  for (int d = 0; d < D; ++d) gh[d] = g_[d] * (c_.rho0 / (c_.c0 * c_.c0));
  const std::size_t nc = occupied.size();
#pragma omp parallel for schedule(dynamic, 16)  // as in wall_pressure_pass
  for (std::size_t ci = 0; ci < nc; ++ci) {
    std::vector<std::uint32_t>& buf = neighbours_.slot(execution::thread_slot());
    const std::uint32_t c = occupied[ci];
    const auto fluid_ranges = cells_.neighbour_ranges(0, c);
    const auto wall_ranges = cells_.neighbour_ranges(1, c);
    for (std::uint32_t i = cells_.begin(0, c); i < cells_.end(0, c); ++i) {
      if (p_.motion[i] == kMirrorGhostMotion) continue;  // a mirror ghost's rates are its source's, mirrored: unused
      Real xi[D], vi[D];
      for (int d = 0; d < D; ++d) {
        xi[d] = X[d][i];
        vi[d] = V[d][i];
      }
      const Real rhoi = rho[i];
      const Real pri = pr2[i];
      Real ax = 0, ay = 0, az = 0, drho = 0, diff = 0;
      for (int block = 0; block < 2; ++block) {
        const bool fluid = block == 0;
        const std::size_t cnt =
            gather_neighbours<D>(fluid ? fluid_ranges : wall_ranges, X, xi, i, support2, buf);
        const std::uint32_t* nb = buf.data();
        const physics::ArtificialViscosity visc{fluid ? visc_fluid : visc_wall, eta2};
        const Real diff_on = fluid ? 1.0 : 0.0;  // density diffusion between fluid particles only
#pragma omp simd reduction(+ : ax, ay, az, drho, diff)
        for (std::size_t k = 0; k < cnt; ++k) {
          const std::uint32_t j = nb[k];
          Real dx[D], r2 = 0, vr = 0, gdx = 0;
          for (int d = 0; d < D; ++d) {
            dx[d] = xi[d] - X[d][j];
            r2 += dx[d] * dx[d];
            vr += (vi[d] - V[d][j]) * dx[d];
            gdx += gh[d] * dx[d];
          }
          const Real f = kernel.grad_factor_in_support(std::sqrt(r2));  // grad_i W_ij = f * dx
          const Real coef = physics::momentum(mass[j], pri, pr2[j], visc(vr, rhoi, rho[j], r2), f);
          ax -= coef * dx[0];
          ay -= coef * dx[1];
          if constexpr (D == 3) az -= coef * dx[D - 1];
          drho += physics::continuity(mass[j], f, vr);
          diff += physics::DensityDiffusion::pair(diff_on, rhoi, rho[j], gdx, f, vol[j]);
        }
      }
      p_.a[i][0] = ax + g_[0];
      p_.a[i][1] = ay + g_[1];
      if constexpr (D == 3) p_.a[i][D - 1] = az + g_[D - 1];
      p_.drho[i] = drho + diffusion.rate(diff);
    }
  }
}

// The fluid's force on each boundary particle j: the reaction of every pair term that the fluid pass
// gave a fluid particle i from j (eq. 7 with the same Pi_ij), so the two are equal and opposite:
//   F_j = sum_i m_i m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W_ij.
// The same pairs (the 2h test is symmetric in i and j), each boundary particle summed by one thread in
// index order: the result does not depend on the thread count.
template <int D>
template <class K>
void Solver<D>::boundary_force_pass(const K& kernel) {
  const Real support2 = kernel.support() * kernel.support();
  std::array<const Real*, D> X, V;
  for (int d = 0; d < D; ++d) {
    X[d] = pos_[d].data();
    V[d] = vel_[d].data();
  }
  const Real* rho = p_.rho.data();
  const Real* mass = p_.mass.data();
  const Real* pr2 = p_over_rho2_.data();
  const physics::ArtificialViscosity visc{c_.alpha * h_ * c_.c0 * c_.wall_viscosity, 0.01 * h_ * h_};
  const std::size_t nb = layout_.size();
  body_force_.resize(nb);
  // The pair forces are stored as terms and summed by add_term_forces, per boundary particle in the
  // fluid particles' order: in one process the neighbour list's (increasing index ranges), decomposed
  // the owned particles' terms of every rank gathered on rank 0 and sorted by their order keys.
  const std::uint8_t* own = link_ ? owned_.data() : nullptr;
  boundary_terms_.resize(static_cast<std::size_t>(execution::max_slots()));
  for (auto& t : boundary_terms_) t.clear();
  execution::particle_for(execution::openmp_static, nb, [&](std::size_t k) WAVESTRIKE_PARTICLE_BODY {
    std::vector<std::uint32_t>& buf = neighbours_.slot(execution::thread_slot());
    std::vector<InterfaceTerm>& terms = boundary_terms_[static_cast<std::size_t>(execution::thread_slot())];
    const std::size_t first_term = own ? terms.size() : 0;
    if (!own) terms.clear();
    const std::uint32_t j = boundary_index_[k];
    Real xj[D], vj[D];
    Vec<D> x;
    for (int d = 0; d < D; ++d) {
      xj[d] = X[d][j];
      vj[d] = V[d][j];
      x[d] = xj[d];
    }
    const auto ranges = cells_.neighbour_ranges(0, cells_.cell_of(x));
    const std::size_t cnt = gather_neighbours<D>(ranges, X, xj, j, support2, buf);
    const std::uint32_t* nb_i = buf.data();
    const Real rhoj = rho[j], prj = pr2[j], mj = mass[j];
    for (std::size_t q = 0; q < cnt; ++q) {
      const std::uint32_t i = nb_i[q];
      if (own && !own[i]) continue;
      Real dx[D], r2 = 0, vr = 0;
      for (int d = 0; d < D; ++d) {
        dx[d] = X[d][i] - xj[d];  // x_i - x_j, as in the fluid pass
        r2 += dx[d] * dx[d];
        vr += (V[d][i] - vj[d]) * dx[d];
      }
      const Real f = kernel.grad_factor_in_support(std::sqrt(r2));
      const Real coef = physics::momentum(mass[i] * mj, pr2[i], prj, visc(vr, rho[i], rhoj, r2), f);
      InterfaceTerm t{static_cast<std::uint32_t>(k), own ? key_[i] : i, Vec<D>::Zero()};
      for (int d = 0; d < D; ++d) t.f[d] = coef * dx[d];
      terms.push_back(t);
    }
    if (!own) body_force_[k] = add_term_forces(terms.data() + first_term, terms.size() - first_term);
  });
  if (!own) return;
  std::vector<InterfaceTerm> mine;
  for (const auto& t : boundary_terms_) mine.insert(mine.end(), t.begin(), t.end());
  const auto all = gather_terms(mine);
  std::fill(body_force_.begin(), body_force_.end(), Vec<D>::Zero());  // rank 0 only holds the sums
  for (std::size_t k = 0; k < all.size();) {
    std::size_t e = k;
    while (e < all.size() && all[e].target == all[k].target) ++e;
    body_force_[all[k].target] = add_term_forces(all.data() + k, e - k);
    k = e;
  }
}

template <int D>
void Solver<D>::check_state_and_update_dt() {
  const std::size_t n = p_.size();
  const Real band = c_.checks.density_band;
  Real vmax2 = 0, amax2 = 0;
  std::size_t bad = std::numeric_limits<std::size_t>::max();
#pragma omp parallel for schedule(static) reduction(max : vmax2, amax2) reduction(min : bad)
  for (std::size_t i = 0; i < n; ++i) {
    if (!p_.is_fluid(i) || !owned(i)) continue;
    const Real v2 = p_.v[i].squaredNorm(), a2 = p_.a[i].squaredNorm();
    const bool finite = std::isfinite(v2) && std::isfinite(a2) && std::isfinite(p_.rho[i]) &&
                        std::isfinite(p_.x[i].squaredNorm());
    const bool ok = finite && std::abs(p_.rho[i] / c_.rho0 - 1.0) <= band && cells_.inside(p_.x[i]);
    if (!ok) bad = std::min(bad, i);
    vmax2 = std::max(vmax2, v2);
    amax2 = std::max(amax2, a2);
  }
  const double t = clock_.time();
  double failed_rank = 0;  // decomposed: 1 + the highest rank that found a bad particle, 0 if none
  if (link_) {  // the maxima over all ranks: exact, whatever the order
    double m[3] = {vmax2, amax2, bad != std::numeric_limits<std::size_t>::max() ? link_->rank() + 1.0 : 0.0};
    link_->max_all(m, 3);
    vmax2 = m[0];
    amax2 = m[1];
    failed_rank = m[2];
  }
  if (failed_rank > 0 && bad == std::numeric_limits<std::size_t>::max()) {
    // Every rank stops at the same step, so that they can gather the failed state together.
    SphFailure f("stopped with rank " + std::to_string(static_cast<int>(failed_rank) - 1), -1, "", t, clock_.step());
    f.elsewhere = true;
    f.collective = true;
    throw f;
  }
  if (bad != std::numeric_limits<std::size_t>::max()) {
    const std::size_t i = bad;
    const Real v2 = p_.v[i].squaredNorm(), a2 = p_.a[i].squaredNorm();
    std::ostringstream what;
    if (!(std::isfinite(v2) && std::isfinite(a2) && std::isfinite(p_.rho[i]) && std::isfinite(p_.x[i].squaredNorm())))
      what << "NaN or infinite value (velocity, acceleration or density)";
    else if (!cells_.inside(p_.x[i]))
      what << "particle left the domain (geometry.domain)";
    else
      what << "density " << p_.rho[i] << " kg/m^3 outside rho0 x (1 +- " << band
           << ") (checks.density_band): the flow is too fast for c0 or unstable (numerics.cfl = " << c_.cfl
           << ", limit " << kCflStabilityLimit << ")";
    SphFailure f(what.str(), p_.id[i], format_position<D>(p_.x[i]), t, clock_.step());
    f.collective = link_ != nullptr;
    f.order = link_ ? key_[i] : i;
    throw f;
  }
  const Real dt_cfl = h_ / (c_.c0 + std::sqrt(vmax2));
  const Real dt_force = amax2 > 0 ? std::sqrt(h_ / std::sqrt(amax2)) : std::numeric_limits<Real>::max();
  stable_dt_ = c_.cfl * std::min(dt_cfl, dt_force);
  if (initial_dt_ > 0 && stable_dt_ < c_.checks.min_dt_ratio * initial_dt_) {
    std::ostringstream what;
    what << "time step collapsed to " << stable_dt_ << " s (below " << c_.checks.min_dt_ratio
         << " x the initial " << initial_dt_ << " s; checks.min_dt_ratio): max |a| = " << std::sqrt(amax2)
         << " m/s^2";
    SphFailure f(what.str(), -1, "", t, clock_.step());
    f.collective = link_ != nullptr;  // from the maxima over the ranks: the same on every rank
    throw f;
  }
}

template <int D>
void Solver<D>::step(std::int64_t dt_ticks) {
  const double t_start = omp_get_wtime();
  const Real dt = common::SimClock::seconds(dt_ticks);
  const std::size_t n = p_.size();
  const bool euler = dt_prev_ <= 0 || (clock_.step() + 1) % kEulerInterval == 0;
  const Real span = euler ? dt : dt_prev_ + dt;
  const Real half_dt2 = 0.5 * dt * dt;
  // Damping (relaxation, wave absorbers) multiplies v^{n+1} by exp(-c span): the two-step Verlet takes
  // v^{n+1} from v^{n-1} over span = dt_prev + dt, so damping over dt alone would apply the rate c/2
  // (docs/notes/issue-11.md). Unconditionally stable for any c dt.
  const Real damp = damping_ > 0 ? std::exp(-damping_ * span) : 1.0;
  const auto& zones = c_.damping_zones;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!p_.is_fluid(i) || !owned(i)) continue;  // ghosts are replaced by the exchange
    const Vec<D> v_n = p_.v[i];
    const Real rho_n = p_.rho[i];
    // Wave absorbers (case_config.hpp DampingZone): exp(-strength xi^2 span) where x^n lies in a zone.
    Real damp_i = damp;
    for (const DampingZone& z : zones) {
      Real along = 0, len2 = 0;
      for (int d = 0; d < D; ++d) {
        const Real e = z.to[d] - z.from[d];
        along += (p_.x[i][d] - z.from[d]) * e;
        len2 += e * e;
      }
      if (along <= 0) continue;
      const Real xi = std::min<Real>(along / len2, 1);
      damp_i *= std::exp(-z.strength * xi * xi * span);
    }
    p_.x[i] += dt * v_n + half_dt2 * p_.a[i];
    p_.v[i] = ((euler ? v_n : p_.v_prev[i]) + span * p_.a[i]) * damp_i;
    p_.rho[i] = (euler ? rho_n : p_.rho_prev[i]) + span * p_.drho[i];
    p_.v_prev[i] = v_n;
    p_.rho_prev[i] = rho_n;
  }
  if (!mirror_.empty()) mirror_.reflect_crossed(p_, n);  // mirror.hpp: a particle beyond a plane comes back
  dt_prev_ = dt;
  const double t_new = common::SimClock::seconds(clock_.ticks() + dt_ticks);
  update_walls(t_new);
  if (!layout_.nodes.empty()) predict_boundary_particles(dt);
  // Particles outside the grid cannot be sorted: check before the cell list is rebuilt.
  std::size_t outside = n;
#pragma omp parallel for schedule(static) reduction(min : outside)
  for (std::size_t i = 0; i < n; ++i)
    if (!cells_.inside(p_.x[i])) outside = std::min(outside, i);
  if (outside < n)
    throw SphFailure(std::isfinite(p_.x[outside].squaredNorm()) ? "particle left the domain (geometry.domain)"
                                                                : "NaN or infinite position",
                     p_.id[outside], format_position<D>(p_.x[outside]), t_new, clock_.step() + 1);
  if (link_) {
    const double t0 = omp_get_wtime();
    exchange();
    exchange_s_ += omp_get_wtime() - t0;
  }
  compute_rates();
  if (contact_p_.size() == n) {
    // The pressure that scales the contact stiffness, filtered over contact.pressure_filter: the particle's
    // own pressure fed straight back (the layer pushes, the fluid compresses, p and K rise, it pushes harder)
    // blew up the quarter float's first milliseconds (issue 11 note).
    const Real keep = std::exp(-dt / c_.contact.pressure_filter);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) contact_p_[i] = keep * contact_p_[i] + (1 - keep) * p_.p[i];
  }
  clock_.advance(dt_ticks);
  check_state_and_update_dt();
  step_s_ += omp_get_wtime() - t_start;
}

template <int D>
void Solver<D>::reset_after_relaxation() {
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.is_fluid(i)) {
      p_.v[i].setZero();
      p_.v_prev[i].setZero();
    }
  clock_.set(0, 0);
  damping_ = 0;
  dt_prev_ = 0;
  compute_rates();
  check_state_and_update_dt();
}

template <int D>
void Solver<D>::refresh_rates() {
  compute_rates();
  check_state_and_update_dt();
}

template <int D>
double Solver<D>::kinetic_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.is_fluid(i)) e += 0.5 * p_.mass[i] * p_.v[i].squaredNorm();
  return e;
}

template <int D>
double Solver<D>::mean_neighbours() const {
  const Real support2 = 4 * h_ * h_;
  long long total = 0;
  for (const std::uint32_t c : cells_.occupied_cells(0)) {
    for (int block = 0; block < 2; ++block) {
      const auto ranges = cells_.neighbour_ranges(block, c);
      for (std::uint32_t i = cells_.begin(0, c); i < cells_.end(0, c); ++i)
        for (const auto& [b, e] : ranges)
          for (std::uint32_t j = b; j < e; ++j)
            if (j != i && (p_.x[i] - p_.x[j]).squaredNorm() < support2) ++total;
    }
  }
  return static_cast<double>(total) / static_cast<double>(n_fluid_);
}

template <int D>
std::size_t Solver<D>::bytes() const {
  std::size_t view = (p_over_rho2_.capacity() + volume_of_.capacity()) * sizeof(Real);
  for (int d = 0; d < D; ++d) view += (pos_[d].capacity() + vel_[d].capacity()) * sizeof(Real);
  return p_.bytes() + cells_.bytes() + order_.capacity() * 4 + view + neighbours_.bytes() + scratch_.capacity();
}

template ParticleSet<2> build_particles<2>(const SphCase&);
template ParticleSet<3> build_particles<3>(const SphCase&);
template class Solver<2>;
template class Solver<3>;

}  // namespace wavestrike::sph
