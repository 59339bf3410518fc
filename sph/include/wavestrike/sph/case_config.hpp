#pragma once
// The SPH part of a case file, parsed once into typed structs (CONVENTIONS.md, "Cases"). Every key is
// validated on load; errors are common::CaseError naming the file, line and key. The schema is
// documented in sph/README.md.

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/sph/contact.hpp"
#include "wavestrike/sph/geometry.hpp"
#include "wavestrike/sph/kernels.hpp"
#include "wavestrike/sph/wave_maker.hpp"

namespace wavestrike::sph {

/// Prescribed motion of a wall (piston wave maker, moving gate). Displacement from the start position:
///   linear:     d(t) = velocity * (t - start)                          for t > start
///   sinusoidal: d(t) = amplitude * [sin(w (t - start) + phase) - sin(phase)],  w = 2 pi / period
///   piston_wave: d(t) = X(t) * direction, X the stroke of a piston wave maker (wave_maker.hpp)
struct WallMotion {
  enum class Type { fixed, linear, sinusoidal, piston_wave };
  std::string name;
  Type type = Type::fixed;
  std::array<Real, 3> velocity{}, amplitude{};
  Real period = 1, phase = 0, start = 0;
  PistonWave wave;  ///< piston_wave only

  std::array<Real, 3> displacement(Real t) const;
  std::array<Real, 3> velocity_at(Real t) const;
  std::array<Real, 3> acceleration_at(Real t) const;
};

/// A wave-absorbing damping zone (`damping_zones:`): from `from` to `to` the fluid's velocity is relaxed
/// towards zero, v <- v exp(-strength w(xi) dt), w = xi^2 with xi the position's fraction of the way from
/// `from` to `to` (0 before, 1 beyond): a smooth start that reflects little (as DualSPHysics' damping
/// zone; Altomare et al. 2017, Coastal Eng. 127). About a wavelength long.
struct DampingZone {
  std::array<Real, 3> from{}, to{};
  Real strength = 10;  ///< [1/s]
};

/// A symmetry plane of the scene (`geometry.symmetry_planes: [{axis: x, at: 0.0}]`): the fluid's
/// mirror image across it takes part in every fluid sum (mirror.hpp), so a half (quarter) model runs
/// where the full scene is symmetric. The case's particles lie on one side of it (`side`).
struct SymmetryPlane {
  int axis = 0;   ///< 0, 1 (2 in 3D): the plane's normal; never the gravity axis (the last)
  Real at = 0;    ///< [m] the plane is x[axis] = at
  int side = 1;   ///< +1: the case's particles lie at x[axis] > at; -1: below
};

struct WallRegion {
  Shape shape;
  int motion = 0;    ///< index into SphCase::motions (0 = fixed)
  std::string name;  ///< optional (`name:`), for force probes; empty if none
};

/// A probe (`probes:`): one history column, sampled at its own interval (sph/README.md, "Probes").
struct ProbeSpec {
  enum class Type { pressure, wave_gauge, velocity, force };
  std::string name;
  Type type = Type::pressure;
  std::array<Real, 3> position{};  ///< pressure, velocity: the point; wave_gauge: x (and y in 3D) of the line
  std::string component = "magnitude";  ///< velocity, force: x | y | z | magnitude
  /// pressure: average over a sensor face of this diameter [m] (0: the point alone), normal to `normal`.
  Real sensor_diameter = 0;
  std::array<Real, 3> normal{};
  /// wave_gauge: the line runs from z_min to z_max (default: the domain's vertical extent).
  std::optional<Real> z_min, z_max;
  Real still_water_level = 0;  ///< wave_gauge: elevation = surface z - this
  int wall = -1;               ///< force: index into SphCase::walls
  /// Sampling interval [s]; 0: every step. Default: time.output_interval.
  Real interval = 0;
  bool every_step = false;
};

/// A reference series for a probe metric: a CSV with one header line.
struct ReferenceSeries {
  std::string file;  ///< resolved path
  std::string time_column, value_column;
};

/// A metric of summary.json computed from a probe's sample series (`metrics:`), in the units of the
/// probe scaled by time_scale and value_scale (for non-dimensional references: t sqrt(g/H), p/(rho g H)).
struct ProbeMetricSpec {
  std::string name, probe;
  int probe_index = -1;
  /// final | max | min | mean (time-weighted over the window) | first_peak | arrival_time | rms_error
  std::string kind;
  Real time_scale = 1, value_scale = 1;
  Real window_start = -1e300, window_end = 1e300;  ///< scaled time
  std::optional<Real> threshold;                   ///< first_peak, arrival_time (scaled value)
  Real peak_window = 0;   ///< first_peak: the peak is the largest value within +- this (scaled time)
  Real smoothing = 0;     ///< centred running mean over this scaled-time width before the statistic (0: none)
  std::optional<ReferenceSeries> reference_data;
  /// With reference_data: value = statistic(probe) - statistic(reference) (`absolute`) or that over
  /// |statistic(reference)| (`relative`); the metric's reference is then 0.
  std::string error = "absolute";
  std::optional<Real> reference, tolerance, relative_tolerance;
  std::string unit, note;
};

struct RelaxationSettings {
  bool enabled = false;
  Real max_time = 1.0;            ///< [s] of damped pseudo-time at most
  Real damping = 10.0;            ///< velocity damping rate [1/s]
  Real kinetic_energy_tolerance = 1e-6;  ///< stop when E_k / (M g H) falls below this
};

struct FailureChecks {
  Real density_band = 0.15;   ///< |rho/rho0 - 1| above this stops the run
  Real min_dt_ratio = 1e-3;   ///< dt below this times the initial dt stops the run
  /// A fluid particle that crosses a structure's interface surface stops a coupled run (`structure_crossing:
  /// fatal`) instead of being counted (`count`, the default; crossing.hpp, metric particles_through_structure).
  bool structure_crossing_fatal = false;
};

struct HydrostaticAnalysis {
  bool enabled = false;
  Real l2_tolerance = 0.01, max_tolerance = 0.02, drift_tolerance_dp = 0.5;
  Real probe_l2_tolerance = 0.01;  ///< probe_pressure_l2_error (when the case has pressure probes)
  Real average_from = -1;  ///< [s] average pressures over outputs with t >= this (default: last 20 %)
};

struct SurgeFrontAnalysis {
  bool enabled = false;
  Real column_width = 0;   ///< a [m]
  Real back_wall = 0;      ///< x of the wall behind the column [m]
  std::string reference;   ///< CSV with columns T and Z (resolved path)
  Real t_max = 2.5;        ///< compare for T <= this
  Real error_low = -0.10, error_high = 0.45, rms_tolerance = 0.30;
  Real z_at_t2_low = 2.45, z_at_t2_high = 2.70;
};

/// The largest `numerics.cfl` the loader accepts: the stability limit of the time step
/// dt = cfl min(h / (c0 + |v|max), sqrt(h / |a|max)) with this integrator (case_config.cpp has the source
/// and the measurement).
inline constexpr Real kCflStabilityLimit = 0.25;

/// How the fluid and a coupled structure exchange force (`interface:`; issue 11).
enum class InterfaceModel {
  contact_potential,   ///< the paper's Cranfield contact potential between particles and nodes (contact.hpp)
  boundary_particles,  ///< boundary particles on the body's wetted surface, in the fluid's sums (boundary_particles.hpp)
};

struct SphCase {
  std::string file, name;
  int dim = 2;
  // fluid
  Real rho0 = 1000, c0 = 20, gamma = 7;
  std::array<Real, 3> gravity{0, -9.81, 0};
  Real alpha = 0.02;   ///< artificial viscosity coefficient (Monaghan 1992)
  Real delta = 0.1;    ///< density-diffusion coefficient (Molteni & Colagrossi 2009)
  // numerics
  KernelType kernel = KernelType::cubic_spline;
  Real dp = 0.01, h_over_dp = 1.3, cfl = 0.2;  ///< cfl in (0, kCflStabilityLimit]
  Real wall_viscosity = 1.0;  ///< factor on alpha for fluid-wall pairs (1: as fluid-fluid, DualSPHysics default; 0: free slip)
  // time
  Real t_end = 1, output_interval = 0.01, fields_interval = 0.05, restart_interval = 0;
  // geometry
  std::array<Real, 3> domain_min{}, domain_max{};
  bool domain_given = false;
  std::vector<Shape> fluid;
  std::vector<WallRegion> walls;
  std::vector<WallMotion> motions;  ///< motions[0] is "fixed"
  std::vector<DampingZone> damping_zones;  ///< `damping_zones:` wave absorbers (empty: none)
  std::vector<SymmetryPlane> symmetry_planes;  ///< `geometry.symmetry_planes:` mirror walls (empty: none)
  RelaxationSettings relaxation;
  FailureChecks checks;
  HydrostaticAnalysis hydrostatic;
  SurgeFrontAnalysis surge_front;
  std::vector<ProbeSpec> probes;
  std::vector<ProbeMetricSpec> probe_metrics;
  ContactSettings contact;  ///< particle-node contact (coupled runs)
  InterfaceModel interface_model = InterfaceModel::contact_potential;
  ContactCapacity contact_capacity;  ///< what the contact layer can hold (when contact.enabled)
  /// Settings that load but may fail at run time (printed by --check and at the start of a run).
  std::vector<std::string> warnings;
  bool coupled = false;     ///< the case has a `structure:` section: run under the coupler

  Real h() const { return h_over_dp * dp; }
  /// Particle layers that reach the kernel's support 2h: ceil(2h/dp).
  int support_layers() const { return static_cast<int>(std::ceil(2 * h_over_dp - 1e-9)); }
  /// Layers of a wall (tank or boundary particles) not given in the case: as deep as the support, and at
  /// least the 3 that the 2D validation cases were run with.
  int default_wall_layers() const { return std::max(3, support_layers()); }
  Real gravity_magnitude() const;
};

/// Parses the SPH sections of a case file. Throws common::CaseError.
SphCase load_sph_case(const std::string& path);
SphCase parse_sph_case(const common::CaseNode& root);

/// Top-level keys that belong to the other programs of a coupled case (ignored by the SPH program).
const std::vector<std::string>& foreign_top_level_keys();

}  // namespace wavestrike::sph
