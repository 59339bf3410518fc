#pragma once
// SPH probes (`probes:` in the case; DESIGN.md "Probes") and the metrics computed on their series
// (`metrics:`). Each probe is one history column, sampled at its own interval:
//   pressure   Shepard-normalised kernel interpolation over the fluid particles,
//              p(x) = sum_j p_j W(x - x_j) V_j / sum_j W(x - x_j) V_j,  V_j = m_j / rho_j;
//              optionally averaged over a sensor face (a segment in 2D, a disc in 3D) of a given
//              diameter. Only fluid particles enter, so a point on a wall face reads the fluid side.
//              A point with no fluid particle within 2h (a dry sensor) reads NaN.
//   velocity   the Shepard-interpolated velocity at a point (a component or its magnitude), NaN if dry.
//   wave_gauge the free surface on a vertical line: the highest z where the kernel-interpolated fluid
//              fraction sum_j W(x - x_j) V_j crosses 0.5 (the criterion of DualSPHysics' gauges), minus
//              still_water_level; NaN if the line holds no fluid.
//   force      the total force of the fluid on the wall particles of a named wall shape, from the same
//              pressure and artificial-viscosity terms the solver applies to the fluid (eq. 7 of Campbell &
//              Vignjevic; equal and opposite to the fluid's share), per metre in 2D.
// Sampling reads a const Solver<D> at its current state through the solver's cell list; the hot part
// allocates nothing.

#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wavestrike/common/run_output.hpp"
#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/solver.hpp"

namespace wavestrike::sph {

/// Samples of one probe: times [s] and values (in the probe's unit).
struct ProbeSeries {
  std::vector<double> t, value;
};

/// The statistic a metric takes of a series already in the metric's (scaled) units. NaN samples (a dry
/// sensor) are skipped. See ProbeMetricSpec for the kinds; `mean` is time-weighted (trapezoidal) over
/// the window, so irregularly sampled reference data weigh by time, not by sample count.
double series_statistic(const ProbeMetricSpec& m, const std::vector<double>& t, const std::vector<double>& v);
/// Index of the first peak (kind first_peak) of a series in the metric's units; t.size() if none.
std::size_t first_peak_index(const ProbeMetricSpec& m, const std::vector<double>& t, const std::vector<double>& v);
/// Centred running mean over a time width (samples with |t_j - t_i| <= width/2, NaN skipped).
std::vector<double> running_mean(const std::vector<double>& t, const std::vector<double>& v, double width);
/// RMS of sim(t_ref) - ref over the reference points inside the window and the simulated span (sim
/// linearly interpolated); NaN if none.
double series_rms_error(const ProbeMetricSpec& m, const std::vector<double>& t, const std::vector<double>& v,
                        const std::vector<double>& ref_t, const std::vector<double>& ref_v);
/// A metric of summary.json from a probe series (dimensional; scaled here by the spec's scales).
common::Metric probe_metric(const ProbeMetricSpec& m, const ProbeSeries& s);

template <int D>
class ProbeSet {
 public:
  /// Binds the case's probes to the solver's particles (force probes: the wall particles of their shape).
  ProbeSet(const SphCase& c, const Solver<D>& s);
  ~ProbeSet();
  ProbeSet(const ProbeSet&) = delete;
  ProbeSet& operator=(const ProbeSet&) = delete;

  std::size_t size() const { return specs_.size(); }
  bool empty() const { return specs_.empty(); }
  /// One history column per probe (name and unit).
  std::vector<common::HistoryWriter::Column> columns() const;
  /// True if a probe samples more often than the output interval: its samples go to DIR/probes.csv.
  bool writes_probe_file() const;
  /// Creates DIR/probes.csv (t + one column per probe) if writes_probe_file().
  void open_probe_file(const std::string& dir);

  /// The earliest due time (SimClock ticks) of the interval probes, for a stepping loop that lands on it;
  /// INT64_MAX if there is none (no probes, or every-step probes only).
  std::int64_t next_due_ticks() const;
  /// Samples the probes that are due at the solver's time (every-step probes always, interval probes
  /// once their time has come; all of them with `all`). A loop that cannot land on due times (the coupled
  /// one) samples at the first step at or after them, at that step's time. Writes a probes.csv row.
  void sample(const Solver<D>& s, bool all = false);
  /// Every probe's value at the solver's current time (this time's samples, others evaluated now), for
  /// a history row. The reference stays valid until the next call.
  const std::vector<double>& values(const Solver<D>& s);
  /// Evaluates probe k at the solver's current state.
  double evaluate(std::size_t k, const Solver<D>& s) const;

  const ProbeSeries& series(std::size_t k) const { return series_[k]; }
  /// The case's probe metrics, and their plots (summary.json "plots" form) against reference data.
  std::vector<common::Metric> metrics(const std::string& case_name, nlohmann::json& plots) const;

 private:
  template <class K>
  double pressure_at(const Solver<D>& s, const K& kernel, const Vec<D>& x) const;
  template <class K>
  Vec<D> velocity_at(const Solver<D>& s, const K& kernel, const Vec<D>& x, bool& wet) const;
  template <class K>
  double fluid_fraction(const Solver<D>& s, const K& kernel, const Vec<D>& x) const;
  template <class K>
  double surface_elevation(const Solver<D>& s, const K& kernel, const ProbeSpec& p) const;
  template <class K>
  Vec<D> wall_force(const Solver<D>& s, const K& kernel, int wall) const;

  SphCase c_;
  std::vector<ProbeSpec> specs_;
  std::vector<std::vector<Vec<D>>> sensor_points_;  ///< pressure: the points averaged over its face
  std::vector<int> wall_region_;                      ///< region of wall particle id fluid_count + k
  std::size_t n_fluid_ = 0;
  std::vector<std::int64_t> interval_ticks_, next_due_, last_ticks_;
  std::vector<double> last_value_;  ///< each probe's value at last_ticks_ (the history row)
  std::vector<ProbeSeries> series_;
  std::FILE* probe_file_ = nullptr;
};

}  // namespace wavestrike::sph
