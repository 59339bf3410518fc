#include "wavestrike/fe/io/probes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

namespace wavestrike::fe {

template <int D>
Probe<D>::Probe(const ProbeSpec& spec, const Solver<D>& solver) : spec_(spec) {
  if (spec.kind == ProbeSpec::Kind::node) {
    node_ = select_nodes(solver.model(), spec.node).front();
  } else if (spec.kind == ProbeSpec::Kind::cable) {
    const auto& m = solver.model();
    for (std::size_t i = 0; i < m.cables.size(); ++i)
      if (m.part_names[m.cables[i].part] == spec.cable) cable_ = static_cast<int>(i);
  } else if (spec.kind == ProbeSpec::Kind::body) {
    const auto& bodies = solver.model().bodies;
    for (std::size_t i = 0; i < bodies.size(); ++i)
      if (bodies[i].name == spec.body) body_ = static_cast<int>(i);
  }
}

template <int D>
std::string Probe<D>::unit() const {
  const auto& q = spec_.quantity;
  if (spec_.kind == ProbeSpec::Kind::energy) return "J";
  if (q == "displacement" || q == "position") return "m";
  if (q == "velocity") return "m/s";
  if (q == "acceleration") return "m/s2";
  if (q == "reaction" || q == "interface_force" || q == "tension") return "N";
  if (q == "touchdown") return "m";
  if (q == "interface_moment") return "N m";
  if (q == "rotation" || q == "angle") return "deg";
  if (q == "angular_velocity") return "deg/s";
  if (q == "angular_momentum") return "kg m2/s";
  return "";
}

namespace {
template <typename Vt>
double component(const Vt& v, const std::string& c) {
  if (c == "x") return v[0];
  if (c == "y") return v.size() > 1 ? v[1] : 0.0;
  if (c == "z") return v.size() > 2 ? v[2] : (v.size() == 1 ? v[0] : 0.0);
  return v.norm();
}
}  // namespace

template <int D>
double Probe<D>::sample(const Solver<D>& solver) const {
  const auto& m = solver.model();
  const auto& q = spec_.quantity;
  const double deg = 180.0 / std::numbers::pi;
  if (spec_.kind == ProbeSpec::Kind::energy) {
    const auto& e = solver.energies();
    if (q == "kinetic") return e.kinetic;
    if (q == "internal") return e.internal;
    if (q == "external_work") return e.external_work;
    return e.kinetic + e.internal;
  }
  if (spec_.kind == ProbeSpec::Kind::cable) {
    const auto& line = m.cables[cable_];
    if (q == "touchdown") {
      // the last node in contact with the seabed counted from the `from` end; the `from` node itself when
      // none touches (the line is fully suspended: its touchdown is at the anchor)
      int last = line.nodes.front();
      for (int n : line.nodes) {
        const int i = m.seabed.index_of(n);
        if (i >= 0 && m.seabed.normal_force[i] > 0) last = n;
      }
      return component(m.x[last], spec_.component);
    }
    // Tension at an end: the force the line exerts on its support there. The end element's axial force N
    // acts at its mid-length; the half element between it and the end node hangs on the support too (its
    // lumped mass at the end node), so the end force is N e + (m_e / 2) g, which is the tension of the
    // continuous line at its end in equilibrium (for a fixed anchor, its reaction).
    const bool from = spec_.end == "from";
    const int e = from ? line.elements.front() : line.elements.back();
    const int n_end = from ? line.nodes.front() : line.nodes.back();
    const auto& tr = m.trusses;
    const int other = tr.nodes[e][0] == n_end ? tr.nodes[e][1] : tr.nodes[e][0];
    const Vec<D> d = m.x[other] - m.x[n_end];
    const Real l = d.norm();
    const Vec<D> force = (l > 0 ? (tr.axial_force[e] + tr.damper_force[e]) / l : 0.0) * d + 0.5 * tr.mass[e] * m.gravity;
    return component(force, spec_.component);
  }
  if (spec_.kind == ProbeSpec::Kind::node) {
    const int n = node_;
    if (q == "displacement") return component(Vec<D>(m.x[n] - m.x0[n]), spec_.component);
    if (q == "position") return component(m.x[n], spec_.component);
    if (q == "velocity") return component(m.v[n], spec_.component);
    if (q == "reaction") return component(m.reaction[n], spec_.component);
    // the coupling partner's force on the node (the fluid's contact force held over the window)
    if (q == "interface_force") return component(m.f_interface[n], spec_.component);
    return deg * m.rot[n][0];  // rotation (2D beams)
  }
  const auto& b = m.bodies[body_];
  if (q == "position") return component(b.x_cg, spec_.component);
  if (q == "velocity") return component(b.v_cg, spec_.component);
  if (q == "acceleration") return component(b.acceleration, spec_.component);
  if (q == "angular_momentum") return component(b.angular_momentum, spec_.component);
  if (q == "angular_velocity") return deg * component(b.angular_velocity(), spec_.component);
  if (q == "interface_force" || q == "interface_moment") {
    // The coupling partner's force on the body and its moment about the centre of mass: with the body
    // held (a relaxation constraint) this is the fluid's restoring moment at the held attitude.
    Vec<D> force = Vec<D>::Zero();
    auto moment = RigidBody<D>::W::Zero().eval();
    for (int n : b.nodes) {
      force += m.f_interface[n];
      moment += RigidBody<D>::moment(m.x[n] - b.x_cg, m.f_interface[n]);
    }
    return q == "interface_force" ? component(force, spec_.component) : component(moment, spec_.component);
  }
  if constexpr (D == 2) {
    return deg * b.angle;
  } else {
    const Eigen::AngleAxisd aa(b.orientation);
    return deg * component(Eigen::Vector3d(aa.angle() * aa.axis()), spec_.component);
  }
}

double series_amplitude(const Series& s, double t0, double t1) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < s.t.size(); ++i)
    if (s.t[i] >= t0 && s.t[i] <= t1) {
      lo = std::min(lo, s.value[i]);
      hi = std::max(hi, s.value[i]);
    }
  return 0.5 * (hi - lo);
}

double series_frequency(const Series& s, double t0, double t1) {
  double sum = 0;
  int count = 0;
  for (std::size_t i = 0; i < s.t.size(); ++i)
    if (s.t[i] >= t0 && s.t[i] <= t1) {
      sum += s.value[i];
      ++count;
    }
  if (count < 3) return std::nan("");
  const double mean = sum / count;
  std::vector<double> crossings;
  for (std::size_t i = 1; i < s.t.size(); ++i) {
    if (s.t[i - 1] < t0 || s.t[i] > t1) continue;
    const double a = s.value[i - 1] - mean, b = s.value[i] - mean;
    if ((a < 0 && b >= 0) || (a > 0 && b <= 0)) crossings.push_back(s.t[i - 1] + (s.t[i] - s.t[i - 1]) * a / (a - b));
  }
  if (crossings.size() < 3) return std::nan("");
  return (crossings.size() - 1) / (2.0 * (crossings.back() - crossings.front()));
}

double series_at(const Series& s, double t) {
  if (s.t.empty() || t < s.t.front() || t > s.t.back()) return std::nan("");
  const auto hi = std::lower_bound(s.t.begin(), s.t.end(), t);
  const std::size_t i = static_cast<std::size_t>(hi - s.t.begin());
  if (s.t[i] == t || i == 0) return s.value[i];
  const double w = (t - s.t[i - 1]) / (s.t[i] - s.t[i - 1]);
  return s.value[i - 1] + w * (s.value[i] - s.value[i - 1]);
}

double series_rms_error(const Series& s, const ReferenceSeries& ref, double t0, double t1) {
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < ref.t.size(); ++k) {
    if (ref.t[k] < t0 || ref.t[k] > t1) continue;
    const double e = series_at(s, ref.t[k]) - ref.value[k];
    sum += e * e;
    ++n;
  }
  return n ? std::sqrt(sum / n) : std::nan("");
}

namespace {
// A body with an N-fold symmetry settles in one of N equivalent states: fold the tilt into
// [0, symmetry) and report it from the face it is farther from (max(t, symmetry - t)), the
// convention of the float references (a square at s = 1/4: 63.4 deg either way it rolled).
double folded_tilt(const MetricSpec& spec, double angle) {
  const double t = std::fmod(std::abs(spec.offset + angle), spec.symmetry);
  return std::max(t, spec.symmetry - t);
}
}  // namespace

nlohmann::json metric_plot(const MetricSpec& spec, const Series& s, const common::Metric& m,
                           const std::string& case_name) {
  if (!m.reference || s.t.empty() || spec.kind == "max_relative_drift") return nullptr;
  if (spec.kind == "rms_error") {  // the run against the reference's samples
    const auto& ref = *spec.reference_series;
    nlohmann::json series = nlohmann::json::array();
    series.push_back(common::plot_series(fmt::format("wavestrike (RMS error {:.4g})", m.value), s.t, s.value, "line"));
    series.push_back(common::plot_series("reference: " + std::filesystem::path(ref.file).filename().string(), ref.t, ref.value, "points"));
    return {{"file", spec.name + ".png"},
            {"title", case_name + ": " + spec.name + (m.note.empty() ? "" : "\n" + m.note)},
            {"xlabel", "t [s] (transient)"},
            {"ylabel", spec.probe + (m.unit.empty() ? "" : " [" + m.unit + "]")},
            {"series", series}};
  }
  std::vector<double> y = s.value;
  for (double& v : y) {
    if (spec.kind == "final_tilt") v = folded_tilt(spec, v);
    if (spec.kind == "final_magnitude") v = std::abs(v);
  }
  const std::vector<double> span{s.t.front(), s.t.back()};
  nlohmann::json series = nlohmann::json::array();
  series.push_back(common::plot_series("wavestrike (" + spec.kind + " " + fmt::format("{:.4g}", m.value) + ")", s.t, y, "line"));
  series.push_back(common::plot_series(fmt::format("reference {:.4g}", *m.reference), span,
                                       {*m.reference, *m.reference}, "line"));
  if (m.tolerance)
    for (double sign : {-1.0, 1.0}) {
      const double b = *m.reference + sign * *m.tolerance;
      series.push_back(common::plot_series(fmt::format("reference {} {:.3g}", sign < 0 ? "-" : "+", *m.tolerance),
                                           span, {b, b}, "dashed"));
    }
  return {{"file", spec.name + ".png"},
          {"title", case_name + ": " + spec.name + (m.note.empty() ? "" : "\n" + m.note)},
          {"xlabel", "t [s] (transient)"},
          {"ylabel", spec.probe + (m.unit.empty() ? "" : " [" + m.unit + "]")},
          {"series", series}};
}

common::Metric compute_metric(const MetricSpec& spec, const Series& s, double relaxed) {
  common::Metric m;
  m.name = spec.name;
  m.unit = spec.unit;
  m.note = spec.note;
  const double t0 = spec.window_start;
  const double t1 = spec.window_end ? *spec.window_end : std::numeric_limits<double>::infinity();
  double v = std::nan("");
  if (spec.kind == "relaxed") {
    v = relaxed;
  } else if (spec.kind == "final") {
    v = s.value.empty() ? std::nan("") : s.value.back();
  } else if (spec.kind == "final_magnitude") {  // a symmetric problem may settle either way (a float's tilt)
    v = s.value.empty() ? std::nan("") : std::abs(s.value.back());
  } else if (spec.kind == "final_tilt") {
    if (!s.value.empty()) v = folded_tilt(spec, s.value.back());
  } else if (spec.kind == "amplitude") {
    v = series_amplitude(s, t0, t1);
  } else if (spec.kind == "frequency") {
    v = series_frequency(s, t0, t1);
  } else if (spec.kind == "rms_error") {
    v = series_rms_error(s, *spec.reference_series, t0, t1);
  } else if (spec.kind == "max_relative_drift") {
    double worst = 0;
    if (!s.value.empty()) {
      const double ref = s.value.front();
      for (double x : s.value) worst = std::max(worst, std::abs(x - ref) / std::max(std::abs(ref), 1e-300));
    }
    v = worst;
  } else {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < s.t.size(); ++i)
      if (s.t[i] >= t0 && s.t[i] <= t1) {
        lo = std::min(lo, s.value[i]);
        hi = std::max(hi, s.value[i]);
        sum += s.value[i];
        ++n;
      }
    v = spec.kind == "max" ? hi : spec.kind == "min" ? lo : (n ? sum / n : std::nan(""));
  }
  m.value = v;
  if (spec.kind == "rms_error") {  // an upper bound: the ideal is 0, the tolerance the largest error
    m.reference = 0.0;
    m.tolerance = *spec.tolerance;
    m.pass = std::isfinite(v) && v <= *m.tolerance;
    return m;
  }
  if (spec.kind == "max_relative_drift") {
    m.reference = spec.reference ? *spec.reference : 0.0;
    if (spec.tolerance) m.tolerance = *spec.tolerance;
    if (spec.relative_tolerance) m.tolerance = *spec.relative_tolerance;
    m.pass = std::isfinite(v) && (!m.tolerance || v <= *m.tolerance);
    return m;
  }
  m.reference = spec.reference;
  if (spec.tolerance) m.tolerance = *spec.tolerance;
  if (spec.relative_tolerance && spec.reference) m.tolerance = *spec.relative_tolerance * std::abs(*spec.reference);
  m.pass = std::isfinite(v) && (!m.tolerance || !m.reference || std::abs(v - *m.reference) <= *m.tolerance);
  return m;
}

nlohmann::json case_plot(const PlotSpec& spec, const std::vector<std::string>& names,
                         const std::vector<Series>& series, const std::string& case_name) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& probe : spec.probes)
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == probe) out.push_back(common::plot_series("wavestrike " + probe, series[k].t, series[k].value, "line"));
  for (const auto& r : spec.references) out.push_back(common::plot_series(r.label, r.series.t, r.series.value, r.style));
  return {{"file", spec.file},
          {"title", case_name + (spec.title.empty() ? "" : ": " + spec.title)},
          {"xlabel", "t [s] (transient)"},
          {"ylabel", spec.ylabel},
          {"series", out}};
}

template class Probe<2>;
template class Probe<3>;

}  // namespace wavestrike::fe
