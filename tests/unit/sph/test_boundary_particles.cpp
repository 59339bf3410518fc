// Boundary particles of a structure (`interface: boundary_particles`, sph/boundary_particles.hpp).
// References: the geometry of an inward offset (each layer at (k + 1/2) dp from the surface, the
// particles at the particle spacing along it), the invariance of affine weights under a rigid motion,
// and Newton's third law with central pair forces: the force and the moment the fluid receives from the
// body are the exact opposite of those sent to the nodes (conservation of linear and angular momentum).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <numbers>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/sph/boundary_particles.hpp"
#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/solver.hpp"

namespace {

using namespace wavestrike;
using namespace wavestrike::sph;
using V2 = Vec<2>;

/// Nodes of the square [x0, x0 + a]^2 at `spacing`, counter-clockwise (or clockwise), as the FE's rigid
/// polygon writes them: each edge from its first vertex, the last vertex left to the next edge.
std::vector<V2> square_nodes(V2 x0, double a, double spacing, bool clockwise = false) {
  std::vector<V2> v{x0, x0 + V2(a, 0), x0 + V2(a, a), x0 + V2(0, a)};
  if (clockwise) std::reverse(v.begin(), v.end());
  std::vector<V2> out;
  for (int e = 0; e < 4; ++e) {
    const V2 p = v[e], q = v[(e + 1) % 4];
    const int n = static_cast<int>(std::ceil(a / spacing - 1e-9));
    for (int k = 0; k < n; ++k) out.push_back(p + (q - p) * (double(k) / n));
  }
  return out;
}

double distance_to_square(const V2& q, V2 x0, double a) {
  const V2 r = q - x0;
  return std::min({r[0], a - r[0], r[1], a - r[1]});  // q inside
}

TEST(BoundaryParticles, SquareLayersSitAtHalfSpacingsInsideTheSurfaceAtTheParticleSpacing) {
  const double a = 0.1, dp = 0.005;
  for (bool cw : {false, true}) {
    const auto nodes = square_nodes(V2(0.2, 0.3), a, dp / 4, cw);
    const auto layout = boundary_particle_layout<2>(nodes, dp, 3);
    EXPECT_EQ(layout.loops, 1u);
    // Layer k is the square of side a - (2k + 1) dp: 4 (a - (2k+1) dp) / dp particles.
    EXPECT_EQ(layout.size(), 76u + 68u + 60u);
    std::vector<V2> x;
    for (std::size_t k = 0; k < layout.size(); ++k) {
      V2 q = V2::Zero();
      double wsum = 0;
      for (int m = 0; m < 3; ++m) {
        q += layout.weights[k][m] * nodes[layout.nodes[k][m]];
        wsum += layout.weights[k][m];
      }
      EXPECT_NEAR(wsum, 1.0, 1e-12);
      const double d = distance_to_square(q, V2(0.2, 0.3), a);
      const double layer = d / dp - 0.5;
      EXPECT_NEAR(layer, std::round(layer), 1e-6) << "particle " << k << " at depth " << d;
      x.push_back(q);
    }
    // No two particles closer than 0.7 dp (the corners are cut, not doubled) and every one has a
    // neighbour in its layer at dp within 2 %.
    for (std::size_t i = 0; i < x.size(); ++i) {
      double nearest = 1e9;
      for (std::size_t j = 0; j < x.size(); ++j)
        if (j != i) nearest = std::min(nearest, (x[i] - x[j]).norm());
      EXPECT_GT(nearest, 0.7 * dp);
      EXPECT_LT(nearest, 1.02 * dp);
    }
  }
}

TEST(BoundaryParticles, RigidMotionOfTheNodesMovesTheParticlesRigidly) {
  const double dp = 0.01;
  // A circle of radius 0.1 with nodes at dp/4, as the FE writes a rigid circle.
  std::vector<V2> nodes;
  const int n = static_cast<int>(std::ceil(2 * std::numbers::pi * 0.1 / (dp / 4)));
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    nodes.push_back(V2(0.5 + 0.1 * std::cos(t), 0.4 + 0.1 * std::sin(t)));
  }
  const auto layout = boundary_particle_layout<2>(nodes, dp, 3);
  // Layer radii 0.095, 0.085, 0.075: about 2 pi r / dp particles each.
  EXPECT_NEAR(static_cast<double>(layout.size()), 2 * std::numbers::pi * (0.095 + 0.085 + 0.075) / dp, 3.0);
  const double th = 0.7;
  Eigen::Matrix2d R;
  R << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
  const V2 shift(0.03, -0.2);
  const double omega = 1.3;
  const V2 vc(0.4, -0.1), c(0.5, 0.4);
  for (std::size_t k = 0; k < layout.size(); ++k) {
    V2 x = V2::Zero(), y = V2::Zero(), v = V2::Zero();
    for (int m = 0; m < 3; ++m) {
      const V2 xn = nodes[layout.nodes[k][m]];
      const V2 r = xn - c;
      x += layout.weights[k][m] * xn;
      y += layout.weights[k][m] * (R * xn + shift);
      v += layout.weights[k][m] * (vc + omega * V2(-r[1], r[0]));  // rigid velocity of the node
    }
    EXPECT_LT((y - (R * x + shift)).norm(), 1e-12);
    const V2 r = x - c;
    EXPECT_LT((v - (vc + omega * V2(-r[1], r[0]))).norm(), 1e-12);
    EXPECT_NEAR(r.norm(), 0.1 - dp * (std::round((0.1 - r.norm()) / dp - 0.5) + 0.5), 1e-3 * dp);
  }
}

TEST(BoundaryParticles, AnOpenLineOfNodesIsRefused) {
  std::vector<V2> nodes;
  for (int i = 0; i < 40; ++i) nodes.push_back(V2(0.0025 * i, 0.0));
  EXPECT_THROW(boundary_particle_layout<2>(nodes, 0.01, 3), std::invalid_argument);
}

SphCase body_case() {
  const std::string text = R"(
name: boundary_particles
dimension: 2
time: {end: 1.0, output_interval: 0.1}
fluid: {density: 1000, sound_speed: 20, gravity: [0, 0]}
numerics: {particle_spacing: 0.01, h_over_dp: 1.3}
geometry:
  domain: {min: [-0.1, -0.1], max: [0.5, 0.5]}
  fluid:
    - difference:
        - box: {min: [0, 0], max: [0.4, 0.4]}
        - polygon: {points: [[0.15, 0.15], [0.25, 0.16], [0.24, 0.26], [0.14, 0.25]]}
contact: {stiffness: 2000.0, exponent: 4, dp_avg: 0.01}
interface: boundary_particles
structure: {backend: fe}
)";
  return parse_sph_case(common::CaseNode::load_string(text, "boundary_particles.yaml"));
}

InterfaceNodes<2> tilted_square_nodes() {
  const std::vector<V2> corner{V2(0.15, 0.15), V2(0.25, 0.16), V2(0.24, 0.26), V2(0.14, 0.25)};
  InterfaceNodes<2> nodes;
  for (int e = 0; e < 4; ++e)
    for (int k = 0; k < 20; ++k) {
      const V2 x = corner[e] + (corner[(e + 1) % 4] - corner[e]) * (k / 20.0);
      nodes.x.push_back(x);
      nodes.v.push_back(V2(0.05, -0.02) + 0.8 * V2(-(x[1] - 0.2), x[0] - 0.2));  // translating and turning
      nodes.volume.push_back(1e-4);
    }
  return nodes;
}

/// Fluid moving and compressed unevenly around the body (so pressure and viscosity both act).
void stir(Solver<2>& s) {
  auto& p = s.mutable_particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) {
      const V2 x = p.x[i];
      p.rho[i] = 1000.0 * (1.0 + 0.004 * std::sin(31 * x[0]) * std::cos(17 * x[1]) + 0.003);
      p.v[i] = V2(0.3 * std::sin(13 * x[1]), -0.2 * std::cos(11 * x[0]));
    }
}

// No gravity, no walls: every force on the fluid is a pair force, fluid-fluid ones cancel in pairs, so
// sum m_i a_i over the fluid is minus the force sent to the nodes, and the same for the moments (the
// pair forces are central, along x_i - x_j, and each node force is placed so that it keeps the
// particle's moment).
TEST(BoundaryParticles, FluidAndNodesReceiveEqualAndOppositeForceAndMoment) {
  const SphCase c = body_case();
  Solver<2> s(c, build_particles<2>(c));
  stir(s);
  InterfaceNodes<2> nodes = tilted_square_nodes();
  s.set_interface_nodes(&nodes);
  s.update_contact();
  ASSERT_EQ(s.boundary_particle_count(), 36u + 28u + 20u);  // side 0.1005 m: 4 (a - (2k+1) dp) / dp
  const auto& p = s.particles();
  V2 on_fluid = V2::Zero(), on_nodes = V2::Zero();
  double m_fluid = 0, m_nodes = 0, scale = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) {
      const V2 f = p.mass[i] * p.a[i];
      on_fluid += f;
      m_fluid += p.x[i][0] * f[1] - p.x[i][1] * f[0];
      scale += f.norm();
    }
  for (std::size_t j = 0; j < nodes.size(); ++j) {
    on_nodes += nodes.force[j];
    m_nodes += nodes.x[j][0] * nodes.force[j][1] - nodes.x[j][1] * nodes.force[j][0];
  }
  ASSERT_GT(on_nodes.norm(), 1e-3 * scale);  // the body does take part
  EXPECT_LT((on_fluid + on_nodes).norm(), 1e-12 * scale) << on_fluid.transpose() << " / " << on_nodes.transpose();
  EXPECT_LT(std::abs(m_fluid + m_nodes), 1e-12 * scale);
}

// The boundary particles' pressure (Adami) and the forces do not depend on the thread count.
TEST(BoundaryParticles, ForcesDoNotDependOnTheThreadCount) {
  const SphCase c = body_case();
  std::vector<std::vector<V2>> result;
  const int threads_before = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Solver<2> s(c, build_particles<2>(c));
    stir(s);
    InterfaceNodes<2> nodes = tilted_square_nodes();
    s.set_interface_nodes(&nodes);
    s.update_contact();
    for (int k = 0; k < 5; ++k) {
      s.step(common::SimClock::to_ticks_nearest(0.5 * s.stable_time_step()));
      for (auto& x : nodes.x) x += 1e-4 * V2(0.05, -0.02);
      s.update_contact();
    }
    result.push_back(nodes.force);
  }
  omp_set_num_threads(threads_before);
  ASSERT_EQ(result[0].size(), result[1].size());
  for (std::size_t j = 0; j < result[0].size(); ++j) EXPECT_EQ(result[0][j], result[1][j]) << "node " << j;
}

}  // namespace
