#pragma once
// The part of a case file the coupler (and the launcher) read: the `coupling:` section, validated
// strictly, plus `name`, `time.end` (and `time.output_interval` as a default) and `structure.backend`. Every other top-level section belongs to a
// participant (sph:, fe:, ...) and is ignored here, so one case file serves every program of a job.

#include <cstdint>
#include <optional>
#include <string>

#include "wavestrike/common/case_file.hpp"

namespace wavestrike::coupler {

/// How the number of FE sub-steps per window is chosen.
struct NSubPolicy {
  bool fixed = false;  ///< true: always `n_sub` sub-steps (the window shrinks to n_sub * dt_fe if needed)
  int n_sub = 1;       ///< the fixed value (fixed only)
  int max_n_sub = 1000;  ///< auto: cap; a window longer than max_n_sub * dt_fe is shortened to it
};

struct CouplingCase {
  std::string file;        ///< the case file as given
  std::string name;        ///< the case's `name:`, else the folder of cases/<name>/case.yaml, else the file stem
  std::string backend;     ///< structure.backend; empty for a fluid-only case (no `structure:` section)
  std::int64_t end_ticks = 0;              ///< time.end of the transient phase
  std::int64_t output_interval_ticks = 0;  ///< windows end on every multiple of this (phase clock)
  NSubPolicy n_sub;
  std::int64_t relaxation_ticks = 0;       ///< 0: no relaxation phase
  std::string relaxation_constraints = "none";
  double window_timeout_s = 60.0;
  /// Transient windows that end at or after each multiple of this (on an output time) have both
  /// participants write restart.h5: a job can be resumed from there (wavestrike run --resume).
  /// coupling.restart_interval, else time.restart_interval, else time.end / 4 (0: none).
  std::int64_t restart_interval_ticks = 0;
  /// The transient starts here (a resumed job; 0 otherwise). Set by the program, not the case.
  std::int64_t start_ticks = 0;

  bool coupled() const { return !backend.empty(); }

  /// Loads and validates FILE; throws common::CaseError naming file, line and key.
  static CouplingCase load(const std::string& file);
  static CouplingCase from_node(const common::CaseNode& root);
};

}  // namespace wavestrike::coupler
