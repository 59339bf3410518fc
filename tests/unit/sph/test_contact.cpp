// Particle-node contact (Cranfield contact potential, sph/contact.hpp). References: the closed-form
// force of one particle-node pair, f = -V_i V_j K n W^(n-1) / W(dp_avg)^n grad_i W (DESIGN.md), and
// Newton's third law: the forces on the nodes are the exact opposite of those on the particles.
#include <gtest/gtest.h>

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
template <int D>
void check_gap_stiffness() {
  const double dp = 0.01, gap = 0.75, p = 500.0;
  const std::string dom = D == 2 ? "{min: [-0.1, -0.1], max: [0.1, 0.1]}" : "{min: [-0.1, -0.1, -0.1], max: [0.1, 0.1, 0.1]}";
  const std::string box = D == 2 ? "{min: [0, 0], max: [0.01, 0.01]}" : "{min: [0, 0, 0], max: [0.01, 0.01, 0.01]}";
  const std::string text = "name: gap\ndimension: " + std::to_string(D) +
                           "\ntime: {end: 1.0, output_interval: 0.1}\n"
                           "fluid: {density: 1000, sound_speed: 20, gravity: [" + (D == 2 ? "0, 0" : "0, 0, 0") +
                           "]}\nnumerics: {particle_spacing: 0.01, h_over_dp: 1.3}\ngeometry:\n  domain: " + dom +
                           "\n  fluid:\n    - box: " + box +
                           "\ncontact: {exponent: 12, dp_avg: 0.01, gap: 0.75, design_pressure: 500}\n";
  const SphCase c = parse_sph_case(common::CaseNode::load_string(text, "gap.yaml"));
  ASSERT_GT(c.contact.stiffness, 0.0);
  Solver<D> s(c, build_particles<D>(c));
  ASSERT_EQ(s.particles().size(), 1u);
  const Vec<D> xp = s.particles().x[0];
  const double spacing = D == 2 ? dp / 20 : dp / 10, reach = 2 * c.h() + spacing;
  const int m = static_cast<int>(std::ceil(reach / spacing));
  InterfaceNodes<D> nodes;
  for (int a = -m; a <= m; ++a)
    for (int b = (D == 2 ? 0 : -m); b <= (D == 2 ? 0 : m); ++b) {
      Vec<D> x = xp;
      x[0] += a * spacing;
      if (D == 3) x[1] += b * spacing;
      x[D - 1] -= gap * dp;  // the wall is a plane below the particle
      nodes.x.push_back(x);
      nodes.v.push_back(Vec<D>::Zero());
      nodes.volume.push_back(std::pow(spacing, D - 1) * c.contact.dp_avg);
    }
  s.set_interface_nodes(&nodes);
  const Vec<D> a0 = s.particles().a[0];
  s.update_contact();
  const Vec<D> f = s.particles().mass[0] * (s.particles().a[0] - a0);
  const double expected = p * std::pow(dp, D - 1);
  EXPECT_NEAR(f[D - 1], expected, 2e-3 * expected);  // pushed away from the wall (+ along the last axis)
  EXPECT_NEAR(f[0], 0.0, 1e-9 * expected);
}

TEST(Contact, StiffnessFromGapHoldsAParticleAtThePressureForce2D) { check_gap_stiffness<2>(); }
TEST(Contact, StiffnessFromGapHoldsAParticleAtThePressureForce3D) { check_gap_stiffness<3>(); }

TEST(Contact, GapAndStiffnessAreExclusive) {
  const std::string text = R"(
name: both
dimension: 2
time: {end: 1.0, output_interval: 0.1}
fluid: {density: 1000, sound_speed: 20, gravity: [0, 0]}
numerics: {particle_spacing: 0.01}
geometry:
  domain: {min: [-0.1, -0.1], max: [0.3, 0.3]}
  fluid:
    - box: {min: [0, 0], max: [0.1, 0.1]}
contact: {stiffness: 2000.0, gap: 0.75, design_pressure: 500}
)";
  try {
    parse_sph_case(common::CaseNode::load_string(text, "both.yaml"));
    FAIL() << "accepted both stiffness and gap";
  } catch (const common::CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("both.yaml:11"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not both"), std::string::npos) << e.what();
  }
}

}  // namespace
