// Case metrics computed from probe series (fe/io/probes.hpp). References: the folding rule of a body
// with N-fold symmetry worked by hand (a square tilted 26.57 deg one way is the same state as 63.43 deg
// the other: both report 63.43), and the plain definitions of max and final_magnitude.
#include <gtest/gtest.h>

#include "wavestrike/fe/io/probes.hpp"

namespace {
using namespace wavestrike::fe;

MetricSpec tilt(double symmetry, double offset) {
  MetricSpec m;
  m.name = "final_angle_deg";
  m.probe = "angle";
  m.kind = "final_tilt";
  m.symmetry = symmetry;
  m.offset = offset;
  m.reference = symmetry == 90 ? 63.435 : 90.0;
  m.tolerance = 2.0;
  return m;
}

Series ending_at(double v) { return Series{{0.0, 1.0, 2.0}, {0.0, v / 2, v}}; }

TEST(Metric, FinalTiltFoldsBySymmetryAndReportsFromTheFartherFace) {
  // Square (symmetry 90) released at a 5 deg tilt: rolled on to 63.43 deg, or back through flat to -26.57.
  EXPECT_NEAR(compute_metric(tilt(90, 5), ending_at(58.435), 0).value, 63.435, 1e-12);
  EXPECT_NEAR(compute_metric(tilt(90, 5), ending_at(-31.565), 0).value, 63.435, 1e-12);
  EXPECT_NEAR(compute_metric(tilt(90, 5), ending_at(21.565), 0).value, 63.435, 1e-12);  // 26.57 from flat
  EXPECT_NEAR(compute_metric(tilt(90, 0), ending_at(-45.0), 0).value, 45.0, 1e-12);
  EXPECT_NEAR(compute_metric(tilt(90, 0), ending_at(135.0), 0).value, 45.0, 1e-12);  // one and a half turns of 90
  // Rectangle (symmetry 180) upright at +5 deg: lying down is 90 either way.
  EXPECT_NEAR(compute_metric(tilt(180, 5), ending_at(85.0), 0).value, 90.0, 1e-12);
  EXPECT_NEAR(compute_metric(tilt(180, 5), ending_at(-95.0), 0).value, 90.0, 1e-12);
  const auto off = compute_metric(tilt(180, 5), ending_at(80.0), 0);  // 85 from upright: 95 from the other side
  EXPECT_NEAR(off.value, 95.0, 1e-12);
  EXPECT_FALSE(off.pass);
}

TEST(Metric, PlotShowsTheFoldedSeriesAndTheToleranceBand) {
  const MetricSpec spec = tilt(90, 5);
  const Series s = ending_at(58.435);
  const auto m = compute_metric(spec, s, 0);
  const auto p = metric_plot(spec, s, m, "float");
  ASSERT_FALSE(p.is_null());
  EXPECT_EQ(p["file"], "final_angle_deg.png");
  ASSERT_EQ(p["series"].size(), 4u);  // the run, the reference, reference -+ tolerance
  EXPECT_NEAR(p["series"][0]["y"][0].get<double>(), 85.0, 1e-12);  // tilt 5 from flat, 85 from the other face
  EXPECT_NEAR(p["series"][2]["y"][0].get<double>(), 61.435, 1e-12);
  MetricSpec none = spec;
  none.reference.reset();
  auto m2 = m;
  m2.reference.reset();
  EXPECT_TRUE(metric_plot(none, s, m2, "float").is_null());
}
}  // namespace
