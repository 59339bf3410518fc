#include "wavestrike/fe/elements/truss.hpp"

#include <cmath>

namespace wavestrike::fe {

template <int D>
void TrussSet<D>::add(int a, int b, Real rest, Real ea, Real rho_a, Real density, bool tension, int part_id) {
  nodes.push_back({a, b});
  rest_length.push_back(rest);
  axial_stiffness.push_back(ea);
  // c = sqrt(EA / (rho A)); with half the element mass at each end the critical step is L0 / c.
  wave_speed.push_back(std::sqrt(ea / rho_a));
  mass.push_back(rho_a * rest);
  tension_only.push_back(tension ? 1 : 0);
  part.push_back(part_id);
  length.push_back(-1.0);  // set on the first compute
  axial_force.push_back(0.0);
  strain_energy.push_back(0.0);
  force_b.push_back(Vec<D>::Zero());
  stable_dt.push_back(0.0);
  (void)density;
}

template <int D>
void TrussSet<D>::compute(const std::vector<Vec<D>>& x) {
  const long n = static_cast<long>(nodes.size());
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (long e = 0; e < n; ++e) {
    const Vec<D> d = x[nodes[e][1]] - x[nodes[e][0]];
    const Real l = d.norm();
    Real force = axial_stiffness[e] * (l - rest_length[e]) / rest_length[e];
    if (tension_only[e] && force < 0) force = 0;
    // strain energy increment, trapezoidal in the elongation (exact for the linear law)
    if (length[e] >= 0) strain_energy[e] += 0.5 * (axial_force[e] + force) * (l - length[e]);
    length[e] = l;
    axial_force[e] = force;
    force_b[e] = (l > 0 ? force / l : 0.0) * d;  // dU/dx_b = N e
    stable_dt[e] = rest_length[e] / wave_speed[e];
  }
}

template struct TrussSet<2>;
template struct TrussSet<3>;

}  // namespace wavestrike::fe
