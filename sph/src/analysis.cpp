#include "wavestrike/sph/analysis.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace wavestrike::sph {

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double xq) {
  if (x.empty() || xq < x.front() || xq > x.back()) return std::numeric_limits<double>::quiet_NaN();
  std::size_t k = 1;
  while (k < x.size() && x[k] < xq) ++k;
  if (k >= x.size()) return y.back();
  const double w = (x[k] == x[k - 1]) ? 0.0 : (xq - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + w * (y[k] - y[k - 1]);
}

std::vector<common::Metric> surge_front_metrics(const SurgeFrontAnalysis& cfg, double g,
                                                const std::vector<double>& t, const std::vector<double>& front) {
  const auto ref = common::CsvTable::read(cfg.reference);
  const auto ref_t = ref.column("T");
  const auto ref_z = ref.column("Z");
  const double a = cfg.column_width;
  const double scale = std::sqrt(2.0 * g / a);
  std::vector<double> sim_t(t.size()), sim_z(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    sim_t[k] = t[k] * scale;
    sim_z[k] = front[k] / a;
  }
  double sum2 = 0, emin = std::numeric_limits<double>::max(), emax = std::numeric_limits<double>::lowest();
  int count = 0;
  bool covered = true;
  for (std::size_t k = 0; k < ref_t.size(); ++k) {
    if (ref_t[k] > cfg.t_max) continue;
    const double z = interpolate(sim_t, sim_z, ref_t[k]);
    if (!std::isfinite(z)) {
      covered = false;
      continue;
    }
    const double e = z - ref_z[k];
    sum2 += e * e;
    emin = std::min(emin, e);
    emax = std::max(emax, e);
    ++count;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double rms = count ? std::sqrt(sum2 / count) : nan;
  const double z2 = interpolate(sim_t, sim_z, 2.0);
  std::vector<common::Metric> m;
  const std::string src = "Martin & Moyce (1952) n^2 = 2 surge front, " + cfg.reference;
  m.push_back({"front_rms_error", rms, 0.0, cfg.rms_tolerance,
               covered && count > 0 && rms <= cfg.rms_tolerance, "-",
               "RMS of Z_sim - Z_ref over the reference points with T <= " + std::to_string(cfg.t_max) + "; " + src});
  m.push_back({"front_error_min", count ? emin : nan, cfg.error_low, std::nullopt, count > 0 && emin >= cfg.error_low,
               "-", "smallest Z_sim - Z_ref for T <= t_max; must be >= the reference (lower bound)"});
  m.push_back({"front_error_max", count ? emax : nan, cfg.error_high, std::nullopt,
               count > 0 && emax <= cfg.error_high, "-",
               "largest Z_sim - Z_ref for T <= t_max; must be <= the reference (upper bound)"});
  const double mid = 0.5 * (cfg.z_at_t2_low + cfg.z_at_t2_high);
  m.push_back({"front_z_at_T2", z2, mid, 0.5 * (cfg.z_at_t2_high - cfg.z_at_t2_low),
               std::isfinite(z2) && z2 >= cfg.z_at_t2_low && z2 <= cfg.z_at_t2_high, "-",
               "Z at T = 2.0; band from converged inviscid solvers (OpenFOAM interFoam 2.58), which lead the "
               "experiment's 2.29"});
  return m;
}

std::pair<double, double> hydrostatic_pressure_errors(const TaitEquationOfState& eos, double g, double height,
                                                      const std::vector<double>& depth,
                                                      const std::vector<double>& pressure) {
  if (depth.empty() || depth.size() != pressure.size())
    throw std::invalid_argument("hydrostatic_pressure_errors: no samples");
  const double scale = eos.rho0() * g * height;
  double sum2 = 0, emax = 0;
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const double e = (pressure[i] - eos.hydrostatic_pressure(depth[i], g)) / scale;
    sum2 += e * e;
    emax = std::max(emax, std::abs(e));
  }
  return {std::sqrt(sum2 / depth.size()), emax};
}

}  // namespace wavestrike::sph
