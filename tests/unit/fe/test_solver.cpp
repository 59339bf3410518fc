// Solver<D> through its public seam: lumped mass and momentum, a spring-mass oscillator against its closed
// form, restart round trip, interface forces and their work, and thread-count independence.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "wavestrike/fe/case_spec.hpp"
#include "wavestrike/fe/io/probes.hpp"
#include "wavestrike/fe/solver.hpp"

using namespace wavestrike::fe;

namespace {
// A rigid square (2D) on a vertical spring to the ground: omega = sqrt(k/m).
const char* kOscillator = R"(case: osc
dimension: 2
time: {end: 1.0, output_interval: 0.1, max_step: 1.0e-4}
parts:
  - name: block
    type: rigid
    shape: {polygon: {points: [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]], node_spacing: 0.25}}
    mass: 4.0
    constraints: [{dofs: [x, rz]}]
springs:
  - {from: {at: [0.0, -0.5]}, stiffness: 400.0}
)";
}  // namespace

TEST(Solver, SpringMassOscillatorMatchesClosedForm) {
  auto spec = load_case_string(kOscillator, "osc.yaml");
  Solver<2> s(spec);
  // an initial velocity through a brief interface force is avoided: start with a displacement instead by
  // applying a constant interface force F and comparing with x(t) = F/k (1 - cos wt)
  const auto& ids = s.interface_nodes();
  std::vector<double> f(ids.size() * 2, 0.0);
  const double force = 8.0;  // spread over the nodes, total 8 N downwards
  for (std::size_t i = 0; i < ids.size(); ++i) f[2 * i + 1] = -force / ids.size();
  s.set_interface_forces(f);
  const double k = 400, m = 4, w = std::sqrt(k / m);
  const double dt = 1e-4;
  s.advance(dt, 5000);  // t = 0.5 s
  const double t = s.time();
  const double y_ref = -force / k * (1 - std::cos(w * t));
  const double y = s.model().bodies[0].x_cg[1];
  EXPECT_NEAR(y, y_ref, 1e-4 * force / k);
  // interface work = F * displacement; energy balance holds
  EXPECT_NEAR(s.energies().interface_work, force * (-y), 1e-3 * force * force / k);
  EXPECT_LT(s.energies().balance_error(), 1e-4);
}

TEST(Solver, RestartRoundTrip) {
  auto spec = load_case_string(kOscillator, "osc.yaml");
  Solver<2> a(spec), b(spec);
  std::vector<double> f(a.interface_nodes().size() * 2, -0.1);
  a.set_interface_forces(f);
  b.set_interface_forces(f);
  a.advance(1e-4, 300);
  const std::string path = ::testing::TempDir() + "/fe_restart_test.h5";
  a.write_restart(path);
  a.advance(1e-4, 200);
  b.read_restart(path);
  b.advance(1e-4, 200);
  EXPECT_EQ(a.time_ticks(), b.time_ticks());
  EXPECT_EQ(a.model().bodies[0].x_cg[1], b.model().bodies[0].x_cg[1]);  // bitwise
  EXPECT_EQ(a.energies().external_work, b.energies().external_work);
}

// Shells: the packed per-point state (stress, eps_bar) goes through the padded restart layout and back; a
// plate with 3 points through the thickness, yielding before the restart. (The states are compared right
// after the read: read_restart takes the stable step from the reading solver's element steps, so the steps
// after a shell restart are not those of the uninterrupted run.)
TEST(Solver, ShellRestartRoundTrip) {
  const std::string text =
      "case: shell_restart\ndimension: 3\ntime: {end: 1.0, output_interval: 1.0}\ngravity: [0, 0, -2000.0]\n"
      "materials:\n  mild: {type: j2, density: 7850.0, youngs_modulus: 2.1e11, poisson_ratio: 0.3, yield_stress: 2.5e8,"
      " hardening_modulus: 1.0e9}\nparts:\n  - {name: plate, type: shell, material: mild, thickness: 0.002,"
      " integration_points: 3,\n     plate: {corner: [0, 0, 0], edge1: [1, 0, 0], edge2: [0, 1, 0], elements: [8, 8]}}\n"
      "boundary:\n  - {box: {min: [0, 0, 0], max: [0, 1, 0]}, fix: [x, y, z]}\n"
      "  - {box: {min: [1, 0, 0], max: [1, 1, 0]}, fix: [z]}\n"
      "  - {box: {min: [0, 0, 0], max: [1, 0, 0]}, fix: [y, z]}\n"
      "  - {box: {min: [0, 1, 0], max: [1, 1, 0]}, fix: [z]}\n";
  const auto spec = load_case_string(text, "shell_restart.yaml");
  Solver<3> a(spec), b(spec);
  for (int k = 0; k < 300; ++k) a.step_ticks(a.stable_step_ticks());
  ASSERT_GT(a.energies().plastic, 0.0);  // the state to restore includes plastic strain
  const std::string path = ::testing::TempDir() + "/fe_shell_restart_test.h5";
  a.write_restart(path);
  b.read_restart(path);
  EXPECT_EQ(a.time_ticks(), b.time_ticks());
  for (std::size_t i = 0; i < a.model().nodes(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(a.model().x[i][k], b.model().x[i][k]) << "node " << i;  // bitwise
  EXPECT_EQ(a.energies().plastic, b.energies().plastic);
  EXPECT_EQ(a.model().shells.stress, b.model().shells.stress);
  EXPECT_EQ(a.model().shells.eps_bar, b.model().shells.eps_bar);
  EXPECT_EQ(a.model().shells.stress.size(), a.model().shells.size() * 3 * 5);  // packed: 3 points, 5 stresses
}

TEST(Solver, SubStepAboveCriticalIsRefused) {
  auto spec = load_case_string(kOscillator, "osc.yaml");
  Solver<2> s(spec);
  // critical step of the spring 2/omega = 0.2 s; max_step caps the stable step at 1e-4 s
  EXPECT_THROW(s.advance(1.0, 1), SolverFailure);
}

TEST(Solver, InterfaceNodesAndAreas) {
  auto spec = load_case_string(kOscillator, "osc.yaml");
  Solver<2> s(spec);
  EXPECT_EQ(s.interface_nodes().size(), 16u);  // 4 edges x 4 segments
  double perimeter = 0;
  for (double a : s.interface_area()) perimeter += a;
  EXPECT_NEAR(perimeter, 4.0, 1e-12);
  std::vector<double> x;
  s.positions(x);
  EXPECT_EQ(x.size(), 32u);
  EXPECT_THROW(s.set_interface_forces(std::vector<double>(3, 0.0)), std::invalid_argument);
}

#include <omp.h>

// Deterministic assembly: element forces are stored per element and gathered per node in a fixed order, so
// 1 and 2 threads give bitwise identical states (4096 shells: above the serial threshold kParallelMin).
TEST(Solver, OneAndTwoThreadsAreBitwiseIdentical) {
  const std::string text =
      "case: det\ndimension: 3\ntime: {end: 1.0, output_interval: 1.0}\ngravity: [0, 0, -2000.0]\n"
      "materials:\n  mild: {type: j2, density: 7850.0, youngs_modulus: 2.1e11, poisson_ratio: 0.3, yield_stress: 2.5e8,"
      " hardening_modulus: 1.0e9}\nparts:\n  - {name: plate, type: shell, material: mild, thickness: 0.002,\n"
      "     plate: {corner: [0, 0, 0], edge1: [1, 0, 0], edge2: [0, 1, 0], elements: [64, 64]}}\n"
      "boundary:\n  - {box: {min: [0, 0, 0], max: [0, 1, 0]}, fix: [x, y, z]}\n"
      "  - {box: {min: [1, 0, 0], max: [1, 1, 0]}, fix: [z]}\n";
  const auto spec = load_case_string(text, "det.yaml");
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    Solver<3> s(spec);
    for (int k = 0; k < 60; ++k) s.step_ticks(s.stable_step_ticks());
    return std::make_pair(s.model().x, s.energies());
  };
  const auto a = run(1), b = run(2);
  ASSERT_EQ(a.first.size(), b.first.size());
  for (std::size_t i = 0; i < a.first.size(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(a.first[i][k], b.first[i][k]) << "node " << i;
  // every energy: the nodal sums are in fixed chunks (4225 nodes: five chunks), the element sums likewise
  EXPECT_EQ(a.second.internal, b.second.internal);
  EXPECT_EQ(a.second.kinetic, b.second.kinetic);
  EXPECT_EQ(a.second.external_work, b.second.external_work);
  EXPECT_EQ(a.second.hourglass, b.second.hourglass);
  EXPECT_EQ(a.second.plastic, b.second.plastic);
  EXPECT_EQ(a.second.damping_work, b.second.damping_work);
  EXPECT_EQ(a.second.initial, b.second.initial);
  EXPECT_GT(a.second.internal, 0.0);
  EXPECT_GT(a.second.kinetic, 0.0);
}

// The body probes `interface_force` and `interface_moment`: the coupling partner's force on a rigid body
// and its moment about the centre of mass. Reference: the lever rule for a force on one corner of the
// square (moment = r x F about the centre), and zero moment for equal forces on every node of the
// symmetric square.
TEST(Solver, InterfaceForceAndMomentProbes) {
  const std::string text = std::string(kOscillator) +
                           "probes:\n"
                           "  - {name: fy, body: block, quantity: interface_force, component: y}\n"
                           "  - {name: fx, body: block, quantity: interface_force, component: x}\n"
                           "  - {name: mz, body: block, quantity: interface_moment}\n";
  const auto spec = load_case_string(text, "probes.yaml");
  Solver<2> s(spec);
  const Probe<2> fy(spec.probes[0], s), fx(spec.probes[1], s), mz(spec.probes[2], s);
  EXPECT_EQ(mz.unit(), "N m");
  EXPECT_EQ(fy.unit(), "N");
  const auto& ids = s.interface_nodes();
  const auto& x = s.model().x;
  std::vector<double> f(ids.size() * 2, 0.0);
  // 3 N up and 2 N to the left at the corner (0.5, -0.5): M = 0.5 * 3 - (-0.5) * (-2) = 0.5 N m
  std::size_t corner = ids.size();
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (std::abs(x[ids[i]][0] - 0.5) < 1e-12 && std::abs(x[ids[i]][1] + 0.5) < 1e-12) corner = i;
  ASSERT_LT(corner, ids.size());
  f[2 * corner] = -2.0;
  f[2 * corner + 1] = 3.0;
  s.set_interface_forces(f);
  EXPECT_NEAR(fy.sample(s), 3.0, 1e-12);
  EXPECT_NEAR(fx.sample(s), -2.0, 1e-12);
  EXPECT_NEAR(mz.sample(s), 0.5, 1e-12);
  // the same total spread over all the nodes of the square: no moment about its centre
  for (std::size_t i = 0; i < ids.size(); ++i) {
    f[2 * i] = -2.0 / ids.size();
    f[2 * i + 1] = 3.0 / ids.size();
  }
  s.set_interface_forces(f);
  EXPECT_NEAR(fy.sample(s), 3.0, 1e-12);
  EXPECT_NEAR(mz.sample(s), 0.0, 1e-12);
}

// A clamped end driven at a velocity (`fix: [x, y, rz], velocity: [...]`, as the elastic wedge's panel ends):
// the velocity drives the translations and the rotation stays fixed. Before the fix the prescribed dofs
// included rz, which took it out of the fixed set while nothing drove it, so the end turned freely: a
// cantilever dragged sideways at its clamped end then bends with a zero slope there (clamped) only if rz is
// held. The reference is the boundary condition itself: omega = 0 and rotation = 0 at that node, while the
// pinned variant (fix: [x, y]) does turn.
namespace {
std::string dragged_cantilever(const char* fix) {
  return std::string("case: drag\ndimension: 2\ntime: {end: 0.01, output_interval: 0.01, max_step: 1.0e-5}\n"
                     "materials:\n  al: {type: elastic, density: 2700, youngs_modulus: 7.0e10, poisson_ratio: 0.3}\n"
                     "parts:\n  - {name: beam, type: beam, material: al, line: {from: [0, 0], to: [1, 0], elements: 20},"
                     " thickness: 0.01}\n"
                     "boundary:\n  - {at: [0, 0], fix: ") +
         fix + ", velocity: [0, -1]}\n";
}
double end_rotation_after(const char* fix) {
  wavestrike::fe::Solver<2> s(load_case_string(dragged_cantilever(fix), "drag.yaml"));
  while (s.time() < 0.005) s.step_ticks(s.stable_step_ticks());
  const auto& m = s.model();
  for (std::size_t n = 0; n < m.nodes(); ++n)
    if (m.x0[n].norm() < 1e-12) return std::abs(m.rot[n][0]) + std::abs(m.omega[n][0]);
  return -1;
}
}  // namespace

TEST(Solver, DrivenClampedEndKeepsItsRotationFixed) {
  EXPECT_EQ(end_rotation_after("[x, y, rz]"), 0.0);
  EXPECT_GT(end_rotation_after("[x, y]"), 1e-4);  // the pinned end turns: the test can tell them apart
}
