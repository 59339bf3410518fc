#include "wavestrike/coupling/window.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "wavestrike/common/sim_clock.hpp"

namespace wavestrike::coupling {

using common::SimClock;

const char* role_name(Role role) {
  switch (role) {
    case Role::coupler: return "coupler";
    case Role::sph: return "sph";
    case Role::fe: return "fe";
  }
  return "unknown";
}

const char* phase_name(Phase phase) {
  return phase == Phase::relaxation ? "relaxation" : "transient";
}

double Window::t_start() const { return SimClock::seconds(t_ticks); }
double Window::t_end() const { return SimClock::seconds(t_ticks + dt_ticks); }
double Window::dt() const { return SimClock::seconds(dt_ticks); }

std::int64_t Window::sub_step_end_ticks(int k) const {
  if (k < 0 || k > n_sub) throw std::out_of_range("Window::sub_step_end_ticks: k outside [0, n_sub]");
  // floor(dt k / n) without forming dt * k, which can exceed 2^63 for long windows with many sub-steps.
  const std::int64_t q = dt_ticks / n_sub, r = dt_ticks % n_sub;
  return t_ticks + q * k + (r * k) / n_sub;
}

double Window::sub_step_dt(int k) const {
  return SimClock::seconds(sub_step_end_ticks(k + 1) - sub_step_end_ticks(k));
}

std::string Window::sub_step_violation(double dt_fe) const {
  if (!(dt_fe > 0 && dt_fe < 9.0e6)) return "";  // the protocol's own checks reject such a dt_fe
  const std::int64_t dt_fe_ticks = SimClock::to_ticks_floor(dt_fe);
  const std::int64_t longest = n_sub > 0 ? dt_ticks / n_sub + (dt_ticks % n_sub != 0 ? 1 : 0) : dt_ticks;
  if (n_sub >= 1 && longest <= dt_fe_ticks) return "";
  return fmt::format("window {}: FE sub-step dt/n_sub = {:.6g} s (dt = {:.6g} s, n_sub = {}) exceeds the FE stable "
                     "step dt_fe = {:.6g} s; the explicit FE integration would diverge",
                     index, SimClock::seconds(longest), dt(), n_sub, dt_fe);
}

double InterfaceState::t() const { return SimClock::seconds(t_ticks); }

}  // namespace wavestrike::coupling
