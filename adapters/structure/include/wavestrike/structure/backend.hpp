#pragma once
// The structure back-end seam (issue 14): what an FE program provides to be the structure of a coupled
// job, and the one runner that drives it. A back end implements `Backend` (C++) or fills the function
// table of backend.h (C, Fortran through ISO_C_BINDING); `run_backend` owns everything else: the command
// line (CASE --out DIR [--restart FILE] [--threads N] | --check CASE), the coupling client, the window
// loop with its sub-step checks, the restart file names (DIR/restart.h5 and, at the end of a relaxation,
// DIR/relaxed.h5, each with a DIR/<name>.json sidecar that the launcher's --resume reads), summary.json's
// coupling keys and the failure path. No MPI here (the coupling client keeps it).
//
// Call order (the runner's; every call on every FE rank unless said otherwise):
//
//   check(case)                               --check: validate the structure section, no MPI, exit 0/2
//   b = make(ctx)                             load the case, build the model, make ctx.out_dir
//   [b->read_restart(file)]                   --restart: a relaxed or a transient state of the same case
//   [b->set_relaxation(false)]                  ... when the file holds a relaxed state: start the transient
//   nodes = b->interface_nodes()              ids, positions, tributary areas (the SPH makes the volumes)
//   --- handshake ---
//   b->start()
//   [b->set_relaxation(true)]                 the coupler runs a relaxation first
//   loop:
//     b->interface_state(x, v); b->facet_mask(m); dt = b->stable_time_step()   -> coupler (state at t)
//     window w, forces f                                           <- coupler
//     [b->set_relaxation(false)]              w is the transient's first window
//     b->advance(w, f)                        n_sub sub-steps ending at w.sub_step_end_ticks(k), f held
//     runner checks b->time_ticks() == w.t_ticks + w.dt_ticks
//     [b->output(w)]                          w.write_output || w.ends_phase || w.ends_run
//     [b->write_restart(DIR/restart.h5) ...]  w.write_restart || w.ends_run (rank 0)
//   b->summary()                              rank 0; the runner adds the coupling keys, writes summary.json
//   --- finalize ---
//   b->after_finalize(wall_s, cpu_s)          rank 0 (plots; the seconds the finalize wait took)
//
// Failure: a back end reports a failure by throwing (structure::Failure or any std::exception) from any
// method; the runner stops the whole job with "wavestrike-coupling: fe rank R, window W: REASON" (exit 3).
// Bad input found by check() or make() is a CaseError naming file, key and line: exit 2 before the job.
//
// Units SI. Node arrays are node-major, dim values per node (x0 y0 [z0] x1 ...), in the order of ids.
// 2D: per metre of out-of-plane width (areas m^2 per metre, forces N/m).

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "wavestrike/coupling/window.hpp"

namespace wavestrike::coupling {
class Participant;
}

namespace wavestrike::structure {

using coupling::Phase;
using coupling::Window;

/// A failure of the structure solver (an instability, a solver error); what() is the reason the job
/// stops with. Any std::exception does the same; this one says that the back end meant it.
class Failure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The nodes that meet the fluid.
struct InterfaceNodes {
  int dim = 3;                      ///< 2 or 3
  std::vector<std::int64_t> ids;    ///< unique, the back end's own numbering (shown in messages)
  std::vector<double> positions;    ///< initial, ids.size() * dim, m
  std::vector<double> areas;        ///< tributary (wetted) area per node > 0, m^2 (2D: m^2 per metre)
  /// Optional: the interface's surface as facets of indices into `ids` (2 per facet in 2D, 4 in 3D; a
  /// triangle repeats its third vertex). The SPH counts the fluid particles that cross them
  /// (particles_through_structure); empty: not counted.
  std::vector<std::int32_t> facets;
};

/// Energies at the end of the last sub-step, J (2D: J/m). NaN: the back end does not compute it.
struct Energies {
  static constexpr double unknown = std::numeric_limits<double>::quiet_NaN();
  double kinetic = unknown;
  double internal = unknown;
  double external_work = unknown;   ///< all external loads, the interface forces included
  double interface_work = unknown;  ///< the part done by the interface (contact) forces
};

/// What the runner knows when it makes the back end.
struct RunContext {
  std::string case_file;
  std::string out_dir;   ///< the back end's folder (DIR/fe of the job); make() creates it
  std::string restart;   ///< empty, or the restart file the runner will pass to read_restart()
  int rank = 0, size = 1;
  int threads = 0;       ///< --threads (0: the back end's default)
};

class Backend {
 public:
  virtual ~Backend() = default;

  /// The interface nodes (after any restart: positions are the current ones).
  virtual InterfaceNodes interface_nodes() = 0;
  /// Reads a state written by write_restart() for the same case; returns the phase it was written in.
  virtual Phase read_restart(const std::string& file) = 0;
  /// Writes the whole state to `file` (a path the runner chooses; any format the back end reads back).
  /// read_restart() of it and the same windows must continue the run exactly (bitwise where the back end
  /// is deterministic).
  virtual void write_restart(const std::string& file) = 0;
  /// on: dynamic relaxation (damped, the case's relaxation-only constraints act). off: the relaxation
  /// ends: velocities to zero, then the case's initial ones; the phase clock back to 0; energy baseline.
  virtual void set_relaxation(bool on) = 0;

  /// The critical (stable) step of the current state, s. The coupler never asks for longer sub-steps.
  virtual double stable_time_step() = 0;
  /// Positions (m) and velocities (m/s) of the interface nodes now.
  virtual void interface_state(std::vector<double>& positions, std::vector<double>& velocities) = 0;
  /// Optional (issue 12, element erosion): which facets of InterfaceNodes::facets still stand now, 1 per
  /// facet, 0 where the element under it has failed; called after each interface_state(). Leaving `active`
  /// empty (the default) says every facet stands. The SPH takes a failed facet out of the interface: its
  /// nodes' contact volume loses that facet's share and a particle through it is counted as through an
  /// opening, not through the structure.
  virtual void facet_mask(std::vector<std::uint8_t>& active) { active.clear(); }
  /// Advances over the window: w.n_sub sub-steps, sub-step k ending at w.sub_step_end_ticks(k + 1)
  /// (SimClock ticks on the phase clock), the interface forces `forces` (N, node-major) held constant.
  virtual void advance(const Window& w, std::span<const double> forces) = 0;
  /// The back end's phase clock in SimClock ticks (after advance: w.t_ticks + w.dt_ticks, which the
  /// runner checks: a back end that rounds its steps differently drifts from the fluid's clock).
  virtual std::int64_t time_ticks() const = 0;
  virtual Energies energies() const = 0;

  /// After the handshake, before the first window (history files, first field frame).
  virtual void start() {}
  /// At the case's output times, the end of the relaxation and the end of the run (history rows, fields).
  virtual void output(const Window& w) { (void)w; }
  /// Rank 0, after the last window: the back end's summary (program, case, status, metrics, ...). The
  /// runner adds coupled, windows, sub_steps, mean_n_sub and interface_work and writes DIR/summary.json.
  virtual nlohmann::json summary() = 0;
  /// Rank 0, after the job ended (the other programs no longer wait): plots. wall_s, cpu_s: the time the
  /// finalize wait took (a test checks that waiting does not burn a core).
  virtual void after_finalize(double wall_s, double cpu_s) { (void)wall_s, (void)cpu_s; }

  /// Tests only (fault injection): called before each state exchange. Returns true to send a NaN.
  virtual bool before_exchange(coupling::Participant& p) {
    (void)p;
    return false;
  }
};

/// A back-end program: what the runner needs to know of it.
struct BackendProgram {
  std::string name;  ///< the program's name in messages ("wavestrike-fe")
  /// --check: validates the case's structure section without MPI; returns one line for the user.
  /// Throws (common::CaseError: file, key, line) on bad input.
  std::function<std::string(const std::string& case_file)> check;
  /// Loads the case and builds the back end. Throws on bad input or a failed set-up.
  std::function<std::unique_ptr<Backend>(const RunContext&)> make;
};

/// The whole back-end program: parses argv (see the top of this file), runs --check or the coupled job.
/// Returns the exit code (0; 2 bad input; a failed job exits 3 from inside the coupling client).
int run_backend(int argc, char** argv, const BackendProgram& program);

/// The restart sidecar DIR/<name>.json the runner writes beside each restart file: the phase clock
/// (ticks) and phase of the state, so that the launcher can line up the programs' restarts (--resume)
/// whatever the back end's own format.
struct RestartStamp {
  std::int64_t ticks = 0;
  Phase phase = Phase::transient;
  std::int64_t window = 0;  ///< the index of the window the state ends
  static RestartStamp read(const std::string& restart_file);  ///< throws naming the file
  void write(const std::string& restart_file) const;
  static std::string path_of(const std::string& restart_file) { return restart_file + ".json"; }
};

}  // namespace wavestrike::structure
