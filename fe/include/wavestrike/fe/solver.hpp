#pragma once
// wavestrike::fe::Solver<D> -- the explicit FE back end, and the in-process seam the coupler uses.
//
// Time integration: central difference with lumped mass (Belytschko, Liu & Moran 2000, Box 6.1):
//   a^n = M^-1 (f_ext^n - f_int^n),  v^{n+1/2} = v^{n-1/2} + dt^n_avg a^n,  x^{n+1} = x^n + dt^{n+1/2} v^{n+1/2}
// with dt^n_avg = (dt^{n-1/2} + dt^{n+1/2}) / 2. Time is an integer count of SimClock ticks (1e-12 s);
// the step counter is 64-bit. No MPI here: the coupling client calls these methods.
//
// Coupling seam (DESIGN.md, "One coupling step"), per window:
//   1. positions()/velocities() of interface_nodes(), stable_time_step()   -> coupler
//   2. set_interface_forces(f)                                              <- coupler (held constant)
//   3. advance(dt_sub, n_sub)                                               (n_sub sub-steps of dt_sub)
// Relaxation: set_phase(Phase::relaxation, damping) before advancing, end_relaxation() after; rigid-body
// constraints with phase "relaxation" act only in between.
//
// Units SI. Vectors are flat arrays of D components per interface node, in the order of interface_nodes().

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "wavestrike/common/real.hpp"
#include "wavestrike/fe/case_spec.hpp"
#include "wavestrike/fe/model.hpp"

namespace wavestrike::fe {

enum class Phase { relaxation, transient };

/// Energies at the last completed step [J]. The balance (LS-DYNA's energy ratio, in this form):
///   kinetic + internal + hourglass + eroded + damping_work - external_work = initial (kinetic + internal at the baseline)
/// internal is from the element stresses (trapezoidal in strain), independent of the nodal work, so the
/// balance is a real check on the forces and the time integration.
struct Energies {
  Real kinetic = 0, internal = 0, plastic = 0, hourglass = 0;
  /// Internal (strain, plastic and hourglass) energy of the eroded shells, frozen at their erosion: it left
  /// the structure with them and stays in the balance. internal, plastic and hourglass count intact elements.
  Real eroded = 0;
  Real external_work = 0;   ///< gravity, loads, prescribed motion and interface forces
  Real interface_work = 0;  ///< the part of external_work done by the interface (coupling) forces
  Real damping_work = 0;    ///< dissipated by relaxation damping and discrete dampers
  /// The work of the elements' nodal forces and moments on the nodes since the baseline, sum of
  /// f_int^n . (x^{n+1} - x^{n-1}) / 2 (the central difference's own pairing): what the elements' energies
  /// (internal + hourglass + eroded, less their baseline) must equal if each element's energy is the work of
  /// its forces. A check of the elements' bookkeeping, not a term of the balance.
  Real element_work = 0;
  Real initial = 0;         ///< kinetic + internal at the baseline (start of the transient)
  Real elastic() const { return internal - plastic; }
  Real balance_error() const;  ///< |imbalance| / max(KE, IE, |W_ext|, initial); 0 if all are ~0
};

/// A run stopped by a failure check: the element (or node) id, the time and the reason.
class SolverFailure : public std::runtime_error {
 public:
  SolverFailure(const std::string& what_kind, long long id, double time, const std::string& reason);
  std::string kind;  ///< "truss", "beam", "node", "body", "step"
  long long id;
  double time;
  std::string reason;
};

struct RelaxationResult {
  bool converged = false;
  double pseudo_time = 0;
  std::int64_t steps = 0;
  Real peak_kinetic = 0, final_kinetic = 0;
};

template <int D>
class Solver {
 public:
  using Model_ = Model<D>;
  /// Builds the model from a validated case (spec.dimension == D). Throws common::CaseError.
  explicit Solver(const CaseSpec& spec);

  // ---- coupling seam ------------------------------------------------------------------------------
  /// Node ids in contact with water: rigid-body surface nodes and nodes of parts with contact: true.
  /// Cable nodes are never among them.
  const std::vector<int>& interface_nodes() const { return model_.interface_nodes; }
  /// Tributary area of each interface node [m^2] (2D: length x out-of-plane width [m^2 per the width]).
  const std::vector<Real>& interface_area() const { return model_.interface_area; }
  /// The interface's facets (Model::interface_facets), as model node ids.
  const std::vector<int>& interface_facets() const { return model_.interface_facets; }
  /// Per interface facet: 1 while the element under it stands, 0 once it has eroded; empty while no shell
  /// has eroded (every facet stands).
  void facet_mask(std::vector<std::uint8_t>& active) const {
    active.clear();
    if (eroded_count_ == 0) return;
    active.resize(model_.interface_facet_shell.size());
    for (std::size_t f = 0; f < active.size(); ++f) {
      const int e = model_.interface_facet_shell[f];
      active[f] = e >= 0 && model_.shells.eroded[static_cast<std::size_t>(e)] ? 0 : 1;
    }
  }
  /// Current positions x^n of the interface nodes, D per node.
  void positions(std::vector<Real>& out) const;
  /// Velocities of the interface nodes, D per node: the central-difference velocity v^{n-1/2} of the last
  /// step (rigid nodes: v_cg + omega x r).
  void velocities(std::vector<Real>& out) const;
  /// Stable step [s]: safety factor x the smallest element step (and discrete springs), capped by
  /// time.max_step. Infinite-free: always finite (the case loader requires max_step without elements).
  Real stable_time_step() const;
  /// The last step taken [s] (restored by read_restart); 0 before the first step.
  Real last_step() const { return dt_prev_; }
  /// Forces on the interface nodes [N], D per node; held constant until the next call.
  void set_interface_forces(const std::vector<Real>& forces);
  /// n_sub steps of dt_sub (rounded down to whole ticks). Throws SolverFailure (state left at the last good
  /// step's output is the caller's business; the model is left as it was when the check fired).
  void advance(Real dt_sub, std::int64_t n_sub);
  /// Switches the phase; in relaxation the velocities are damped by c [1/s] (v' = -c v) and the
  /// relaxation-only constraints act.
  void set_phase(Phase phase, Real damping = 0);
  Phase phase() const { return phase_; }
  /// Ends a relaxation: zero velocities, then the case's initial velocities; clock to t = 0; energy baseline.
  void end_relaxation();
  /// Stand-alone dynamic relaxation: damped steps at the stable step until KE <= tol * peak KE for
  /// hold_steps steps, or max_time. Calls on_step(pseudo_time, step, ke) after each step.
  RelaxationResult relax(const RelaxationSpec& spec,
                         const std::function<void(double, std::int64_t, Real)>& on_step = {});
  void write_restart(const std::string& path) const;
  /// Reads a state written by write_restart for the same case (node and element counts are checked).
  void read_restart(const std::string& path);
  const Energies& energies() const { return energies_; }
  /// Work done on the structure by the interface forces [J] (also in energies()).
  Real interface_work() const { return energies_.interface_work; }

  // ---- stand-alone program helpers ------------------------------------------------------------------
  double time() const;
  std::int64_t time_ticks() const { return ticks_; }
  std::int64_t steps() const { return steps_; }
  std::int64_t element_steps() const { return element_steps_; }
  /// Sets the energy baseline to the current state (kinetic + internal), external/damping work to 0.
  void reset_energy_baseline();
  /// One step of exactly dt_ticks (used by advance and by the program's output-time clipping).
  void step_ticks(std::int64_t dt_ticks);
  std::int64_t stable_step_ticks() const;
  const Model_& model() const { return model_; }
  int stable_step_element() const { return dt_element_; }  ///< id of the element that sets the step
  const std::string& stable_step_kind() const { return dt_kind_; }
  /// Shells eroded so far, and the time of the first erosion [s] (-1: none).
  std::size_t eroded_shells() const { return eroded_count_; }
  double first_erosion_time() const { return first_erosion_time_; }

 private:
  void compute_forces(double t);
  void update_stable_step();
  void update_slaved_nodes();
  void apply_initial_velocities();
  Real kinetic_energy_half() const;  ///< KE with the half-step velocities

  const CaseSpec spec_;
  Model_ model_;
  Phase phase_ = Phase::transient;
  Real damping_ = 0;
  std::int64_t ticks_ = 0, steps_ = 0, element_steps_ = 0;
  Real dt_prev_ = 0;  ///< dt^{n-1/2} [s]; 0 before the first step
  Real ke_half_ = 0;  ///< KE at v^{n-1/2}
  Energies energies_;
  Real dt_stable_ = 0, dt_initial_ = 0;
  int dt_element_ = -1;
  std::string dt_kind_;
  std::vector<typename Model_::V> body_force_prev_;
  std::vector<typename Model_::W> body_torque_prev_;
  std::vector<typename Model_::V> v_prescribed_;  ///< prescribed velocity of the driven dofs, per node (allocated once)
  std::vector<typename Model_::V> damp_prev_, body_damp_prev_;  ///< relaxation damping force at t^{n-1}
  std::vector<typename Model_::W> damp_rot_prev_, body_damp_rot_prev_;
  bool nodal_damping_zero_ = true;  ///< damp_prev_ and damp_rot_prev_ are all zero (the last step was undamped)
  std::vector<unsigned> driven_;  ///< dofs with a prescribed velocity, per node
  std::vector<std::array<Real, 8>> sum_scratch_;  ///< per-chunk partial sums of the energy bookkeeping
  Real damping_acc_ = 0, damper_baseline_ = 0;
  std::size_t eroded_count_ = 0;
  double first_erosion_time_ = -1;
};

extern template class Solver<2>;
extern template class Solver<3>;

}  // namespace wavestrike::fe
