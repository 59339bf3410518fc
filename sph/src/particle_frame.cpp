#include "wavestrike/sph/particle_frame.hpp"

namespace wavestrike::sph {

template <int D>
common::FieldFrame particle_frame(const Solver<D>& s) {
  const auto& p = s.particles();
  common::FieldFrame f;
  f.time = s.clock().time();
  f.dim = D;
  const std::size_t n = p.size();
  f.points.resize(n * D);
  common::Field vel{"velocity", D, std::vector<double>(n * D)};
  common::Field pres{"pressure", 1, p.p};
  common::Field dens{"density", 1, p.rho};
  common::Field kind{"kind", 1, std::vector<double>(n)};
  common::Field id{"id", 1, std::vector<double>(n)};
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < D; ++d) {
      f.points[D * i + d] = p.x[i][d];
      vel.values[D * i + d] = p.v[i][d];
    }
    kind.values[i] = p.kind[i];
    id.values[i] = static_cast<double>(p.id[i]);
  }
  f.point_fields = {vel, pres, dens, kind, id};
  return f;
}

template common::FieldFrame particle_frame<2>(const Solver<2>&);
template common::FieldFrame particle_frame<3>(const Solver<3>&);

}  // namespace wavestrike::sph
