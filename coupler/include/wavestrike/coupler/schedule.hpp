#pragma once
// The coupling schedule: which window comes next. Pure integer arithmetic on SimClock ticks, no MPI,
// so it is unit-tested on its own.
//
// A window starts at t (phase clock) and lasts dt = min(dt_sph, next output time - t, phase end - t,
// cap), where cap = n_sub_max * dt_fe keeps the FE sub-cycling within the case's limit (max_n_sub, or
// the fixed n_sub). The FE takes n_sub = ceil(dt / dt_fe) sub-steps (or the fixed n_sub), so each
// sub-step is <= dt_fe. Restart files: at the end of the relaxation (relaxed.h5), and in the
// transient on the first output window that ends at or after each multiple of the restart interval.
// Times are counted, never accumulated: t_next = t + dt in ticks, and the last
// window of a phase ends exactly on the phase end.

#include <cstdint>

#include "wavestrike/coupler/coupling_case.hpp"
#include "wavestrike/coupling/window.hpp"

namespace wavestrike::coupler {

/// ceil(a / b) for a >= 0, b > 0.
std::int64_t ceil_div(std::int64_t a, std::int64_t b);

/// The first multiple of `interval` strictly after t, or phase_end if that comes first.
std::int64_t next_output_ticks(std::int64_t t, std::int64_t interval, std::int64_t phase_end);

/// Length and sub-cycling of the window starting at t; dt_sph and dt_fe in ticks (>= 1).
struct WindowPlan {
  std::int64_t dt_ticks = 0;
  int n_sub = 1;
  bool write_output = false;
  bool ends_phase = false;
};
WindowPlan plan_window(std::int64_t t, std::int64_t phase_end, std::int64_t output_interval,
                       std::int64_t dt_sph, std::int64_t dt_fe, const NSubPolicy& policy);

class Schedule {
 public:
  explicit Schedule(const CouplingCase& c);

  coupling::Phase phase() const { return phase_; }
  std::int64_t t_ticks() const { return t_; }
  std::int64_t window_index() const { return index_; }
  std::int64_t phase_end_ticks() const;
  bool done() const { return done_; }
  /// Simulated ticks over all phases so far, and in all (for progress).
  std::int64_t elapsed_ticks() const;
  std::int64_t total_ticks() const { return relaxation_ + end_; }

  /// The next window for the proposed steps (seconds; converted to ticks by floor, so never longer).
  coupling::Window next(double dt_sph, double dt_fe) const;
  /// Moves past `w` (which must be next()'s window).
  void advance(const coupling::Window& w);

 private:
  std::int64_t relaxation_, end_, output_, restart_;
  NSubPolicy policy_;
  bool constraints_;
  coupling::Phase phase_;
  std::int64_t t_ = 0, index_ = 0;  // t_ after phase_ in the constructor's initialiser list
  std::int64_t next_restart_ = 0;   ///< transient: the next window to end at or after this writes restart.h5
  bool done_ = false;
};

}  // namespace wavestrike::coupler
