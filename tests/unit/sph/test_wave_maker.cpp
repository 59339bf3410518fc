// Piston wave makers (issue 13): the dispersion relation, Biesel's transfer function and Madsen's
// second-order stroke against FORMULAS.md §7 and its table (computed there from the closed forms
// independently of this code), the paddle's motion and its exact derivatives, the focused group's phases,
// and the case keys.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/wave_maker.hpp"

using namespace wavestrike::sph;
using wavestrike::Real;

namespace {
constexpr Real g = 9.81;
}

// FORMULAS.md §7.1's worked examples (3-4 significant figures there).
TEST(WaveMaker, DispersionAndBieselMatchTheWorkedExamples) {
  struct Example {
    Real period, depth, kh, h_over_s;
  };
  for (const auto& e : {Example{1.0, 0.5, 2.076, 1.714}, Example{1.2, 0.4, 1.298, 1.240}, Example{2.0, 1.0, 1.205, 1.163}}) {
    const Real w = 2 * std::numbers::pi / e.period;
    const Real k = dispersion_wave_number(w, e.depth, g);
    EXPECT_NEAR(w * w, g * k * std::tanh(k * e.depth), 1e-12 * w * w);  // the relation itself
    EXPECT_NEAR(k * e.depth, e.kh, 6e-4) << "T = " << e.period;
    EXPECT_NEAR(piston_height_over_stroke(k * e.depth), e.h_over_s, 6e-4) << "T = " << e.period;
  }
  // Limits: H/S -> kh in shallow water, -> 2 in deep water.
  EXPECT_NEAR(piston_height_over_stroke(1e-3) / 1e-3, 1.0, 1e-5);
  EXPECT_NEAR(piston_height_over_stroke(20.0), 2.0, 1e-12);
}

// The reference table (shared/reference-data/wavemaker/biesel_transfer_functions.csv, copied beside the
// flume case): H/S and Madsen's C2 = 3 cosh kh / sinh^3 kh - 2/(H/S) at kh = 0.1 ... 6.
TEST(WaveMaker, BieselAndMadsenMatchTheReferenceTable) {
  std::ifstream in(std::string(WAVESTRIKE_CASES_DIR) + "/wave_flume_2d/biesel_transfer_functions.csv");
  ASSERT_TRUE(in) << "reference table missing";
  std::string line;
  std::getline(in, line);
  int rows = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<Real> v;
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 4u);
    const Real kh = v[0];
    EXPECT_NEAR(piston_height_over_stroke(kh), v[1], 2e-6) << "kh = " << kh;
    // a2 = H^2/(32 h) C2: with H = 1, h = 1, C2 = 32 a2.
    EXPECT_NEAR(32 * madsen_second_order_amplitude(1.0, 1.0, kh), v[3], 2e-6 * std::max<Real>(1, std::abs(v[3])))
        << "kh = " << kh;
    ++rows;
  }
  EXPECT_GE(rows, 50);
}

// The paddle starts at rest (no impulsive start) and its velocity and acceleration are the derivatives of
// its stroke, in the ramp and after it (central differences, O(dt^2)).
TEST(WaveMaker, StrokeRateAndAccelerationAreTheStrokesDerivatives) {
  const PistonWave w = regular_piston_wave(0.05, 1.2, 0.4, g, 2, 2.4);
  EXPECT_EQ(w.components.size(), 2u);
  EXPECT_EQ(w.stroke(0.0), 0.0);
  EXPECT_EQ(w.stroke_rate(0.0), 0.0);
  EXPECT_NEAR(w.stroke_rate(1e-4), 0.0, 1e-6);
  const Real dt = 1e-5;
  for (Real t : {0.3, 1.1, 2.0, 2.4, 3.7, 10.05}) {
    const Real rate = (w.stroke(t + dt) - w.stroke(t - dt)) / (2 * dt);
    const Real acc = (w.stroke_rate(t + dt) - w.stroke_rate(t - dt)) / (2 * dt);
    EXPECT_NEAR(w.stroke_rate(t), rate, 1e-7) << "t = " << t;
    EXPECT_NEAR(w.stroke_accel(t), acc, 1e-6) << "t = " << t;
  }
  // After the ramp the first-order part has the stroke S = H / (H/S): half of it is the amplitude.
  const Real k = dispersion_wave_number(2 * std::numbers::pi / 1.2, 0.4, g);
  EXPECT_NEAR(2 * w.components[0].amplitude, 0.05 / piston_height_over_stroke(k * 0.4), 1e-15);
}

// Every component's linear wave eta_i = a_i cos(k_i x - w_i t - phi_i) (from X_i = (S_i/2) sin(w_i t +
// phi_i), a_i = (H/S)_i S_i / 2) crests at (x_f, t_f): the sum there is the crest amplitude, and smaller
// elsewhere.
TEST(WaveMaker, FocusedGroupCrestsAtItsPlaceAndTime) {
  const Real depth = 0.5, xf = 6.0, tf = 20.0, A = 0.04;
  const PistonWave w = focused_piston_group(A, 0.6, 1.2, 25, xf, tf, depth, g, 1.0);
  ASSERT_EQ(w.components.size(), 25u);
  auto eta = [&](Real x, Real t) {
    Real e = 0;
    for (const auto& c : w.components) {
      const Real k = dispersion_wave_number(c.omega, depth, g);
      e += c.amplitude * piston_height_over_stroke(k * depth) * std::cos(k * x - c.omega * t - c.phase);
    }
    return e;
  };
  EXPECT_NEAR(eta(xf, tf), A, 1e-12);
  EXPECT_LT(std::abs(eta(xf, tf - 3.0)), 0.5 * A);
  EXPECT_LT(std::abs(eta(xf - 2.0, tf)), 0.5 * A);
}

TEST(WaveMaker, MadsenOutsideItsValidityIsRefused) {
  // Long waves in shallow water: H L^2 / h^3 far above 8 pi^2 / 3.
  EXPECT_THROW(regular_piston_wave(0.05, 4.0, 0.2, g, 2, 0.0), std::invalid_argument);
  EXPECT_NO_THROW(regular_piston_wave(0.05, 4.0, 0.2, g, 1, 0.0));
}

namespace {
std::string flume_case(const std::string& paddle) {
  return "name: flume\ndimension: 2\ntime: {end: 1.0, output_interval: 0.1}\n"
         "fluid: {density: 1000, sound_speed: 20, gravity: [0, -9.81]}\n"
         "numerics: {particle_spacing: 0.02}\n"
         "motions:\n  paddle: " + paddle + "\n"
         "damping_zones:\n  - {from: [3.0, 0], to: [4.0, 0], strength: 8}\n"
         "geometry:\n  fluid:\n    - box: {min: [0, 0], max: [4, 0.4]}\n"
         "  walls:\n    - {tank: {min: [0, 0], max: [4, 0.6], layers: 3}}\n";
}
}  // namespace

TEST(WaveMaker, CaseKeysBuildThePaddleAndTheZone) {
  const SphCase c = parse_sph_case(wavestrike::common::CaseNode::load_string(
      flume_case("{type: piston_wave, wave: regular, depth: 0.4, height: 0.05, period: 1.2, order: 2}"), "flume.yaml"));
  ASSERT_EQ(c.motions.size(), 2u);
  EXPECT_EQ(c.motions[1].type, WallMotion::Type::piston_wave);
  EXPECT_NEAR(c.motions[1].wave.ramp, 2.4, 1e-15);  // default: two periods
  EXPECT_NEAR(c.motions[1].displacement(5.0)[0], c.motions[1].wave.stroke(5.0), 1e-15);
  EXPECT_EQ(c.motions[1].displacement(5.0)[1], 0.0);
  ASSERT_EQ(c.damping_zones.size(), 1u);
  EXPECT_EQ(c.damping_zones[0].strength, 8.0);
  // Bad keys name the key and the line.
  try {
    parse_sph_case(wavestrike::common::CaseNode::load_string(
        flume_case("{type: piston_wave, wave: regular, depth: 0.2, height: 0.05, period: 4.0, order: 2}"), "flume.yaml"));
    FAIL() << "Madsen beyond its validity was accepted";
  } catch (const wavestrike::common::CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("order"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("flume.yaml"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_sph_case(wavestrike::common::CaseNode::load_string(
                   flume_case("{type: piston_wave, wave: regular, depth: 0.4, height: 0.05}"), "flume.yaml")),
               wavestrike::common::CaseError);  // no period
}
