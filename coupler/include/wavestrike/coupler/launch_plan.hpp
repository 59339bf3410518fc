#pragma once
// What `wavestrike run` starts: the command line of the job (one mpirun MPMD line for a coupled case,
// wavestrike-sph alone for a fluid-only one), the threads per SPH rank, and the rank -> role layout
// for messages. A pure function of the case and the options, so it is unit-tested.

#include <cstdint>
#include <string>
#include <vector>

#include "wavestrike/coupler/coupling_case.hpp"

namespace wavestrike::coupler {

struct LaunchOptions {
  std::string case_file;
  std::string out_dir;
  std::string bin_dir;                      ///< where the programs are (the launcher's own folder)
  int sph_ranks = 1;
  int cores = 1;                            ///< cores for the whole job
  /// MPI slots on this machine (what mpirun allocates without a hostfile: one per physical core in the
  /// process's CPU set, machine_slots()); 0: the same as `cores`. `--oversubscribe` is decided from it.
  int slots = 0;
  double timeout_s = 86400.0;               ///< mpirun --timeout; 0: none
  std::string sph_program = "wavestrike-sph";  ///< a name in bin_dir, or a path
  std::string mpiexec = "mpirun";
  bool as_root = false;                     ///< adds --allow-run-as-root
  /// An earlier job's output folder: the transient starts from its relaxed.h5 files (sph/, fe/), the
  /// coupler skips the relaxation. Empty: the case's own relaxation, if any.
  std::string restart_dir;
  /// An earlier job's output folder whose transient is resumed from its periodic sph/restart.h5 and
  /// fe/restart.h5, written at `resume_ticks` (read from them by the launcher: resume_point()).
  std::string resume_dir;
  std::int64_t resume_ticks = 0;
};

/// The time [ticks] of DIR/sph/restart.h5 and DIR/fe/restart.h5, which must be transient states of the
/// same window; throws std::invalid_argument naming the files and what is wrong.
std::int64_t resume_point(const std::string& dir);

struct LaunchPlan {
  std::vector<std::string> argv;  ///< the command, argv[0] first
  bool coupled = false;
  bool restarted = false;         ///< from an earlier job's relaxed state (LaunchOptions::restart_dir)
  int sph_threads = 1;            ///< OMP_NUM_THREADS of each SPH rank
  /// Coupled: the SPH may run with fewer threads than sph_threads, down to this many, when the FE back
  /// end's sub-steps compete for a core (it measures both settings over its first windows; --threads-min).
  int sph_threads_min = 1;
  bool oversubscribe = false;
  /// Every process of a coupled job has a core of its own (SPH threads + coupler + FE within the slots):
  /// the waits then spin (WAVESTRIKE_COUPLING_SPIN_US) instead of sleeping, which takes the wake-up
  /// latency out of each window's hops at the cost of cores nobody else needs.
  bool spin_waits = false;
  std::vector<std::string> programs;  ///< every program the command runs (to check they exist)
  /// Programs that validate the case with `--check` before the job starts (bad input: exit 2, nothing run)
  std::vector<std::string> preflight;
  std::string sph_out, fe_out, coupler_out;
  std::vector<std::string> warnings;  ///< said to the user before the job starts

  /// Role of MPI_COMM_WORLD rank r: "coupler", "sph" or "fe".
  std::string role_of_rank(int r) const;
  int sph_ranks = 1;
  /// The command as one shell-quoted line (for logs and --dry-run).
  std::string command_line() const;
};

/// Throws std::invalid_argument for options that cannot run (naming the option and why).
LaunchPlan plan_launch(const CouplingCase& c, const LaunchOptions& o);

/// The slots mpirun allocates on this machine: physical cores (distinct physical id / core id pairs of
/// /proc/cpuinfo) among the CPUs this process may run on; the logical CPU count where that is unknown.
int machine_slots();

/// mpirun names failed processes by world rank only ("process rank 3 ... exited on signal 9"): the
/// line with the role added ("... [rank 3 = fe]"), or the line unchanged when it names no rank.
std::string annotate_ranks(const std::string& line, const LaunchPlan& plan);

}  // namespace wavestrike::coupler
