// ThreadTuner: times whole windows at each candidate thread count and keeps the fastest.
#include <gtest/gtest.h>

#include <functional>

#include "wavestrike/sph/thread_tuner.hpp"

using wavestrike::sph::ThreadTuner;

namespace {
/// Drives the tuner with a clock on which a window at k threads takes cost(k) seconds; returns the count
/// it runs at after `windows` windows.
int drive(ThreadTuner& tuner, const std::function<double(int)>& cost, int windows, double& clock) {
  int k = tuner.on_window(clock);
  for (int w = 0; w < windows; ++w) {
    clock += cost(k);
    k = tuner.on_window(clock);
  }
  return k;
}
}  // namespace

TEST(ThreadTuner, KeepsEveryThreadWhenTheStructureIsLight) {
  ThreadTuner t(2, 1, 2, 5, 0.0, 0);
  double clock = 0;
  // A light FE: two SPH threads run a window in 0.6 of one thread's time.
  const int k = drive(t, [](int n) { return n == 2 ? 0.006 : 0.010; }, 100, clock);
  EXPECT_EQ(k, 2);
  EXPECT_FALSE(t.tuning());
  ASSERT_EQ(t.trials().size(), 2u);
  EXPECT_EQ(t.trials()[0].threads, 2);
  EXPECT_EQ(t.trials()[1].threads, 1);
  EXPECT_NEAR(t.trials()[0].seconds_per_window, 0.006, 1e-12);
  EXPECT_NEAR(t.trials()[1].seconds_per_window, 0.010, 1e-12);
}

TEST(ThreadTuner, LeavesACoreToAHeavyStructure) {
  ThreadTuner t(2, 1, 2, 5, 0.0, 0);
  double clock = 0;
  // A heavy FE shares a core with one of two SPH threads: the team waits for it every loop.
  EXPECT_EQ(drive(t, [](int n) { return n == 2 ? 0.013 : 0.010; }, 100, clock), 1);
}

TEST(ThreadTuner, ABlockLastsItsMinimumTimeAndTiesKeepMoreThreads) {
  ThreadTuner t(4, 3, 0, 2, 1.0, 0);
  double clock = 0;
  drive(t, [](int) { return 0.1; }, 60, clock);
  ASSERT_EQ(t.trials().size(), 2u);
  EXPECT_GE(t.trials()[0].windows, 10);  // 1 s at 0.1 s per window
  EXPECT_EQ(t.threads(), 4);
}

TEST(ThreadTuner, OneCandidateNeverTunesAndRemeasureStartsAgain) {
  ThreadTuner fixed(3, 3);
  EXPECT_FALSE(fixed.tuning());
  EXPECT_EQ(fixed.on_window(0.0), 3);
  ThreadTuner t(2, 1, 1, 3, 0.0, 0);
  double clock = 0;
  drive(t, [](int n) { return n == 2 ? 0.02 : 0.01; }, 50, clock);
  EXPECT_EQ(t.threads(), 1);
  t.remeasure();  // a new phase: the FE got light
  EXPECT_TRUE(t.tuning());
  EXPECT_EQ(drive(t, [](int n) { return n == 2 ? 0.005 : 0.01; }, 50, clock), 2);
  EXPECT_EQ(t.trials().size(), 4u);
}

TEST(ThreadTuner, MeasuresAgainAfterRecheckWindows) {
  ThreadTuner t(2, 1, 0, 2, 0.0, 30);
  double clock = 0;
  drive(t, [](int n) { return n == 2 ? 0.02 : 0.01; }, 10, clock);
  EXPECT_EQ(t.threads(), 1);
  EXPECT_EQ(drive(t, [](int n) { return n == 2 ? 0.005 : 0.01; }, 60, clock), 2);
}
