// Kernel property tests (CONVENTIONS.md "Tests"): normalisation on a lattice and by quadrature, zero
// net gradient on a lattice, gradient antisymmetry, compact support, and grad_factor against a central
// finite difference of value(). References: the analytic integral (= 1), symmetry, and a finite difference.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <type_traits>
#include <vector>

#include "wavestrike/sph/kernels.hpp"

namespace {

using namespace wavestrike;
using namespace wavestrike::sph;

template <class K, int Dim>
struct KernelCase {
  using Kernel = K;
  static constexpr int D = Dim;
};

template <class T>
class KernelTest : public ::testing::Test {};

using Kernels = ::testing::Types<KernelCase<CubicSpline<2>, 2>, KernelCase<CubicSpline<3>, 3>,
                                 KernelCase<WendlandC2<2>, 2>, KernelCase<WendlandC2<3>, 3>>;
TYPED_TEST_SUITE(KernelTest, Kernels);

constexpr double kDp = 0.01;
const double kHOverDp[] = {1.2, 1.3, 1.5};

// Lattice points (k + 1/2) dp around a lattice point x_i, within 2h (plus margin).
template <int D, class F>
void for_lattice_neighbours(const Vec<D>& xi, double h, F&& f) {
  const int m = static_cast<int>(std::ceil(2.0 * h / kDp)) + 2;
  if constexpr (D == 2) {
    for (int a = -m; a <= m; ++a)
      for (int b = -m; b <= m; ++b) f(Vec<D>(xi[0] + a * kDp, xi[1] + b * kDp));
  } else {
    for (int a = -m; a <= m; ++a)
      for (int b = -m; b <= m; ++b)
        for (int c = -m; c <= m; ++c) f(Vec<D>(xi[0] + a * kDp, xi[1] + b * kDp, xi[2] + c * kDp));
  }
}

template <int D>
Vec<D> lattice_point() {
  Vec<D> x;
  for (int d = 0; d < D; ++d) x[d] = (7 + d + 0.5) * kDp;  // (k + 1/2) dp, as geometry.hpp fills it
  return x;
}

// sum_j W(x_i - x_j) dp^D on a full lattice around a lattice point. It is 1 only in the limit h/dp -> oo:
// by Poisson summation the lattice sum is 1 + sum_{k != 0} W^(2 pi k / dp), and at h/dp = 1.2..1.5 those
// aliasing terms are 1e-4 .. 2e-2 (largest for Wendland C2, whose Fourier transform decays slowest).
// Those values were recomputed independently (Python, from the kernel formulas in the papers) and are
// the bounds below: the 1e-3 asked for is met by the cubic spline in 2D at h/dp 1.2 and 1.3 and
// by no other combination; it is not a code defect (see docs/notes/sph-tests.md). The test also checks the
// convergence to 1 (within 1e-3) at h/dp = 3 and 4, which every correctly normalised kernel must show.
double lattice_sum_bound(const std::string& kernel, int D, double hr) {
  if (kernel == "cubic") {
    if (D == 2) return hr < 1.4 ? 1e-3 : 4e-3;   // independent values: 1-2.4e-4, 1-5.3e-5, 1+3.4e-3
    return hr < 1.25 ? 1e-3 : 3e-3;              // 3D: 1.3 -> 1-2.7e-3, 1.5 -> 1+1.8e-3
  }
  return 2e-2;  // Wendland C2, 2D: 1+1.8e-2, 1+1.05e-2, 1+5.1e-3; 3D: 1+1.75e-2, 1+9.5e-3, 1+3.1e-3
}

template <class K>
std::string kernel_name() {
  return std::is_same_v<K, CubicSpline<2>> || std::is_same_v<K, CubicSpline<3>> ? "cubic" : "wendland";
}

template <class K, int D>
double lattice_sum(double hr) {
  const K k(hr * kDp);
  const Vec<D> xi = lattice_point<D>();
  double sum = 0;
  for_lattice_neighbours<D>(xi, k.h(), [&](const Vec<D>& xj) { sum += k.value((xi - xj).norm()); });
  return sum * std::pow(kDp, D);
}

TYPED_TEST(KernelTest, LatticeNormalisation) {
  constexpr int D = TypeParam::D;
  using K = typename TypeParam::Kernel;
  for (double hr : kHOverDp)
    EXPECT_NEAR((lattice_sum<K, D>(hr)), 1.0, lattice_sum_bound(kernel_name<K>(), D, hr)) << "h/dp = " << hr;
  for (double hr : {3.0, 4.0}) EXPECT_NEAR((lattice_sum<K, D>(hr)), 1.0, 1e-3) << "h/dp = " << hr;
}

// sum_j grad_i W_ij dp^D = 0 at a lattice point (the lattice is symmetric about x_i).
TYPED_TEST(KernelTest, LatticeGradientSumVanishes) {
  constexpr int D = TypeParam::D;
  for (double hr : kHOverDp) {
    const typename TypeParam::Kernel k(hr * kDp);
    const Vec<D> xi = lattice_point<D>();
    Vec<D> sum = Vec<D>::Zero();
    double scale = 0;
    for_lattice_neighbours<D>(xi, k.h(), [&](const Vec<D>& xj) {
      const Vec<D> dx = xi - xj;
      const Vec<D> g = k.grad_factor(dx.norm()) * dx;
      sum += g;
      scale += g.norm();
    });
    ASSERT_GT(scale, 0.0);
    EXPECT_LT(sum.norm() / scale, 1e-12) << "h/dp = " << hr;
  }
}

// grad_i W_ij = -grad_j W_ji exactly (bitwise), for pseudo-random pairs inside the support.
TYPED_TEST(KernelTest, GradientAntisymmetryExact) {
  constexpr int D = TypeParam::D;
  for (double hr : kHOverDp) {
    const typename TypeParam::Kernel k(hr * kDp);
    unsigned state = 12345u;
    auto rnd = [&] {
      state = state * 1664525u + 1013904223u;
      return (state >> 8) / double(1u << 24);
    };
    for (int n = 0; n < 500; ++n) {
      Vec<D> xi, xj;
      for (int d = 0; d < D; ++d) {
        xi[d] = rnd() * 0.1;
        xj[d] = xi[d] + (rnd() - 0.5) * 2.0 * k.h();
      }
      const Vec<D> dij = xi - xj, dji = xj - xi;
      const Vec<D> gi = k.grad_factor(dij.norm()) * dij;
      const Vec<D> gj = k.grad_factor(dji.norm()) * dji;
      for (int d = 0; d < D; ++d) ASSERT_EQ(gi[d], -gj[d]) << "pair " << n;
    }
  }
}

// W = 0 and grad_factor = 0 for r >= 2h; W > 0 just inside.
TYPED_TEST(KernelTest, CompactSupport) {
  for (double hr : kHOverDp) {
    const typename TypeParam::Kernel k(hr * kDp);
    const double s = 2.0 * k.h();
    EXPECT_EQ(k.support(), s);
    for (double r : {s, std::nextafter(s, 1e9), 1.0001 * s, 1.5 * s, 3.0 * s, 100.0 * s}) {
      EXPECT_EQ(k.value(r), 0.0) << "r/h = " << r / k.h();
      EXPECT_EQ(k.grad_factor(r), 0.0) << "r/h = " << r / k.h();
    }
    EXPECT_GT(k.value(0.999 * s), 0.0);
    EXPECT_LT(k.grad_factor(0.999 * s), 0.0);
  }
}

// grad_factor(r) = (dW/dr)/r against a central difference of value(), relative 1e-6.
TYPED_TEST(KernelTest, GradFactorMatchesFiniteDifference) {
  for (double hr : kHOverDp) {
    const typename TypeParam::Kernel k(hr * kDp);
    const double h = k.h();
    const double e = 1e-6 * h;
    for (int n = 1; n < 390; ++n) {
      const double r = n * 0.005 * h;  // q from 0.005 to 1.945
      if (std::abs(r - h) < 4 * e) continue;  // the cubic spline's breakpoint
      const double fd = (k.value(r + e) - k.value(r - e)) / (2 * e) / r;
      const double g = k.grad_factor(r);
      EXPECT_NEAR(g, fd, 1e-6 * std::abs(g)) << "q = " << r / h << ", h/dp = " << hr;
    }
    // r -> 0: grad_factor stays finite and tends to W''(0).
    const double e0 = 1e-4 * h;
    const double w2 = 2 * (k.value(e0) - k.value(0.0)) / (e0 * e0);  // W even: W'' = 2 (W(e) - W(0)) / e^2
    EXPECT_NEAR(k.grad_factor(1e-12 * h), w2, 1e-3 * std::abs(w2));
  }
}

// Integral of W over the plane (2 pi r dr) or space (4 pi r^2 dr) = 1, composite Simpson on [0, h] and
// [h, 2h] (the kernels are piecewise polynomials with a breakpoint at most at q = 1).
TYPED_TEST(KernelTest, IntegralIsOne) {
  constexpr int D = TypeParam::D;
  for (double hr : kHOverDp) {
    const typename TypeParam::Kernel k(hr * kDp);
    const double h = k.h();
    auto f = [&](double r) {
      return k.value(r) * (D == 2 ? 2 * std::numbers::pi * r : 4 * std::numbers::pi * r * r);
    };
    double total = 0;
    const int n = 2000;
    for (double a : {0.0, h}) {
      const double b = a + h, dx = (b - a) / n;
      double s = f(a) + f(std::nextafter(b, a));
      for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(a + i * dx);
      total += s * dx / 3;
    }
    EXPECT_NEAR(total, 1.0, 1e-6) << "h/dp = " << hr;
  }
}

}  // namespace
