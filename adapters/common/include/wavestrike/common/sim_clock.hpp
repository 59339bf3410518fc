#pragma once
// Simulation time as integers (CONVENTIONS.md, "Time is integers"): time is a 64-bit count of ticks of
// 1e-12 s, and every step length is a whole number of ticks. t = ticks * tick is computed, never
// accumulated in floating point, so two programs that agree on ticks agree on t bit for bit, and a
// restarted run continues on exactly the same times.

#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace wavestrike::common {

class SimClock {
 public:
  static constexpr double kTick = 1e-12;  ///< seconds per tick

  static std::int64_t to_ticks_floor(double seconds) {
    if (!(seconds >= 0.0) || seconds > 9.0e6) throw std::range_error("SimClock: time out of range");
    return static_cast<std::int64_t>(std::floor(seconds / kTick));
  }
  static std::int64_t to_ticks_nearest(double seconds) {
    if (!(seconds >= 0.0) || seconds > 9.0e6) throw std::range_error("SimClock: time out of range");
    return static_cast<std::int64_t>(std::llround(seconds / kTick));
  }
  /// ticks / 1e12, correctly rounded: a time that is a whole number of ticks, such as a case's end
  /// time 0.05 s, comes back as exactly the double the case file's decimal reads as (ticks * 1e-12
  /// would be off by one ulp for many such times, and `t == t_end` would fail).
  static double seconds(std::int64_t ticks) { return static_cast<double>(ticks) / kTicksPerSecond; }
  static constexpr double kTicksPerSecond = 1e12;

  std::int64_t ticks() const { return ticks_; }
  std::int64_t step() const { return step_; }
  double time() const { return seconds(ticks_); }
  void advance(std::int64_t dt_ticks) {
    ticks_ += dt_ticks;
    ++step_;
  }
  void set(std::int64_t ticks, std::int64_t step) {
    ticks_ = ticks;
    step_ = step;
  }

 private:
  std::int64_t ticks_ = 0;
  std::int64_t step_ = 0;
};

}  // namespace wavestrike::common
