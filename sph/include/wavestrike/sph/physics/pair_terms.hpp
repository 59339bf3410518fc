#pragma once
// The pair terms of the weakly compressible SPH step, one place per term (CONVENTIONS.md "One place
// per physics term"; TrixiParticles keeps state equation, density diffusion, viscosity and rhs apart).
// Each is a small value type or inline function of one pair (i, j), evaluated inside the vectorised
// pair loops of solver.cpp: no virtual call, no allocation, no branch beyond selects. The loops give
// each term the pair's geometry
//   dx = x_i - x_j,  r2 = |dx|^2,  vr = (v_i - v_j) . dx,  f = grad_factor(r)  (grad_i W_ij = f dx)
// and accumulate the returned contributions in a fixed order per particle (solver.hpp gives the rates).
// The expressions are written exactly as the sums need them (the order of the products matters
// bit for bit once the compiler contracts a product and a sum into an FMA).

#include <algorithm>
#include <cmath>

#include "wavestrike/common/real.hpp"

namespace wavestrike::sph::physics {

/// Continuity equation: the contribution of j to drho_i/dt = sum_j m_j v_ij . grad_i W_ij.
inline Real continuity(Real m_j, Real f, Real vr) { return m_j * f * vr; }

/// Monaghan (1992) artificial viscosity, Pi_ij = -alpha c0 h (v_ij . r_ij) / (rho_ij (r^2 + eta^2)) for
/// approaching pairs (v_ij . r_ij < 0), 0 otherwise; rho_ij the mean density, eta^2 = 0.01 h^2.
struct ArtificialViscosity {
  Real coefficient;  ///< alpha c0 h [m^2/s] (times the wall factor for fluid-wall pairs; 0: none)
  Real eta2;         ///< 0.01 h^2 [m^2]
  Real operator()(Real vr, Real rho_i, Real rho_j, Real r2) const {
    return vr < 0 ? -coefficient * vr / (0.5 * (rho_i + rho_j) * (r2 + eta2)) : 0.0;
  }
};

/// Momentum equation (eq. 7 of Campbell & Vignjevic): the scalar c of the pair force, with
/// dv_i/dt -= c dx for the fluid (m = m_j) and F_j += c dx on a boundary particle (m = m_i m_j):
///   c = m (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) f.
inline Real momentum(Real m, Real p_over_rho2_i, Real p_over_rho2_j, Real pi_ij, Real f) {
  return m * (p_over_rho2_i + p_over_rho2_j + pi_ij) * f;
}

/// Density diffusion (delta-SPH, Molteni & Colagrossi 2009) with the hydrostatic part removed
/// (Fourtakas et al. 2019): drho_i/dt += 2 delta h c0 sum_j (rho_j - rho_i - rho^H_ji) F_ij V_j, where
/// F_ij = -f (so that grad W . r / r^2 > 0 in the original form) and, linearised,
/// rho^H_ji = rho0 g . (x_j - x_i) / c0^2 = -gh . dx with gh = rho0 g / c0^2 (the pair loop sums gdx = gh . dx
/// with the pair's geometry).
struct DensityDiffusion {
  Real coefficient;  ///< 2 delta h c0 [m^2/s]
  /// The pair's term of the sum; `on` is 1 for fluid-fluid pairs and 0 for fluid-wall pairs (no
  /// diffusion from walls, whose density is extrapolated).
  static Real pair(Real on, Real rho_i, Real rho_j, Real gdx, Real f, Real vol_j) {
    return on * (rho_j - rho_i + gdx) * (-f) * vol_j;
  }
  /// The rate from the sum over the neighbours.
  Real rate(Real sum) const { return coefficient * sum; }
};

/// Wall (dummy) particle pressure extrapolated from the fluid (Adami, Hu & Adams 2012, eq. 27):
///   p_w = [ sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf ] / sum_f W_wf,   r_wf = x_w - x_f,
/// clipped at 0 (no suction: a negative pressure would glue particles to the wall). The pair loop sums
/// W, p_f W and rho_f W r_wf; `extrapolate` turns the sums into the pressure.
struct AdamiWallPressure {
  static Real extrapolate(Real sum_w, Real sum_pw, Real hydro) {
    Real pw = 0;
    if (sum_w > 0) pw = (sum_pw + hydro) / sum_w;
    return pw;
  }
  static Real clip(Real pw) { return std::max<Real>(pw, 0.0); }
};

/// Cranfield contact potential (contact.hpp): the scalar s of the force on particle i from node j,
/// f_i = s dx with dx = x_i - x_j, s = -V_i V_j K n W^(n-1) / W(dp_avg)^n (dW/dr)/r, pushing the pair
/// apart; the node gets -f_i.
struct ContactPotential {
  Real scale;     ///< K n / W(dp_avg)^n
  Real exponent;  ///< n
  Real operator()(Real vol_i, Real vol_j, Real w, Real grad_factor) const {
    return -vol_i * vol_j * scale * std::pow(w, exponent - 1) * grad_factor;
  }
};

}  // namespace wavestrike::sph::physics
