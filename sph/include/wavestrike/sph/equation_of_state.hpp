#pragma once
// Murnaghan/Tait equation of state (eq. 10 of Campbell & Vignjevic; Monaghan 1994):
//   p = B [ (rho/rho0)^gamma - 1 ],  B = rho0 c0^2 / gamma,  gamma = 7,
// with an artificial speed of sound c0 (about 10x the largest expected flow speed).

#include <cmath>

#include "wavestrike/common/real.hpp"

namespace wavestrike::sph {

class TaitEquationOfState {
 public:
  TaitEquationOfState(Real rho0, Real c0, Real gamma = 7.0)
      : rho0_(rho0), c0_(c0), gamma_(gamma), b_(rho0 * c0 * c0 / gamma), inv_rho0_(1.0 / rho0) {}

  Real rho0() const { return rho0_; }
  Real c0() const { return c0_; }
  Real gamma() const { return gamma_; }
  Real b() const { return b_; }

  Real pressure(Real rho) const {
    if (gamma_ == 7.0) {  // (rho/rho0)^7 by multiplication: pow() is the cost of a whole pair loop
      const Real x = rho / rho0_;  // a division, so that p(rho0) is exactly 0
      const Real x2 = x * x;
      return b_ * (x2 * x2 * x2 * x - 1.0);
    }
    return b_ * (std::pow(rho / rho0_, gamma_) - 1.0);
  }
  Real density(Real p) const { return rho0_ * std::pow(p / b_ + 1.0, 1.0 / gamma_); }
  /// Local speed of sound c = c0 (rho/rho0)^((gamma-1)/2).
  Real sound_speed(Real rho) const { return c0_ * std::pow(rho * inv_rho0_, 0.5 * (gamma_ - 1.0)); }

  /// Exact hydrostatic density of the Tait fluid at depth d below a free surface (FORMULAS.md 1):
  ///   rho(d) = rho0 [1 + (gamma - 1) g d / c0^2]^(1/(gamma-1)).
  Real hydrostatic_density(Real depth, Real g) const {
    return rho0_ * std::pow(1.0 + (gamma_ - 1.0) * g * depth / (c0_ * c0_), 1.0 / (gamma_ - 1.0));
  }
  Real hydrostatic_pressure(Real depth, Real g) const { return pressure(hydrostatic_density(depth, g)); }

 private:
  Real rho0_, c0_, gamma_, b_, inv_rho0_;
};

}  // namespace wavestrike::sph
