#include "wavestrike/coupler/schedule.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "wavestrike/common/sim_clock.hpp"

namespace wavestrike::coupler {

using common::SimClock;
using coupling::Phase;
using coupling::Window;

std::int64_t ceil_div(std::int64_t a, std::int64_t b) { return a / b + (a % b != 0 ? 1 : 0); }

std::int64_t next_output_ticks(std::int64_t t, std::int64_t interval, std::int64_t phase_end) {
  const std::int64_t next = (t / interval + 1) * interval;
  return std::min(next, phase_end);
}

WindowPlan plan_window(std::int64_t t, std::int64_t phase_end, std::int64_t output_interval, std::int64_t dt_sph,
                       std::int64_t dt_fe, const NSubPolicy& policy) {
  if (dt_sph < 1 || dt_fe < 1) throw std::invalid_argument("plan_window: dt_sph and dt_fe must be >= 1 tick");
  if (t >= phase_end) throw std::invalid_argument("plan_window: the phase has ended");
  const std::int64_t next_output = next_output_ticks(t, output_interval, phase_end);
  const std::int64_t n_max = policy.fixed ? policy.n_sub : policy.max_n_sub;
  // dt_fe * n_max cannot overflow for n_max <= 1e9 and dt_fe <= 9e18/1e9 ticks (9e6 s).
  const std::int64_t cap = dt_fe > INT64_MAX / n_max ? INT64_MAX : dt_fe * n_max;
  WindowPlan p;
  p.dt_ticks = std::min({dt_sph, next_output - t, cap});
  p.n_sub = policy.fixed ? policy.n_sub : static_cast<int>(ceil_div(p.dt_ticks, dt_fe));
  p.write_output = t + p.dt_ticks == next_output;
  p.ends_phase = t + p.dt_ticks == phase_end;
  return p;
}

Schedule::Schedule(const CouplingCase& c)
    : relaxation_(c.relaxation_ticks),
      end_(c.end_ticks),
      output_(c.output_interval_ticks),
      policy_(c.n_sub),
      constraints_(c.relaxation_constraints != "none"),
      restart_(c.restart_interval_ticks),
      phase_(c.relaxation_ticks > 0 ? Phase::relaxation : Phase::transient),
      t_(c.relaxation_ticks > 0 ? 0 : c.start_ticks) {
  if (t_ < 0 || t_ >= end_) throw std::invalid_argument("Schedule: the transient's start is not before its end");
  next_restart_ = restart_ > 0 ? (t_ / restart_ + 1) * restart_ : INT64_MAX;
}

std::int64_t Schedule::phase_end_ticks() const { return phase_ == Phase::relaxation ? relaxation_ : end_; }

std::int64_t Schedule::elapsed_ticks() const {
  if (done_) return total_ticks();
  return phase_ == Phase::relaxation ? t_ : relaxation_ + t_;
}

Window Schedule::next(double dt_sph, double dt_fe) const {
  if (done_) throw std::logic_error("Schedule::next after the end of the run");
  const std::int64_t dt_sph_ticks = SimClock::to_ticks_floor(dt_sph);
  const std::int64_t dt_fe_ticks = SimClock::to_ticks_floor(dt_fe);
  if (dt_sph_ticks < 1 || dt_fe_ticks < 1)
    throw std::invalid_argument(fmt::format("dt_sph = {:g} s, dt_fe = {:g} s: a step below the clock tick", dt_sph, dt_fe));
  const WindowPlan p = plan_window(t_, phase_end_ticks(), output_, dt_sph_ticks, dt_fe_ticks, policy_);
  Window w;
  w.index = index_;
  w.phase = phase_;
  w.t_ticks = t_;
  w.dt_ticks = p.dt_ticks;
  w.n_sub = p.n_sub;
  w.constraints_active = phase_ == Phase::relaxation && constraints_;
  w.write_output = p.write_output;
  w.ends_phase = p.ends_phase;
  // The relaxed state at the relaxation's end; in the transient, the output window at or after each
  // multiple of the restart interval (not the last one: the participants write their final state anyway).
  w.write_restart = phase_ == Phase::relaxation ? p.ends_phase
                                                : p.write_output && !p.ends_phase && t_ + p.dt_ticks >= next_restart_;
  w.ends_run = p.ends_phase && phase_ == Phase::transient;
  return w;
}

void Schedule::advance(const Window& w) {
  if (w.index != index_ || w.t_ticks != t_ || w.phase != phase_)
    throw std::logic_error("Schedule::advance with a window that is not the next one");
  ++index_;
  if (w.write_restart && w.phase == Phase::transient && restart_ > 0) next_restart_ = ((w.t_ticks + w.dt_ticks) / restart_ + 1) * restart_;
  if (w.ends_run) {
    t_ += w.dt_ticks;
    done_ = true;
  } else if (w.ends_phase) {
    phase_ = Phase::transient;
    t_ = 0;
    next_restart_ = restart_ > 0 ? restart_ : INT64_MAX;
  } else {
    t_ += w.dt_ticks;
  }
}

}  // namespace wavestrike::coupler
