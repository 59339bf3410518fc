// SimClock: integer ticks of 1e-12 s; reference values computed by hand.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "wavestrike/common/sim_clock.hpp"

namespace {
using wavestrike::common::SimClock;

TEST(SimClock, ToTicksAndSeconds) {
  EXPECT_EQ(SimClock::to_ticks_nearest(0.0), 0);
  EXPECT_EQ(SimClock::to_ticks_nearest(1.0), 1000000000000LL);
  EXPECT_EQ(SimClock::to_ticks_nearest(0.001), 1000000000LL);
  EXPECT_EQ(SimClock::to_ticks_nearest(2.5e-12), 3);  // llround: halves away from zero
  EXPECT_EQ(SimClock::to_ticks_floor(2.9e-12), 2);
  // floor never rounds up: ticks * tick <= seconds (to the rounding of the division).
  for (double s : {4.3e-5, 1.234567e-3, 0.1, 3.3}) {
    const auto t = SimClock::to_ticks_floor(s);
    EXPECT_LE(static_cast<double>(t), s / SimClock::kTick);
    EXPECT_GT(static_cast<double>(t + 1), s / SimClock::kTick);
  }
  EXPECT_EQ(SimClock::seconds(1000000000000LL), 1.0);
  EXPECT_EQ(SimClock::seconds(0), 0.0);
  EXPECT_DOUBLE_EQ(SimClock::seconds(140400000000LL), 0.1404);
  // Round trip of whole-millisecond times.
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(SimClock::to_ticks_nearest(SimClock::seconds(k * 1000000000LL)), k * 1000000000LL);
}

TEST(SimClock, RejectsOutOfRange) {
  EXPECT_THROW(SimClock::to_ticks_floor(-1e-9), std::range_error);
  EXPECT_THROW(SimClock::to_ticks_nearest(-1.0), std::range_error);
  EXPECT_THROW(SimClock::to_ticks_nearest(1e7), std::range_error);
  EXPECT_THROW(SimClock::to_ticks_floor(std::numeric_limits<double>::quiet_NaN()), std::range_error);
}

TEST(SimClock, AdvanceIsExactIntegerArithmetic) {
  SimClock c;
  EXPECT_EQ(c.ticks(), 0);
  EXPECT_EQ(c.step(), 0);
  // 10^6 steps of 1e-7 s: t = 0.1 s exactly in ticks (no floating-point accumulation).
  for (int k = 0; k < 1000000; ++k) c.advance(100000);
  EXPECT_EQ(c.ticks(), 100000000000LL);
  EXPECT_EQ(c.step(), 1000000);
  EXPECT_EQ(c.time(), SimClock::seconds(100000000000LL));
  c.set(42, 7);
  EXPECT_EQ(c.ticks(), 42);
  EXPECT_EQ(c.step(), 7);
}
}  // namespace
