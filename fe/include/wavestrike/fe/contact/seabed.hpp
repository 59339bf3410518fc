#pragma once
// Seabed contact for the lying part of a mooring line: a flat, rigid seabed at `level` along the up axis
// (y in 2D, z in 3D), acting on the nodes of cable parts. Penalty contact (Belytschko, Liu & Moran 2000,
// sec. 10.4): a node below the plane gets the normal force k g + c v_n (never pulling), with g the
// penetration; the stiffness is tied to the node's own fastest truss mode, k = ratio m (2/dt_e)^2, so the
// contact does not set the step and the resting penetration is g = m g0 / k = g0 dt_e^2 / (4 ratio) (a
// micrometre for a steel chain). Coulomb friction (optional) opposes the sliding velocity with
// min(mu N, m |v_t| / dt): the bound is the force that stops the node in one step (stick), so the explicit
// scheme never reverses the sliding direction. The elastic part is a state function (0.5 k g^2, booked as
// internal energy); the dashpot and the friction dissipate (booked as damping work, trapezoidal over the
// step, as the solver books the trusses' dashpots).
//
// Serial over the few line nodes; per-node state only, so results do not depend on the thread count.

#include <cstdint>
#include <vector>

#include "wavestrike/common/real.hpp"

namespace wavestrike::fe {

template <int D>
struct Seabed {
  bool enabled = false;
  Real level = 0;          ///< height of the seabed plane along the up axis [m]
  Real friction = 0;       ///< Coulomb coefficient mu (0: frictionless, the elastic catenary's seabed)
  Real stiffness_ratio = 0.1;  ///< penalty: k = ratio m (2/dt_e)^2 (see above)
  Real damping_ratio = 0.2;    ///< normal dashpot, fraction of the critical damping 2 sqrt(k m)
  // per contact node (the nodes of cable parts that are not slaved to a rigid body)
  std::vector<int> nodes;
  std::vector<Real> stiffness, damping;
  // state
  std::vector<Real> normal_force;      ///< last normal force [N] (>= 0; 0 off the seabed)
  std::vector<Vec<D>> dissipative;     ///< dashpot + friction force of the last compute [N]
  std::vector<Vec<D>> x_last;          ///< position at the last compute
  std::vector<std::uint8_t> started;
  Real energy = 0;      ///< penalty energy at the last compute [J]
  Real dissipated = 0;  ///< work of the dashpot and the friction so far [J]

  static constexpr int up = D - 1;
  /// Adds the seabed forces to f (the nodes' applied-force accumulator, here f_int with the sign of an
  /// internal force: f_int -= contact force). x: positions x^n; v: velocities v^{n-1/2}; dt: the step
  /// about to be taken (friction's stick bound; 0 before the first step: no friction).
  void compute(const std::vector<Vec<D>>& x, const std::vector<Vec<D>>& v, const std::vector<Real>& mass, Real dt,
               std::vector<Vec<D>>& f_int);
  /// Index into `nodes` of model node n, or -1.
  int index_of(int n) const;
};

}  // namespace wavestrike::fe
