// RigidBody: the orientation drift (splitting of the free rotor) against an independent RK4 integration of
// Euler's equations for the body angular momentum, dPi/dt = Pi x (I^-1 Pi).

#include <gtest/gtest.h>

#include <cmath>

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
