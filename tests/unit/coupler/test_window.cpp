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
