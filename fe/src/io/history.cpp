#include "wavestrike/fe/io/history.hpp"

#include <numbers>

namespace wavestrike::fe {

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;
const char* const kAxes[] = {"x", "y", "z"};
}  // namespace

template <int D>
HistoryLayout<D>::HistoryLayout(const Solver<D>& solver, const std::vector<Probe<D>>& probes, bool coupled)
    : coupled_(coupled) {
  using Column = common::HistoryWriter::Column;
  const std::string J = D == 2 ? "J/m" : "J";  // 2D: per metre of width
  columns_ = {{"t", "s"}};
  if (coupled_) columns_.push_back({"phase", "0 relaxation 1 transient"});
  for (const Column& c : std::vector<Column>{{"step", "-"},
                                             {"dt", "s"},
                                             {"kinetic", J},
                                             {"internal", J},
                                             {"internal_elastic", J},
                                             {"internal_plastic", J},
                                             {"hourglass", J},
                                             {"eroded", J},
                                             {"external_work", J},
                                             {"interface_work", J},
                                             {"damping_work", J},
                                             {"element_work", J},
                                             {"energy_balance_error", "-"}})
    columns_.push_back(c);
  for (const auto& b : solver.model().bodies) {
    for (int k = 0; k < D; ++k) columns_.push_back({b.name + "." + kAxes[k], "m"});
    for (int k = 0; k < D; ++k) columns_.push_back({b.name + ".v" + kAxes[k], "m/s"});
    if constexpr (D == 2) {
      columns_.push_back({b.name + ".angle", "deg"});
      columns_.push_back({b.name + ".omega", "deg/s"});
      angle0_.push_back(b.angle);
    } else {
      for (int k = 0; k < 3; ++k) columns_.push_back({b.name + ".r" + kAxes[k], "deg"});
      for (int k = 0; k < 3; ++k) columns_.push_back({b.name + ".w" + kAxes[k], "deg/s"});
      orientation0_.push_back(b.orientation);
    }
  }
  if (coupled_) columns_.push_back({"n_sub", "-"});
  for (const auto& p : probes) columns_.push_back({p.spec().name, p.unit()});
}

template <int D>
std::vector<double> HistoryLayout<D>::row(const Solver<D>& solver, double dt, const std::vector<double>& probe_values,
                                          double phase, double n_sub) const {
  const auto& e = solver.energies();
  std::vector<double> r{solver.time()};
  r.reserve(columns_.size());
  if (coupled_) r.push_back(phase);
  for (double v : {static_cast<double>(solver.steps()), dt, e.kinetic, e.internal, e.elastic(), e.plastic, e.hourglass,
                   e.eroded, e.external_work, e.interface_work, e.damping_work, e.element_work, e.balance_error()})
    r.push_back(v);
  const auto& bodies = solver.model().bodies;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const auto& b = bodies[i];
    for (int k = 0; k < D; ++k) r.push_back(b.x_cg[k]);
    for (int k = 0; k < D; ++k) r.push_back(b.v_cg[k]);
    const auto w = b.angular_velocity();
    if constexpr (D == 2) {
      r.push_back((b.angle - angle0_[i]) * kDeg);
      r.push_back(w[0] * kDeg);
    } else {
      const Eigen::AngleAxisd turned(b.orientation * orientation0_[i].conjugate());
      const Eigen::Vector3d rv = turned.axis() * turned.angle() * kDeg;
      for (int k = 0; k < 3; ++k) r.push_back(rv[k]);
      for (int k = 0; k < 3; ++k) r.push_back(w[k] * kDeg);
    }
  }
  if (coupled_) r.push_back(n_sub);
  r.insert(r.end(), probe_values.begin(), probe_values.end());
  return r;
}

template class HistoryLayout<2>;
template class HistoryLayout<3>;

}  // namespace wavestrike::fe
