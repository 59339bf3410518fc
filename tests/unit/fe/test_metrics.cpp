// Case metrics computed from probe series (fe/io/probes.hpp). References: the folding rule of a body
// with N-fold symmetry worked by hand (a square tilted 26.57 deg one way is the same state as 63.43 deg
// the other: both report 63.43), the plain definitions of max and final_magnitude, and an RMS error
// against reference samples computed by hand.
#include <gtest/gtest.h>

#include <cmath>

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

namespace {
using namespace wavestrike::fe;

// Probe u(t) = 0, 1, 4, 9 at t = 0, 0.1, 0.2, 0.3 (linear between samples); reference (0.05, 1),
// (0.15, 2), (0.3, 9): the run at those times is 0.5, 2.5, 9, errors -0.5, +0.5, 0, so
// RMS = sqrt((0.25 + 0.25 + 0) / 3) = sqrt(1/6) = 0.40825 (by hand).
MetricSpec rms(double tolerance) {
  MetricSpec m;
  m.name = "tip_ux_rms_error";
  m.probe = "tip_ux";
  m.kind = "rms_error";
  m.tolerance = tolerance;
  m.reference_series = ReferenceSeries{"/cases/x/experiment.csv", {0.05, 0.15, 0.3}, {1.0, 2.0, 9.0}};
  return m;
}
const Series kQuadratic{{0.0, 0.1, 0.2, 0.3}, {0.0, 1.0, 4.0, 9.0}};

TEST(Metric, RmsErrorInterpolatesTheRunAtTheReferenceTimes) {
  EXPECT_NEAR(series_at(kQuadratic, 0.05), 0.5, 1e-12);
  EXPECT_NEAR(series_at(kQuadratic, 0.3), 9.0, 1e-12);
  EXPECT_TRUE(std::isnan(series_at(kQuadratic, 0.31)));
  const auto pass = compute_metric(rms(0.41), kQuadratic, 0);
  EXPECT_NEAR(pass.value, std::sqrt(1.0 / 6.0), 1e-12);
  EXPECT_TRUE(pass.pass);
  EXPECT_EQ(*pass.reference, 0.0);
  const auto fail = compute_metric(rms(0.40), kQuadratic, 0);
  EXPECT_FALSE(fail.pass);
  // a window keeps the reference samples inside it: (0.15, 2) and (0.3, 9): sqrt(0.25 / 2)
  auto windowed = rms(0.41);
  windowed.window_start = 0.1;
  windowed.window_end = 0.4;
  EXPECT_NEAR(compute_metric(windowed, kQuadratic, 0).value, std::sqrt(0.125), 1e-12);
}

TEST(Metric, RmsErrorFailsWhenTheRunStopsBeforeTheReference) {
  auto late = rms(1.0);
  late.reference_series->t.back() = 0.35;  // after the run's last sample
  const auto m = compute_metric(late, kQuadratic, 0);
  EXPECT_TRUE(std::isnan(m.value));
  EXPECT_FALSE(m.pass);
}

TEST(Metric, RmsErrorPlotShowsTheRunAndTheReferencePoints) {
  const auto spec = rms(0.41);
  const auto m = compute_metric(spec, kQuadratic, 0);
  const auto p = metric_plot(spec, kQuadratic, m, "gate");
  ASSERT_FALSE(p.is_null());
  ASSERT_EQ(p["series"].size(), 2u);
  EXPECT_EQ(p["series"][1]["style"], "points");
  EXPECT_EQ(p["series"][1]["x"].size(), 3u);
  EXPECT_NE(p["series"][1]["label"].get<std::string>().find("experiment.csv"), std::string::npos);
}

TEST(Metric, CasePlotDrawsItsProbesAndReferences) {
  PlotSpec ps;
  ps.file = "tip.png";
  ps.probes = {"tip_uy"};
  ps.references.push_back({ReferenceSeries{"e.csv", {0.1}, {0.2}}, "experiment uy", "points"});
  const auto p = case_plot(ps, {"tip_ux", "tip_uy"}, {kQuadratic, Series{{0.0, 1.0}, {5.0, 6.0}}}, "gate");
  EXPECT_EQ(p["file"], "tip.png");
  ASSERT_EQ(p["series"].size(), 2u);
  EXPECT_EQ(p["series"][0]["y"][1].get<double>(), 6.0);  // the probe named, not the first one
  EXPECT_EQ(p["series"][1]["label"], "experiment uy");
}
}  // namespace
