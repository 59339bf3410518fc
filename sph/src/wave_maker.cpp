#include "wavestrike/sph/wave_maker.hpp"

#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <stdexcept>

namespace wavestrike::sph {

Real dispersion_wave_number(Real omega, Real depth, Real g) {
  if (!(omega > 0) || !(depth > 0) || !(g > 0))
    throw std::invalid_argument(fmt::format("wave number: need w, h, g > 0 (w = {}, h = {}, g = {})", omega, depth, g));
  // Newton on f(k) = g k tanh(kh) - w^2 from k0 = max(deep water w^2/g, shallow water w/sqrt(gh)): f is
  // increasing and convex in k, so from above the iteration converges monotonically.
  Real k = std::max(omega * omega / g, omega / std::sqrt(g * depth));
  for (int it = 0; it < 100; ++it) {
    const Real th = std::tanh(k * depth);
    const Real f = g * k * th - omega * omega;
    const Real df = g * th + g * k * depth * (1 - th * th);
    const Real dk = f / df;
    k -= dk;
    if (std::abs(dk) <= 1e-14 * k) return k;
  }
  throw std::runtime_error("wave number: Newton did not converge");
}

Real piston_height_over_stroke(Real kh) {
  return 2 * (std::cosh(2 * kh) - 1) / (std::sinh(2 * kh) + 2 * kh);
}

Real madsen_second_order_amplitude(Real height, Real depth, Real kh) {
  const Real m1 = piston_height_over_stroke(kh);
  const Real s = std::sinh(kh);
  return height * height / (32 * depth) * (3 * std::cosh(kh) / (s * s * s) - 2 / m1);
}

Real madsen_ursell_limit() { return 8 * std::numbers::pi * std::numbers::pi / 3; }

namespace {
// The ramp r(s) and its derivatives (half cosine over `ramp` seconds).
struct Ramp {
  Real r = 1, dr = 0, ddr = 0;
};
Ramp ramp_at(Real s, Real ramp) {
  if (ramp <= 0 || s >= ramp) return {};
  const Real w = std::numbers::pi / ramp;
  return {0.5 * (1 - std::cos(w * s)), 0.5 * w * std::sin(w * s), 0.5 * w * w * std::cos(w * s)};
}
}  // namespace

Real PistonWave::stroke(Real t) const {
  const Real s = t - start;
  if (s <= 0) return 0;
  Real x = 0;
  for (const auto& c : components) x += c.amplitude * std::sin(c.omega * s + c.phase);
  return ramp_at(s, ramp).r * x;
}

Real PistonWave::stroke_rate(Real t) const {
  const Real s = t - start;
  if (s <= 0) return 0;
  Real x = 0, dx = 0;
  for (const auto& c : components) {
    x += c.amplitude * std::sin(c.omega * s + c.phase);
    dx += c.amplitude * c.omega * std::cos(c.omega * s + c.phase);
  }
  const Ramp r = ramp_at(s, ramp);
  return r.dr * x + r.r * dx;
}

Real PistonWave::stroke_accel(Real t) const {
  const Real s = t - start;
  if (s <= 0) return 0;
  Real x = 0, dx = 0, ddx = 0;
  for (const auto& c : components) {
    const Real sn = std::sin(c.omega * s + c.phase), cs = std::cos(c.omega * s + c.phase);
    x += c.amplitude * sn;
    dx += c.amplitude * c.omega * cs;
    ddx -= c.amplitude * c.omega * c.omega * sn;
  }
  const Ramp r = ramp_at(s, ramp);
  return r.ddr * x + 2 * r.dr * dx + r.r * ddx;
}

PistonWave regular_piston_wave(Real height, Real period, Real depth, Real g, int order, Real ramp) {
  if (!(height > 0) || !(period > 0) || !(depth > 0))
    throw std::invalid_argument(fmt::format("need height, period, depth > 0 (H = {}, T = {}, h = {})", height, period, depth));
  if (order != 1 && order != 2) throw std::invalid_argument(fmt::format("order must be 1 or 2, not {}", order));
  const Real omega = 2 * std::numbers::pi / period;
  const Real k = dispersion_wave_number(omega, depth, g);
  const Real kh = k * depth;
  const Real stroke = height / piston_height_over_stroke(kh);  // S, peak to peak
  PistonWave w;
  w.components.push_back({0.5 * stroke, omega, 0.0});
  w.ramp = ramp;
  w.target_height = height;
  w.target_period = period;
  w.depth = depth;
  w.wave_number = k;
  const Real length = 2 * std::numbers::pi / k;
  if (order == 2) {
    const Real ursell = height * length * length / (depth * depth * depth);
    if (ursell >= madsen_ursell_limit())
      throw std::invalid_argument(fmt::format(
          "second order (Madsen) is not valid here: H L^2 / h^3 = {:.3g} >= 8 pi^2 / 3 = {:.3g} (H = {} m, L = {:.4g} m, "
          "h = {} m); use order: 1 or a smaller wave", ursell, madsen_ursell_limit(), height, length, depth));
    w.components.push_back({madsen_second_order_amplitude(height, depth, kh), 2 * omega, 0.0});
  }
  w.description = fmt::format("regular waves, order {}: H = {} m, T = {} s, h = {} m: kh = {:.4f}, L = {:.4g} m, "
                              "H/S = {:.4f}, stroke S = {:.4g} m{}",
                              order, height, period, depth, kh, length, piston_height_over_stroke(kh), stroke,
                              order == 2 ? fmt::format(", a2 = {:.4g} m", w.components[1].amplitude) : "");
  return w;
}

PistonWave focused_piston_group(Real crest_amplitude, Real f_min, Real f_max, int components, Real x_focus,
                                Real t_focus, Real depth, Real g, Real ramp) {
  if (!(crest_amplitude > 0) || !(f_min > 0) || !(f_max >= f_min) || components < 1 || !(depth > 0))
    throw std::invalid_argument(fmt::format(
        "focused group: need amplitude > 0, 0 < f_min <= f_max, components >= 1, depth > 0 (A = {}, f = [{}, {}], n = {}, h = {})",
        crest_amplitude, f_min, f_max, components, depth));
  PistonWave w;
  w.ramp = ramp;
  w.depth = depth;
  const Real a = crest_amplitude / components;
  for (int i = 0; i < components; ++i) {
    const Real f = components == 1 ? f_min : f_min + (f_max - f_min) * i / (components - 1);
    const Real omega = 2 * std::numbers::pi * f;
    const Real k = dispersion_wave_number(omega, depth, g);
    const Real half_stroke = a / piston_height_over_stroke(k * depth);  // S_i / 2 = a_i / (H/S)
    // X_i = (S_i/2) sin(w_i (t - t_f) + k_i x_f), with t counted from the motion's start.
    w.components.push_back({half_stroke, omega, k * x_focus - omega * t_focus});
  }
  const Real f_mid = 0.5 * (f_min + f_max);
  w.target_height = 2 * crest_amplitude;
  w.target_period = 1 / f_mid;
  w.wave_number = dispersion_wave_number(2 * std::numbers::pi * f_mid, depth, g);
  w.description = fmt::format("focused group: crest {} m at x = {} m, t = {} s; {} components over {}-{} Hz, h = {} m",
                              crest_amplitude, x_focus, t_focus, components, f_min, f_max, depth);
  return w;
}

}  // namespace wavestrike::sph
