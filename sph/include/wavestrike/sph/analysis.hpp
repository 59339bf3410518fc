#pragma once
// Case metrics against their references (DESIGN.md: every validation case names its metrics and its
// reference in summary.json).

#include <vector>

#include "wavestrike/common/run_output.hpp"
#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/equation_of_state.hpp"

namespace wavestrike::sph {

/// Linear interpolation of y(x) at xq (x ascending); NaN outside [x.front(), x.back()].
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double xq);

/// Martin & Moyce surge front: compares Z = front/a against the reference (T, Z) for T <= t_max with
/// T = t sqrt(2 g / a). Metrics front_rms_error, front_error_min, front_error_max, front_z_at_T2.
std::vector<common::Metric> surge_front_metrics(const SurgeFrontAnalysis& cfg, double g,
                                                const std::vector<double>& t, const std::vector<double>& front);

/// Pressure of each sample against the Tait hydrostatic profile (FORMULAS.md 1), normalised by rho0 g H:
/// returns {L2, Linf}. depth[i] is below the free surface; samples are already filtered.
std::pair<double, double> hydrostatic_pressure_errors(const TaitEquationOfState& eos, double g, double height,
                                                      const std::vector<double>& depth,
                                                      const std::vector<double>& pressure);

}  // namespace wavestrike::sph
