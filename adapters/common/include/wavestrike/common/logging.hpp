#pragma once
// Logging (spdlog) and the progress line of long runs.

#include <chrono>
#include <string>

namespace wavestrike::common {

/// Sets up the default spdlog logger: "[program] level: message" on stderr; level from verbosity.
void setup_logging(const std::string& program, bool verbose = false);

/// A progress line: sim time, step, rate and ETA. On a terminal it redraws one line; otherwise it prints
/// a full line at most every `interval_s` wall seconds, so CI logs stay short.
class ProgressLine {
 public:
  explicit ProgressLine(double t_end, double interval_s = 5.0);
  /// Call as often as you like; prints only when due.
  void update(double t, long long step, const std::string& extra = "");
  void finish(double t, long long step);

 private:
  double t_end_, interval_s_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

/// Wall-clock seconds since an arbitrary epoch (monotonic).
double wall_seconds();

}  // namespace wavestrike::common
