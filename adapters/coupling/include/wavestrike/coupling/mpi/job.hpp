#pragma once
// MPI plumbing shared by the coupling client and the coupler program: starting MPI, splitting
// MPI_COMM_WORLD by application, the intercommunicators, and stopping the whole job.
// Only the coupling client and the program mains include this header (CONVENTIONS.md): physics code
// never sees MPI_COMM_WORLD or an intercommunicator.

#include <mpi.h>

#include <string>

#include "wavestrike/coupling/window.hpp"

namespace wavestrike::coupling::mpi {

/// This program's communicators in a coupled MPMD job.
struct JobComms {
  Role role = Role::coupler;
  MPI_Comm app = MPI_COMM_NULL;         ///< this program's own ranks (split of MPI_COMM_WORLD by role)
  MPI_Comm to_coupler = MPI_COMM_NULL;  ///< participants: intercommunicator to the coupler
  MPI_Comm to_sph = MPI_COMM_NULL;      ///< coupler: intercommunicator to the SPH group
  MPI_Comm to_fe = MPI_COMM_NULL;       ///< coupler: intercommunicator to the FE group
  int app_rank = 0, app_size = 1;
  int world_rank = 0, world_size = 1;
  int sph_size = 0, fe_size = 0;        ///< group sizes found in the job
  bool owns_mpi = false;                ///< MPI_Init was called here, so finalize() calls MPI_Finalize
};

/// Starts MPI if it is not running (MPI_THREAD_FUNNELED: SPH uses OpenMP threads between calls),
/// splits MPI_COMM_WORLD by role and builds the intercommunicators (coupler <-> sph, coupler <-> fe).
/// Collective over MPI_COMM_WORLD. A job without exactly one coupler rank, or without SPH or FE
/// ranks, is reported on stderr and the job is aborted (every rank sees the same layout).
JobComms connect(Role role, int* argc, char*** argv);

/// Meets every other program of the job in a sleeping barrier, frees the communicators and, if
/// connect() started MPI, finalises it. Every program of the job must call it once at its end.
void disconnect(JobComms& comms);

/// Prints "wavestrike-coupling: ROLE rank R, window W: REASON" on stderr, tells the other side of
/// the coupling (a participant tells the coupler; the coupler tells both participants) and stops
/// every process of the job with MPI_Abort(MPI_COMM_WORLD, exit_code). Never returns.
[[noreturn]] void abort_job(const JobComms& comms, long long window, const std::string& reason,
                            int exit_code = 3 /* common::kExitRunFailed */);

/// Like abort_job() but without telling anyone (used when the reason came from the other side).
/// With print_reason false only the exit happens (the other ranks of a group whose rank 0 prints).
[[noreturn]] void abort_silently(const JobComms& comms, long long window, const std::string& reason,
                                 int exit_code = 3 /* common::kExitRunFailed */, bool print_reason = true);

}  // namespace wavestrike::coupling::mpi
