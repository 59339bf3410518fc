#pragma once
// J2 (von Mises) plasticity with isotropic hardening, small-strain radial return (Simo & Hughes 1998,
// Box 3.2). The flow stress sigma_bar(eps_p) is linear (sigma_y + H eps_p) or a piecewise-linear table
// continued with its last slope. Because sigma_bar is piecewise linear, the consistency equation is solved
// exactly segment by segment (no Newton iteration), so proportional paths are exact for any step size.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <vector>

#include "wavestrike/common/real.hpp"

namespace wavestrike::fe {

class Hardening {
 public:
  Hardening() = default;
  /// Linear: sigma_bar = yield + slope * eps_p.
  Hardening(Real yield, Real slope);
  /// Piecewise linear through (plastic_strain[i], stress[i]); plastic_strain[0] = 0, slopes >= 0.
  Hardening(std::vector<Real> plastic_strain, std::vector<Real> stress);

  Real flow_stress(Real eps_p) const { return linear_ ? yield_ + slope0_ * eps_p : table_flow_stress(eps_p); }
  /// d sigma_bar / d eps_p on the segment holding eps_p
  Real slope(Real eps_p) const { return linear_ ? slope0_ : table_slope(eps_p); }
  /// Solves a - b x - sigma_bar(eps_p0 + x) = 0 for x >= 0, given a - sigma_bar(eps_p0) > 0, b > 0.
  Real solve_increment(Real a, Real b, Real eps_p0) const;
  Real initial_yield() const { return stress_.front(); }

 private:
  Real table_flow_stress(Real eps_p) const;
  Real table_slope(Real eps_p) const;
  std::vector<Real> strain_{0.0}, stress_{0.0}, slope_{0.0};  ///< segment k starts at strain_[k]
  // one segment (linear law): the same numbers, kept out of the vectors for the per-point calls
  bool linear_ = true;
  Real yield_ = 0, slope0_ = 0;
};

/// Elastic-plastic J2 material constants (or purely elastic: `plastic` false).
struct J2Material {
  Real youngs_modulus = 0, poisson_ratio = 0, shear_modulus = 0, bulk_modulus = 0;
  Real plane_modulus = 0;  ///< E / (1 - nu^2), the plane-stress modulus
  bool plastic = false;
  Hardening hardening;

  static J2Material elastic(Real e, Real nu);
  static J2Material with_hardening(Real e, Real nu, Hardening h);

  /// 3D small-strain return map. eps: total strain tensor; eps_plastic, eps_bar: state at t_n, updated.
  /// Returns the Cauchy stress. Simo & Hughes Box 3.2 with the exact piecewise-linear consistency solve.
  Eigen::Matrix3d stress_3d(const Eigen::Matrix3d& eps, Eigen::Matrix3d& eps_plastic, Real& eps_bar) const;

  /// Uniaxial stress (beam fibres): sigma = E (eps - eps_p), |sigma| <= sigma_bar(eps_bar).
  /// `modulus` is the elastic modulus used (E, or E/(1 - nu^2) for elastic plane-strain beams).
  Real stress_1d(Real eps, Real& eps_plastic, Real& eps_bar, Real modulus) const;

  /// Plane stress (shells), incremental: sigma = (s11, s22, s12) at t_n, d_eps = (de11, de22, dgamma12).
  /// Elastic predictor, then the plane-stress return of Simo & Taylor (1986) (Simo & Hughes 1998, sec. 3.4):
  /// in the coordinates a1 = (s11 + s22)/sqrt2, a2 = (s22 - s11)/sqrt2, a3 = s12 the return is a diagonal
  /// scaling by 1/(1 + mu k_i) with k = (E/(2(1 - nu)), 3G, 3G), and mu solves the consistency condition
  /// sigma_eq(mu) = sigma_bar(eps_bar + mu sigma_eq(mu)) (Newton, bracketed). Returns the plastic-strain
  /// increment; updates sigma and eps_bar.
  /// Inline: the elastic predictor and the yield check (most calls end there); the return is out of line.
  Real stress_plane(Real* sigma, const Real* d_eps, Real& eps_bar) const {
    const Real c = plane_modulus, nu = poisson_ratio;
    Real s11 = sigma[0] + c * (d_eps[0] + nu * d_eps[1]);
    Real s22 = sigma[1] + c * (nu * d_eps[0] + d_eps[1]);
    Real s12 = sigma[2] + shear_modulus * d_eps[2];
    Real dep = 0;
    if (plastic) {
      const Real q2 = s11 * s11 + s22 * s22 - s11 * s22 + 3 * s12 * s12;
      const Real y0 = hardening.flow_stress(eps_bar);
      // certainly elastic (q2 < y0^2 with a margin far above the rounding of either side): no square root;
      // otherwise the check sqrt(q2) > y0 exactly as before, so the elastic/plastic decision is unchanged
      if (!(y0 > 0 && q2 < y0 * y0 * (1 - 1e-12)) && std::sqrt(q2) > y0) dep = return_plane(s11, s22, s12, eps_bar);
    }
    sigma[0] = s11;
    sigma[1] = s22;
    sigma[2] = s12;
    return dep;
  }

 private:
  /// The plane-stress return from a trial stress (s11, s22, s12) above the yield surface (updated in place).
  Real return_plane(Real& s11, Real& s22, Real& s12, Real& eps_bar) const;
};

}  // namespace wavestrike::fe
