#include "wavestrike/sph/probes.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/sph/analysis.hpp"

namespace wavestrike::sph {

namespace {

using common::SimClock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <int D>
Vec<D> to_vec(const std::array<Real, 3>& a) {
  Vec<D> v;
  for (int d = 0; d < D; ++d) v[d] = a[d];
  return v;
}

template <int D>
double component(const Vec<D>& v, const std::string& c) {
  if (c == "x") return v[0];
  if (c == "y") return v[1];
  if (c == "z") return v[D - 1];
  return v.norm();
}

// Points of a sensor face: a segment (2D) or a disc (3D) of diameter d through x, normal to n, sampled
// finer than the particle spacing (at least 5 points across) so that the average resolves the face.
template <int D>
std::vector<Vec<D>> sensor_face(const Vec<D>& x, const Vec<D>& n, Real d, Real dp) {
  if (d <= 0) return {x};
  const int m = std::max(5, static_cast<int>(std::ceil(4.0 * d / dp)));
  std::vector<Vec<D>> pts;
  if constexpr (D == 2) {
    const Vec<D> t(-n[1], n[0]);
    for (int k = 0; k < m; ++k) pts.push_back(x + (-0.5 * d + (k + 0.5) * d / m) * t);
  } else {
    // Two tangents of the face: any vector not parallel to n, made orthogonal.
    Vec<D> a = std::abs(n[0]) < 0.9 ? Vec<D>(1, 0, 0) : Vec<D>(0, 1, 0);
    const Vec<D> t1 = (a - a.dot(n) * n).normalized();
    const Vec<D> t2 = n.cross(t1);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) {
        const Real u = -0.5 * d + (i + 0.5) * d / m, w = -0.5 * d + (j + 0.5) * d / m;
        if (u * u + w * w <= 0.25 * d * d) pts.push_back(x + u * t1 + w * t2);
      }
  }
  return pts;
}

std::string probe_unit(const ProbeSpec& p, int dim) {
  switch (p.type) {
    case ProbeSpec::Type::pressure: return "Pa";
    case ProbeSpec::Type::velocity: return "m/s";
    case ProbeSpec::Type::wave_gauge: return "m";
    case ProbeSpec::Type::force: return dim == 2 ? "N/m" : "N";
  }
  return "";
}

// Time-weighted mean over [t0, t1] of the piecewise-linear series through the finite samples.
double time_weighted_mean(const std::vector<double>& t, const std::vector<double>& v, double t0, double t1) {
  double integral = 0, span = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (!std::isfinite(v[k - 1]) || !std::isfinite(v[k])) continue;
    const double a = std::max(t[k - 1], t0), b = std::min(t[k], t1);
    if (!(b > a)) continue;
    const double slope = (v[k] - v[k - 1]) / (t[k] - t[k - 1]);
    const double va = v[k - 1] + slope * (a - t[k - 1]), vb = v[k - 1] + slope * (b - t[k - 1]);
    integral += 0.5 * (va + vb) * (b - a);
    span += b - a;
  }
  if (span > 0) return integral / span;
  // A single sample in the window (or a window between two samples): its value.
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t0 && t[k] <= t1 && std::isfinite(v[k])) return v[k];
  return kNaN;
}

}  // namespace

std::vector<double> running_mean(const std::vector<double>& t, const std::vector<double>& v, double width) {
  if (width <= 0) return v;
  std::vector<double> out(v.size(), kNaN);
  std::size_t lo = 0, hi = 0;
  double sum = 0;
  long count = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    // Window [t_i - w/2, t_i + w/2]: advance both ends (t ascending).
    // A window edge that falls on a sample (to rounding) includes it on both sides alike.
    const double half = 0.5 * width, eps = 1e-9 * std::max(1.0, std::abs(t[i]));
    while (hi < t.size() && t[hi] <= t[i] + half + eps) {
      if (std::isfinite(v[hi])) sum += v[hi], ++count;
      ++hi;
    }
    while (lo < hi && t[lo] < t[i] - half - eps) {
      if (std::isfinite(v[lo])) sum -= v[lo], --count;
      ++lo;
    }
    if (std::isfinite(v[i]) && count > 0) out[i] = sum / count;
  }
  return out;
}

double series_statistic(const ProbeMetricSpec& m, const std::vector<double>& t, const std::vector<double>& v) {
  const double t0 = m.window_start, t1 = m.window_end;
  auto in = [&](std::size_t k) { return t[k] >= t0 && t[k] <= t1 && std::isfinite(v[k]); };
  if (m.kind == "final") {
    for (std::size_t k = t.size(); k-- > 0;)
      if (in(k)) return v[k];
    return kNaN;
  }
  if (m.kind == "max" || m.kind == "min") {
    double best = kNaN;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (in(k) && (!std::isfinite(best) || (m.kind == "max" ? v[k] > best : v[k] < best))) best = v[k];
    return best;
  }
  if (m.kind == "mean") return time_weighted_mean(t, v, t0, t1);
  const double thr = m.threshold.value_or(0.0);
  if (m.kind == "arrival_time") {
    // First time the value reaches the threshold, interpolated linearly from the sample before.
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (!in(k) || v[k] < thr) continue;
      if (k > 0 && std::isfinite(v[k - 1]) && v[k - 1] < thr && t[k - 1] >= t0)
        return t[k - 1] + (thr - v[k - 1]) / (v[k] - v[k - 1]) * (t[k] - t[k - 1]);
      return t[k];
    }
    return kNaN;
  }
  if (m.kind == "first_peak") {
    const std::size_t k = first_peak_index(m, t, v);
    return k < t.size() ? v[k] : kNaN;
  }
  throw std::logic_error("series_statistic: unknown kind '" + m.kind + "'");
}

std::size_t first_peak_index(const ProbeMetricSpec& m, const std::vector<double>& t, const std::vector<double>& v) {
  const double t0 = m.window_start, t1 = m.window_end;
  const double thr = m.threshold.value_or(0.0);
  auto in = [&](std::size_t k) { return t[k] >= t0 && t[k] <= t1 && std::isfinite(v[k]); };
  {
    // The first local maximum at or above the threshold: a sample no smaller than every finite sample
    // within +- peak_window (at least its immediate neighbours), with a sample after it (a series that
    // still rises at its end has no peak yet).
    for (std::size_t k = 1; k + 1 < t.size(); ++k) {
      if (!in(k) || v[k] < thr) continue;
      bool peak = true;
      for (std::size_t j = k; j-- > 0 && peak;) {
        if (t[j] < t[k] - m.peak_window && j + 1 < k) break;
        if (std::isfinite(v[j]) && v[j] > v[k]) peak = false;
      }
      for (std::size_t j = k + 1; j < t.size() && peak; ++j) {
        if (t[j] > t[k] + m.peak_window && j > k + 1) break;
        if (std::isfinite(v[j]) && v[j] >= v[k]) peak = false;
      }
      if (peak) return k;
    }
    return t.size();
  }
}

double series_rms_error(const ProbeMetricSpec& m, const std::vector<double>& t, const std::vector<double>& v,
                        const std::vector<double>& ref_t, const std::vector<double>& ref_v) {
  double sum2 = 0;
  long n = 0;
  for (std::size_t k = 0; k < ref_t.size(); ++k) {
    if (ref_t[k] < m.window_start || ref_t[k] > m.window_end || !std::isfinite(ref_v[k])) continue;
    const double s = interpolate(t, v, ref_t[k]);
    if (!std::isfinite(s)) continue;
    sum2 += (s - ref_v[k]) * (s - ref_v[k]);
    ++n;
  }
  return n ? std::sqrt(sum2 / n) : kNaN;
}

common::Metric probe_metric(const ProbeMetricSpec& m, const ProbeSeries& s) {
  std::vector<double> t(s.t.size()), v(s.value.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    t[k] = s.t[k] * m.time_scale;
    v[k] = s.value[k] * m.value_scale;
  }
  v = running_mean(t, v, m.smoothing);
  common::Metric out;
  out.name = m.name;
  out.unit = m.unit;
  out.reference = m.reference;
  if (m.reference_data) {
    const auto table = common::CsvTable::read(m.reference_data->file);
    const auto rt = table.column(m.reference_data->time_column);
    const auto rv = table.column(m.reference_data->value_column);
    if (m.kind == "rms_error") {
      out.value = series_rms_error(m, t, v, rt, rv);
      out.note = fmt::format("RMS of {} - {} ({}) at the reference times", m.probe, m.reference_data->value_column,
                             m.reference_data->file);
    } else {
      const double sim = series_statistic(m, t, v), ref = series_statistic(m, rt, rv);
      out.value = m.error == "relative" ? (sim - ref) / std::abs(ref) : sim - ref;
      // Where a first peak lies says whether the two peaks are the same event.
      auto at = [&](const std::vector<double>& tt, const std::vector<double>& vv) {
        const std::size_t k = first_peak_index(m, tt, vv);
        return m.kind == "first_peak" && k < tt.size() ? fmt::format(" at t = {:.4g}", tt[k]) : std::string();
      };
      out.note = fmt::format("{} of {}: {:.4g}{}, of the reference {} ({}): {:.4g}{}; {} error", m.kind, m.probe, sim,
                             at(t, v), m.reference_data->value_column, m.reference_data->file, ref, at(rt, rv), m.error);
    }
  } else {
    out.value = series_statistic(m, t, v);
  }
  if (!m.note.empty()) out.note = out.note.empty() ? m.note : m.note + "; " + out.note;
  if (m.tolerance) out.tolerance = *m.tolerance;
  if (m.relative_tolerance && m.reference) out.tolerance = *m.relative_tolerance * std::abs(*m.reference);
  out.pass = std::isfinite(out.value) && (!out.tolerance || !out.reference ||
                                          std::abs(out.value - *out.reference) <= *out.tolerance);
  return out;
}

template <int D>
ProbeSet<D>::ProbeSet(const SphCase& c, const Solver<D>& s) : c_(c), specs_(c.probes), n_fluid_(s.fluid_count()) {
  bool force = false;
  for (const auto& p : specs_) {
    force = force || p.type == ProbeSpec::Type::force;
    sensor_points_.push_back(p.type == ProbeSpec::Type::pressure
                                 ? sensor_face<D>(to_vec<D>(p.position), to_vec<D>(p.normal), p.sensor_diameter, c.dp)
                                 : std::vector<Vec<D>>{});
    interval_ticks_.push_back(p.every_step ? 0 : std::max<std::int64_t>(1, SimClock::to_ticks_nearest(p.interval)));
  }
  if (force) {
    wall_region_ = wall_regions(c);
    if (wall_region_.size() != s.wall_count())
      throw std::runtime_error(c.file + ": the particles hold " + std::to_string(s.wall_count()) +
                               " wall particles but the case's walls build " + std::to_string(wall_region_.size()));
  }
  next_due_.assign(specs_.size(), s.clock().ticks());
  last_ticks_.assign(specs_.size(), std::numeric_limits<std::int64_t>::min());
  last_value_.assign(specs_.size(), kNaN);
  series_.resize(specs_.size());
}

template <int D>
ProbeSet<D>::~ProbeSet() {
  if (probe_file_) std::fclose(probe_file_);
}

template <int D>
std::vector<common::HistoryWriter::Column> ProbeSet<D>::columns() const {
  std::vector<common::HistoryWriter::Column> cols;
  for (const auto& p : specs_) cols.push_back({p.name, probe_unit(p, D)});
  return cols;
}

template <int D>
bool ProbeSet<D>::writes_probe_file() const {
  const std::int64_t out = SimClock::to_ticks_nearest(c_.output_interval);
  for (std::size_t k = 0; k < specs_.size(); ++k)
    if (interval_ticks_[k] < out) return true;
  return false;
}

template <int D>
void ProbeSet<D>::open_probe_file(const std::string& dir) {
  if (!writes_probe_file()) return;
  const std::string path = dir + "/probes.csv";
  probe_file_ = std::fopen(path.c_str(), "w");
  if (!probe_file_) throw std::runtime_error("cannot write " + path);
  std::fprintf(probe_file_, "t [s]");
  for (const auto& col : columns()) std::fprintf(probe_file_, ",%s [%s]", col.name.c_str(), col.unit.c_str());
  std::fprintf(probe_file_, "\n");
}

template <int D>
std::int64_t ProbeSet<D>::next_due_ticks() const {
  std::int64_t next = std::numeric_limits<std::int64_t>::max();
  for (std::size_t k = 0; k < specs_.size(); ++k)
    if (interval_ticks_[k] > 0) next = std::min(next, next_due_[k]);
  return next;
}

template <int D>
void ProbeSet<D>::sample(const Solver<D>& s, bool all) {
  const std::int64_t now = s.clock().ticks();
  bool any = false;
  for (std::size_t k = 0; k < specs_.size(); ++k) {
    const bool due = all || interval_ticks_[k] == 0 || now >= next_due_[k];
    if (!due || last_ticks_[k] == now) continue;
    last_value_[k] = evaluate(k, s);
    last_ticks_[k] = now;
    series_[k].t.push_back(s.clock().time());
    series_[k].value.push_back(last_value_[k]);
    if (interval_ticks_[k] > 0) next_due_[k] = (now / interval_ticks_[k] + 1) * interval_ticks_[k];
    any = true;
  }
  if (any && probe_file_) {
    const auto& row = values(s);
    std::fprintf(probe_file_, "%.10g", s.clock().time());
    for (double v : row) std::fprintf(probe_file_, ",%.10g", v);
    std::fprintf(probe_file_, "\n");
    std::fflush(probe_file_);
  }
}

template <int D>
const std::vector<double>& ProbeSet<D>::values(const Solver<D>& s) {
  const std::int64_t now = s.clock().ticks();
  for (std::size_t k = 0; k < specs_.size(); ++k)
    if (last_ticks_[k] != now) {
      last_value_[k] = evaluate(k, s);
      last_ticks_[k] = now;
    }
  return last_value_;
}

template <int D>
double ProbeSet<D>::evaluate(std::size_t k, const Solver<D>& s) const {
  const ProbeSpec& p = specs_[k];
  return with_kernel<D>(c_.kernel, c_.h(), [&](const auto& kernel) -> double {
    switch (p.type) {
      case ProbeSpec::Type::pressure: {
        // Average over the sensor face: a dry point reads 0 (atmospheric) once some of the face is wet.
        double sum = 0;
        int wet = 0;
        for (const Vec<D>& x : sensor_points_[k]) {
          const double v = pressure_at(s, kernel, x);
          if (std::isfinite(v)) sum += v, ++wet;
        }
        return wet ? sum / static_cast<double>(sensor_points_[k].size()) : kNaN;
      }
      case ProbeSpec::Type::velocity: {
        bool wet = false;
        const Vec<D> v = velocity_at(s, kernel, to_vec<D>(p.position), wet);
        return wet ? component<D>(v, p.component) : kNaN;
      }
      case ProbeSpec::Type::wave_gauge: return surface_elevation(s, kernel, p);
      case ProbeSpec::Type::force: return component<D>(wall_force(s, kernel, p.wall), p.component);
    }
    return kNaN;
  });
}

// Shepard interpolation over the fluid block of the cell list (block 0): the neighbours of x lie in the
// 3 (2D) or 9 (3D) ranges of its cell.
namespace {
/// Shepard (kernel-normalised) interpolation at x over the fluid particles within the support:
/// sum_i f_i W_i V_i / sum_i W_i V_i with V_i = m_i / rho_i. Calls add(i, W_i V_i) for each; returns the
/// normalising sum (0: no fluid near x, a dry point).
template <int D, class K, class Add>
Real shepard_sum(const Solver<D>& s, const K& kernel, const Vec<D>& x, Add&& add) {
  const auto& cl = s.cell_list();
  if (!cl.inside(x)) return 0;
  const auto& p = s.particles();
  const Real support2 = kernel.support() * kernel.support();
  Real sum_w = 0;
  for (const auto& [b, e] : cl.neighbour_ranges(0, cl.cell_of(x)))
    for (std::uint32_t i = b; i < e; ++i) {
      const Real r2 = (x - p.x[i]).squaredNorm();
      if (r2 >= support2) continue;
      const Real w = kernel.value(std::sqrt(r2)) * p.mass[i] / p.rho[i];
      sum_w += w;
      add(i, w);
    }
  return sum_w;
}
}  // namespace

template <int D>
template <class K>
double ProbeSet<D>::pressure_at(const Solver<D>& s, const K& kernel, const Vec<D>& x) const {
  const auto& p = s.particles();
  Real sum_pw = 0;
  const Real sum_w = shepard_sum(s, kernel, x, [&](std::uint32_t i, Real w) { sum_pw += w * p.p[i]; });
  return sum_w > 0 ? sum_pw / sum_w : kNaN;
}

template <int D>
template <class K>
Vec<D> ProbeSet<D>::velocity_at(const Solver<D>& s, const K& kernel, const Vec<D>& x, bool& wet) const {
  const auto& p = s.particles();
  Vec<D> sum_vw = Vec<D>::Zero();
  const Real sum_w = shepard_sum(s, kernel, x, [&](std::uint32_t i, Real w) { sum_vw += w * p.v[i]; });
  wet = sum_w > 0;
  return wet ? Vec<D>(sum_vw / sum_w) : Vec<D>::Zero();
}

template <int D>
template <class K>
double ProbeSet<D>::fluid_fraction(const Solver<D>& s, const K& kernel, const Vec<D>& x) const {
  return shepard_sum(s, kernel, x, [](std::uint32_t, Real) {});  // sum_i W_i V_i alone
}

// The free surface on the vertical line: start 2h above the highest fluid particle near the line (or
// at z_max) and step down by dp/8 until the fluid fraction reaches 0.5; the crossing is interpolated
// linearly between the last two points. A lone droplet (fraction W(0) dp^D < 0.5) does not count.
template <int D>
template <class K>
double ProbeSet<D>::surface_elevation(const Solver<D>& s, const K& kernel, const ProbeSpec& spec) const {
  const auto& cl = s.cell_list();
  const auto& p = s.particles();
  const Real size = cl.cell_size();
  const Real z_lo = spec.z_min.value_or(cl.lo()[D - 1]), z_hi = spec.z_max.value_or(cl.hi()[D - 1]);
  Vec<D> x = to_vec<D>(spec.position);
  const Real support = kernel.support();
  // Highest fluid particle within a horizontal distance of 2h of the line: the first row of cells from
  // the top that holds one (rows lie in z order, so its highest is the overall highest).
  const int rows = static_cast<int>(std::lround((cl.hi()[D - 1] - cl.lo()[D - 1]) / size));
  Real top = -std::numeric_limits<Real>::infinity();
  for (int r = rows - 1; r >= 0 && !std::isfinite(top); --r) {
    x[D - 1] = cl.lo()[D - 1] + (r + 0.5) * size;
    if (!cl.inside(x)) continue;
    for (const auto& [b, e] : cl.neighbour_ranges(0, cl.cell_of(x)))
      for (std::uint32_t i = b; i < e; ++i) {
        Real h2 = 0;
        for (int d = 0; d < D - 1; ++d) h2 += (p.x[i][d] - x[d]) * (p.x[i][d] - x[d]);
        if (h2 < support * support) top = std::max(top, p.x[i][D - 1]);
      }
  }
  if (!std::isfinite(top)) return kNaN;
  const Real dz = c_.dp / 8;
  Real z = std::min(z_hi, top + support);
  x[D - 1] = z;
  Real f_prev = fluid_fraction(s, kernel, x);
  if (f_prev >= 0.5) return z - spec.still_water_level;  // the surface is at or above z_max
  for (long k = 1;; ++k) {
    const Real zk = std::min(z_hi, top + support) - k * dz;
    if (zk < z_lo) return kNaN;
    x[D - 1] = zk;
    const Real f = fluid_fraction(s, kernel, x);
    if (f >= 0.5) return zk + dz * (f - 0.5) / (f - f_prev) - spec.still_water_level;
    f_prev = f;
  }
}

// The reaction of eq. 7's fluid-wall terms: the fluid particle i gets
//   m_i a_i += -m_i m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W_ij   from wall particle j,
// so the wall particle gets the opposite, with the same p/rho^2, artificial viscosity (alpha h c0 times
// wall_viscosity, eta^2 = 0.01 h^2) and kernel gradient as the solver's fluid pass. Summed in a fixed
// order (serial), so the value does not depend on the thread count.
template <int D>
template <class K>
Vec<D> ProbeSet<D>::wall_force(const Solver<D>& s, const K& kernel, int wall) const {
  const auto& cl = s.cell_list();
  const auto& p = s.particles();
  const Real h = c_.h();
  const Real support2 = kernel.support() * kernel.support();
  const Real eta2 = 0.01 * h * h;
  const Real visc = c_.alpha * h * c_.c0 * c_.wall_viscosity;
  Vec<D> force = Vec<D>::Zero();
  for (const std::uint32_t c : cl.occupied_cells(1)) {
    const auto ranges = cl.neighbour_ranges(0, c);
    for (std::uint32_t j = cl.begin(1, c); j < cl.end(1, c); ++j) {
      const auto k = static_cast<std::size_t>(p.id[j]) - n_fluid_;
      if (k >= wall_region_.size() || wall_region_[k] != wall) continue;  // a structure's boundary particle
      const Real prj = p.p[j] / (p.rho[j] * p.rho[j]);
      Vec<D> fj = Vec<D>::Zero();
      for (const auto& [b, e] : ranges)
        for (std::uint32_t i = b; i < e; ++i) {
          const Vec<D> dx = p.x[i] - p.x[j];
          const Real r2 = dx.squaredNorm();
          if (r2 >= support2 || r2 <= 0) continue;
          const Real vr = (p.v[i] - p.v[j]).dot(dx);
          const Real pi_ij = vr < 0 ? -visc * vr / (0.5 * (p.rho[i] + p.rho[j]) * (r2 + eta2)) : 0.0;
          const Real pri = p.p[i] / (p.rho[i] * p.rho[i]);
          fj += (p.mass[i] * p.mass[j] * (pri + prj + pi_ij) * kernel.grad_factor(std::sqrt(r2))) * dx;
        }
      force += fj;
    }
  }
  return force;
}

template <int D>
std::vector<common::Metric> ProbeSet<D>::metrics(const std::string& case_name, nlohmann::json& plots) const {
  std::vector<common::Metric> out;
  std::vector<std::string> plotted;
  for (const auto& m : c_.probe_metrics) {
    const ProbeSeries& s = series_[static_cast<std::size_t>(m.probe_index)];
    out.push_back(probe_metric(m, s));
    if (!m.reference_data) continue;
    // One plot per probe and reference file: the probe in the metric's units against the reference.
    const std::string key = m.probe + "|" + m.reference_data->file;
    if (std::find(plotted.begin(), plotted.end(), key) != plotted.end()) continue;
    plotted.push_back(key);
    std::vector<double> t(s.t.size()), v(s.value.size());
    for (std::size_t k = 0; k < t.size(); ++k) {
      t[k] = s.t[k] * m.time_scale;
      v[k] = s.value[k] * m.value_scale;
    }
    const auto table = common::CsvTable::read(m.reference_data->file);
    nlohmann::json series = nlohmann::json::array();
    series.push_back(common::plot_series("wavestrike-sph " + m.probe, t, v, "line"));
    if (m.smoothing > 0)
      series.push_back(common::plot_series(fmt::format("wavestrike-sph {} (running mean over {:g})", m.probe, m.smoothing),
                                           t, running_mean(t, v, m.smoothing), "line"));
    series.push_back(common::plot_series(m.reference_data->value_column + " (" + m.reference_data->file.substr(
                                             m.reference_data->file.find_last_of('/') + 1) + ")",
                                         table.column(m.reference_data->time_column),
                                         table.column(m.reference_data->value_column), "points"));
    plots.push_back({{"file", "probe_" + m.probe + ".png"},
                     {"title", case_name + ": probe " + m.probe + " against " + m.reference_data->value_column},
                     {"xlabel", m.time_scale == 1 ? "t [s]" : fmt::format("t x {:.6g}", m.time_scale)},
                     {"ylabel", m.value_scale == 1 ? m.probe + " [" + probe_unit(specs_[m.probe_index], D) + "]"
                                                   : fmt::format("{} x {:.6g}", m.probe, m.value_scale)},
                     {"series", series}});
  }
  return out;
}

template class ProbeSet<2>;
template class ProbeSet<3>;

}  // namespace wavestrike::sph
