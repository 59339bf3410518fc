// J2 radial return against the closed-form single-element paths of FORMULAS.md section 8d (uniaxial stress,
// uniaxial strain, pure shear; linear and piecewise-linear hardening). The references below solve the
// closed-form consistency conditions by bisection with their own hardening interpolation, independent of
// Hardening::solve_increment. Tolerance 1e-8 relative (issue 3), for 1 and for 10 strain increments.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "wavestrike/fe/materials/j2.hpp"

using wavestrike::fe::Hardening;
using wavestrike::fe::J2Material;

namespace {

constexpr double kE = 200e9, kNu = 0.3, kG = kE / (2 * (1 + kNu)), kK = kE / (3 * (1 - 2 * kNu));

struct Law {
  std::vector<double> ep, sig;  // piecewise-linear flow stress, continued with the last slope
  double operator()(double p) const {
    std::size_t k = 0;
    while (k + 2 < ep.size() && p > ep[k + 1]) ++k;
    return sig[k] + (sig[k + 1] - sig[k]) / (ep[k + 1] - ep[k]) * (p - ep[k]);
  }
};

const Law kLinear{{0.0, 1.0}, {250e6, 250e6 + 2e9}};                        // H = 2 GPa
const Law kTable{{0.0, 0.01, 0.05}, {250e6, 300e6, 340e6}};                   // slopes 5 GPa then 1 GPa

J2Material make(const Law& law, bool table) {
  return J2Material::with_hardening(kE, kNu, table ? Hardening(law.ep, law.sig) : Hardening(250e6, 2e9));
}

/// Root of the decreasing function g on [0, hi] by bisection to machine precision.
double bisect(const std::function<double(double)>& g, double hi) {
  double lo = 0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Eigen::Matrix3d drive(const J2Material& m, const Eigen::Matrix3d& eps, int steps, double& ep) {
  Eigen::Matrix3d eps_p = Eigen::Matrix3d::Zero(), sig;
  ep = 0;
  for (int k = 1; k <= steps; ++k) sig = m.stress_3d(eps * (double(k) / steps), eps_p, ep);
  return sig;
}

class J2Paths : public ::testing::TestWithParam<std::tuple<bool, int>> {};

}  // namespace

TEST_P(J2Paths, UniaxialStress) {
  const auto [table, steps] = GetParam();
  const Law& law = table ? kTable : kLinear;
  const auto mat = make(law, table);
  for (double sigma : {200e6, 260e6, 299e6, 320e6, 400e6}) {
    // closed form: the plastic strain that carries sigma, then the strain tensor of uniaxial stress
    const double p = sigma <= law(0) ? 0.0 : bisect([&](double x) { return sigma - law(x); }, 1.0);
    Eigen::Matrix3d eps = Eigen::Matrix3d::Zero();
    eps(0, 0) = sigma / kE + p;
    eps(1, 1) = eps(2, 2) = -kNu * sigma / kE - 0.5 * p;
    double ep;
    const auto s = drive(mat, eps, steps, ep);
    EXPECT_NEAR(s(0, 0), sigma, 1e-8 * sigma) << sigma;
    EXPECT_NEAR(s(1, 1), 0.0, 1e-8 * sigma);
    EXPECT_NEAR(s(2, 2), 0.0, 1e-8 * sigma);
    EXPECT_NEAR(ep, p, 1e-8 * std::max(p, 1e-3));
  }
}

TEST_P(J2Paths, UniaxialStrain) {
  const auto [table, steps] = GetParam();
  const Law& law = table ? kTable : kLinear;
  const auto mat = make(law, table);
  for (double e : {0.5e-3, 2e-3, 0.02, 0.08}) {
    // q = sigma11 - sigma22 = 2G (e - 3p/2) = sigma_bar(p) after yield (FORMULAS.md 8d)
    const double p = 2 * kG * e <= law(0) ? 0.0 : bisect([&](double x) { return 2 * kG * (e - 1.5 * x) - law(x); }, e);
    const double q = 2 * kG * (e - 1.5 * p);
    Eigen::Matrix3d eps = Eigen::Matrix3d::Zero();
    eps(0, 0) = e;
    double ep;
    const auto s = drive(mat, eps, steps, ep);
    const double s11 = kK * e + 2.0 / 3.0 * q, s22 = kK * e - q / 3.0;
    EXPECT_NEAR(s(0, 0), s11, 1e-8 * std::abs(s11)) << e;
    EXPECT_NEAR(s(1, 1), s22, 1e-8 * std::abs(s11));
    EXPECT_NEAR(s(2, 2), s22, 1e-8 * std::abs(s11));
    EXPECT_NEAR(ep, p, 1e-8 * std::max(p, 1e-3));
  }
}

TEST_P(J2Paths, PureShear) {
  const auto [table, steps] = GetParam();
  const Law& law = table ? kTable : kLinear;
  const auto mat = make(law, table);
  for (double gamma : {1e-3, 3e-3, 0.03, 0.15}) {
    // sqrt(3) tau = sigma_bar(p), tau = G (gamma - sqrt(3) p)
    const double p = std::sqrt(3.0) * kG * gamma <= law(0)
                         ? 0.0
                         : bisect([&](double x) { return std::sqrt(3.0) * kG * (gamma - std::sqrt(3.0) * x) - law(x); }, gamma);
    const double tau = kG * (gamma - std::sqrt(3.0) * p);
    Eigen::Matrix3d eps = Eigen::Matrix3d::Zero();
    eps(0, 1) = eps(1, 0) = 0.5 * gamma;
    double ep;
    const auto s = drive(mat, eps, steps, ep);
    EXPECT_NEAR(s(0, 1), tau, 1e-8 * tau) << gamma;
    EXPECT_NEAR(s(1, 0), tau, 1e-8 * tau);
    EXPECT_NEAR(s(0, 0), 0.0, 1e-8 * tau);
    EXPECT_NEAR(ep, p, 1e-8 * std::max(p, 1e-3));
  }
}

// The fibre law of the beams (uniaxial stress, 1D return): sigma = sigma_bar(p), eps = sigma/E + p.
TEST_P(J2Paths, FibreUniaxial) {
  const auto [table, steps] = GetParam();
  const Law& law = table ? kTable : kLinear;
  const auto mat = make(law, table);
  for (double eps : {1e-3, 2e-3, 0.01, 0.1}) {
    const double p = kE * eps <= law(0) ? 0.0 : bisect([&](double x) { return kE * (eps - x) - law(x); }, eps);
    double eps_p = 0, ep = 0, sig = 0;
    for (int k = 1; k <= steps; ++k) sig = mat.stress_1d(-eps * k / steps, eps_p, ep, kE);  // compression
    EXPECT_NEAR(sig, -kE * (eps - p), 1e-8 * kE * eps) << eps;
    EXPECT_NEAR(ep, p, 1e-8 * std::max(p, 1e-3));
  }
}

INSTANTIATE_TEST_SUITE_P(LinearAndTable, J2Paths,
                         ::testing::Combine(::testing::Bool(), ::testing::Values(1, 10)));

// Slopes from the closed forms of FORMULAS.md 8d with linear hardening: E_t = EH/(E+H) in uniaxial stress.
TEST(J2, TangentSlopeUniaxialStress) {
  const double h = 2e9, et = kE * h / (kE + h);
  const auto mat = J2Material::with_hardening(kE, kNu, Hardening(250e6, h));
  double ep1 = 0, ep2 = 0, a = 0, b = 0;
  const double e1 = 0.01, e2 = 0.02;
  const double s1 = mat.stress_1d(e1, a, ep1, kE), s2 = mat.stress_1d(e2, b, ep2, kE);
  EXPECT_NEAR((s2 - s1) / (e2 - e1), et, 1e-8 * et);
}

TEST(J2, ElasticUnloadingAfterYield) {
  const auto mat = J2Material::with_hardening(kE, kNu, Hardening(250e6, 2e9));
  double eps_p = 0, ep = 0;
  const double s_peak = mat.stress_1d(0.01, eps_p, ep, kE);
  const double s_back = mat.stress_1d(0.009, eps_p, ep, kE);
  EXPECT_NEAR(s_peak - s_back, kE * 0.001, 1e-6 * kE * 0.001);  // unloading is elastic
}

// Plane-stress return (shells): pure shear and equibiaxial stretching have closed forms. Pure shear:
// tau = G (gamma - sqrt3 p) = sigma_bar(p)/sqrt3. Equibiaxial: sigma = E/(1 - nu) (eps - p/2) = sigma_bar(p)
// (the flow direction P sigma is (1/2, 1/2, 0)). Tolerance 1e-8 relative, 1 and 10 increments.
TEST_P(J2Paths, PlaneStressShearAndEquibiaxial) {
  const auto [table, steps] = GetParam();
  const Law& law = table ? kTable : kLinear;
  const auto mat = make(law, table);
  for (double gamma : {1e-3, 0.03, 0.15}) {
    const double p = std::sqrt(3.0) * kG * gamma <= law(0)
                         ? 0.0
                         : bisect([&](double x) { return std::sqrt(3.0) * kG * (gamma - std::sqrt(3.0) * x) - law(x); }, gamma);
    double sig[3] = {0, 0, 0}, ep = 0;
    const double de[3] = {0, 0, gamma / steps};
    for (int k = 0; k < steps; ++k) mat.stress_plane(sig, de, ep);
    const double tau = kG * (gamma - std::sqrt(3.0) * p);
    EXPECT_NEAR(sig[2], tau, 1e-8 * tau) << gamma;
    EXPECT_NEAR(sig[0], 0.0, 1e-8 * tau);
    EXPECT_NEAR(ep, p, 1e-8 * std::max(p, 1e-3));
  }
  for (double eps : {5e-4, 3e-3, 0.05}) {
    const double c = kE / (1 - kNu);
    const double p = c * eps <= law(0) ? 0.0 : bisect([&](double x) { return c * (eps - 0.5 * x) - law(x); }, 2 * eps);
    double sig[3] = {0, 0, 0}, ep = 0;
    const double de[3] = {eps / steps, eps / steps, 0};
    for (int k = 0; k < steps; ++k) mat.stress_plane(sig, de, ep);
    const double s_ref = c * (eps - 0.5 * p);
    EXPECT_NEAR(sig[0], s_ref, 1e-8 * s_ref) << eps;
    EXPECT_NEAR(sig[1], s_ref, 1e-8 * s_ref);
    EXPECT_NEAR(ep, p, 1e-8 * std::max(p, 1e-3));
  }
}
