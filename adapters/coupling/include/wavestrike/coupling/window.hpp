#pragma once
// What one coupling window is, as the participants see it: the roles, the phases the coupler runs,
// and the window the coupler decided (start, length and FE sub-cycling), all in integer SimClock ticks.

#include <cstdint>
#include <string>
#include <vector>

namespace wavestrike::coupling {

/// The programs of a coupled job. The value is the MPI colour each program splits MPI_COMM_WORLD with.
enum class Role : std::uint8_t { coupler = 0, sph = 1, fe = 2 };

/// "coupler", "sph" or "fe": the name used in every message.
const char* role_name(Role role);

/// The coupler runs a case in up to two phases; each phase has its own clock starting at t = 0.
///  - relaxation: dynamic relaxation of the coupled system to static equilibrium; the relaxation
///    constraints (e.g. no rotation) are active; ends with every participant writing its restart file.
///  - transient: the physical run from t = 0 to the case's end time.
enum class Phase : std::uint8_t { relaxation = 0, transient = 1 };

const char* phase_name(Phase phase);

/// The coupler's decision for one coupling window [t, t + dt] of the current phase.
struct Window {
  std::int64_t index = 0;       ///< global window counter, 0-based, over all phases
  Phase phase = Phase::transient;
  std::int64_t t_ticks = 0;     ///< start of the window on the phase clock (SimClock ticks)
  std::int64_t dt_ticks = 0;    ///< window length (ticks), >= 1
  int n_sub = 1;                ///< FE sub-steps in this window, >= 1 (forces held constant over them)
  bool constraints_active = false;  ///< relaxation constraints hold in this window
  bool write_output = false;    ///< write field output at t + dt (an output time of the case)
  bool write_restart = false;   ///< write the restart file at t + dt (the end of relaxation)
  bool ends_phase = false;      ///< t + dt is the end of the phase; the next window starts the next phase at t = 0
  bool ends_run = false;        ///< t + dt is the end of the run; the next call returns "no window"

  double t_start() const;  ///< seconds
  double t_end() const;    ///< seconds, exactly seconds(t_ticks + dt_ticks)
  double dt() const;       ///< seconds

  /// End of FE sub-step k (1 <= k <= n_sub) in ticks on the phase clock: t + floor(k dt / n_sub).
  /// Sub-step n_sub ends exactly at t + dt; consecutive sub-steps differ in length by at most one tick.
  std::int64_t sub_step_end_ticks(int k) const;
  /// Length in seconds of FE sub-step k (0 <= k < n_sub). Each is <= the dt_fe the FE proposed.
  double sub_step_dt(int k) const;
  /// Empty when every sub-step is <= dt_fe (floored to ticks, as the coupler plans it); else why not:
  /// "window W: FE sub-step dt/n_sub = ... s (dt = ... s, n_sub = N) exceeds the FE stable step dt_fe = ... s".
  /// The coupler's schedule never sends such a window (a fixed n_sub shortens the window to n_sub dt_fe);
  /// an FE program checks it anyway before it steps, because past dt_fe its explicit integration diverges.
  std::string sub_step_violation(double dt_fe) const;
};

/// What the coupler sends SPH at the start of a window: the interface nodes at t, from the FE.
struct InterfaceState {
  std::int64_t window = 0;
  Phase phase = Phase::transient;
  std::int64_t t_ticks = 0;
  bool constraints_active = false;
  std::vector<double> positions;   ///< node_count * dim, node-major (x0 y0 [z0] x1 ...), m
  std::vector<double> velocities;  ///< node_count * dim, m/s
  /// Empty: every facet stands. Else one entry per facet (CouplingSetup::facets order): 0 where the element
  /// under it has failed (eroded), so the SPH takes it out of the interface (its nodes' contact volume and
  /// the crossing test); the structure's solver keeps the nodes.
  std::vector<std::uint8_t> facet_active;
  double t() const;
};

/// What the coupler tells every participant at the handshake.
struct CouplingSetup {
  int dim = 3;
  std::vector<std::int64_t> node_ids;        ///< interface node ids (the FE's numbering)
  /// Tributary area per node, m^2 (2D: m^2 per metre of width). The SPH turns it into the volume its
  /// contact kernel weights (area x contact.dp_avg): the layer thickness is the fluid's, not the structure's.
  std::vector<double> node_areas;
  std::vector<double> initial_positions;     ///< node_count * dim, m
  /// The interface's surface, optional (empty: nodes only): facets as indices into node_ids, 2 per
  /// facet in 2D (a segment), 4 per facet in 3D (a quad a b c d; a triangle repeats c as d). The SPH
  /// uses them to count particles that cross the structure (sph/include/wavestrike/sph/crossing.hpp).
  std::vector<std::int32_t> facets;
  double window_timeout_s = 60.0;            ///< every wait of the job gives up after this long
  std::int64_t relaxation_ticks = 0;         ///< length of the relaxation phase; 0 = no relaxation
  std::string relaxation_constraints = "none";
  std::int64_t end_ticks = 0;                ///< end of the transient phase
  std::int64_t start_ticks = 0;              ///< start of the transient phase (a resumed job; else 0)
};

}  // namespace wavestrike::coupling
