#pragma once
// Piston wave makers (issue 13): the stroke of a piston paddle that makes a chosen wave, from linear
// wave-maker theory (Biesel 1951; ../shared/reference-data/FORMULAS.md §7), with Madsen's (1971)
// second-order correction for regular waves and a focused group of linear components that crest
// together at a chosen place and time. The paddle's motion is a sum of sines times a half-cosine ramp;
// displacement, velocity and acceleration are exact derivatives of one expression, so the wall's
// position, velocity and the Adami extrapolation's acceleration agree.
#include <array>
#include <string>
#include <vector>

#include "wavestrike/common/real.hpp"

namespace wavestrike::sph {

/// The wave number k of the linear dispersion relation w^2 = g k tanh(k h) (Newton from the deep-water
/// guess; converged to 1e-14 relative). Throws std::invalid_argument for w, g or h not positive.
Real dispersion_wave_number(Real omega, Real depth, Real g);

/// Biesel's piston transfer function H/S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh): wave height over the
/// paddle's peak-to-peak stroke. Limits: kh (shallow water), 2 (deep water).
Real piston_height_over_stroke(Real kh);

/// Madsen's second-order stroke amplitude a2 of X(t) = (S/2) sin(wt) + a2 sin(2wt), which cancels the
/// free second harmonic of a first-order paddle: a2 = H^2 / (32 h) [3 cosh kh / sinh^3 kh - 2 / m1],
/// m1 = H/S (FORMULAS.md §7.2; the DualSPHysics second-order generation).
Real madsen_second_order_amplitude(Real height, Real depth, Real kh);

/// Madsen's validity limit as the DualSPHysics scripts use it: the Ursell-type number H L^2 / h^3 must stay
/// below 8 pi^2 / 3 (beyond it second-order theory is not valid: cnoidal waves).
Real madsen_ursell_limit();

/// One paddle component: half-stroke a [m] of a sin(w (t - start) + phase).
struct PaddleComponent {
  Real amplitude = 0, omega = 0, phase = 0;
};

/// A piston paddle's motion along `direction` (unit vector): X(t) = r(s) sum_i a_i sin(w_i s + phi_i),
/// s = t - start, with the ramp r = (1 - cos(pi s / ramp)) / 2 for s < ramp, 1 after (r(0) = r'(0) = 0:
/// the paddle starts at rest, with no impulsive start).
struct PistonWave {
  std::array<Real, 3> direction{1, 0, 0};
  std::vector<PaddleComponent> components;
  Real ramp = 0, start = 0;
  /// What it was built for, for the log and --check: "regular, first order, H = ..., T = ...".
  std::string description;
  /// The target wave at the paddle (linear theory, for the history and the check): height and period.
  Real target_height = 0, target_period = 0, depth = 0, wave_number = 0;

  Real stroke(Real t) const;        ///< X(t) [m]
  Real stroke_rate(Real t) const;   ///< dX/dt [m/s]
  Real stroke_accel(Real t) const;  ///< d2X/dt2 [m/s^2]
};

/// Regular waves of height H and period T in depth h: first order (Biesel) or second order (Madsen).
/// Throws std::invalid_argument naming what is out of range (order 2 beyond madsen_ursell_limit()).
PistonWave regular_piston_wave(Real height, Real period, Real depth, Real g, int order, Real ramp);

/// A focused group: n linear components of equal amplitude A/n at frequencies evenly spread over
/// [f_min, f_max] Hz, phased so that every crest meets at x_focus (distance from the paddle's rest
/// position along `direction`) at t_focus: eta = sum a_i cos(k_i (x - x_f) - w_i (t - t_f)); the paddle
/// stroke of each is 2 a_i / (H/S)(k_i h) (Biesel), X_i = (S_i/2) sin(w_i (t - t_f) + k_i x_f) (a paddle
/// X = (S/2) sin(wt) makes eta = (H/2) cos(kx - wt)).
PistonWave focused_piston_group(Real crest_amplitude, Real f_min, Real f_max, int components, Real x_focus,
                                Real t_focus, Real depth, Real g, Real ramp);

}  // namespace wavestrike::sph
