#pragma once
// Truss / cable elements: two nodes, axial force only, N = EA (l - L0) / L0 (engineering strain, the
// Hooke law of the elastic catenary, Irvine 1981), optionally tension-only (a slack cable carries nothing).
// An axial dashpot of a fraction zeta of the element's critical damping damps the axial ringing: with a
// tension-only law, undamped ringing at the top of the spectrum crosses the slack/taut kink every few steps,
// and an explicit scheme near its critical step gains energy at each crossing (the same mechanism as
// penalty contact, Belytschko, Liu & Moran 2000, sec. 10.4); zeta = 0.05 removes it at a 5 % smaller step.
// Structure of arrays; compute() is a per-element kernel run over all elements with OpenMP and writes
// per-element results only, so the nodal gather (Model) is in a fixed order and thread-count independent.

#include <array>
#include <cstdint>
#include <vector>

#include "wavestrike/common/real.hpp"

namespace wavestrike::fe {

/// Loops shorter than this run on one thread: a parallel region costs more than it saves, and on a shared,
/// oversubscribed machine an OpenMP barrier per step can cost a millisecond. At 512, a plate of 1 024
/// shells runs 1.57x faster on 2 threads than on 1 (quiet machine; 2048 kept it serial).
inline constexpr long kParallelMin = 512;

template <int D>
struct TrussSet {
  // definition
  std::vector<std::array<int, 2>> nodes;
  std::vector<Real> rest_length, axial_stiffness /*EA*/, wave_speed, mass;
  std::vector<Real> damping_ratio, damping_coefficient;  ///< axial dashpot: fraction of critical, N s/m
  std::vector<std::uint8_t> tension_only;
  std::vector<int> part;
  // state
  std::vector<Real> length, axial_force, strain_energy, damper_force, damper_work;
  // per-element results of the last compute()
  std::vector<Vec<D>> force_b;  ///< internal force on node b; node a gets the opposite
  std::vector<Real> stable_dt;

  std::size_t size() const { return nodes.size(); }
  void add(int a, int b, Real rest, Real ea, Real rho_a, bool tension, Real zeta, int part_id);
  /// Internal forces at positions x and half-step velocities v; strain energy (state function) and the
  /// work of the axial dashpot (trapezoidal).
  void compute(const std::vector<Vec<D>>& x, const std::vector<Vec<D>>& v);
};

}  // namespace wavestrike::fe
