// RigidBody: the orientation drift (splitting of the free rotor) against an independent RK4 integration of
// Euler's equations for the body angular momentum, dPi/dt = Pi x (I^-1 Pi).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <numbers>
#include <utility>

#include "wavestrike/fe/case_spec.hpp"
#include "wavestrike/fe/model.hpp"
#include "wavestrike/fe/rigid/rigid_body.hpp"

using wavestrike::fe::RigidBody;

namespace {
Eigen::Vector3d euler_rhs(const Eigen::Vector3d& pi, const Eigen::Vector3d& inertia) {
  return pi.cross(pi.cwiseQuotient(inertia));
}
}  // namespace

TEST(RigidBody, FreeRotorMatchesEulerEquations) {
  RigidBody<3> b;
  b.principal_inertia = Eigen::Vector3d(0.375, 0.908, 1.133);
  b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  b.set_angular_velocity(Eigen::Vector3d(0.5, 0.4, 3.0));
  const Eigen::Vector3d l0 = b.angular_momentum;
  Eigen::Vector3d pi = b.orientation.toRotationMatrix().transpose() * l0;
  const double t_end = 5.0;
  const int n = 5000;
  const double dt = t_end / n;
  for (int i = 0; i < n; ++i) b.drift_rotation(dt);
  // reference: RK4 with 100x smaller steps (error ~ 1e-14)
  const int m = 500000;
  const double h = t_end / m;
  for (int i = 0; i < m; ++i) {
    const auto k1 = euler_rhs(pi, b.principal_inertia);
    const auto k2 = euler_rhs(pi + 0.5 * h * k1, b.principal_inertia);
    const auto k3 = euler_rhs(pi + 0.5 * h * k2, b.principal_inertia);
    const auto k4 = euler_rhs(pi + h * k3, b.principal_inertia);
    pi += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const Eigen::Vector3d pi_split = b.orientation.toRotationMatrix().transpose() * b.angular_momentum;
  // second-order splitting: error ~ (omega dt)^2 ~ 1e-5 relative over this horizon
  EXPECT_LT((pi_split - pi).norm() / pi.norm(), 1e-4);
  // the spatial angular momentum of the rotated body frame: Q Pi = L
  EXPECT_LT((b.orientation.toRotationMatrix() * pi_split - l0).norm() / l0.norm(), 1e-12);
}

TEST(RigidBody, Planar) {
  RigidBody<2> b;
  b.principal_inertia[0] = 2.0;
  b.set_angular_velocity(Eigen::Matrix<double, 1, 1>(0.5));
  EXPECT_DOUBLE_EQ(b.angular_momentum[0], 1.0);
  b.drift_rotation(2.0);
  EXPECT_DOUBLE_EQ(b.angle, 1.0);
  EXPECT_DOUBLE_EQ(b.rotational_energy(), 0.25);
}

namespace {
/// A 3D rigid body's interface facets (4 node indices each, a triangle repeating its third): the summed
/// area (0.5 |d1 x d2| is exact for planar quads and for triangles) and whether the surface is closed, every
/// edge shared by exactly two facets.
struct FacetSummary {
  std::size_t facets = 0;
  double area = 0;
  bool watertight = true;
  bool on_interface_nodes = true;
};
FacetSummary facet_summary(const wavestrike::fe::Model<3>& m) {
  FacetSummary out;
  const auto& f = m.interface_facets;
  out.facets = f.size() / 4;
  std::map<std::pair<int, int>, int> edges;
  for (std::size_t e = 0; e < out.facets; ++e) {
    const int* v = &f[4 * e];
    const auto& a = m.x0[v[0]];
    const auto& b = m.x0[v[1]];
    const auto& c = m.x0[v[2]];
    const auto& d = m.x0[v[3]];
    out.area += 0.5 * (c - a).cross(d - b).norm();
    const int nv = v[3] == v[2] ? 3 : 4;
    for (int k = 0; k < nv; ++k) {
      const int p = v[k], q = v[(k + 1) % nv];
      ++edges[{std::min(p, q), std::max(p, q)}];
    }
    for (int k = 0; k < 4; ++k)
      out.on_interface_nodes = out.on_interface_nodes &&
                               std::find(m.interface_nodes.begin(), m.interface_nodes.end(), v[k]) != m.interface_nodes.end();
  }
  for (const auto& [edge, count] : edges) out.watertight = out.watertight && count == 2;
  return out;
}

std::string rigid_3d_case(const std::string& shape) {
  return "case: t\ndimension: 3\ntime: {end: 1.0, output_interval: 0.1}\nparts:\n"
         "  - {name: b, type: rigid, mass: 10.0, shape: {" + shape + "}}\n";
}
}  // namespace

// 3D rigid bodies send their closed surface to the water (the crossing monitor's facets).
TEST(RigidSurface3D, CylinderFacetsCloseTheSurfaceWithThePrismsArea) {
  // node spacing 0.4: nt = ceil(2 pi 1.5 / 0.4) = 24 around, nz = 5 along, nr = 4 rings
  const double r = 1.5, len = 2.0;
  const int nt = 24;
  const auto m = wavestrike::fe::build_model<3>(wavestrike::fe::load_case_string(
      rigid_3d_case("cylinder: {centre: [1, 2, 3], radius: 1.5, length: 2.0, node_spacing: 0.4}"), "c.yaml"));
  const auto s = facet_summary(m);
  EXPECT_EQ(s.facets, static_cast<std::size_t>(nt * 5 + 2 * nt * 4));
  EXPECT_TRUE(s.watertight);
  EXPECT_TRUE(s.on_interface_nodes);
  // the inscribed prism: nt flat side strips of chord 2 r sin(pi / nt), two regular nt-gons
  const double exact = nt * 2 * r * std::sin(std::numbers::pi / nt) * len + 2 * 0.5 * nt * r * r * std::sin(2 * std::numbers::pi / nt);
  EXPECT_NEAR(s.area, exact, 1e-12 * exact);
}

TEST(RigidSurface3D, BoxFacetsCloseTheSurfaceWithItsArea) {
  const auto m = wavestrike::fe::build_model<3>(wavestrike::fe::load_case_string(
      rigid_3d_case("box: {centre: [0, 0, 0], size: [1.0, 0.6, 0.3], node_spacing: 0.15}"), "b.yaml"));
  const auto s = facet_summary(m);
  EXPECT_EQ(s.facets, static_cast<std::size_t>(2 * (7 * 4 + 4 * 2 + 2 * 7)));
  EXPECT_TRUE(s.watertight);
  EXPECT_TRUE(s.on_interface_nodes);
  EXPECT_NEAR(s.area, 2 * (1.0 * 0.6 + 0.6 * 0.3 + 0.3 * 1.0), 1e-12);
}

TEST(RigidSurface3D, NoFacetsWithoutContact) {
  const auto m = wavestrike::fe::build_model<3>(wavestrike::fe::load_case_string(
      "case: t\ndimension: 3\ntime: {end: 1.0, output_interval: 0.1}\nparts:\n"
      "  - {name: b, type: rigid, mass: 10.0, contact: false, shape: {box: {centre: [0, 0, 0], size: [1, 1, 1], node_spacing: 0.5}}}\n",
      "n.yaml"));
  EXPECT_TRUE(m.interface_facets.empty());
}
