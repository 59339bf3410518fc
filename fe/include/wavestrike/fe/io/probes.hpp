#pragma once
// Probes (values sampled at every output into history.csv) and the metrics of summary.json computed from
// their series: final, relaxed, min/max/mean, amplitude, frequency (zero crossings about the mean),
// max_relative_drift, rms_error against a reference series.

#include <string>
#include <vector>

#include "wavestrike/common/run_output.hpp"
#include "wavestrike/fe/case_spec.hpp"
#include "wavestrike/fe/solver.hpp"

namespace wavestrike::fe {

/// A probe bound to the model: resolved node / body once.
template <int D>
class Probe {
 public:
  Probe(const ProbeSpec& spec, const Solver<D>& solver);
  const ProbeSpec& spec() const { return spec_; }
  double sample(const Solver<D>& solver) const;
  std::string unit() const;

 private:
  ProbeSpec spec_;
  int node_ = -1, body_ = -1, cable_ = -1;  ///< cable_: index into Model::cables
};

/// A sampled series.
struct Series {
  std::vector<double> t, value;
};

/// (max - min) / 2 over the samples in [t0, t1].
double series_amplitude(const Series& s, double t0, double t1);
/// Frequency [Hz] from the zero crossings of value - mean over [t0, t1] (linear interpolation between
/// samples): (crossings - 1) / (2 (t_last_crossing - t_first_crossing)). NaN with fewer than 3 crossings.
double series_frequency(const Series& s, double t0, double t1);

/// The series at time t, linear between samples; NaN outside [t.front(), t.back()].
double series_at(const Series& s, double t);
/// RMS over the reference's samples with t in [t0, t1] of series_at(s, t_ref) - value_ref; NaN when no
/// reference sample lies in the window or one lies outside the series.
double series_rms_error(const Series& s, const ReferenceSeries& ref, double t0, double t1);

/// Computes one metric. `relaxed` is the probe value at the end of relaxation.
common::Metric compute_metric(const MetricSpec& spec, const Series& series, double relaxed);

/// A plot (summary.json "plots" form, common::render_plots) of a metric's probe against time, in the
/// metric's own terms (final_tilt folds every sample as it folds the last), with the reference and its
/// tolerance band. Null for a metric without a reference.
nlohmann::json metric_plot(const MetricSpec& spec, const Series& series, const common::Metric& m,
                           const std::string& case_name);

/// A case plot (`plots:` of the case file): its probes' series against time and its reference series.
/// `names` and `series` are the probes' names and series in the same order.
nlohmann::json case_plot(const PlotSpec& spec, const std::vector<std::string>& names,
                         const std::vector<Series>& series, const std::string& case_name);

}  // namespace wavestrike::fe
