#pragma once
// One SPH simulation (DESIGN.md "Files a run writes", CONVENTIONS.md "Drivers and seams", issue 10):
// the solver, its probes and case analyses (surge front, hydrostatic profile), and the files of a run
// (history.csv, particles.h5/.xdmf, restart.h5/relaxed.h5/failed_state.h5, summary.json). Both the
// stand-alone loop (run.cpp: relaxation, landing on output and probe times) and the coupled loop
// (coupled_run.cpp: the coupler's windows) drive one, so the two runs of one case write the same
// shared history columns and summary keys; a loop adds only what is its own (sph/README.md lists both).
//
// Ownership: the Simulation owns the Solver (moved in) and the writers. Preconditions: the output
// folder exists when it is constructed. Nothing here touches MPI.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wavestrike/common/field_output.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/probes.hpp"
#include "wavestrike/sph/solver.hpp"

namespace wavestrike::sph {

template <int D>
class Simulation {
 public:
  using Column = common::HistoryWriter::Column;

  /// Takes the solver; `restart_from` is the restart file it was read from (summary.json only). Starts
  /// the wall clock of summary.json's wall_s and creates the (empty) field series DIR/particles.*.
  Simulation(const SphCase& c, Solver<D>&& solver, std::string out_dir, std::optional<std::string> restart_from);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  Solver<D>& solver() { return solver_; }
  const Solver<D>& solver() const { return solver_; }
  const SphCase& case_config() const { return c_; }
  const std::string& out_dir() const { return dir_; }

  /// The shared history columns: t, kinetic_energy, max_velocity, dt (the stable step at the row's
  /// state), front_x (surge_front cases), surface_level (hydrostatic cases), then one per probe.
  std::vector<Column> history_columns() const;
  /// Creates DIR/history.csv with history_columns() followed by the loop's own `extra` columns.
  void open_history(const std::vector<Column>& extra = {});

  /// The transient begins (after the relaxation, whose end resets the clock to 0): binds the probes
  /// (DIR/probes.csv), takes their first samples, and fixes the reference state of the case analyses
  /// (the initial free-surface level, the particles excluded from the hydrostatic profile).
  void begin_transient();
  bool in_transient() const { return probes_.has_value(); }
  ProbeSet<D>* probes() { return probes_ ? &*probes_ : nullptr; }

  /// One solver step of dt_ticks, then (in the transient) the probes that are due, and the counters.
  /// A SphFailure of the solver propagates.
  void step(std::int64_t dt_ticks);
  long long steps() const { return steps_; }
  /// Counts steps that another solver ran (a decomposed run: its ranks step, this solver mirrors them
  /// at the output times through Solver::adopt_state).
  void count_steps(long long steps, double particle_steps) {
    steps_ += steps;
    particle_steps_ += particle_steps;
  }

  /// The shared values of a history row at the solver's current state (probe columns NaN before the
  /// transient). In the transient it also records the row in the case analyses' series (front, surface
  /// level, time-averaged pressure): call it once per output time.
  std::vector<double> history_values();
  /// Writes one history row: `shared` (from history_values()) then the loop's `extra` values.
  void write_history_row(const std::vector<double>& shared, const std::vector<double>& extra = {});
  /// history_values() written at once with `extra`.
  void record_history(const std::vector<double>& extra = {}) { write_history_row(history_values(), extra); }

  /// Appends the current state to the field series DIR/particles.h5/.xdmf.
  void write_fields();
  /// kind "relaxed": DIR/relaxed.h5 and DIR/restart.h5; "transient": DIR/restart.h5; "failed":
  /// DIR/failed_state.h5. The file's phase attribute is the kind.
  void write_restart(const std::string& kind) const;

  /// The shared part of summary.json: case, case_file, program, dimension, threads, particles,
  /// fluid_particles, wall_particles, numerics, restart_from, status, wall_s, steps, t_end,
  /// particle_steps_per_s, mean_neighbours, bytes_per_particle, metrics, metrics_pass, plots (and, by
  /// case, reference_data and hydrostatic). The metrics (probes and case analyses) are computed for
  /// status "ok" only; metrics() then holds them.
  nlohmann::json summary(const std::string& status);
  const std::vector<common::Metric>& metrics() const { return metrics_; }
  /// Writes DIR/summary.json atomically.
  void write_summary(const nlohmann::json& summary) const;

 private:
  void analysis_metrics(nlohmann::json& summary, nlohmann::json& plots);

  SphCase c_;
  Solver<D> solver_;
  std::string dir_;
  std::optional<std::string> restart_from_;
  double wall_start_ = 0;
  long long steps_ = 0;
  double particle_steps_ = 0;
  std::optional<ProbeSet<D>> probes_;
  std::optional<common::HistoryWriter> history_;
  common::FieldSeriesWriter fields_;
  std::vector<common::Metric> metrics_;

  // Case analyses, sampled at the transient's history rows.
  std::vector<double> hist_t_, hist_front_, hist_surface_;
  double surface0_ = 0;                 ///< free-surface level at the transient's start
  std::vector<double> p_sum_;           ///< hydrostatic: summed pressure of each fluid particle (by id)
  std::vector<char> excluded_;          ///< hydrostatic: particles left out of the profile (by id)
  int p_samples_ = 0;
};

extern template class Simulation<2>;
extern template class Simulation<3>;

}  // namespace wavestrike::sph
