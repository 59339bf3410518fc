#pragma once
// SPH smoothing kernels with support radius 2h.
//
// Each kernel is a small value type used as a template parameter of the interaction loops, so the
// per-pair evaluation is inlined (no virtual call per pair). Besides W(r) each kernel provides
// grad_factor(r) = (dW/dr) / r, so that grad_i W_ij = grad_factor(r) * (x_i - x_j).

#include <cmath>
#include <numbers>

#include "wavestrike/common/real.hpp"

namespace wavestrike::sph {

enum class KernelType { cubic_spline, wendland_c2 };

/// Cubic B-spline (Monaghan & Lattanzio 1985; eq. 3 of Campbell & Vignjevic):
///   W(q) = sigma_D * { 1 - 3/2 q^2 + 3/4 q^3   for 0 <= q < 1
///                      1/4 (2 - q)^3           for 1 <= q < 2
///                      0                       otherwise },   q = r / h,
/// sigma_2 = 10 / (7 pi h^2), sigma_3 = 1 / (pi h^3).
template <int D>
class CubicSpline {
 public:
  explicit CubicSpline(Real h) : h_(h), inv_h_(1.0 / h) {
    const Real pi = std::numbers::pi_v<Real>;
    sigma_ = (D == 2) ? 10.0 / (7.0 * pi * h * h) : 1.0 / (pi * h * h * h);
  }
  Real h() const { return h_; }
  Real support() const { return 2.0 * h_; }
  Real value(Real r) const {
    const Real q = r * inv_h_;
    if (q < 1.0) return sigma_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    if (q < 2.0) {
      const Real t = 2.0 - q;
      return sigma_ * 0.25 * t * t * t;
    }
    return 0.0;
  }
  /// value() and grad_factor() for 0 < r < 2h, written as selects so the pair loops vectorise.
  Real value_in_support(Real r) const {
    const Real q = r * inv_h_;
    const Real t = 2.0 - q;
    const Real inner = 1.0 - 1.5 * q * q + 0.75 * q * q * q;
    return sigma_ * (q < 1.0 ? inner : 0.25 * t * t * t);
  }
  Real grad_factor_in_support(Real r) const {
    const Real q = r * inv_h_;
    const Real t = 2.0 - q;
    const Real inner = sigma_ * inv_h_ * inv_h_ * (-3.0 + 2.25 * q);
    const Real outer = -0.75 * sigma_ * inv_h_ * t * t / r;
    return q < 1.0 ? inner : outer;
  }
  /// (dW/dr)/r; finite at r -> 0 (limit -3 sigma / h^2).
  Real grad_factor(Real r) const {
    const Real q = r * inv_h_;
    if (q < 1.0) return sigma_ * inv_h_ * inv_h_ * (-3.0 + 2.25 * q);
    if (q < 2.0) {
      const Real t = 2.0 - q;
      return -0.75 * sigma_ * inv_h_ * t * t / r;
    }
    return 0.0;
  }

 private:
  Real h_, inv_h_, sigma_;
};

/// Wendland C2 (Wendland 1995; Dehnen & Aly 2012 normalisation), support 2h:
///   W(q) = alpha_D (1 - q/2)^4 (2q + 1),  alpha_2 = 7 / (4 pi h^2),  alpha_3 = 21 / (16 pi h^3).
template <int D>
class WendlandC2 {
 public:
  explicit WendlandC2(Real h) : h_(h), inv_h_(1.0 / h) {
    const Real pi = std::numbers::pi_v<Real>;
    alpha_ = (D == 2) ? 7.0 / (4.0 * pi * h * h) : 21.0 / (16.0 * pi * h * h * h);
  }
  Real h() const { return h_; }
  Real support() const { return 2.0 * h_; }
  Real value(Real r) const {
    const Real q = r * inv_h_;
    if (q >= 2.0) return 0.0;
    const Real t = 1.0 - 0.5 * q;
    return alpha_ * t * t * t * t * (2.0 * q + 1.0);
  }
  Real value_in_support(Real r) const {
    const Real q = r * inv_h_;
    const Real t = 1.0 - 0.5 * q;
    return alpha_ * t * t * t * t * (2.0 * q + 1.0);
  }
  Real grad_factor_in_support(Real r) const {
    const Real t = 1.0 - 0.5 * r * inv_h_;
    return -5.0 * alpha_ * inv_h_ * inv_h_ * t * t * t;
  }
  /// dW/dr = -5 alpha q (1 - q/2)^3 / h, so (dW/dr)/r = -5 alpha (1 - q/2)^3 / h^2.
  Real grad_factor(Real r) const {
    const Real q = r * inv_h_;
    if (q >= 2.0) return 0.0;
    const Real t = 1.0 - 0.5 * q;
    return -5.0 * alpha_ * inv_h_ * inv_h_ * t * t * t;
  }

 private:
  Real h_, inv_h_, alpha_;
};

/// Calls f(kernel) with the kernel object for `type`: the one switch from a run-time choice to the
/// compile-time kernel the loops are instantiated with.
template <int D, class F>
decltype(auto) with_kernel(KernelType type, Real h, F&& f) {
  if (type == KernelType::wendland_c2) return f(WendlandC2<D>(h));
  return f(CubicSpline<D>(h));
}

}  // namespace wavestrike::sph
