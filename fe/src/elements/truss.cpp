#include "wavestrike/fe/elements/truss.hpp"

#include <cmath>

namespace wavestrike::fe {

template <int D>
void TrussSet<D>::add(int a, int b, Real rest, Real ea, Real rho_a, bool tension, Real zeta, int part_id) {
  nodes.push_back({a, b});
  rest_length.push_back(rest);
  axial_stiffness.push_back(ea);
  // c = sqrt(EA / (rho A)); with half the element mass at each end the critical step is L0 / c.
  wave_speed.push_back(std::sqrt(ea / rho_a));
  mass.push_back(rho_a * rest);
  // critical damping of the axial mode of two end masses m/2: c_crit = 2 sqrt(k m/4) = sqrt(k m)
  damping_ratio.push_back(zeta);
  damping_coefficient.push_back(zeta * std::sqrt(ea / rest * rho_a * rest));
  damper_force.push_back(0.0);
  damper_work.push_back(0.0);
  tension_only.push_back(tension ? 1 : 0);
  part.push_back(part_id);
  length.push_back(-1.0);  // set on the first compute
  axial_force.push_back(0.0);
  strain_energy.push_back(0.0);
  force_b.push_back(Vec<D>::Zero());
  stable_dt.push_back(0.0);
}

template <int D>
void TrussSet<D>::compute(const std::vector<Vec<D>>& x, const std::vector<Vec<D>>& v) {
  const long n = static_cast<long>(nodes.size());
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (long e = 0; e < n; ++e) {
    const Vec<D> d = x[nodes[e][1]] - x[nodes[e][0]];
    const Real l = d.norm();
    Real force = axial_stiffness[e] * (l - rest_length[e]) / rest_length[e];
    if (tension_only[e] && force < 0) force = 0;
    // dashpot on the elongation rate (half-step velocities); acts only while the element carries load
    Real fd = 0;
    if (damping_coefficient[e] > 0 && (force > 0 || !tension_only[e]) && l > 0)
      fd = damping_coefficient[e] * (v[nodes[e][1]] - v[nodes[e][0]]).dot(d) / l;
    if (length[e] >= 0) damper_work[e] += 0.5 * (damper_force[e] + fd) * (l - length[e]);
    damper_force[e] = fd;
    // strain energy of the (elastic) law as a state function, U = N^2 L0 / (2 EA): exact also across the
    // slack/taut kink of a tension-only cable, where an incremental rule would pick up a step-size error
    strain_energy[e] = 0.5 * force * force * rest_length[e] / axial_stiffness[e];
    length[e] = l;
    axial_force[e] = force;
    force_b[e] = (l > 0 ? (force + fd) / l : 0.0) * d;  // dU/dx_b = N e
    // critical step of a damped oscillator: (2/omega)(sqrt(1 + zeta^2) - zeta)
    const Real z = damping_ratio[e];
    stable_dt[e] = rest_length[e] / wave_speed[e] * (std::sqrt(1 + z * z) - z);
  }
}

template struct TrussSet<2>;
template struct TrussSet<3>;

}  // namespace wavestrike::fe
