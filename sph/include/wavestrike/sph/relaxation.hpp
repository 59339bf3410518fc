#pragma once
// The fluid-only dynamic relaxation's measures, shared by the one-process loop (run.cpp) and the
// decomposed one (sph/distributed_run.cpp): the energy scale M g H, the stop test, and the report.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/particles.hpp"

namespace wavestrike::sph {

/// The height H of the fluid (its vertical extent plus one dp) [m].
template <int D>
double fluid_height(const ParticleSet<D>& p, const SphCase& c) {
  double zmax = -1e300, zmin = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) {
      zmax = std::max<double>(zmax, p.x[i][D - 1]);
      zmin = std::min<double>(zmin, p.x[i][D - 1]);
    }
  return zmax - zmin + c.dp;
}

/// M g H: the scale of the fluid's kinetic energy that the relaxation's tolerance is relative to.
template <int D>
double relaxation_energy_scale(const ParticleSet<D>& p, const SphCase& c) {
  double fluid_mass = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) fluid_mass += p.mass[i];
  return fluid_mass * std::max(c.gravity_magnitude(), 1e-12) * fluid_height(p, c);
}

/// The relaxation has converged: E_k / (M g H) below its tolerance, and not before 5 % of max_time.
inline bool relaxation_converged(const RelaxationSettings& rx, double ke_ratio, double t) {
  return ke_ratio < rx.kinetic_energy_tolerance && t > 0.05 * rx.max_time;
}

/// Logs the relaxation's end and returns its summary entry.
inline nlohmann::json relaxation_report(const RelaxationSettings& rx, double t, std::int64_t steps, double ke_ratio) {
  spdlog::info("relaxation ended at t = {:.4g} s after {} steps, E_k/(M g H) = {:.3g}", t, steps, ke_ratio);
  return {{"time", t}, {"steps", steps}, {"kinetic_energy_ratio", ke_ratio},
          {"converged", ke_ratio < rx.kinetic_energy_tolerance}};
}

}  // namespace wavestrike::sph
