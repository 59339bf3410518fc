#include "wavestrike/fe/contact/seabed.hpp"

#include <algorithm>
#include <cmath>

namespace wavestrike::fe {

template <int D>
void Seabed<D>::compute(const std::vector<Vec<D>>& x, const std::vector<Vec<D>>& v, const std::vector<Real>& mass,
                        Real dt, std::vector<Vec<D>>& f_int) {
  if (!enabled) return;
  Real e = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const int n = nodes[i];
    const Real gap = level - x[n][up];  // > 0: below the seabed
    Vec<D> f_diss = Vec<D>::Zero();
    Real fn = 0;
    if (gap > 0) {
      const Real fe = stiffness[i] * gap;
      // dashpot on the normal velocity; the total normal force never pulls the node down
      const Real fd = std::max(-damping[i] * v[n][up], -fe);
      fn = fe + fd;
      e += 0.5 * fe * gap;
      f_diss[up] = fd;
      if (friction > 0 && dt > 0) {
        Vec<D> vt = v[n];
        vt[up] = 0;
        const Real speed = vt.norm();
        if (speed > 0) {
          const Real ft = std::min(friction * fn, mass[n] * speed / dt);
          f_diss -= (ft / speed) * vt;
        }
      }
      Vec<D> f = f_diss;
      f[up] += fe;
      f_int[n] -= f;
    }
    if (started[i]) dissipated -= 0.5 * (dissipative[i] + f_diss).dot(x[n] - x_last[i]);
    dissipative[i] = f_diss;
    x_last[i] = x[n];
    started[i] = 1;
    normal_force[i] = fn;
  }
  energy = e;
}

template <int D>
int Seabed<D>::index_of(int n) const {
  const auto it = std::lower_bound(nodes.begin(), nodes.end(), n);
  return (it != nodes.end() && *it == n) ? static_cast<int>(it - nodes.begin()) : -1;
}

template struct Seabed<2>;
template struct Seabed<3>;

}  // namespace wavestrike::fe
