#include "wavestrike/fe/elements/beam2d.hpp"

#include <cmath>
#include <numbers>

namespace wavestrike::fe {

namespace {
// Gauss-Legendre points and weights on [-1, 1].
void gauss_legendre(int n, Real* xi, Real* w) {
  switch (n) {
    case 1: xi[0] = 0; w[0] = 2; return;
    default: break;
  }
  // Newton on the Legendre polynomial; n <= 9.
  for (int i = 0; i < n; ++i) {
    Real z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      Real p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const Real p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const Real dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    xi[i] = z;
    w[i] = 2 / ((1 - z * z) * dp * dp);
  }
}
}  // namespace

int BeamSet::add_section(int points, Real thickness, Real width) {
  Section s;
  s.points = points;
  s.thickness = thickness;
  s.width = width;
  s.area = thickness * width;
  Real xi[kMaxThickness], w[kMaxThickness];
  gauss_legendre(points, xi, w);
  for (int i = 0; i < points; ++i) {
    s.y[i] = 0.5 * thickness * xi[i];
    s.w[i] = 0.5 * thickness * w[i] * width;
  }
  sections.push_back(s);
  return static_cast<int>(sections.size()) - 1;
}

void BeamSet::add(int a, int b, Real l0, Real angle0, int section_id, int material_id, Real density, int part_id) {
  nodes.push_back({a, b});
  section.push_back(section_id);
  material.push_back(material_id);
  part.push_back(part_id);
  rest_length.push_back(l0);
  rest_angle.push_back(angle0);
  wave_speed.push_back(std::sqrt(moduli[section_id] / density));
  mass.push_back(density * sections[section_id].area * l0);
  {
    // Highest bending frequency of one free element with its lumped masses (an upper bound of the
    // assembly's, by the element eigenvalue theorem): the mode w1 = -w2, theta1 = theta2 with
    // U = 6 EI (theta + 2w/l)^2 / l gives omega^2 = (12 EI / l) (4 / (l^2 m) + 1 / (2 J)). It exceeds the
    // axial 2c/l when the element is shorter than about its thickness.
    const Section& sec = sections[section_id];
    Real ei = 0;
    for (int i = 0; i < sec.points; ++i) ei += moduli[section_id] * sec.y[i] * sec.y[i] * sec.w[i];
    const std::size_t e = mass.size() - 1;
    const Real j = rotary_inertia(e), m = mass[e];
    bending_dt.push_back(2.0 / std::sqrt(12 * ei / l0 * (4 / (l0 * l0 * m) + 1 / (2 * j))));
  }
  chord_rotation.push_back(0.0);
  for (int k = 0; k < kAlong * kMaxThickness; ++k) {
    fibre_stress.push_back(0);
    fibre_strain.push_back(0);
    fibre_plastic.push_back(0);
    fibre_eps_bar.push_back(0);
  }
  strain_energy.push_back(0);
  plastic_work.push_back(0);
  force.push_back({});
  axial_force.push_back(0);
  stable_dt.push_back(0);
  max_eps_bar.push_back(0);
  max_stress.push_back(0);
}

Real BeamSet::rotary_inertia(std::size_t e) const {
  // The physical rotary inertia rho I l0 / 2 would make the rotational modes of thick elements stiffer than
  // the axial one and cut the step. Scaled to m/2 (l0^2/12 + h^2/4), the highest rotational frequency stays
  // below the axial 2c/l0, so the critical step is l0/c; the extra rotary inertia is O((l0/L)^2) on the
  // bending frequencies (Hughes 1987, sec. 9.3, on rotary-inertia scaling in explicit beams).
  const Real h = sections[section[e]].thickness, l0 = rest_length[e];
  return 0.5 * mass[e] * (l0 * l0 / 12 + h * h / 4);
}

void BeamSet::compute(const std::vector<Vec<2>>& x, const std::vector<Eigen::Matrix<Real, 1, 1>>& theta) {
  // Gauss points along the element, xi in [0, 1], weight 1/2 each.
  static constexpr Real g = 0.28867513459481288225;  // 1 / (2 sqrt 3)
  static constexpr Real xi_g[kAlong] = {0.5 - g, 0.5 + g};
  const long n = static_cast<long>(nodes.size());
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (long e = 0; e < n; ++e) {
    const int a = nodes[e][0], b = nodes[e][1];
    const Vec<2> d = x[b] - x[a];
    const Real l = d.norm(), l0 = rest_length[e];
    const Real c = d[0] / l, s = d[1] / l;
    // chord rotation alpha = beta - beta0, unwrapped against the last value so that it is continuous
    const Real beta0 = rest_angle[e];
    Real alpha = std::atan2(s * std::cos(beta0) - c * std::sin(beta0), c * std::cos(beta0) + s * std::sin(beta0));
    const Real prev = chord_rotation[e];
    alpha += 2 * std::numbers::pi * std::round((prev - alpha) / (2 * std::numbers::pi));
    chord_rotation[e] = alpha;
    const Real u_local = l - l0;
    const Real th1 = std::remainder(theta[a][0] - alpha, 2 * std::numbers::pi);
    const Real th2 = std::remainder(theta[b][0] - alpha, 2 * std::numbers::pi);

    const Section& sec = sections[section[e]];
    const J2Material& mat = materials[material[e]];
    const Real modulus = moduli[section[e]];
    Real f_u = 0, m1 = 0, m2 = 0, energy = 0, plastic = 0, max_ep = 0, max_sig = 0;
    for (int q = 0; q < kAlong; ++q) {
      // Hermite curvature w'' = [(6 xi - 4) th1 + (6 xi - 2) th2] / l0; fibre strain eps = u/l0 - y w''
      const Real b1 = 6 * xi_g[q] - 4, b2 = 6 * xi_g[q] - 2;
      const Real kappa = (b1 * th1 + b2 * th2) / l0;
      Real n_q = 0, m_q = 0;
      for (int i = 0; i < sec.points; ++i) {
        const std::size_t k = (static_cast<std::size_t>(e) * kAlong + q) * kMaxThickness + i;
        const Real eps = u_local / l0 - sec.y[i] * kappa;
        const Real sig_old = fibre_stress[k], eps_old = fibre_strain[k], ep_old = fibre_eps_bar[k];
        const Real sig = mat.stress_1d(eps, fibre_plastic[k], fibre_eps_bar[k], modulus);
        // internal energy per fibre point, trapezoidal in strain (independent of the nodal force work)
        const Real vol = sec.w[i] * 0.5 * l0;
        energy += 0.5 * (sig_old + sig) * (eps - eps_old) * vol;
        plastic += 0.5 * (mat.hardening.flow_stress(ep_old) + mat.hardening.flow_stress(fibre_eps_bar[k])) *
                   (fibre_eps_bar[k] - ep_old) * vol * (mat.plastic ? 1.0 : 0.0);
        fibre_stress[k] = sig;
        fibre_strain[k] = eps;
        max_ep = std::max(max_ep, fibre_eps_bar[k]);
        max_sig = std::max(max_sig, std::abs(sig));
        n_q += sig * sec.w[i];
        m_q -= sig * sec.y[i] * sec.w[i];
      }
      // local internal forces from virtual work, weight 1/2 per Gauss point
      f_u += 0.5 * n_q;
      m1 += 0.5 * m_q * b1;
      m2 += 0.5 * m_q * b2;
    }
    strain_energy[e] += energy;
    plastic_work[e] += plastic;
    max_eps_bar[e] = max_ep;
    max_stress[e] = max_sig;
    axial_force[e] = f_u;
    // global forces f = B^T q (Crisfield eq. 7.32): r = (-c, -s, 0, c, s, 0), z = (s, -c, 0, -s, c, 0)
    const Real mz = (m1 + m2) / l;
    force[e] = {-c * f_u - s * mz, -s * f_u + c * mz, m1, c * f_u + s * mz, s * f_u - c * mz, m2};
    stable_dt[e] = std::min(l0 / wave_speed[e], bending_dt[e]);
  }
}

}  // namespace wavestrike::fe
