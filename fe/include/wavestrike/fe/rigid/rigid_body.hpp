#pragma once
// Rigid bodies with slaved surface nodes (the nodes the water touches).
//
// Translation: central difference on the centre of gravity. Rotation, 2D: one angle. Rotation, 3D: the
// spatial angular momentum L is kicked by the torque, then the orientation drifts by the free rigid-body
// flow split into exact rotations about the principal axes (Dullweber, Leimkuhler & McLachlan 1997,
// "Symplectic splitting methods for rigid body molecular dynamics", J. Chem. Phys. 107). Each sub-rotation
// leaves L unchanged, so a torque-free body keeps L to round-off and its energy to O(dt^2), bounded.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "wavestrike/common/real.hpp"

namespace wavestrike::fe {

template <int D>
struct RigidBody {
  static constexpr int R = D == 2 ? 1 : 3;
  using V = Vec<D>;
  using W = Eigen::Matrix<Real, R, 1>;

  std::string name;
  Real mass = 0;
  W principal_inertia = W::Ones();  ///< body (principal) frame moments; 2D: Izz
  V x_cg = V::Zero(), v_cg = V::Zero();  ///< v at the half step t - dt/2
  Real angle = 0;  ///< 2D orientation [rad]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< 3D: body -> space
  W angular_momentum = W::Zero();  ///< spatial, at the half step
  std::vector<int> nodes;         ///< slaved node ids (surface nodes, then tied nodes)
  Real tied_mass = 0;             ///< the tied nodes' mass, included in `mass`
  V acceleration = V::Zero();     ///< (v^{n+1/2} - v^{n-1/2}) / dt^n_avg of the last step [m/s^2]
  std::vector<V> offsets;         ///< node position - cg, in the body frame
  // constraints: bit i for translation i, bit D + j for rotation j
  unsigned fixed_always = 0, fixed_relaxation = 0;
  bool prescribed = false;
  V prescribed_velocity = V::Zero();
  int prescribed_curve = -1;
  // accumulated this step (spatial)
  V force = V::Zero();
  W torque = W::Zero();

  /// Moment about the centre of mass of a force f applied at r from it: r x f (2D: its z component).
  static W moment(const V& r, const V& f) {
    if constexpr (D == 2)
      return W(r[0] * f[1] - r[1] * f[0]);
    else
      return r.cross(f);
  }
  /// Spatial angular velocity from the spatial angular momentum at the current orientation.
  W angular_velocity() const;
  /// Rotation matrix body -> space (2D: 2x2).
  Eigen::Matrix<Real, D, D> rotation() const;
  /// Sets angular momentum from a spatial angular velocity.
  void set_angular_velocity(const W& omega);
  /// Rotational kinetic energy 1/2 L . omega.
  Real rotational_energy() const;
  /// Orientation drift over dt at constant L (2D: angle += dt omega; 3D: DLM splitting).
  void drift_rotation(Real dt);
};

}  // namespace wavestrike::fe
