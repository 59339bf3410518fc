#include "wavestrike/fe/materials/j2.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace wavestrike::fe {

Hardening::Hardening(Real yield, Real slope)
    : strain_{0.0}, stress_{yield}, slope_{slope}, linear_(true), yield_(yield), slope0_(slope) {}

Hardening::Hardening(std::vector<Real> plastic_strain, std::vector<Real> stress)
    : strain_(std::move(plastic_strain)), stress_(std::move(stress)) {
  if (strain_.size() != stress_.size() || strain_.size() < 2 || strain_[0] != 0.0)
    throw std::invalid_argument("Hardening: table needs >= 2 points starting at plastic strain 0");
  slope_.resize(strain_.size());
  for (std::size_t k = 0; k + 1 < strain_.size(); ++k)
    slope_[k] = (stress_[k + 1] - stress_[k]) / (strain_[k + 1] - strain_[k]);
  slope_.back() = slope_[slope_.size() - 2];  // continued with the last slope
  linear_ = false;
}

Real Hardening::table_flow_stress(Real eps_p) const {
  std::size_t k = 0;
  while (k + 1 < strain_.size() && eps_p >= strain_[k + 1]) ++k;
  return stress_[k] + slope_[k] * (eps_p - strain_[k]);
}

Real Hardening::table_slope(Real eps_p) const {
  std::size_t k = 0;
  while (k + 1 < strain_.size() && eps_p >= strain_[k + 1]) ++k;
  return slope_[k];
}

Real Hardening::solve_increment(Real a, Real b, Real eps_p0) const {
  std::size_t k = 0;
  while (k + 1 < strain_.size() && eps_p0 >= strain_[k + 1]) ++k;
  // On segment k, sigma_bar(e) = stress_[k] + slope_[k] (e - strain_[k]) is linear, so the consistency
  // condition is linear in x; if the root leaves the segment, move on (sigma_bar is continuous).
  for (;; ++k) {
    const Real x = (a - stress_[k] - slope_[k] * (eps_p0 - strain_[k])) / (b + slope_[k]);
    if (k + 1 >= strain_.size() || eps_p0 + x <= strain_[k + 1]) return x;
  }
}

J2Material J2Material::elastic(Real e, Real nu) {
  J2Material m;
  m.youngs_modulus = e;
  m.poisson_ratio = nu;
  m.shear_modulus = e / (2 * (1 + nu));
  m.bulk_modulus = e / (3 * (1 - 2 * nu));
  m.plane_modulus = e / (1 - nu * nu);
  return m;
}

J2Material J2Material::with_hardening(Real e, Real nu, Hardening h) {
  J2Material m = elastic(e, nu);
  m.plastic = true;
  m.hardening = std::move(h);
  return m;
}

Eigen::Matrix3d J2Material::stress_3d(const Eigen::Matrix3d& eps, Eigen::Matrix3d& eps_plastic,
                                      Real& eps_bar) const {
  const Real tr = eps.trace();
  const Eigen::Matrix3d eye = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d s = 2 * shear_modulus * ((eps - eps_plastic) - (tr / 3.0) * eye);  // plastic strain is deviatoric
  if (plastic) {
    const Real norm = s.norm();
    const Real q_trial = std::sqrt(1.5) * norm;  // von Mises equivalent of the trial state
    const Real f = q_trial - hardening.flow_stress(eps_bar);
    if (f > 0) {
      // In terms of x = d(eps_bar) = sqrt(2/3) dgamma, the consistency condition of Box 3.2 reads
      // q_trial - 3 G x - sigma_bar(eps_bar + x) = 0.
      const Real x = hardening.solve_increment(q_trial, 3 * shear_modulus, eps_bar);
      const Eigen::Matrix3d n = s / norm;
      const Real dgamma = std::sqrt(1.5) * x;
      s -= 2 * shear_modulus * dgamma * n;
      eps_plastic += dgamma * n;
      eps_bar += x;
    }
  }
  return s + bulk_modulus * tr * eye;
}

Real J2Material::stress_1d(Real eps, Real& eps_plastic, Real& eps_bar, Real modulus) const {
  Real sigma = modulus * (eps - eps_plastic);
  if (plastic) {
    const Real f = std::abs(sigma) - hardening.flow_stress(eps_bar);
    if (f > 0) {
      const Real x = hardening.solve_increment(std::abs(sigma), modulus, eps_bar);
      const Real sign = sigma > 0 ? 1.0 : -1.0;
      sigma -= sign * modulus * x;
      eps_plastic += sign * x;
      eps_bar += x;
    }
  }
  return sigma;
}

Real J2Material::return_plane(Real& s11, Real& s22, Real& s12, Real& eps_bar) const {
  const Real e = youngs_modulus, nu = poisson_ratio, g = shear_modulus;
  constexpr Real r2 = 1.4142135623730950488;
  const Real a1 = (s11 + s22) / r2, a2 = (s22 - s11) / r2, a3 = s12;
  const Real k1 = e / (2 * (1 - nu)), k2 = 3 * g;
  auto q_of = [&](Real mu, Real& dq) {
    const Real b1 = a1 / (1 + mu * k1), b2 = a2 / (1 + mu * k2), b3 = a3 / (1 + mu * k2);
    const Real q = std::sqrt(0.5 * b1 * b1 + 1.5 * b2 * b2 + 3 * b3 * b3);
    const Real dq2 = -b1 * b1 * k1 / (1 + mu * k1) - 3 * b2 * b2 * k2 / (1 + mu * k2) -
                     6 * b3 * b3 * k2 / (1 + mu * k2);
    dq = dq2 / (2 * q);
    return q;
  };
  // g(mu) = q(mu) - sigma_bar(eps_bar + mu q(mu)) is decreasing; bracket [0, hi], Newton inside.
  Real lo = 0, hi = 1.0 / k2, mu = 0;
  for (int it = 0; it < 200; ++it) {
    Real dq;
    const Real q = q_of(hi, dq);
    if (q - hardening.flow_stress(eps_bar + hi * q) < 0) break;
    hi *= 2;
  }
  for (int it = 0; it < 100; ++it) {
    Real dq;
    const Real q = q_of(mu, dq);
    const Real lam = mu * q;
    const Real gval = q - hardening.flow_stress(eps_bar + lam);
    // Converged when the residual is at the rounding of q and sigma_bar (a few ulp of q). The tests on the
    // step below alone are out of reach for small increments (mu k << 1): there the rounding of g moves mu
    // by ~1e-16 / (mu k) relative, and the loop then ran ~14 Newton steps per return (shell bench).
    if (std::abs(gval) <= 8 * std::numeric_limits<Real>::epsilon() * q) break;
    if (gval > 0) lo = mu; else hi = mu;
    const Real dg = dq - hardening.slope(eps_bar + lam) * (q + mu * dq);
    Real next = mu - gval / dg;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - mu) <= 1e-15 * std::max(mu, Real(1e-300)) || hi - lo <= 1e-16 * hi) {
      mu = next;
      break;
    }
    mu = next;
  }
  Real dq;
  const Real q = q_of(mu, dq);
  const Real b1 = a1 / (1 + mu * k1), b2 = a2 / (1 + mu * k2), b3 = a3 / (1 + mu * k2);
  s11 = (b1 - b2) / r2;
  s22 = (b1 + b2) / r2;
  s12 = b3;
  const Real dep = mu * q;
  eps_bar += dep;
  return dep;
}

}  // namespace wavestrike::fe
