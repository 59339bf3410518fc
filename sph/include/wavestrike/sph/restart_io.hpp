#pragma once
// Restart files of the SPH solver: the whole state of a step (positions, velocities, densities and the
// rates of that step, the clock in ticks), so that a run started from one continues bitwise identical.

#include <string>

#include "wavestrike/sph/solver.hpp"

namespace wavestrike::sph {

template <int D>
void write_restart(const Solver<D>& solver, const std::string& path, const std::string& phase);

/// Reads a restart file into a solver for case `c`. Throws std::runtime_error naming the file when it
/// does not fit the case (dimension, particle count).
template <int D>
Solver<D> read_restart(const SphCase& c, const std::string& path);

/// The particles of a restart file in the file's order (the global order of the run that wrote it) and
/// its clock, for a decomposed run (each rank keeps its slab of them). Throws as read_restart.
template <int D>
struct RestartState {
  ParticleSet<D> particles;
  std::int64_t ticks = 0, step = 0;
  double initial_dt = 0, dt_prev = 0;
};
template <int D>
RestartState<D> read_restart_state(const SphCase& c, const std::string& path);

/// The dimension stored in a restart file (to pick the template before reading).
int restart_dimension(const std::string& path);

}  // namespace wavestrike::sph
