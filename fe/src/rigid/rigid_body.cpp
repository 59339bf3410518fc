#include "wavestrike/fe/rigid/rigid_body.hpp"

#include <cmath>

namespace wavestrike::fe {

template <int D>
typename RigidBody<D>::W RigidBody<D>::angular_velocity() const {
  if constexpr (D == 2) {
    return W(angular_momentum[0] / principal_inertia[0]);
  } else {
    const Eigen::Matrix3d q = orientation.toRotationMatrix();
    const Eigen::Vector3d body = q.transpose() * angular_momentum;
    return q * body.cwiseQuotient(principal_inertia);
  }
}

template <int D>
Eigen::Matrix<Real, D, D> RigidBody<D>::rotation() const {
  if constexpr (D == 2) {
    Eigen::Matrix2d r;
    r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    return r;
  } else {
    return orientation.toRotationMatrix();
  }
}

template <int D>
void RigidBody<D>::set_angular_velocity(const W& omega) {
  if constexpr (D == 2) {
    angular_momentum = principal_inertia[0] * omega;
  } else {
    const Eigen::Matrix3d q = orientation.toRotationMatrix();
    angular_momentum = q * (principal_inertia.cwiseProduct(q.transpose() * omega));
  }
}

template <int D>
Real RigidBody<D>::rotational_energy() const {
  return 0.5 * angular_momentum.dot(angular_velocity());
}

template <int D>
void RigidBody<D>::drift_rotation(Real dt) {
  if constexpr (D == 2) {
    angle += dt * angular_momentum[0] / principal_inertia[0];
  } else {
    // Free rotor H = sum_i Pi_i^2 / (2 I_i) split into its three terms; the flow of each is an exact
    // rotation about body axis i by h Pi_i / I_i. Symmetric sequence 1/2, 2/2, 3, 2/2, 1/2 (2nd order).
    Eigen::Quaterniond q = orientation;
    Eigen::Vector3d pi = q.toRotationMatrix().transpose() * angular_momentum;  // body momentum
    const int axis_seq[5] = {0, 1, 2, 1, 0};
    const Real frac[5] = {0.5, 0.5, 1.0, 0.5, 0.5};
    for (int k = 0; k < 5; ++k) {
      const int i = axis_seq[k];
      const Real phi = frac[k] * dt * pi[i] / principal_inertia[i];
      const Eigen::AngleAxisd rot(phi, Eigen::Vector3d::Unit(i));
      q = q * Eigen::Quaterniond(rot);
      pi = rot.toRotationMatrix().transpose() * pi;
    }
    orientation = q.normalized();
    // L = Q Pi is unchanged by construction; keep the stored spatial L as is (no round-off drift from
    // re-multiplying).
  }
}

template struct RigidBody<2>;
template struct RigidBody<3>;

}  // namespace wavestrike::fe
