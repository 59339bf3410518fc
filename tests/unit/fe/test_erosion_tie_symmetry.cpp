// Issue 12's FE pieces: shell erosion (effective-plastic-strain limit) against the closed form of a strip in
// uniaxial tension, with the eroded energy in the balance; a rigid body tied to shell nodes (a trolley) in
// free fall (Newton: a = g for the whole system, the tied mass in the body); symmetry planes (a half plate
// with its symmetry condition against the full plate).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "case_error.hpp"
#include "wavestrike/fe/case_spec.hpp"
#include "wavestrike/fe/solver.hpp"

using namespace wavestrike::fe;

namespace {
// A strip 1 m x 0.1 m x 2 mm of ten shells (nu = 0: uniaxial stress without lateral coupling; held in its
// plane), held at x = 0, pulled at x = 1 at 0.1 m/s. Linear hardening: sigma = sigma_y + H eps_p. Its
// strain is uniform to v/c_p ~ 1.6e-4 (c_p = sqrt(H / rho) = 610 m/s, the plastic wave), so the elements
// reach eps_p = eps_f when the total strain is eps_f + (sigma_y + H eps_f) / E, at t = L (that strain) / v.
std::string strip(double failure_strain) {
  return "case: erosion_strip\ndimension: 3\ntime: {end: 1.0, output_interval: 1.0, max_step: 1.0e-5}\n"
         "materials:\n  al: {type: j2, density: 2700.0, youngs_modulus: 7.0e10, poisson_ratio: 0.0, yield_stress: 1.0e8,"
         " hardening_modulus: 1.0e9, failure_strain: " +
         std::to_string(failure_strain) +
         "}\n"
         "parts:\n  - {name: strip, type: shell, material: al, thickness: 0.002,\n"
         "     plate: {corner: [0, 0, 0], edge1: [1, 0, 0], edge2: [0, 0.1, 0], elements: [10, 1]}}\n"
         // the held edge keeps x only (one node y): fixing y along it would stop the plastic lateral contraction
         // there (plane strain, a 15 % larger equivalent plastic strain) and erode that element first
         "boundary:\n  - {box: {min: [0, 0, 0], max: [0, 0.1, 0]}, fix: [x]}\n"
         "  - {at: [0, 0, 0], fix: [y]}\n"
         "  - {box: {min: [0, 0, 0], max: [1, 0.1, 0]}, fix: [z, rx, ry]}\n"
         "  - {box: {min: [1, 0, 0], max: [1, 0.1, 0]}, fix: [x], velocity: [0.1, 0, 0]}\n";
}
}  // namespace

TEST(Erosion, StripErodesAtTheFailureStrainOfUniaxialTension) {
  const double eps_f = 0.01, sigma_y = 1e8, h = 1e9, e_mod = 7e10;
  Solver<3> s(load_case_string(strip(eps_f), "erosion_strip.yaml"));
  const double t_ref = (eps_f + (sigma_y + h * eps_f) / e_mod) / 0.1;  // L = 1 m, v = 0.1 m/s
  while (s.time() < 1.3 * t_ref) s.step_ticks(s.stable_step_ticks());
  ASSERT_GT(s.eroded_shells(), 0u);
  EXPECT_NEAR(s.first_erosion_time(), t_ref, 0.03 * t_ref);
  // the energy each eroded element took with it: its volume times the work per volume up to eps_f,
  // sigma_y eps_f + H eps_f^2 / 2 (plastic) + sigma^2 / (2E) (elastic)
  const double sigma_f = sigma_y + h * eps_f;
  const double w_element = 0.1 * 0.1 * 0.002 * (sigma_y * eps_f + 0.5 * h * eps_f * eps_f + 0.5 * sigma_f * sigma_f / e_mod);
  const auto& en = s.energies();
  EXPECT_NEAR(en.eroded / static_cast<double>(s.eroded_shells()), w_element, 0.05 * w_element);
  // eroded energy stays in the balance (without it the error would be en.eroded / scale, order 1)
  EXPECT_LT(en.balance_error(), 0.01);
  // the intact elements unloaded: their plastic work stays, their elastic energy is a fraction of the eroded
  EXPECT_LT(en.elastic(), 0.2 * en.eroded);
}

// The facet mask the FE sends the SPH each window (issue 12: an eroded shell leaves the interface): empty
// while every shell stands, then one entry per interface facet (here the strip's ten quads, contact: true),
// 0 exactly for the eroded shells' facets.
TEST(Erosion, ErodedShellsLeaveTheInterfaceFacetMask) {
  std::string text = strip(0.01);
  const std::string from = "thickness: 0.002,", to = "thickness: 0.002, contact: true,";
  text.replace(text.find(from), from.size(), to);
  Solver<3> s(load_case_string(text, "erosion_strip.yaml"));
  ASSERT_EQ(s.interface_facets().size(), 40u);
  std::vector<std::uint8_t> mask;
  s.facet_mask(mask);
  EXPECT_TRUE(mask.empty());
  while (s.eroded_shells() == 0) s.step_ticks(s.stable_step_ticks());
  s.facet_mask(mask);
  ASSERT_EQ(mask.size(), 10u);
  std::size_t failed = 0;
  for (std::size_t f = 0; f < mask.size(); ++f) {
    EXPECT_EQ(mask[f] == 0, s.model().shells.eroded[f] != 0) << "facet " << f;
    failed += mask[f] == 0;
  }
  EXPECT_EQ(failed, s.eroded_shells());
}

TEST(Erosion, ErodedStateSurvivesARestart) {
  const double eps_f = 0.01;
  const auto spec = load_case_string(strip(eps_f), "erosion_strip.yaml");
  Solver<3> a(spec), b(spec);
  while (a.eroded_shells() == 0) a.step_ticks(a.stable_step_ticks());
  for (int k = 0; k < 10; ++k) a.step_ticks(a.stable_step_ticks());
  const std::string path = ::testing::TempDir() + "/fe_erosion_restart.h5";
  a.write_restart(path);
  b.read_restart(path);
  EXPECT_EQ(a.model().shells.eroded, b.model().shells.eroded);
  EXPECT_EQ(a.energies().eroded, b.energies().eroded);
  EXPECT_EQ(a.first_erosion_time(), b.first_erosion_time());
  for (int k = 0; k < 20; ++k) {
    a.step_ticks(a.stable_step_ticks());
    b.step_ticks(b.stable_step_ticks());
  }
  for (std::size_t i = 0; i < a.model().nodes(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(a.model().x[i][k], b.model().x[i][k]) << "node " << i;
}

TEST(Erosion, FailureStrainOnlyForJ2) {
  const std::string text =
      "case: bad\ndimension: 3\ntime: {end: 1.0, output_interval: 1.0}\n"
      "materials:\n  al: {type: elastic, density: 2700.0, youngs_modulus: 7.0e10, failure_strain: 0.1}\n"
      "parts:\n  - {name: p, type: shell, material: al, thickness: 0.002,\n"
      "     plate: {corner: [0, 0, 0], edge1: [1, 0, 0], edge2: [0, 1, 0], elements: [2, 2]}}\n";
  EXPECT_THROW(load_case_string(text, "bad.yaml"), wavestrike::common::CaseError);
}

namespace {
// A plate hanging from a trolley (a rigid body without a shape tied to the plate's top edge), both given
// an initial downward velocity, falling under gravity.
std::string trolley(const std::string& constraints) {
  return "case: trolley\ndimension: 3\ngravity: [0, 0, -9.81]\ntime: {end: 1.0, output_interval: 1.0}\n"
         "materials:\n  al: {type: elastic, density: 2700.0, youngs_modulus: 7.0e10, poisson_ratio: 0.33}\n"
         "parts:\n"
         "  - {name: web, type: shell, material: al, thickness: 0.002,\n"
         "     plate: {corner: [0, 0, 0], edge1: [1, 0, 0], edge2: [0, 0, 0.2], elements: [10, 2]}}\n"
         "  - {name: trolley, type: rigid, mass: 10.0, centre_of_gravity: [0.5, 0, 0.3], inertia: [1, 1, 1],\n"
         "     velocity: [0, 0, -2.0], tie: {box: {min: [0, 0, 0.2], max: [1, 0, 0.2]}},\n"
         "     constraints: [{dofs: " +
         constraints +
         "}]}\n"
         "initial_velocities:\n  - {part: web, velocity: [0, 0, -2.0]}\n";
}
}  // namespace

TEST(Trolley, TiedStructureFallsFreelyWithItsMassInTheBody) {
  Solver<3> s(load_case_string(trolley("[x, y, rx, ry, rz]"), "trolley.yaml"));
  const auto& m = s.model();
  ASSERT_EQ(m.bodies.size(), 1u);
  const auto& b = m.bodies[0];
  // 11 tied nodes on the top edge carry half a row of elements' mass: 2700 * 0.002 * 1 * 0.1 / 2 = 0.27 kg
  EXPECT_EQ(b.nodes.size(), 11u);
  EXPECT_NEAR(b.tied_mass, 0.27, 1e-12);
  EXPECT_NEAR(b.mass, 10.27, 1e-12);
  double total = b.mass;
  for (std::size_t n = 0; n < m.nodes(); ++n) total += m.mass[n];
  EXPECT_NEAR(total, 10.0 + 2700 * 0.002 * 0.2, 1e-9);  // every kilogram counted once
  for (int k = 0; k < 400; ++k) s.step_ticks(s.stable_step_ticks());
  // v is the central difference's half-step velocity, at t - dt/2
  const double t = s.time() - 0.5 * s.last_step();
  // a uniform free fall does not strain the web: everything at v = v0 - g t, a = -g
  EXPECT_NEAR(b.acceleration[2], -9.81, 1e-9);
  EXPECT_NEAR(b.v_cg[2], -2.0 - 9.81 * t, 1e-9);
  for (std::size_t n = 0; n < m.nodes(); ++n)
    if (m.body[n] < 0) {
      EXPECT_NEAR(m.v[n][2], -2.0 - 9.81 * t, 1e-9) << "node " << n;
    }
  EXPECT_LT(s.energies().balance_error(), 1e-6);
}

TEST(Trolley, TieNeedsTheRotationsFixed) {
  EXPECT_THROW(Solver<3>(load_case_string(trolley("[x, y]"), "trolley.yaml")), wavestrike::common::CaseError);
}

namespace {
// A simply supported plate (x in [0, a], y in [0, b]) under its weight: the full plate, and its half
// x in [0, a/2] with a symmetry plane at x = a/2.
std::string plate(bool half) {
  const std::string ax = half ? "0.5" : "1.0", nx = half ? "6" : "12";
  std::string t = "case: sym\ndimension: 3\ngravity: [0, 0, -20000.0]\ntime: {end: 1.0, output_interval: 1.0}\n"
                  "materials:\n  al: {type: j2, density: 2700.0, youngs_modulus: 7.0e10, poisson_ratio: 0.33, yield_stress: 2.0e8}\n"
                  "parts:\n  - {name: p, type: shell, material: al, thickness: 0.002,\n"
                  "     plate: {corner: [0, 0, 0], edge1: [" + ax + ", 0, 0], edge2: [0, 0.6, 0], elements: [" + nx + ", 7]}}\n"
                  "boundary:\n  - {box: {min: [0, 0, 0], max: [0, 0.6, 0]}, fix: [x, y, z]}\n"
                  "  - {box: {min: [0, 0, 0], max: [1, 0, 0]}, fix: [z]}\n"
                  "  - {box: {min: [0, 0.6, 0], max: [1, 0.6, 0]}, fix: [z]}\n";
  if (half)
    t += "symmetry:\n  - {plane: x, at: 0.5}\n";
  else
    t += "  - {box: {min: [1, 0, 0], max: [1, 0.6, 0]}, fix: [x, y, z]}\n";
  return t;
}
}  // namespace

TEST(Symmetry, HalfPlateWithItsSymmetryPlaneMatchesTheFullPlate) {
  Solver<3> full(load_case_string(plate(false), "full.yaml")), half(load_case_string(plate(true), "half.yaml"));
  // the same step on both (the full plate's elements are the half's, so their stable steps agree)
  ASSERT_EQ(full.stable_step_ticks(), half.stable_step_ticks());
  for (int k = 0; k < 1500; ++k) {
    const auto dt = full.stable_step_ticks();
    full.step_ticks(dt);
    half.step_ticks(dt);
  }
  ASSERT_GT(full.energies().plastic, 0.0);  // into plastic flow: the condition holds beyond the elastic range
  // every node of the half is at its position in the full plate
  int compared = 0;
  double scale = 0, worst = 0;
  for (std::size_t i = 0; i < half.model().nodes(); ++i)
    for (std::size_t j = 0; j < full.model().nodes(); ++j)
      if ((half.model().x0[i] - full.model().x0[j]).norm() < 1e-9) {
        scale = std::max(scale, std::abs(full.model().x[j][2]));
        worst = std::max(worst, (half.model().x[i] - full.model().x[j]).norm());
        ++compared;
      }
  EXPECT_EQ(compared, static_cast<int>(half.model().nodes()));
  ASSERT_GT(scale, 1e-4);
  EXPECT_LT(worst, 1e-9 * std::max(1.0, scale * 1e3));
  EXPECT_NEAR(2 * half.energies().plastic, full.energies().plastic, 1e-9 * full.energies().plastic);
}

// A node two contact parts share (the keel of a wedge made of two beams) is one interface node with both
// parts' tributary lengths: the coupling protocol refuses a node id twice.
TEST(Interface, NodeSharedByTwoContactPartsJoinsOnce) {
  const std::string text =
      "case: two_panels\ndimension: 2\ntime: {end: 1.0e-3, output_interval: 1.0e-3}\n"
      "materials:\n  al: {type: elastic, density: 2700.0, youngs_modulus: 6.75e10, poisson_ratio: 0.34}\n"
      "parts:\n"
      "  - {name: left, type: beam, material: al, thickness: 0.04, contact: true,\n"
      "     line: {from: [-0.6, 0.1], to: [0.0, 0.0], elements: 4}}\n"
      "  - {name: right, type: beam, material: al, thickness: 0.04, contact: true,\n"
      "     line: {from: [0.0, 0.0], to: [0.6, 0.1], elements: 4}}\n";
  Solver<2> s(load_case_string(text, "two_panels.yaml"));
  const auto& ids = s.interface_nodes();
  ASSERT_EQ(ids.size(), 9u);  // 5 + 5 nodes, the keel once
  const double element = std::hypot(0.6, 0.1) / 4;
  double total = 0;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    total += s.interface_area()[k];
    const auto& x = s.model().x[ids[k]];
    if (std::abs(x[0]) < 1e-12 && std::abs(x[1]) < 1e-12) {
      EXPECT_NEAR(s.interface_area()[k], element, 1e-12);
    }
  }
  EXPECT_NEAR(total, 8 * element, 1e-12);
  EXPECT_EQ(s.interface_facets().size(), 16u);  // 8 segments
}
