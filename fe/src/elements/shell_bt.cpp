#include "wavestrike/fe/elements/shell_bt.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace wavestrike::fe {

namespace {

/// The co-rotational frame of a quad (Belytschko, Lin & Tsay 1984, eq. 2: e3 normal to the diagonals, e1 along
/// 1-2) and, in it, the nodes' in-plane coordinates about the centre, their velocities and rotation rates, the
/// area and the one-point gradients b1, b2 (BLT eq. 4). False (normal_found false) when the diagonals are
/// parallel; area and gradients are set only when it returns true, the gradients only for a positive area.
struct QuadFrame {
  Eigen::Matrix3d rot;
  Real xh[4], yh[4], vx[4], vy[4], vz[4], wx[4], wy[4], b1[4], b2[4];
  Real area = 0;
  bool normal_found = false;
};

bool quad_frame(const Eigen::Vector3d (&p)[4], const Eigen::Vector3d (&vel)[4], const Eigen::Vector3d (&om)[4], QuadFrame& f) {
  using V3 = Eigen::Vector3d;
  V3 e3 = (p[2] - p[0]).cross(p[3] - p[1]);
  const Real n3 = e3.norm();
  if (!(n3 > 0)) return false;
  f.normal_found = true;
  e3 /= n3;
  V3 e1 = (p[1] - p[0]) - (p[1] - p[0]).dot(e3) * e3;
  e1.normalize();
  const V3 e2 = e3.cross(e1);
  f.rot.row(0) = e1;
  f.rot.row(1) = e2;
  f.rot.row(2) = e3;
  const V3 c = 0.25 * (p[0] + p[1] + p[2] + p[3]);
  for (int i = 0; i < 4; ++i) {
    const V3 d = f.rot * (p[i] - c);
    f.xh[i] = d[0];
    f.yh[i] = d[1];
    const V3 vl = f.rot * vel[i];
    const V3 wl = f.rot * om[i];
    f.vx[i] = vl[0];
    f.vy[i] = vl[1];
    f.vz[i] = vl[2];
    f.wx[i] = wl[0];
    f.wy[i] = wl[1];
  }
  const Real* xh = f.xh;
  const Real* yh = f.yh;
  f.area = 0.5 * ((xh[2] - xh[0]) * (yh[3] - yh[1]) + (xh[1] - xh[3]) * (yh[2] - yh[0]));
  if (f.area > 0) {
    const Real inv2a = 1 / (2 * f.area);
    const Real c1[4] = {(yh[1] - yh[3]), (yh[2] - yh[0]), (yh[3] - yh[1]), (yh[0] - yh[2])};
    const Real c2[4] = {(xh[3] - xh[1]), (xh[0] - xh[2]), (xh[1] - xh[3]), (xh[2] - xh[0])};
    for (int i = 0; i < 4; ++i) f.b1[i] = c1[i] * inv2a, f.b2[i] = c2[i] * inv2a;
  }
  return true;
}
void gauss_points(int n, Real* z, Real* w) {
  // Gauss-Legendre on [-1, 1] by Newton on P_n
  if (n == 1) {
    z[0] = 0;
    w[0] = 2;
    return;
  }
  for (int i = 0; i < n; ++i) {
    Real x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      Real p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const Real p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const Real dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    z[i] = x;
    w[i] = 2 / ((1 - x * x) * dp * dp);
  }
}
/// Gauss-Legendre points and weights for 1..kMaxThickness points, computed once (not per element and step).
struct GaussTable {
  Real z[ShellSet::kMaxThickness + 1][ShellSet::kMaxThickness], w[ShellSet::kMaxThickness + 1][ShellSet::kMaxThickness];
  GaussTable() {
    for (int n = 1; n <= ShellSet::kMaxThickness; ++n) gauss_points(n, z[n], w[n]);
  }
};
const GaussTable& gauss_table() {
  static const GaussTable table;
  return table;
}
}  // namespace

void ShellSet::add(const std::array<int, 4>& n, int material_id, Real t, int nip, Real rho, Real hourglass,
                   int part_id, Real failure_eps) {
  nodes.push_back(n);
  failure_strain.push_back(failure_eps);
  eroded.push_back(0);
  material.push_back(material_id);
  points.push_back(nip);
  part.push_back(part_id);
  thickness.push_back(t);
  density.push_back(rho);
  hourglass_ratio.push_back(hourglass);
  const J2Material& mat = materials.at(static_cast<std::size_t>(material_id));
  wave_speed.push_back(std::sqrt(mat.youngs_modulus / (rho * (1 - mat.poisson_ratio * mat.poisson_ratio))));
  point_start.push_back(eps_bar.size());
  stress.insert(stress.end(), static_cast<std::size_t>(nip) * kStress, 0.0);
  eps_bar.insert(eps_bar.end(), static_cast<std::size_t>(nip), 0.0);
  hourglass_force.push_back({});
  strain_energy.push_back(0);
  plastic_work.push_back(0);
  hourglass_energy.push_back(0);
  force.push_back({});
  stable_dt.push_back(0);
  max_eps_bar.push_back(0);
  max_von_mises.push_back(0);
  area.push_back(0);
  status.push_back(0);
}

std::size_t ShellSet::eroded_count() const {
  std::size_t k = 0;
  for (auto f : eroded) k += f;
  return k;
}

void ShellSet::padded_state(std::vector<Real>& stress_out, std::vector<Real>& eps_bar_out) const {
  stress_out.assign(size() * kMaxThickness * kStress, 0.0);
  eps_bar_out.assign(size() * kMaxThickness, 0.0);
  for (std::size_t e = 0; e < size(); ++e)
    for (int k = 0; k < points[e]; ++k) {
      for (int j = 0; j < kStress; ++j)
        stress_out[(e * kMaxThickness + k) * kStress + j] = stress[(point_start[e] + k) * kStress + j];
      eps_bar_out[e * kMaxThickness + k] = eps_bar[point_start[e] + k];
    }
}

void ShellSet::set_padded_state(const std::vector<Real>& stress_in, const std::vector<Real>& eps_bar_in) {
  if (stress_in.size() != size() * kMaxThickness * kStress || eps_bar_in.size() != size() * kMaxThickness)
    throw std::runtime_error("shell point state has the wrong size");
  for (std::size_t e = 0; e < size(); ++e)
    for (int k = 0; k < points[e]; ++k) {
      for (int j = 0; j < kStress; ++j)
        stress[(point_start[e] + k) * kStress + j] = stress_in[(e * kMaxThickness + k) * kStress + j];
      eps_bar[point_start[e] + k] = eps_bar_in[e * kMaxThickness + k];
    }
}

void ShellSet::compute(const std::vector<Vec<3>>& x, const std::vector<Vec<3>>& v,
                       const std::vector<Eigen::Matrix<Real, 3, 1>>& omega, Real dt) {
  using V3 = Eigen::Vector3d;
  const long n = static_cast<long>(nodes.size());
  (void)gauss_table();  // initialise outside the parallel region
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (long e = 0; e < n; ++e) {
    if (eroded[e]) {
      // gone: no force, no step limit (its force array was zeroed when it eroded)
      stable_dt[e] = std::numeric_limits<Real>::infinity();
      status[e] = 0;
      continue;
    }
    const auto& nd = nodes[e];
    status[e] = 0;
    const V3 vn[4] = {v[nd[0]], v[nd[1]], v[nd[2]], v[nd[3]]}, wn[4] = {omega[nd[0]], omega[nd[1]], omega[nd[2]], omega[nd[3]]};
    const V3 xn[4] = {x[nd[0]], x[nd[1]], x[nd[2]], x[nd[3]]};
    QuadFrame now;
    if (!quad_frame(xn, vn, wn, now) || !(now.area > 0)) {
      if (now.normal_found) area[e] = now.area;
      status[e] = 1;
      stable_dt[e] = 0;
      continue;
    }
    area[e] = now.area;
    const Eigen::Matrix3d& rot = now.rot;
    const Real a = now.area;
    const Real* xh = now.xh;
    const Real* yh = now.yh;
    const Real* b1 = now.b1;
    const Real* b2 = now.b2;
    // The rates of the step from x^{n-1} to x^n: by default in the frame and gradients of x^n (BLT); with
    // midstep_strain in those of the mid-step x^{n-1/2} = x^n - dt/2 v^{n-1/2} (Hughes & Winget 1980: the strain
    // increment is then second-order accurate and the element's sigma:d_eps matches the work of its nodal
    // forces over the step to second order; the forces stay at x^n). A mid-step quad with no normal keeps
    // everything of x^n; one of no area keeps the gradients of x^n.
    QuadFrame rates = now;
    if (midstep_strain && dt > 0) {
      const V3 ym[4] = {xn[0] - 0.5 * dt * vn[0], xn[1] - 0.5 * dt * vn[1], xn[2] - 0.5 * dt * vn[2], xn[3] - 0.5 * dt * vn[3]};
      QuadFrame m;
      if (quad_frame(ym, vn, wn, m)) {
        rates = m;
        if (!(m.area > 0))
          for (int i = 0; i < 4; ++i) rates.b1[i] = now.b1[i], rates.b2[i] = now.b2[i];
      }
    }
    const Real *rb1 = rates.b1, *rb2 = rates.b2, *rvx = rates.vx, *rvy = rates.vy, *rvz = rates.vz, *rwx = rates.wx, *rwy = rates.wy;
    const Real *rxh = rates.xh, *ryh = rates.yh;
    // mid-surface rates: membrane, curvature, transverse shear (BLT eqs. 5-7, one-point quadrature)
    Real dxx = 0, dyy = 0, dxy = 0, kxx = 0, kyy = 0, kxy = 0, gxz = 0, gyz = 0;
    for (int i = 0; i < 4; ++i) {
      dxx += rb1[i] * rvx[i];
      dyy += rb2[i] * rvy[i];
      dxy += rb2[i] * rvx[i] + rb1[i] * rvy[i];
      kxx += rb1[i] * rwy[i];
      kyy -= rb2[i] * rwx[i];
      kxy += rb2[i] * rwy[i] - rb1[i] * rwx[i];
      gxz += rb1[i] * rvz[i] + 0.25 * rwy[i];
      gyz += rb2[i] * rvz[i] - 0.25 * rwx[i];
    }
    const J2Material& mat = materials[material[e]];
    const Real t = thickness[e], kappa_g = 5.0 / 6.0 * mat.shear_modulus;
    const Real* zq = gauss_table().z[points[e]];
    const Real* wq = gauss_table().w[points[e]];
    Real nxx = 0, nyy = 0, nxy = 0, mxx = 0, myy = 0, mxy = 0, qx = 0, qy = 0;
    Real energy = 0, plastic = 0, max_ep = 0, max_vm2 = 0;  // max_vm2: the largest squared von Mises stress
    for (int k = 0; k < points[e]; ++k) {
      const Real z = 0.5 * t * zq[k], w = 0.5 * t * wq[k];  // [m]
      Real* s = &stress[(point_start[e] + k) * kStress];
      Real& ep = eps_bar[point_start[e] + k];
      const Real de[3] = {(dxx + z * kxx) * dt, (dyy + z * kyy) * dt, (dxy + z * kxy) * dt};
      const Real old[5] = {s[0], s[1], s[2], s[3], s[4]};
      const Real ep_old = ep;
      mat.stress_plane(s, de, ep);
      s[3] += kappa_g * gxz * dt;
      s[4] += kappa_g * gyz * dt;
      // internal energy, trapezoidal in strain, per unit area
      energy += w * (0.5 * (old[0] + s[0]) * de[0] + 0.5 * (old[1] + s[1]) * de[1] + 0.5 * (old[2] + s[2]) * de[2] +
                     0.5 * (old[3] + s[3]) * gxz * dt + 0.5 * (old[4] + s[4]) * gyz * dt);
      // (an elastic point adds exactly 0: skipping it changes no bit)
      if (ep != ep_old)
        plastic += w * 0.5 * (mat.hardening.flow_stress(ep_old) + mat.hardening.flow_stress(ep)) * (ep - ep_old);
      max_ep = std::max(max_ep, ep);
      max_vm2 = std::max(max_vm2, s[0] * s[0] + s[1] * s[1] - s[0] * s[1] + 3 * s[2] * s[2]);
      nxx += w * s[0];
      nyy += w * s[1];
      nxy += w * s[2];
      mxx += w * z * s[0];
      myy += w * z * s[1];
      mxy += w * z * s[2];
      qx += w * s[3];
      qy += w * s[4];
    }
    strain_energy[e] += a * energy;
    plastic_work[e] += a * plastic;
    max_eps_bar[e] = max_ep;
    max_von_mises[e] = std::sqrt(max_vm2);  // sqrt is monotonic: the same as the largest square root
    // nodal internal forces and moments = d(power)/d(velocity), local frame
    Real f[4][5];
    for (int i = 0; i < 4; ++i) {
      f[i][0] = a * (b1[i] * nxx + b2[i] * nxy);
      f[i][1] = a * (b2[i] * nyy + b1[i] * nxy);
      f[i][2] = a * (b1[i] * qx + b2[i] * qy);
      f[i][3] = a * (-b2[i] * myy - b1[i] * mxy - 0.25 * qy);
      f[i][4] = a * (b1[i] * mxx + b2[i] * mxy + 0.25 * qx);
    }
    // hourglass control, stiffness form (BLT eqs. 21-25): gamma = h - (h.x) b1 - (h.y) b2, h = (1,-1,1,-1)
    const Real hx = xh[0] - xh[1] + xh[2] - xh[3], hy = yh[0] - yh[1] + yh[2] - yh[3];
    Real gam[4];
    const Real hsign[4] = {1, -1, 1, -1};
    Real bb = 0;
    for (int i = 0; i < 4; ++i) {
      gam[i] = hsign[i] - hx * b1[i] - hy * b2[i];
      bb += b1[i] * b1[i] + b2[i] * b2[i];
    }
    // the hourglass rates of the step in the same geometry as the strain rates (x^n, or x^{n-1/2})
    Real rgam[4];
    {
      const Real rhx = rxh[0] - rxh[1] + rxh[2] - rxh[3], rhy = ryh[0] - ryh[1] + ryh[2] - ryh[3];
      for (int i = 0; i < 4; ++i) rgam[i] = hsign[i] - rhx * rb1[i] - rhy * rb2[i];
    }
    Real qd[5] = {0, 0, 0, 0, 0};
    for (int i = 0; i < 4; ++i) {
      qd[0] += rgam[i] * rvx[i];
      qd[1] += rgam[i] * rvy[i];
      qd[2] += rgam[i] * rvz[i];
      qd[3] += rgam[i] * rwx[i];
      qd[4] += rgam[i] * rwy[i];
    }
    const Real r = hourglass_ratio[e], ym = mat.youngs_modulus;
    const Real cm = r * ym * t * a * bb / 8, cw = r * kappa_g * t * t * t * a * bb / 12,
               ct = r * ym * t * t * t * a * bb / 192;
    const Real coef[5] = {cm, cm, cw, ct, ct};
    auto& q = hourglass_force[e];
    Real hg_energy = 0;
    for (int j = 0; j < 5; ++j) {
      const Real q_old = q[j];
      q[j] += coef[j] * qd[j] * dt;
      hg_energy += 0.5 * (q_old + q[j]) * qd[j] * dt;
    }
    hourglass_energy[e] += hg_energy;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 5; ++j) f[i][j] += gam[i] * q[j];
    // back to the global frame
    auto& out = force[e];
    for (int i = 0; i < 4; ++i) {
      const V3 fg = rot.transpose() * V3(f[i][0], f[i][1], f[i][2]);
      const V3 mg = rot.transpose() * V3(f[i][3], f[i][4], 0.0);
      for (int k = 0; k < 3; ++k) {
        out[6 * i + k] = fg[k];
        out[6 * i + 3 + k] = mg[k];
      }
    }
    // stable step (LS-DYNA): characteristic length = area / longest side, plate wave speed
    Real l2max = 0;
    for (int i = 0; i < 4; ++i) {
      const int j = (i + 1) % 4;
      const Real dx = xh[j] - xh[i], dy = yh[j] - yh[i];
      l2max = std::max(l2max, dx * dx + dy * dy);  // no std::hypot: no over/underflow at element sizes
    }
    const Real lmax = std::sqrt(l2max);
    stable_dt[e] = a / lmax / wave_speed[e];
    if (max_ep >= failure_strain[e]) {
      // erosion at the end of this step: the element's last force is not applied
      eroded[e] = 1;
      out.fill(0.0);
      stable_dt[e] = std::numeric_limits<Real>::infinity();
    }
  }
}

}  // namespace wavestrike::fe
