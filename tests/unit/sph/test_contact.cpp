// Particle-node contact (Cranfield contact potential, sph/contact.hpp). References: the closed-form
// force of one particle-node pair, f = -V_i V_j K n W^(n-1) / W(dp_avg)^n grad_i W (DESIGN.md), and
// Newton's third law: the forces on the nodes are the exact opposite of those on the particles.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/kernels.hpp"
#include "wavestrike/sph/solver.hpp"

namespace {

using namespace wavestrike;
using namespace wavestrike::sph;

SphCase contact_case(const std::string& fluid_box) {
  const std::string text = R"(
name: contact
dimension: 2
time: {end: 1.0, output_interval: 0.1}
fluid: {density: 1000, sound_speed: 20, gravity: [0, 0]}
numerics: {particle_spacing: 0.01, h_over_dp: 1.3}
geometry:
  domain: {min: [-0.1, -0.1], max: [0.3, 0.3]}
  fluid:
    - box: )" + fluid_box + R"(
contact: {stiffness: 2000.0, exponent: 4, dp_avg: 0.01}
)";
  return parse_sph_case(common::CaseNode::load_string(text, "contact.yaml"));
}

// One particle at (0.005, 0.005) and one node below it: the force on the node is the closed form.
TEST(Contact, SinglePairMatchesTheClosedForm) {
  const SphCase c = contact_case("{min: [0, 0], max: [0.01, 0.01]}");
  Solver<2> s(c, build_particles<2>(c));
  ASSERT_EQ(s.particles().size(), 1u);
  InterfaceNodes<2> nodes;
  nodes.x = {Vec<2>(0.008, -0.006)};
  nodes.v = {Vec<2>::Zero()};
  nodes.volume = {0.5e-4};
  s.set_interface_nodes(&nodes);
  const Vec<2> a_before = s.particles().a[0];
  s.update_contact();
  const CubicSpline<2> k(c.h());
  const Vec<2> dx = s.particles().x[0] - nodes.x[0];
  const double r = dx.norm();
  ASSERT_LT(r, 2 * c.h());
  const double vi = s.particles().mass[0] / s.particles().rho[0];
  const double n = 4, K = 2000.0, w = k.value(r), w0 = k.value(0.01);
  const Vec<2> f_particle = (-vi * 0.5e-4 * K * n * std::pow(w, n - 1) / std::pow(w0, n) * k.grad_factor(r)) * dx;
  for (int d = 0; d < 2; ++d) {
    EXPECT_NEAR(nodes.force[0][d], -f_particle[d], 1e-12 * f_particle.norm());
    EXPECT_NEAR(s.particles().mass[0] * (s.particles().a[0][d] - a_before[d]), f_particle[d], 1e-9 * f_particle.norm());
  }
  // It pushes the pair apart: the particle away from the node.
  EXPECT_GT(f_particle.dot(dx), 0.0);
}

// A block of fluid with a row of nodes under it: the sum of the node forces is minus the sum of the
// contact forces on the particles, and every node is pushed down, away from the water.
TEST(Contact, ForcesAreEqualAndOpposite) {
  const SphCase c = contact_case("{min: [0, 0], max: [0.1, 0.05]}");
  Solver<2> s(c, build_particles<2>(c));
  std::vector<Vec<2>> a0 = s.particles().a;
  InterfaceNodes<2> nodes;
  for (int k = 0; k < 12; ++k) {
    nodes.x.push_back(Vec<2>(-0.005 + 0.01 * k, -0.004));
    nodes.v.push_back(Vec<2>::Zero());
    nodes.volume.push_back(1e-4);
  }
  s.set_interface_nodes(&nodes);
  s.update_contact();
  Vec<2> on_particles = Vec<2>::Zero(), on_nodes = Vec<2>::Zero();
  for (std::size_t i = 0; i < s.particles().size(); ++i)
    on_particles += s.particles().mass[i] * (s.particles().a[i] - a0[i]);
  for (const auto& f : nodes.force) {
    on_nodes += f;
    EXPECT_LE(f[1], 0.0);
  }
  ASSERT_GT(on_nodes.norm(), 0.0);
  EXPECT_LT((on_particles + on_nodes).norm(), 1e-9 * on_nodes.norm());
}

// contact: {gap, design_pressure} sets K so that a particle gap*dp from a flat wall of nodes is held by
// the pressure force p dp^(D-1). Checked with the solver's own discrete contact pass on one particle
// over a wall of nodes much denser than the particles (spacing dp/20 in 2D, dp/10 in 3D), each node
// carrying volume = its tributary area x dp_avg as the FE side gives it.
// The normal contact force on one particle `distance` above a flat, dense wall of nodes, the particle's
// pressure set to `pressure` through its density (Tait: rho = rho0 (1 + 7 p / (rho0 c0^2))^(1/7)).
// Returns {force along the wall normal, force along the wall, the particle's volume m/rho / dp^D}.
template <int D>
std::array<double, 3> wall_contact_force(const std::string& contact, double distance, double pressure) {
  const double dp = 0.01;
  const std::string dom = D == 2 ? "{min: [-0.1, -0.1], max: [0.1, 0.1]}" : "{min: [-0.1, -0.1, -0.1], max: [0.1, 0.1, 0.1]}";
  const std::string box = D == 2 ? "{min: [0, 0], max: [0.01, 0.01]}" : "{min: [0, 0, 0], max: [0.01, 0.01, 0.01]}";
  const std::string text = "name: gap\ndimension: " + std::to_string(D) +
                           "\ntime: {end: 1.0, output_interval: 0.1}\n"
                           "fluid: {density: 1000, sound_speed: 20, gravity: [" + (D == 2 ? "0, 0" : "0, 0, 0") +
                           "]}\nnumerics: {particle_spacing: 0.01, h_over_dp: 1.3}\ngeometry:\n  domain: " + dom +
                           "\n  fluid:\n    - box: " + box + "\ncontact: " + contact + "\n";
  const SphCase c = parse_sph_case(common::CaseNode::load_string(text, "gap.yaml"));
  EXPECT_GT(c.contact.stiffness, 0.0);
  Solver<D> s(c, build_particles<D>(c));
  EXPECT_EQ(s.particles().size(), 1u);
  if (pressure != 0) {
    s.mutable_particles().rho[0] = 1000.0 * std::pow(1 + 7 * pressure / (1000.0 * 20 * 20), 1.0 / 7);
    s.refresh_rates();
    EXPECT_NEAR(s.particles().p[0], pressure, 1e-9 * pressure);
  }
  const Vec<D> xp = s.particles().x[0];
  const double spacing = D == 2 ? dp / 20 : dp / 10, reach = 2 * c.h() + spacing;
  const int m = static_cast<int>(std::ceil(reach / spacing));
  InterfaceNodes<D> nodes;
  for (int a = -m; a <= m; ++a)
    for (int b = (D == 2 ? 0 : -m); b <= (D == 2 ? 0 : m); ++b) {
      Vec<D> x = xp;
      x[0] += a * spacing;
      if (D == 3) x[1] += b * spacing;
      x[D - 1] -= distance;  // the wall is a plane below the particle
      nodes.x.push_back(x);
      nodes.v.push_back(Vec<D>::Zero());
      nodes.volume.push_back(std::pow(spacing, D - 1) * c.contact.dp_avg);
    }
  s.set_interface_nodes(&nodes);
  const Vec<D> a0 = s.particles().a[0];
  s.update_contact();
  const Vec<D> f = s.particles().mass[0] * (s.particles().a[0] - a0);
  return {f[D - 1], f[0], s.particles().mass[0] / s.particles().rho[0] / std::pow(dp, D)};
}

// contact: {gap, design_pressure} sets K so that a particle gap*dp from a flat wall of nodes is held by
// the pressure force p dp^(D-1). Checked with the solver's own discrete contact pass on one particle
// over a wall of nodes much denser than the particles (spacing dp/20 in 2D, dp/10 in 3D), each node
// carrying volume = its tributary area x dp_avg as the FE side gives it.
template <int D>
void check_gap_stiffness() {
  const double dp = 0.01, p = 500.0;
  const auto f = wall_contact_force<D>("{exponent: 12, dp_avg: 0.01, gap: 0.75, design_pressure: 500}", 0.75 * dp, 0.0);
  const double expected = p * std::pow(dp, D - 1);
  EXPECT_NEAR(f[0], expected, 2e-3 * expected);  // pushed away from the wall (+ along the last axis)
  EXPECT_NEAR(f[1], 0.0, 1e-9 * expected);
}

// scaling: pressure: the layer holds a particle at the gap with its own pressure force p dp^(D-1) at
// every pressure (the issue-11 requirement that the gap not depend on depth), not only at the design
// pressure. The particle's volume m/rho enters the force, so the closed form carries rho0/rho.
template <int D>
void check_pressure_scaled_gap() {
  const double dp = 0.01;
  const std::string scaled = "{exponent: 12, dp_avg: 0.01, gap: 0.75, design_pressure: 500, scaling: pressure}";
  for (const double p : {60.0, 500.0, 4000.0}) {
    const auto f = wall_contact_force<D>(scaled, 0.75 * dp, p);
    const double expected = p * std::pow(dp, D - 1) * f[2];
    EXPECT_NEAR(f[0], expected, 2e-3 * expected) << "pressure " << p << " Pa";
  }
  // Below the floor (default design_pressure / 10 = 50 Pa) the floor's force holds it.
  const auto floor = wall_contact_force<D>(scaled, 0.75 * dp, 0.0);
  EXPECT_NEAR(floor[0], 50.0 * std::pow(dp, D - 1), 2e-3 * 50.0 * std::pow(dp, D - 1));
}

// The penetration guard, pair by pair: a particle at the floor's pressure and one node. Closer to the node
// than the peak of the layer's force (contact_layer_capacity), the pair has the unscaled K; farther,
// K x floor / design_pressure. A fast particle with little pressure (the fluid's sums do not see the body)
// driven into the layer is thus still pushed back with the design stiffness.
TEST(Contact, PressureScaledStiffnessKeepsTheDesignStiffnessInsideThePeak) {
  auto pair_force = [](const std::string& scaling, double r) {
    const std::string text = "name: guard\ndimension: 2\ntime: {end: 1.0, output_interval: 0.1}\n"
                             "fluid: {density: 1000, sound_speed: 20, gravity: [0, 0]}\n"
                             "numerics: {particle_spacing: 0.01, h_over_dp: 1.3}\n"
                             "geometry:\n  domain: {min: [-0.1, -0.1], max: [0.1, 0.1]}\n"
                             "  fluid:\n    - box: {min: [0, 0], max: [0.01, 0.01]}\n"
                             "contact: {exponent: 12, dp_avg: 0.01, gap: 0.75, design_pressure: 500" + scaling + "}\n";
    const SphCase c = parse_sph_case(common::CaseNode::load_string(text, "guard.yaml"));
    Solver<2> s(c, build_particles<2>(c));
    InterfaceNodes<2> nodes;
    nodes.x = {s.particles().x[0] - Vec<2>(0, r)};
    nodes.v = {Vec<2>::Zero()};
    nodes.volume = {0.25e-4};
    s.set_interface_nodes(&nodes);
    s.update_contact();
    return std::make_pair(nodes.force[0][1], c.contact_capacity.peak_distance);
  };
  const auto [inside_constant, peak] = pair_force("", 0.2e-2);
  ASSERT_GT(peak, 0.2e-2);
  ASSERT_LT(peak, 0.6e-2);
  const double inside_scaled = pair_force(", scaling: pressure", 0.2e-2).first;
  EXPECT_LT(inside_constant, 0.0);  // the node is pushed away from the particle (down)
  EXPECT_EQ(inside_scaled, inside_constant);
  const double outside_constant = pair_force("", 0.6e-2).first;
  const double outside_scaled = pair_force(", scaling: pressure", 0.6e-2).first;
  EXPECT_NEAR(outside_scaled, 0.1 * outside_constant, 1e-12 * std::abs(outside_constant));
}

TEST(Contact, StiffnessFromGapHoldsAParticleAtThePressureForce2D) { check_gap_stiffness<2>(); }
TEST(Contact, StiffnessFromGapHoldsAParticleAtThePressureForce3D) { check_gap_stiffness<3>(); }
TEST(Contact, PressureScaledStiffnessHoldsTheGapAtEveryPressure2D) { check_pressure_scaled_gap<2>(); }
TEST(Contact, PressureScaledStiffnessHoldsTheGapAtEveryPressure3D) { check_pressure_scaled_gap<3>(); }

// A contact section the parser must refuse, naming the file and line (`at`) and saying why (`why`).
void expect_contact_refused(const std::string& contact, const std::string& at, const std::string& why) {
  const std::string text = R"(
name: refused
dimension: 2
time: {end: 1.0, output_interval: 0.1}
fluid: {density: 1000, sound_speed: 20, gravity: [0, 0]}
numerics: {particle_spacing: 0.01}
geometry:
  domain: {min: [-0.1, -0.1], max: [0.3, 0.3]}
  fluid:
    - box: {min: [0, 0], max: [0.1, 0.1]}
)" + contact;
  try {
    parse_sph_case(common::CaseNode::load_string(text, "refused.yaml"));
    FAIL() << "accepted " << contact;
  } catch (const common::CaseError& e) {
    EXPECT_NE(std::string(e.what()).find(at), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
  }
}

TEST(Contact, PressureScalingNeedsTheGapForm) {
  expect_contact_refused("contact:\n  stiffness: 2000.0\n  scaling: pressure\n", "refused.yaml:13", "scaling");
}

TEST(Contact, GapAndStiffnessAreExclusive) {
  expect_contact_refused("contact: {stiffness: 2000.0, gap: 0.75, design_pressure: 500}\n", "refused.yaml:11", "not both");
}

}  // namespace
