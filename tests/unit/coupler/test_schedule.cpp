#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/coupler/schedule.hpp"

using namespace wavestrike::coupler;
using wavestrike::common::SimClock;
using wavestrike::coupling::Phase;
using wavestrike::coupling::Window;

namespace {
CouplingCase make_case(double t_end, double output, double relax = 0.0) {
  CouplingCase c;
  c.backend = "fake";
  c.end_ticks = SimClock::to_ticks_nearest(t_end);
  c.output_interval_ticks = SimClock::to_ticks_nearest(output);
  c.relaxation_ticks = relax > 0 ? SimClock::to_ticks_nearest(relax) : 0;
  return c;
}
}  // namespace

TEST(Schedule, CeilDiv) {
  EXPECT_EQ(ceil_div(0, 5), 0);
  EXPECT_EQ(ceil_div(1, 5), 1);
  EXPECT_EQ(ceil_div(5, 5), 1);
  EXPECT_EQ(ceil_div(6, 5), 2);
  EXPECT_EQ(ceil_div(100000000, 15000000), 7);  // 1e-4 s over 1.5e-5 s
}

TEST(Schedule, NSubIsCeilOfDtOverDtFe) {
  const NSubPolicy automatic;
  // dt = 1e-4 s, dt_fe = 1.5e-5 s: 6.67 -> 7 sub-steps, each <= dt_fe.
  const WindowPlan p = plan_window(0, 1'000'000'000'000, 1'000'000'000'000, 100'000'000, 15'000'000, automatic);
  EXPECT_EQ(p.dt_ticks, 100'000'000);
  EXPECT_EQ(p.n_sub, 7);
  // dt an exact multiple of dt_fe: no extra sub-step.
  EXPECT_EQ(plan_window(0, 1'000'000'000'000, 1'000'000'000'000, 100'000'000, 25'000'000, automatic).n_sub, 4);
  // dt_fe > dt: one sub-step.
  EXPECT_EQ(plan_window(0, 1'000'000'000'000, 1'000'000'000'000, 100'000'000, 300'000'000, automatic).n_sub, 1);
}

TEST(Schedule, WindowEndsOnOutputTimesAndPhaseEnd) {
  const NSubPolicy automatic;
  // t = 0.95 ms, output every 1 ms, dt_sph = 0.2 ms: the window stops at 1 ms.
  WindowPlan p = plan_window(950'000'000, 10'000'000'000, 1'000'000'000, 200'000'000, 1'000'000, automatic);
  EXPECT_EQ(p.dt_ticks, 50'000'000);
  EXPECT_TRUE(p.write_output);
  EXPECT_FALSE(p.ends_phase);
  EXPECT_EQ(p.n_sub, 50);
  // Near the end: stops exactly on it, and that is an output time too.
  p = plan_window(9'990'000'000, 10'000'000'000, 3'000'000'000, 200'000'000, 1'000'000, automatic);
  EXPECT_EQ(p.dt_ticks, 10'000'000);
  EXPECT_TRUE(p.ends_phase);
  EXPECT_TRUE(p.write_output);
}

TEST(Schedule, MaxNSubCapsTheWindow) {
  NSubPolicy capped;
  capped.max_n_sub = 10;
  // dt_sph 1 ms, dt_fe 10 us: 100 sub-steps wanted, capped at 10 -> window of 100 us.
  const WindowPlan p = plan_window(0, 1'000'000'000'000, 1'000'000'000'000, 1'000'000'000, 10'000'000, capped);
  EXPECT_EQ(p.n_sub, 10);
  EXPECT_EQ(p.dt_ticks, 100'000'000);
}

TEST(Schedule, FixedNSubKeepsTheCountAndBoundsTheSubStep) {
  NSubPolicy fixed;
  fixed.fixed = true;
  fixed.n_sub = 4;
  // dt_sph 100 us, dt_fe 10 us: 4 sub-steps can only cover 40 us.
  WindowPlan p = plan_window(0, 1'000'000'000'000, 1'000'000'000'000, 100'000'000, 10'000'000, fixed);
  EXPECT_EQ(p.n_sub, 4);
  EXPECT_EQ(p.dt_ticks, 40'000'000);
  // dt_fe large: the window is dt_sph, still 4 (smaller) sub-steps.
  p = plan_window(0, 1'000'000'000'000, 1'000'000'000'000, 100'000'000, 1'000'000'000, fixed);
  EXPECT_EQ(p.n_sub, 4);
  EXPECT_EQ(p.dt_ticks, 100'000'000);
}

TEST(Schedule, RejectsStepsBelowATick) {
  EXPECT_THROW(plan_window(0, 100, 100, 0, 1, NSubPolicy{}), std::invalid_argument);
  EXPECT_THROW(plan_window(0, 100, 100, 1, 0, NSubPolicy{}), std::invalid_argument);
  EXPECT_THROW(plan_window(100, 100, 100, 1, 1, NSubPolicy{}), std::invalid_argument);
}

TEST(Schedule, RandomStepsReachTheEndExactlyAndHitEveryOutput) {
  const CouplingCase c = make_case(0.05, 0.001);
  Schedule s(c);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> dt_sph(3e-5, 2.7e-4), dt_fe(1e-6, 4e-5);
  std::int64_t outputs = 0, windows = 0, sum = 0;
  while (!s.done()) {
    const double a = dt_sph(rng), b = dt_fe(rng);
    const Window w = s.next(a, b);
    EXPECT_EQ(w.index, windows);
    EXPECT_EQ(w.t_ticks, sum);
    EXPECT_LE(w.dt_ticks, SimClock::to_ticks_floor(a));
    EXPECT_EQ(w.n_sub, ceil_div(w.dt_ticks, SimClock::to_ticks_floor(b)));
    if (w.write_output) {
      ++outputs;
      EXPECT_EQ((w.t_ticks + w.dt_ticks) % c.output_interval_ticks, 0);
    }
    sum += w.dt_ticks;
    s.advance(w);
    ++windows;
  }
  EXPECT_EQ(sum, c.end_ticks);
  EXPECT_EQ(s.t_ticks(), c.end_ticks);
  EXPECT_EQ(SimClock::seconds(s.t_ticks()), 0.05);
  EXPECT_EQ(outputs, 50);
}

TEST(Schedule, RelaxationThenTransientRestartsThePhaseClock) {
  CouplingCase c = make_case(0.002, 0.001, 0.0015);
  c.relaxation_constraints = "no_rotation";
  Schedule s(c);
  EXPECT_EQ(s.phase(), Phase::relaxation);
  EXPECT_EQ(s.total_ticks(), SimClock::to_ticks_nearest(0.0035));
  int restarts = 0, relaxation_windows = 0, ends_run = 0;
  std::int64_t last_index = -1;
  while (!s.done()) {
    const Window w = s.next(4e-4, 1e-4);
    EXPECT_EQ(w.index, last_index + 1);
    last_index = w.index;
    EXPECT_EQ(w.constraints_active, w.phase == Phase::relaxation);
    restarts += w.write_restart;
    ends_run += w.ends_run;
    if (w.phase == Phase::relaxation) {
      ++relaxation_windows;
      if (w.ends_phase) {
        EXPECT_TRUE(w.write_restart);
        EXPECT_EQ(w.t_ticks + w.dt_ticks, c.relaxation_ticks);
      }
    }
    s.advance(w);
    if (w.ends_phase && !w.ends_run) {
      EXPECT_EQ(s.phase(), Phase::transient);
      EXPECT_EQ(s.t_ticks(), 0);
    }
  }
  // Relaxation: 0.4, 0.4, 0.2 (output at 1 ms), 0.4, 0.1 (end at 1.5 ms) -> 5 windows.
  EXPECT_EQ(relaxation_windows, 5);
  EXPECT_EQ(restarts, 1);
  EXPECT_EQ(ends_run, 1);
  EXPECT_EQ(s.t_ticks(), c.end_ticks);
  EXPECT_EQ(s.elapsed_ticks(), s.total_ticks());
}

TEST(Schedule, PeriodicRestartsOnTheFirstOutputAtOrAfterEachMultiple) {
  CouplingCase c = make_case(0.01, 0.0015);
  c.restart_interval_ticks = SimClock::to_ticks_nearest(0.0025);
  Schedule s(c);
  std::vector<double> restart_times;
  while (!s.done()) {
    const Window w = s.next(4e-4, 1e-4);
    if (w.write_restart) {
      EXPECT_TRUE(w.write_output);
      EXPECT_FALSE(w.ends_run);
      restart_times.push_back(SimClock::seconds(w.t_ticks + w.dt_ticks));
    }
    s.advance(w);
  }
  // Outputs at 1.5, 3, 4.5, 6, 7.5, 9 ms; multiples of 2.5 ms at 2.5, 5, 7.5 (10 is the end).
  ASSERT_EQ(restart_times.size(), 3u);
  EXPECT_DOUBLE_EQ(restart_times[0], 0.003);
  EXPECT_DOUBLE_EQ(restart_times[1], 0.006);
  EXPECT_DOUBLE_EQ(restart_times[2], 0.0075);
}

TEST(Schedule, AResumedTransientStartsAtItsRestartTime) {
  CouplingCase c = make_case(0.004, 0.001);
  c.start_ticks = SimClock::to_ticks_nearest(0.002);
  Schedule s(c);
  EXPECT_EQ(s.phase(), Phase::transient);
  EXPECT_EQ(s.t_ticks(), c.start_ticks);
  const Window w = s.next(4e-4, 1e-4);
  EXPECT_EQ(w.t_ticks, c.start_ticks);
  while (!s.done()) s.advance(s.next(4e-4, 1e-4));
  EXPECT_EQ(s.t_ticks(), c.end_ticks);
  c.start_ticks = c.end_ticks;
  EXPECT_THROW(Schedule{c}, std::invalid_argument);
}
