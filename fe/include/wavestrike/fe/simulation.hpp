#pragma once
// One FE simulation (DESIGN.md "Files a run writes", issue 10 "One driver per solver"): the solver, the
// case's probes and their series, and the files of a run (history.csv in the shared HistoryLayout,
// structure/shells/rigid_nodes.h5/.xdmf, restart files, summary.json). Both the stand-alone loop
// (io/program.cpp: relaxation, equal steps up to the output times) and the coupled loop
// (coupled_run.cpp: the coupler's windows) drive one, so the two runs of one case write the same
// history columns (the coupled one adds phase and n_sub), the same field series and the same shared
// summary keys; a loop adds only what is its own (fe/README.md lists both).
//
// Ownership: the Simulation owns the Solver and the writers. Nothing is written before open_history()
// or the first write_*; the output folder must exist by then. Nothing here touches MPI.

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wavestrike/common/field_output.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/fe/case_spec.hpp"
#include "wavestrike/fe/io/history.hpp"
#include "wavestrike/fe/io/probes.hpp"
#include "wavestrike/fe/solver.hpp"

namespace wavestrike::fe {

template <int D>
class Simulation {
 public:
  /// Builds the solver (may throw CaseError: mesh-level references), binds the probes and fixes the
  /// history layout, before any restart or relaxation: rotations in history.csv count from the case's
  /// orientation. `coupled`: the history has the coupling columns phase and n_sub. `relaxed_default`:
  /// the value a probe's "relaxed" takes when no relaxation sampled it (NaN stand-alone, 0 coupled, as
  /// before issue 10). Starts the wall clock of summary.json's wall_s.
  Simulation(const CaseSpec& spec, std::string out_dir, bool coupled, double relaxed_default);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  Solver<D>& solver() { return solver_; }
  const Solver<D>& solver() const { return solver_; }
  const CaseSpec& spec() const { return spec_; }
  const std::string& out_dir() const { return dir_; }

  /// Creates DIR/history.csv with the layout's columns.
  void open_history();

  /// Samples every probe as its value at the end of the relaxation (metrics "relaxed"), no history row.
  void sample_relaxed();
  /// One output: samples the probes and writes a history row (`dt` the step the row reports; `phase`
  /// and `n_sub` for a coupled layout only). In the transient the samples join the probes' series and
  /// the energy balance error joins its maximum; in the relaxation they are the relaxed values.
  void record(double dt, bool transient, double phase = 1.0, double n_sub = 0.0);
  /// A balance error seen elsewhere (the stand-alone relaxation's) that the metric's maximum includes.
  void note_balance_error(double e) { max_balance_error_ = std::max(max_balance_error_, e); }
  double max_balance_error() const { return max_balance_error_; }

  /// Appends the current state to the field series DIR/structure.* (trusses and beams), DIR/shells.*
  /// and DIR/rigid_nodes.* (made at their first frame), if the case writes fields and `field_interval`
  /// has passed since the last frame.
  void write_fields();
  /// The solver's restart state to DIR/`name`.
  void write_restart(const std::string& name) const;

  /// The shared part of summary.json: case, program, dimension, threads, nodes, elements, rigid_bodies,
  /// interface_nodes, status, [reason], wall_s, steps, element_steps, element_steps_per_s, t_end_s,
  /// energies, metrics (the probes' metrics, then energy_balance_error), metrics_pass, plots.
  nlohmann::json summary(const std::string& status, const std::string& reason = "") const;
  /// Writes DIR/summary.json atomically.
  void write_summary(const nlohmann::json& summary) const;

 private:
  CaseSpec spec_;
  Solver<D> solver_;
  std::string dir_;
  std::vector<Probe<D>> probes_;
  HistoryLayout<D> layout_;
  double wall_start_ = 0;
  std::optional<common::HistoryWriter> history_;
  std::vector<double> probe_values_, relaxed_;
  std::vector<Series> series_;
  double max_balance_error_ = 0;
  double next_field_ = -1;
  std::unique_ptr<common::FieldSeriesWriter> lines_, shells_, rigid_;
};

extern template class Simulation<2>;
extern template class Simulation<3>;

}  // namespace wavestrike::fe
