// SPH probes and probe metrics (sph/probes.hpp) against closed forms:
//  - the statistics of analytic series (sin t: max 1, time mean 2/pi, arrival of 1/2 at pi/6, ...);
//  - pressure probes in the hydrostatic initial state against the Tait profile (FORMULAS.md 1), in 2D
//    and 3D, including a point on a wall face and a sensor face; a dry point reads NaN;
//  - the velocity probe reads a uniform velocity field exactly (Shepard interpolation is exact for it);
//  - the wave gauge finds the free surface of the initial column;
//  - the force on the walls is the reaction of the wall terms in the fluid's accelerations (Newton's
//    third law: sum_i m_i (g - a_i) over the fluid), and the tank carries the water's weight.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/probes.hpp"
#include "wavestrike/sph/solver.hpp"

namespace {

using namespace wavestrike;
using namespace wavestrike::sph;
using common::CaseNode;

ProbeMetricSpec spec(const std::string& kind) {
  ProbeMetricSpec m;
  m.kind = kind;
  return m;
}

struct Sine {
  std::vector<double> t, v;
  explicit Sine(int n, double t1 = std::numbers::pi) {
    for (int k = 0; k <= n; ++k) {
      t.push_back(t1 * k / n);
      v.push_back(std::sin(t.back()));
    }
  }
};

TEST(ProbeMetrics, StatisticsOfASine) {
  const Sine s(2000);
  EXPECT_NEAR(series_statistic(spec("max"), s.t, s.v), 1.0, 1e-6);
  EXPECT_NEAR(series_statistic(spec("min"), s.t, s.v), 0.0, 1e-12);
  EXPECT_NEAR(series_statistic(spec("final"), s.t, s.v), 0.0, 1e-12);
  EXPECT_NEAR(series_statistic(spec("mean"), s.t, s.v), 2.0 / std::numbers::pi, 1e-6);  // time mean of sin on [0, pi]
  auto w = spec("mean");
  w.window_start = 0.0;
  w.window_end = std::numbers::pi / 2;
  EXPECT_NEAR(series_statistic(w, s.t, s.v), 2.0 / std::numbers::pi, 1e-6);  // (1 - cos(pi/2)) / (pi/2)
  auto a = spec("arrival_time");
  a.threshold = 0.5;
  EXPECT_NEAR(series_statistic(a, s.t, s.v), std::numbers::pi / 6, 1e-6);
  auto p = spec("first_peak");
  p.threshold = 0.5;
  EXPECT_NEAR(series_statistic(p, s.t, s.v), 1.0, 1e-6);
}

TEST(ProbeMetrics, TimeMeanWeighsByTimeNotBySamples) {
  // Dense samples of 1 on [0, 1], one sample of 0 at t = 2: the time mean over [0, 2] is 0.75.
  std::vector<double> t, v;
  for (int k = 0; k <= 100; ++k) t.push_back(0.01 * k), v.push_back(1.0);
  t.push_back(2.0), v.push_back(0.0);
  auto m = spec("mean");
  m.window_start = 0;
  m.window_end = 2;
  EXPECT_NEAR(series_statistic(m, t, v), 0.75, 1e-12);
}

TEST(ProbeMetrics, FirstPeakIsTheFirstOfTwoAndIgnoresRipple) {
  // Two bumps of heights 0.7 and 0.9 with a ripple of period 0.02 on the rise of the first one.
  std::vector<double> t, v;
  for (int k = 0; k <= 4000; ++k) {
    const double x = 0.001 * k;
    double y = 0.7 * std::exp(-std::pow((x - 1.0) / 0.2, 2)) + 0.9 * std::exp(-std::pow((x - 3.0) / 0.2, 2));
    if (x > 0.7 && x < 0.9) y += 0.01 * std::sin(2 * std::numbers::pi * x / 0.02);
    t.push_back(x), v.push_back(y);
  }
  auto p = spec("first_peak");
  p.threshold = 0.3;
  p.peak_window = 0.2;
  EXPECT_NEAR(series_statistic(p, t, v), 0.7, 1e-4);
  p.threshold = 0.8;
  EXPECT_NEAR(series_statistic(p, t, v), 0.9, 1e-4);
  p.threshold = 0.95;
  EXPECT_TRUE(std::isnan(series_statistic(p, t, v)));
}

TEST(ProbeMetrics, DrySamplesAreSkipped) {
  const double nan = std::nan("");
  const std::vector<double> t{0, 1, 2, 3, 4}, v{nan, nan, 0.2, 0.6, 0.4};
  auto a = spec("arrival_time");
  a.threshold = 0.4;
  EXPECT_NEAR(series_statistic(a, t, v), 2.5, 1e-12);
  EXPECT_NEAR(series_statistic(spec("max"), t, v), 0.6, 1e-12);
  EXPECT_NEAR(series_statistic(spec("mean"), t, v), 0.45, 1e-12);  // trapezoid over [2, 4]
}

TEST(ProbeMetrics, RunningMeanKeepsALineAndRmsOfAnOffsetIsTheOffset) {
  std::vector<double> t, v, ref;
  for (int k = 0; k <= 100; ++k) t.push_back(0.1 * k), v.push_back(2 * t.back() + 1), ref.push_back(v.back() - 0.3);
  const auto m = running_mean(t, v, 1.0);
  for (std::size_t k = 10; k + 10 < t.size(); ++k) EXPECT_NEAR(m[k], v[k], 1e-9);
  EXPECT_NEAR(series_rms_error(spec("rms_error"), t, v, t, ref), 0.3, 1e-12);
}

TEST(ProbeMetrics, ScalesAndReferenceTolerance) {
  // A probe in seconds and pascals against a non-dimensional target, with the case's scales.
  ProbeSeries s;
  for (int k = 0; k <= 100; ++k) s.t.push_back(0.01 * k), s.value.push_back(1000.0 * s.t.back());
  auto m = spec("max");
  m.name = "peak";
  m.time_scale = 2.0;
  m.value_scale = 1e-3;
  m.reference = 1.0;
  m.relative_tolerance = 0.01;
  const auto out = probe_metric(m, s);
  EXPECT_NEAR(out.value, 1.0, 1e-12);
  EXPECT_TRUE(out.pass);
  m.reference = 1.1;
  EXPECT_FALSE(probe_metric(m, s).pass);
}

// --- probes on a solver's state -------------------------------------------------------------------

const char* kTank2D = R"(
name: probe_tank_2d
dimension: 2
time: {end: 1.0, output_interval: 0.01}
fluid: {density: 1000, sound_speed: 20, gravity: [0, -9.81]}
numerics: {kernel: KERNEL, particle_spacing: 0.01, h_over_dp: 1.3, cfl: 0.2}
geometry:
  fluid:
    - box: {min: [0, 0], max: [0.4, 0.3]}
  walls:
    - box: {min: [0.4, -0.03], max: [0.43, 0.5]}
      name: right
    - tank: {min: [0, 0], max: [0.4, 0.5], layers: 3}
      name: tank
probes:
  - {name: p_mid, type: pressure, position: [0.2, 0.1]}
  - {name: p_wall, type: pressure, position: [0.4, 0.1]}
  - {name: p_sensor, type: pressure, position: [0.4, 0.1], sensor: {diameter: 0.02, normal: [-1, 0]}}
  - {name: p_dry, type: pressure, position: [0.2, 0.45]}
  - {name: u, type: velocity, position: [0.2, 0.15], component: x}
  - {name: eta, type: wave_gauge, position: [0.2]}
  - {name: f_tank_x, type: force, wall: tank, component: x}
  - {name: f_tank_y, type: force, wall: tank, component: y}
  - {name: f_right_x, type: force, wall: right, component: x}
  - {name: f_right_y, type: force, wall: right, component: y}
)";

const char* kTank3D = R"(
name: probe_tank_3d
dimension: 3
time: {end: 1.0, output_interval: 0.01}
fluid: {density: 1000, sound_speed: 20, gravity: [0, 0, -9.81]}
numerics: {kernel: KERNEL, particle_spacing: 0.02, h_over_dp: 1.3, cfl: 0.2}
geometry:
  fluid:
    - box: {min: [0, 0, 0], max: [0.4, 0.3, 0.3]}
  walls:
    - tank: {min: [0, 0, 0], max: [0.4, 0.3, 0.5], layers: 3}
      name: tank
probes:
  - {name: p_mid, type: pressure, position: [0.2, 0.15, 0.1]}
  - {name: p_sensor, type: pressure, position: [0.4, 0.15, 0.1], sensor: {diameter: 0.03, normal: [-1, 0, 0]}}
  - {name: p_dry, type: pressure, position: [0.2, 0.15, 0.45]}
  - {name: u, type: velocity, position: [0.2, 0.15, 0.15], component: magnitude}
  - {name: eta, type: wave_gauge, position: [0.2, 0.15]}
  - {name: f_tank_x, type: force, wall: tank, component: x}
  - {name: f_tank_y, type: force, wall: tank, component: y}
  - {name: f_tank_z, type: force, wall: tank, component: z}
)";

template <int D>
Vec<D> to_vec(const std::array<double, 3>& a) {
  Vec<D> v;
  for (int d = 0; d < D; ++d) v[d] = a[d];
  return v;
}

std::string with_kernel_name(std::string text, const std::string& kernel) {
  text.replace(text.find("KERNEL"), 6, kernel);
  return text;
}

template <int D>
void check_probes(const char* text, const std::string& kernel) {
  const SphCase c = parse_sph_case(CaseNode::load_string(with_kernel_name(text, kernel), "probe_tank.yaml"));
  Solver<D> s(c, build_particles<D>(c));
  ProbeSet<D> probes(c, s);
  const TaitEquationOfState& eos = s.eos();
  const double g = 9.81, surface = 0.3, dp = c.dp;
  auto value = [&](const std::string& name) {
    for (std::size_t k = 0; k < probes.size(); ++k)
      if (c.probes[k].name == name) return probes.evaluate(k, s);
    ADD_FAILURE() << "no probe " << name;
    return std::nan("");
  };
  // Pressure: the Tait hydrostatic profile at 0.2 m depth; the particles start on it, so the Shepard
  // interpolation of a (nearly) linear field is within a fraction of a percent of rho0 g H.
  const double p_exact = eos.hydrostatic_pressure(surface - 0.1, g);
  const double scale = c.rho0 * g * surface;
  EXPECT_NEAR(value("p_mid"), p_exact, 0.005 * scale) << kernel;
  if constexpr (D == 2) {
    EXPECT_NEAR(value("p_wall"), p_exact, 0.01 * scale) << kernel;  // the fluid side of the wall
  }
  EXPECT_NEAR(value("p_sensor"), p_exact, 0.01 * scale) << kernel;
  EXPECT_TRUE(std::isnan(value("p_dry")));
  // Velocity: a uniform field is interpolated exactly.
  Vec<D> u = Vec<D>::Zero();
  u[0] = 0.3;
  u[1] = -0.4;
  for (std::size_t i = 0; i < s.particles().size(); ++i)
    if (s.particles().is_fluid(i)) s.mutable_particles().v[i] = u;
  EXPECT_NEAR(value("u"), D == 2 ? 0.3 : 0.5, 1e-12);
  for (std::size_t i = 0; i < s.particles().size(); ++i) s.mutable_particles().v[i].setZero();  // as the rates were computed
  // Wave gauge: the free surface of the column within a quarter of a spacing.
  EXPECT_NEAR(value("eta"), surface, 0.25 * dp) << kernel;
  // Force on the walls: Newton's third law. Fluid-fluid forces cancel in pairs, so the walls take
  // sum_i m_i (g - a_i) from the fluid; the two named walls together are all the walls.
  Vec<D> expected = Vec<D>::Zero();
  const auto& p = s.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) expected += p.mass[i] * (Vec<D>(to_vec<D>(c.gravity)) - p.a[i]);
  double weight = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) weight += p.mass[i] * g;
  for (int d = 0; d < D; ++d) {
    const char* axis = d == 0 ? "x" : (d == D - 1 ? (D == 2 ? "y" : "z") : "y");
    double total = value(std::string("f_tank_") + axis);
    if constexpr (D == 2) total += value(std::string("f_right_") + axis);
    EXPECT_NEAR(total, expected[d], 1e-9 * weight) << kernel << " component " << axis;
  }
  // ... and the tank carries (about) the water's weight already at the initial, unrelaxed state (the
  // closed forms against the time-averaged force at rest are checked by the hydrostatic validation).
  EXPECT_NEAR(value(D == 2 ? "f_tank_y" : "f_tank_z") + (D == 2 ? value("f_right_y") : 0.0), -weight, 0.05 * weight);
}

TEST(ProbeSet, HydrostaticTank2DCubic) { check_probes<2>(kTank2D, "cubic_spline"); }
TEST(ProbeSet, HydrostaticTank2DWendland) { check_probes<2>(kTank2D, "wendland_c2"); }
TEST(ProbeSet, HydrostaticTank3DCubic) { check_probes<3>(kTank3D, "cubic_spline"); }

TEST(ProbeSet, SamplesAtItsOwnIntervalAndEveryStep) {
  std::string text = with_kernel_name(kTank2D, "cubic_spline");
  text += "  - {name: fast, type: pressure, position: [0.2, 0.1], interval: 0.002}\n"
          "  - {name: each, type: pressure, position: [0.2, 0.1], every_step: true}\n";
  const SphCase c = parse_sph_case(CaseNode::load_string(text, "probe_tank.yaml"));
  Solver<2> s(c, build_particles<2>(c));
  ProbeSet<2> probes(c, s);
  EXPECT_TRUE(probes.writes_probe_file());
  probes.sample(s, true);
  const std::int64_t end = common::SimClock::to_ticks_nearest(0.02);
  long steps = 0;
  while (s.clock().ticks() < end) {
    std::int64_t dt = common::SimClock::to_ticks_floor(s.stable_time_step());
    dt = std::min({dt, end - s.clock().ticks(), probes.next_due_ticks() - s.clock().ticks()});
    s.step(dt);
    probes.sample(s);
    ++steps;
  }
  const std::size_t fast = c.probes.size() - 2, each = c.probes.size() - 1;
  ASSERT_EQ(probes.series(fast).t.size(), 11u);  // t = 0, 0.002, ..., 0.02
  for (std::size_t k = 0; k < 11; ++k) EXPECT_NEAR(probes.series(fast).t[k], 0.002 * k, 1e-12);
  EXPECT_EQ(probes.series(each).t.size(), static_cast<std::size_t>(steps + 1));
  EXPECT_EQ(probes.series(0).t.size(), 3u);  // the output interval 0.01: t = 0, 0.01, 0.02
}

}  // namespace
