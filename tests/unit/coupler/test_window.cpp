#include <gtest/gtest.h>

#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/coupling/window.hpp"

using wavestrike::common::SimClock;
using wavestrike::coupling::Window;

TEST(Window, SubStepsTileTheWindowExactly) {
  for (std::int64_t dt : {1LL, 7LL, 100000000LL, 99999999977LL}) {
    for (int n : {1, 2, 3, 7, 1000}) {
      Window w;
      w.t_ticks = 123456789;
      w.dt_ticks = dt;
      w.n_sub = n;
      EXPECT_EQ(w.sub_step_end_ticks(0), w.t_ticks);
      EXPECT_EQ(w.sub_step_end_ticks(n), w.t_ticks + dt);
      std::int64_t shortest = INT64_MAX, longest = 0;
      for (int k = 0; k < n; ++k) {
        const std::int64_t len = w.sub_step_end_ticks(k + 1) - w.sub_step_end_ticks(k);
        shortest = std::min(shortest, len);
        longest = std::max(longest, len);
      }
      EXPECT_LE(longest - shortest, 1) << "dt " << dt << " n " << n;
      EXPECT_LE(longest, (dt + n - 1) / n);
    }
  }
}

TEST(Window, LongWindowWithManySubStepsDoesNotOverflow) {
  Window w;
  w.t_ticks = 0;
  w.dt_ticks = 4'000'000'000'000'000'000LL;  // 4e6 s
  w.n_sub = 1'000'000'000;
  EXPECT_EQ(w.sub_step_end_ticks(w.n_sub), w.dt_ticks);
  EXPECT_EQ(w.sub_step_end_ticks(w.n_sub / 2), w.dt_ticks / 2);
}

TEST(Window, TimesComeFromTicks) {
  Window w;
  w.t_ticks = SimClock::to_ticks_nearest(0.3);
  w.dt_ticks = SimClock::to_ticks_nearest(0.1);
  EXPECT_DOUBLE_EQ(w.t_start(), 0.3);
  EXPECT_EQ(w.t_end(), SimClock::seconds(w.t_ticks + w.dt_ticks));
  EXPECT_DOUBLE_EQ(w.dt(), 0.1);
}

// n_sub past the FE's stability: a window whose sub-steps would exceed dt_fe is named, with dt, n_sub
// and dt_fe, so that the FE program stops instead of integrating past its stable step.
TEST(Window, SubStepLongerThanTheFeStableStepIsNamed) {
  Window w;
  w.index = 12;
  w.t_ticks = 0;
  w.dt_ticks = 100'000'000;  // 1e-4 s
  w.n_sub = 4;               // sub-steps of 2.5e-5 s
  EXPECT_EQ(w.sub_step_violation(2.5000001e-5), "");
  EXPECT_EQ(w.sub_step_violation(3e-5), "");
  const std::string m = w.sub_step_violation(2e-5);
  EXPECT_NE(m.find("window 12"), std::string::npos) << m;
  EXPECT_NE(m.find("dt/n_sub = 2.5e-05 s"), std::string::npos) << m;
  EXPECT_NE(m.find("dt = 0.0001 s"), std::string::npos) << m;
  EXPECT_NE(m.find("n_sub = 4"), std::string::npos) << m;
  EXPECT_NE(m.find("dt_fe = 2e-05 s"), std::string::npos) << m;
  // uneven split: the longest sub-step is one tick longer than dt / n_sub
  w.dt_ticks = 10;
  w.n_sub = 3;
  EXPECT_NE(w.sub_step_violation(3.5e-12), "");  // 3 ticks < 4
  EXPECT_EQ(w.sub_step_violation(4.5e-12), "");
}
