#pragma once
// wavestrike-sph decomposed over the ranks of its own MPI job (issue 15; sph/include/wavestrike/sph/
// decomposition.hpp): a fluid-only case started as `mpirun -np N wavestrike-sph CASE --out DIR` (or
// `wavestrike run CASE --sph-ranks N`). Only this file, coupled_run.cpp and main.cpp of the SPH program
// see MPI; the SPH library talks to the other ranks through RankLink.
#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/run.hpp"

namespace wavestrike::sph {
/// Runs the case over the job's ranks and returns the exit code (0 ok, 2 bad input or a feature that is
/// not decomposed yet, 3 run failed: then the job is aborted).
int run_distributed(const SphCase& c, const RunOptions& options, int& argc, char**& argv);
}  // namespace wavestrike::sph
