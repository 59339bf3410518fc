#pragma once
// The OpenMP thread count of the coupled SPH, chosen by measurement. In a coupled job the FE back end's
// sub-steps run at the same time as the SPH step (DESIGN.md, "One coupling step"). Whether the SPH should
// take every core or leave one to the FE depends on how heavy those sub-steps are, which only the run
// shows: a rigid body costs microseconds per window, a beam gate at n_sub ~ 100 as much as the SPH step.
// The tuner times whole windows (the job's critical path, waits included) at each candidate count over a
// block of windows, keeps the fastest, and measures again at the start of each phase and every
// `recheck_windows` windows, since the FE's share changes with n_sub. The SPH's results do not depend on
// the thread count (tests/regression/sph/test_determinism.cpp), so this changes speed only.

#include <vector>

namespace wavestrike::sph {

class ThreadTuner {
 public:
  struct Trial {
    int threads;
    int windows;
    double seconds_per_window;
  };

  /// Candidates from max_threads down to min_threads (both >= 1; min > max is clamped to max).
  /// A block lasts at least block_windows windows and block_min_s seconds; the first warmup_windows
  /// windows of a measurement (cold caches, the first cell sort) are not timed.
  ThreadTuner(int max_threads, int min_threads, int warmup_windows = 10, int block_windows = 40,
              double block_min_s = 0.25, long long recheck_windows = 20000);

  /// At the start of every window, with the wall clock [s]; returns the thread count for the window.
  int on_window(double wall_s);
  /// Measure again from the next window (a new phase).
  void remeasure();

  bool tuning() const { return candidate_ >= 0; }
  int threads() const { return current_; }
  const std::vector<Trial>& trials() const { return trials_; }

 private:
  void start_block(double wall_s);

  int max_, min_, warmup_, block_windows_;
  double block_min_s_;
  long long recheck_;
  int current_;
  int candidate_ = -1;  ///< index of the count being timed (max_ - candidate_ threads); -1: settled
  int skip_ = 0;        ///< warm-up windows still to skip
  int block_count_ = 0;
  double block_start_ = 0;
  long long since_settled_ = 0;
  std::vector<double> block_seconds_per_window_;
  std::vector<Trial> trials_;
};

}  // namespace wavestrike::sph
