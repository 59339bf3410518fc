#pragma once
// wavestrike coupling client: the plugin an SPH or FE program links to (wavestrike::coupling) to take
// part in a coupled job run by wavestrike-coupler. No MPI types here (preCICE `Participant` style):
// the client starts MPI if the program has not, splits MPI_COMM_WORLD by role, talks to the coupler
// over an intercommunicator and keeps all of that away from the physics code.
//
// Call order, SPH side (every SPH rank calls every method; rank 0 talks to the coupler and the client
// broadcasts/reduces inside the SPH group):
//
//   Participant p(Role::sph, case_file, argc, argv);
//   p.initialize();                          // handshake; p.setup() now holds the interface nodes
//   while (auto nodes = p.receive_interface()) {   // nullopt: the run is over
//     ... contact forces on the particles from nodes->positions/velocities (phase, constraints too) ...
//     Window w = p.send_forces(node_forces, dt_sph, work_on_particles_in_previous_window);
//     ... advance the particles by w.dt(); if (w.write_output) fields; if (w.write_restart) restart ...
//   }
//   p.finalize(work_on_particles_in_last_window);
//
// Call order, FE side (the structure back end):
//
//   Participant p(Role::fe, case_file, argc, argv);
//   p.set_interface_nodes(ids, positions, areas, dim);
//   p.initialize();
//   while (auto w = p.exchange_structure(positions, velocities, dt_fe)) {   // state at t; nullopt: over
//     const auto& f = p.forces();            // hold constant over the sub-steps
//     for (int k = 0; k < w->n_sub; ++k) step(w->sub_step_dt(k), f);
//     ... outputs / restart per w->write_output / w->write_restart ...
//   }
//   p.finalize();
//
// Failure: every method checks its inputs (sizes, NaN/Inf, dt > 0) and every message it receives
// (kind, window index, sizes, phase and time). Any failure, a wait longer than 1.5 x the case's
// coupling.window_timeout_s + 2 s (longer than the coupler's own deadline, so the coupler names a late
// program first), or an abort from the other side prints "wavestrike-coupling: ROLE rank R, window W:
// REASON" and stops the whole job (MPI_Abort, exit code 3; a rejected handshake, such as a different
// case file than the coupler's, exit code 2): the methods return only on success. A program that
// hits its own error (an exception, an instability) calls abort(reason). A Participant destroyed
// without finalize() (an escaping exception) aborts the job too, so no other process is left waiting.
//
// Units: SI (m, m/s, N, s; 2D: per unit depth). Node arrays are node-major, dim values per node, in
// the order of setup().node_ids.

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "wavestrike/coupling/window.hpp"

namespace wavestrike::coupling {

namespace detail {
struct Access;
}

class Participant {
 public:
  /// Joins the coupled job as `role` (sph or fe). Starts MPI if it is not running (then finalize()
  /// ends it), splits MPI_COMM_WORLD by role and connects to the coupler. Collective over the whole
  /// job: call it early in main, before any long set-up. `case_file` is hashed for the handshake.
  Participant(Role role, const std::string& case_file, int& argc, char**& argv);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  Role role() const;
  int rank() const;  ///< rank in this program's own group (0 .. size-1)
  int size() const;  ///< ranks of this program

  /// FE only, before initialize(): the interface nodes. ids unique; positions node_count*dim (m);
  /// tributary areas per node (m^2; 2D: m^2 per metre of width) > 0 (the SPH makes the contact volumes
  /// from them); dim 2 or 3. Only rank 0's arguments are used. A back end normally calls this through
  /// the structure runner (wavestrike/structure/runner.hpp), not itself.
  void set_interface_nodes(std::vector<std::int64_t> ids, std::vector<double> positions,
                           std::vector<double> areas, int dim);

  /// FE only, optional, after set_interface_nodes() and before initialize(): the interface's surface
  /// as facets of indices into the ids given there (CouplingSetup::facets: 2 per facet in 2D, 4 in 3D).
  /// The SPH counts the fluid particles that cross them. Only rank 0's argument is used.
  void set_interface_facets(std::vector<std::int32_t> facets);

  /// Handshake with the coupler: role, protocol version, case-file hash (a different case file than
  /// the coupler's stops the job naming both hashes), FE's interface nodes. Collective in the group.
  void initialize();

  /// After initialize(): dimension, interface node ids/areas/initial positions, phases, timeout.
  const CouplingSetup& setup() const;
  std::size_t node_count() const;

  // ---- SPH side -------------------------------------------------------------------------------
  /// Waits for the interface nodes at the start of the next window (all SPH ranks receive them).
  /// nullopt when the coupler ended the run.
  std::optional<InterfaceState> receive_interface();

  /// Sends the contact force on every interface node (node_count*dim, N) and this rank's stable step
  /// dt_sph (s), then waits for the window the coupler chose. Each rank passes the forces its own
  /// particles exert (the client sums them over the SPH ranks) and its own dt (the client takes the
  /// minimum). work_previous: the work of the contact forces on this rank's particles over the
  /// previous window, J (summed over ranks; NaN if not computed; ignored in the first window).
  Window send_forces(std::span<const double> forces, double dt_sph,
                     double work_previous = std::numeric_limits<double>::quiet_NaN());

  // ---- FE side --------------------------------------------------------------------------------
  /// Sends the interface node positions (m) and velocities (m/s) at the start of the next window and
  /// the FE stable step dt_fe (s); waits for the coupler's window and the contact forces. nullopt
  /// when the coupler ended the run (the state just sent was the final one). Only rank 0's arguments
  /// are used; every FE rank gets the window and the forces. facet_active (optional, issue 12): empty, or
  /// one entry per facet of set_interface_facets(), 0 where the facet's element has failed (eroded): the
  /// SPH takes such a facet out of the interface (InterfaceState::facet_active).
  std::optional<Window> exchange_structure(std::span<const double> positions, std::span<const double> velocities,
                                           double dt_fe, std::span<const std::uint8_t> facet_active = {});
  /// The contact forces of the last window (node_count*dim, N), to hold over its sub-steps.
  const std::vector<double>& forces() const;

  // ---- both -----------------------------------------------------------------------------------
  /// After the run ended (receive_interface / exchange_structure returned nullopt): tells the coupler
  /// this participant finished cleanly and, if the client started MPI, finalises it. SPH: work_last
  /// is the work of the contact forces on this rank's particles in the last window, J (summed over
  /// the ranks). Collective in the group.
  void finalize(double work_last = std::numeric_limits<double>::quiet_NaN());

  /// Stops the whole job now: prints role, rank, window and reason, tells the coupler, MPI_Abort.
  [[noreturn]] void abort(const std::string& reason);

  /// Index of the window in progress (or the next one), for the program's own messages.
  std::int64_t window_index() const;
  /// Wall seconds since initialize() spent inside coupling calls (waiting) and outside them (computing).
  double wait_seconds() const;
  double compute_seconds() const;

 private:
  friend struct detail::Access;
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wavestrike::coupling
