#pragma once
// The standalone run of wavestrike-sph: optional dynamic relaxation, the transient, the files of
// DESIGN.md ("Files a run writes") and the case metrics.

#include <optional>
#include <string>

#include "wavestrike/sph/case_config.hpp"

namespace wavestrike::sph {

struct RunOptions {
  std::string out_dir;
  int threads = 0;                     ///< 0: OpenMP default
  /// Coupled runs: the SPH may use fewer threads, down to this many, where that runs the job faster
  /// (ThreadTuner, thread_tuner.hpp); 0: always `threads`.
  int threads_min = 0;
  std::optional<std::string> restart;  ///< start from this restart file
  bool check_only = false;             ///< validate and print what would run
  bool plots = true;                   ///< render PNG plots at the end (needs /usr/bin/python3 + matplotlib)
  long long max_steps = -1;            ///< stop after this many steps (tests, benchmarks); -1: none
};

/// Runs a case; returns the process exit code (0 ok, 2 bad input, 3 run failed).
int run_case(const SphCase& c, const RunOptions& options);

}  // namespace wavestrike::sph
