#pragma once
// Contact between SPH particles and structural interface nodes: the Cranfield contact potential
// (Campbell & Vignjevic; DESIGN.md "Numerics"). The potential of a particle-node pair is
//   phi_ij = K (W(r_ij, h) / W(dp_avg, h))^n,
// and the force on particle i is the part of -V_i V_j grad_i phi_ij that pushes the pair apart:
//   f_i = -V_i sum_j V_j K n W^(n-1) / W(dp_avg)^n grad_i W(x_i - x_j, h),
// over the nodes j within 2h (grad_i W points from i towards j, so -grad_i W pushes i away from j).
// The node receives -f_i from each particle: forces are equal and opposite, so momentum is conserved.

#include <vector>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/real.hpp"
#include "wavestrike/sph/kernels.hpp"

namespace wavestrike::sph {

struct ContactSettings {
  bool enabled = false;
  /// K [Pa/m^D] (2D: Pa/m^2 with forces per metre; 3D: Pa/m^3), not Pa: f = V_i V_j K n W^(n-1)/W0^n grad W has
  /// units m^D m^D m^D m^-(D+1) K = m^(2D-1) K, a force [N/m^(3-D)], with V [m^D], W [m^-D], grad W [m^-(D+1)];
  /// in 2D (N/m) that is K [N/m^4] = [Pa/m^2]. (Issue 11 wrote Pa/m^(D-1); the count above gives one power more.)
  Real stiffness = 0;
  Real exponent = 4;    ///< n (>= 1)
  Real dp_avg = 0;      ///< average particle-node spacing [m]; default the particle spacing
  /// K given by the contact layer instead: `gap` (in particle spacings) is where a particle next to a
  /// flat, densely noded wall is held at the fluid pressure `design_pressure` (contact_stiffness_for_gap).
  Real gap = 0, design_pressure = 0;
  bool stiffness_from_gap() const { return gap > 0; }
  /// `scaling: pressure` (needs gap and design_pressure): each particle's K is K max(p_i, pressure_floor) /
  /// design_pressure, so that the layer holds every particle at the gap whatever its pressure (a flat,
  /// densely noded wall: K F(d) = p dp^(D-1) has the root d = gap at every p). With one K for all, the gap
  /// spreads with depth (issue 11: 0.74 / 0.31 / 0.20 dp over 25-400 Pa for n = 4 / 8 / 12), and a float
  /// rides on a layer that is thicker where the pressure is low.
  bool scale_with_pressure = false;
  /// [Pa] the floor of the scaled pressure: near the free surface p -> 0 would leave no contact at all
  /// (default design_pressure / 10).
  Real pressure_floor = 0;
  /// [m] the penetration guard: a particle closer to a node than this (the peak of the layer's force,
  /// contact_layer_capacity) gets at least the unscaled K, so a low-pressure particle driven into the
  /// unstable part of the layer is still pushed back with the design stiffness. Set by the case parser.
  Real guard_distance = 0;
  /// [s] the time constant over which the particle's pressure is filtered before it scales K (default
  /// 100 h / c0, set by the case parser): far longer than the layer's own response (a few h / c0), so
  /// the push of the layer does not feed back into its stiffness, and short against a relaxation.
  Real pressure_filter = 0;
  /// The factor on K for a particle of pressure p (1 without scaling).
  Real stiffness_factor(Real p, Real r) const {
    if (!scale_with_pressure) return 1;
    const Real f = (p > pressure_floor ? p : pressure_floor) / design_pressure;
    return r < guard_distance && f < 1 ? 1 : f;
  }
};

/// Parses the top-level `contact:` section (K, n, dp_avg; or n, dp_avg, gap, design_pressure) if present.
ContactSettings parse_contact(const common::CaseNode& root, Real dp);

/// The stiffness K at which the contact force on a fluid particle (volume dp^D) a distance gap*dp from a
/// flat wall of interface nodes equals the pressure force p dp^(D-1) that the fluid behind it exerts.
/// Each node gets the volume (its tributary area, from the FE) x dp_avg (sph/coupled_run.cpp), so the nodes of a wall carry
/// dp_avg of volume per unit area and the sum over nodes becomes an integral over the wall:
///   F(d) = dp^D dp_avg K n / W(dp_avg)^n  INT W(r)^(n-1) |dW/dr| (d/r) dA,  r^2 = d^2 + rho^2.
/// Why: the potential is soft, so a particle settles where contact and pressure balance. With K from
/// a fixed stiffness that distance depends on the pressure (1.4 dp at 400 Pa for K = 5e7, n = 4 and
/// dp = 5 mm), and every extra layer of gap adds displaced volume (a float rides high). A gap of dp/2
/// at the body's pressure puts the particles where the continuum boundary of the fluid is.
Real contact_stiffness_for_gap(KernelType kernel, int dim, Real h, Real dp, const ContactSettings& s);

/// What the layer can hold against a flat, densely noded wall (the F(d) above, with K = s.stiffness):
/// F rises from 0 at d = 0 (the wall-normal part of grad W vanishes there) to a peak and falls to 0 at
/// 2h. A particle is held stably only beyond the peak (closer in, a push feels less force and it passes
/// through the structure), and no pressure above F_peak / dp^(D-1) can be held anywhere.
struct ContactCapacity {
  Real peak_distance = 0;  ///< d at the peak of F [m]
  Real max_pressure = 0;   ///< F_peak / dp^(D-1) [Pa]
};
ContactCapacity contact_layer_capacity(KernelType kernel, int dim, Real h, Real dp, const ContactSettings& s);

/// Interface nodes as the coupler sends them (positions, velocities, volumes), and the contact force
/// the fluid exerts on each (the output of the SPH step).
template <int D>
struct InterfaceNodes {
  std::vector<Vec<D>> x, v;
  std::vector<Real> volume;
  std::vector<Vec<D>> force;  ///< [N] (2D: per metre), filled by the solver
  std::size_t size() const { return x.size(); }
};

}  // namespace wavestrike::sph
