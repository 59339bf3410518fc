#pragma once
// The weakly compressible SPH solver (DESIGN.md, "Numerics"). One code path for 2D and 3D (D is a
// template parameter, explicitly instantiated for 2 and 3).
//
// Time integration: the two-step Verlet scheme of DualSPHysics (Crespo et al. 2015, Comput. Phys.
// Commun. 187, eqs. 22-24), one evaluation of the rates per step, at the state of step n:
//   x^{n+1}   = x^n + dt v^n + dt^2/2 a^n
//   v^{n+1}   = v^{n-1} + (dt^{n-1} + dt) a^n,     rho^{n+1} = rho^{n-1} + (dt^{n-1} + dt) drho^n
// and every kEulerInterval-th step the Euler form (v^n + dt a^n, rho^n + dt drho^n), which couples the
// two leapfrog sequences (odd and even steps) again. (A kick-drift-kick scheme that kicks density and
// velocity together from the same evaluation is unconditionally unstable for the acoustic mode, since
// density then plays the role of a position updated with the old velocity; two-step Verlet is a true
// leapfrog in (rho, v) and is stable for dt omega < 1.)
// Rates:
//   drho_i/dt = sum_j m_j v_ij . grad W_ij + 2 delta h c0 sum_j (rho_j - rho_i - rho^H_ji) F_ij V_j
//   dv_i/dt   = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad W_ij + g            (eq. 7)
// with the Monaghan (1992) artificial viscosity Pi_ij and the Molteni & Colagrossi (2009) density
// diffusion, whose hydrostatic part rho^H_ji is removed as in Fourtakas et al. (2019).

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/sph/boundary_particles.hpp"
#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/cell_list.hpp"
#include "wavestrike/sph/contact.hpp"
#include "wavestrike/sph/decomposition.hpp"
#include "wavestrike/sph/equation_of_state.hpp"
#include "wavestrike/sph/mirror.hpp"
#include "wavestrike/sph/neighbours.hpp"
#include "wavestrike/sph/particles.hpp"

namespace wavestrike::sph {

/// A run stopped by a failure check: what failed, for which particle, where and when.
class SphFailure : public std::runtime_error {
 public:
  SphFailure(const std::string& what, std::int64_t particle, std::string where, double t, std::int64_t step)
      : std::runtime_error(what), particle(particle), where(std::move(where)), t(t), step(step) {}
  std::int64_t particle;  ///< particle id (creation index), -1 if none
  std::string where;      ///< position, formatted
  double t;
  std::int64_t step;
  /// Decomposed runs: this rank stopped because another one failed in the same step's check (every
  /// rank throws there, so that they can gather the failed state); the other rank holds the reason.
  bool elsewhere = false;
  /// Decomposed runs: every rank threw at this point of the same step (the collective check); false for a
  /// failure that one rank found alone (its neighbours wait for it in the next exchange).
  bool collective = false;
  /// The failing particle's place in the global order (its index in one process): of several ranks'
  /// failures in one step, the lowest is the one a single process reports.
  std::uint64_t order = 0;
};

/// Builds the initial particle set of a case: fluid on the lattice with the hydrostatic density of the
/// Tait fluid in its column (FORMULAS.md 1) and mass rho dp^D; walls with volume dp^D.
template <int D>
ParticleSet<D> build_particles(const SphCase& c);

/// The wall region (index into c.walls) of every wall particle in creation order: the wall particle with
/// id fluid_count + k belongs to c.walls[wall_regions(c)[k]] (ids are stable through sorting and restarts).
std::vector<int> wall_regions(const SphCase& c);

template <int D>
class Solver {
 public:
  /// Takes the case and its particles. Computes the initial rates unless `restored` (a restart whose
  /// particles already hold the rates of their step: recomputing them would change the trajectory).
  Solver(const SphCase& c, ParticleSet<D> particles, bool restored = false);
  /// A decomposed solver (decomposition.hpp): `particles` is the whole set of the case (every rank passes
  /// the same one, in its global order: creation order or a restart file's order); this rank keeps its
  /// slab's particles and the halo's. Fluid cases with static walls only (the program refuses the rest).
  /// `link` must outlive the solver.
  Solver(const SphCase& c, ParticleSet<D> particles, bool restored, RankLink* link);

  /// Stable time step from the CFL and force criteria at the current state (Monaghan 1992):
  ///   dt = cfl * min( h / (c0 + |v|_max), sqrt(h / |a|_max) ).
  Real stable_time_step() const { return stable_dt_; }

  /// Advances by dt_ticks (SimClock ticks). Throws SphFailure if a check fails after the step.
  void step(std::int64_t dt_ticks);

  /// Damping rate [1/s] applied to fluid velocities during dynamic relaxation (0: none).
  void set_damping(Real rate) { damping_ = rate; }
  /// Restarts the clock at zero and zeroes velocities and accelerations (end of dynamic relaxation).
  void reset_after_relaxation();

  const ParticleSet<D>& particles() const { return p_; }
  ParticleSet<D>& mutable_particles() { return p_; }
  const common::SimClock& clock() const { return clock_; }
  common::SimClock& mutable_clock() { return clock_; }
  const SphCase& config() const { return c_; }
  /// The cell list of the current state: after step() or refresh_rates() it holds the particles' current
  /// positions and order (block 0 fluid, block 1 walls), for neighbour queries at arbitrary points.
  const CellList<D>& cell_list() const { return cells_; }
  const TaitEquationOfState& eos() const { return eos_; }
  std::size_t fluid_count() const { return n_fluid_; }
  std::size_t wall_count() const { return p_.size() - n_fluid_; }
  Real initial_dt() const { return initial_dt_; }
  void set_initial_dt(Real dt) { initial_dt_ = dt; }
  Real previous_dt() const { return dt_prev_; }
  void set_previous_dt(Real dt) { dt_prev_ = dt; }

  /// Decomposed runs: the split, whether particle i is owned by this rank (else a ghost or a halo wall),
  /// and the owned particles of every rank gathered on rank 0 in the global order (the array order of the
  /// same run in one process; empty on the other ranks). Collective.
  bool decomposed() const { return link_ != nullptr; }
  const SlabSplit& split() const { return split_; }
  bool owned(std::size_t i) const { return link_ == nullptr || owned_[i] != 0; }
  /// Decomposed runs: 1 where particle i is owned (indexed as particles()); empty in one process.
  const std::vector<std::uint8_t>& owned_mask() const { return owned_; }
  ParticleSet<D> gather_owned() const;
  /// Seconds spent in the halo exchange and migration (exchange()), and in the rest of step(), so far.
  double exchange_seconds() const { return exchange_s_; }
  double step_seconds() const { return step_s_; }
  /// Particles this rank sent to a neighbour as their new owner (migration), and as ghosts, so far.
  long long migrated() const { return migrated_; }
  long long ghosts_sent() const { return ghosts_sent_; }
  /// Seconds in the gathers of the interface terms to rank 0 (contact or boundary-particle forces, the
  /// contact work and gap), so far (decomposed coupled runs; inside step_seconds() where a step gathers).
  double interface_seconds() const { return interface_s_; }
  /// Interface terms (particle-node or particle-boundary-particle pairs) this rank sent to rank 0, so far.
  long long interface_terms_sent() const { return interface_terms_sent_; }
  /// Owned fluid particles, and ghost fluid particles, of this rank now.
  std::size_t owned_fluid_count() const;
  /// Takes a state of the whole particle set in the global order (gather_owned() of a decomposed run) with
  /// its clock: a single-process solver then holds exactly what the decomposed run holds, for the output,
  /// the history and the analyses (rank 0). The rates come with the particles; nothing is recomputed.
  void adopt_state(ParticleSet<D>&& p, std::int64_t ticks, std::int64_t step, Real dt_prev);

  /// Kinetic energy of the fluid [J (per metre in 2D)].
  double kinetic_energy() const;
  /// Mean number of neighbours (within 2h, self excluded) per fluid particle at the current state.
  double mean_neighbours() const;
  /// Bytes held by the solver's arrays (particles, cell list, scratch).
  std::size_t bytes() const;

  /// Recomputes the cell order, pressures and rates at the current state (after a restart load).
  void refresh_rates();

  /// Interface nodes of a coupled run (not owned; null: none). Their positions, velocities and volumes
  /// are read when the rates are computed, and their `force` is filled with the contact force of the
  /// fluid on each node (the reaction of the force on the particles). Set them before step().
  /// Decomposed (issue 15): every rank holds every node and computes the terms of its owned particles;
  /// the terms are gathered to rank 0 and summed there per node in the global particle order (the order
  /// of one process), so the force is bitwise that of one process on rank 0 and zero on the others (the
  /// coupling client sums the ranks: x + 0 = x). update_contact(), contact_work() and
  /// contact_gap_statistics() are then collective, their results on rank 0.
  void set_interface_nodes(InterfaceNodes<D>* nodes) { nodes_ = nodes; }
  /// Computes the contact forces of the current state again (after the nodes moved, before a step).
  void update_contact();
  /// Work [J] that the contact forces of the current state will do on the particles over a step of dt:
  /// sum_i f_i . (dt v_i + dt^2/2 a_i), the displacement the next step gives each particle.
  double contact_work(Real dt);
  /// The contact layer as the last contact pass left it: for every particle within kFirstLayer dp of an
  /// interface node, its distance to the nearest node [dp], and quantiles over those particles. With
  /// nodes at dp/4 on a flat wall the nearest node is at most 1.4 % farther than the wall at 0.75 dp.
  struct ContactGapStatistics {
    static constexpr Real kFirstLayer = 1.5;  ///< [dp] the second layer sits at gap + 0.87 dp or more
    std::size_t particles = 0;
    Real min = 0, p05 = 0, median = 0, p95 = 0, max = 0;  ///< [dp]
  };
  ContactGapStatistics contact_gap_statistics();

  /// Boundary particles of the structure (`interface: boundary_particles`): their count (0 until the
  /// first update_contact() with the nodes builds them) and their layout on the interface nodes.
  std::size_t boundary_particle_count() const { return layout_.size(); }
  const BoundaryParticleLayout& boundary_layout() const { return layout_; }
  /// Force of the fluid on each boundary particle at the state of the last rate evaluation [N (2D: N/m)],
  /// indexed as the layout. It is the sum of the reactions of the fluid's pair terms with that particle.
  const std::vector<Vec<D>>& boundary_forces() const { return body_force_; }

 private:
  void sort_by_cell();
  void update_walls(Real t);
  void compute_rates();
  template <class K>
  void wall_pressure_pass(const K& kernel);
  template <class K>
  void fluid_rate_pass(const K& kernel);
  template <class K>
  void contact_pass(const K& kernel, bool sum_forces);
  void sum_contact_forces();
  template <class K>
  void boundary_force_pass(const K& kernel);
  bool boundary_model() const { return c_.interface_model == InterfaceModel::boundary_particles; }
  /// Places the boundary particles where the nodes are now (building them the first time) and sends
  /// the fluid's force on them to the nodes.
  void update_boundary_particles();
  /// The boundary particles at t + dt, from their state at t (x + dt v + dt^2/2 a): the nodes of t + dt
  /// arrive only with the next window, after the rates of t + dt are needed.
  void predict_boundary_particles(Real dt);
  void map_boundary_indices();
  void check_state_and_update_dt();
  // Mirror walls (mirror.hpp): the ghost walls take their source's Adami pressure (a ghost's own
  // neighbourhood beyond the ghost layer is empty), then the ghosts leave the set.
  void copy_ghost_wall_pressure();
  void drop_mirror_ghosts();
  // Decomposed runs (decomposition.hpp).
  void decompose(bool restored);
  void exchange();
  int layer_of_cell(std::uint32_t cell) const;
  void pack(std::vector<char>& buf, std::size_t i) const;
  void unpack(const std::vector<char>& buf);
  const std::vector<std::uint32_t>& active_cells(int block) const {
    return link_ ? active_cells_[block] : cells_.occupied_cells(block);
  }
  static constexpr std::int64_t kEulerInterval = 40;
  template <class T>
  void permute(std::vector<T>& a);

  SphCase c_;
  TaitEquationOfState eos_;
  ParticleSet<D> p_;
  CellList<D> cells_;
  common::SimClock clock_;
  std::vector<std::uint32_t> order_;
  // Interaction view, rebuilt after each sort: positions and velocities split by component (so the
  // pair loops read unit-stride arrays and vectorise), p/rho^2 and the volume m/rho of every particle.
  std::array<std::vector<Real>, D> pos_, vel_;
  std::vector<Real> p_over_rho2_, volume_of_;
  // Per-thread neighbour lists (candidates that passed the 2h test), grown as needed, never shrunk.
  NeighbourBuffers neighbours_;
  std::vector<char> scratch_;
  std::vector<Vec<D>> motion_disp_, motion_vel_, motion_acc_;
  Vec<D> g_;
  Real h_, volume_, damping_ = 0, stable_dt_ = 0, initial_dt_ = 0;
  Real dt_prev_ = 0;  ///< length of the previous step [s]; 0 before the first step (forces an Euler step)
  std::size_t n_fluid_ = 0;
  InterfaceNodes<D>* nodes_ = nullptr;
  MirrorPlanes<D> mirror_;                  ///< geometry.symmetry_planes (empty: none)
  std::vector<std::uint32_t> index_of_id_;  ///< mirror ghosts: the index of the real particle of each id
  /// Contact accelerations added by the last contact pass (particle index, delta a), so that
  /// update_contact() can replace them without recomputing the fluid rates.
  std::vector<std::pair<std::uint32_t, Vec<D>>> contact_added_;
  std::vector<Real> contact_r_;  ///< the pair distance of each contact_added_ entry [m]
  std::vector<Vec<D>> contact_f_;            ///< the force on the particle of each entry [N]
  std::vector<std::uint32_t> contact_node_;  ///< the node of each entry
  std::vector<double> work_terms_;
  /// Boundary particles: per thread slot, the fluid's pair forces on them (boundary index, particle
  /// order key, force), summed per boundary particle in the particle order.
  struct InterfaceTerm {
    std::uint32_t target;
    std::uint64_t key;
    Vec<D> f;
  };
  std::vector<std::vector<InterfaceTerm>> boundary_terms_;
  /// Decomposed: the terms of every rank on rank 0 (target, key, f), sorted by (target, key).
  std::vector<InterfaceTerm> gather_terms(const std::vector<InterfaceTerm>& mine);
  /// contact.scaling: pressure: each particle's pressure filtered over contact.pressure_filter [Pa]
  /// (empty until the first contact pass; permuted with the particles).
  std::vector<Real> contact_p_;
  // Boundary particles (interface: boundary_particles): the layout on the nodes, the id of the first
  // one (they follow the case's particles), the current index of each (by layout index, after each
  // sort), their velocity at the last window (for the body's acceleration) and the fluid's force on them.
  BoundaryParticleLayout layout_;
  std::int64_t boundary_id0_ = 0;
  std::vector<std::uint32_t> boundary_index_;
  std::vector<Vec<D>> boundary_v_last_, body_force_;
  bool boundary_v_last_valid_ = false;
  // Decomposed runs: the link, the split, each particle's global order key (decomposition.hpp), whether
  // it is owned, the cells whose rates this rank computes (fluid: owned; walls: owned and the first halo
  // layer), the message buffers and the timers.
  RankLink* link_ = nullptr;
  SlabSplit split_;
  std::vector<std::uint64_t> key_;
  std::vector<std::uint8_t> owned_;
  std::array<std::vector<std::uint32_t>, 2> active_cells_;
  std::array<std::vector<char>, 2> send_, recv_;
  double exchange_s_ = 0, step_s_ = 0, interface_s_ = 0;
  long long migrated_ = 0, ghosts_sent_ = 0, interface_terms_sent_ = 0;
};

}  // namespace wavestrike::sph
