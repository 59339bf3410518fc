#pragma once
// The coupler program's run: handshake with both participants, the window loop of DESIGN.md "One
// coupling step", the end of the run, and the coupler's outputs in its --out folder:
//   history.csv   one row per window: time, dt, n_sub, dt_sph, dt_fe, total contact force, work of
//                 the contact forces on the structure and on the fluid (per window and cumulative)
//   summary.json  windows, n_sub statistics, wall time computing and waiting per side, energies
//   progress.json sim time, window, n_sub, wall time; rewritten about twice a second (the launcher
//                 reads it for its progress line)
// Any failure stops the whole job (mpi::abort_job) with a message naming role, rank, window, reason.

#include <string>

#include "wavestrike/coupler/coupling_case.hpp"
#include "wavestrike/coupling/mpi/job.hpp"

namespace wavestrike::coupler {

/// Runs the coupled job; returns on success only (the participants have said Bye and the outputs are
/// written). The case has been validated; out_dir exists.
void run_coupler(const CouplingCase& c, coupling::mpi::JobComms& comms, const std::string& out_dir);

}  // namespace wavestrike::coupler
