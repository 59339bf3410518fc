#include "wavestrike/sph/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "wavestrike/common/logging.hpp"
#include "wavestrike/sph/analysis.hpp"
#include "wavestrike/sph/particle_frame.hpp"
#include "wavestrike/sph/restart_io.hpp"

namespace wavestrike::sph {

namespace {

using nlohmann::json;

/// Free-surface level: mean over lattice columns of the top of the highest fluid particle.
template <int D>
double surface_level(const ParticleSet<D>& p, double dp) {
  std::map<std::array<long, 2>, double> top;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    std::array<long, 2> k{std::lround(p.x[i][0] / dp - 0.5), D == 3 ? std::lround(p.x[i][1] / dp - 0.5) : 0};
    auto [it, fresh] = top.emplace(k, p.x[i][D - 1]);
    if (!fresh) it->second = std::max(it->second, p.x[i][D - 1]);
  }
  double sum = 0;
  for (const auto& [k, y] : top) sum += y;
  return top.empty() ? 0.0 : sum / top.size() + 0.5 * dp;
}

template <int D>
double front_position(const ParticleSet<D>& p, double dp, double back_wall) {
  double xmax = std::numeric_limits<double>::lowest();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) xmax = std::max(xmax, p.x[i][0]);
  // The water reaches half a spacing beyond the centre of its leading particle.
  return xmax + 0.5 * dp - back_wall;
}

const char* kernel_name(KernelType k) { return k == KernelType::cubic_spline ? "cubic_spline" : "wendland_c2"; }

}  // namespace

template <int D>
Simulation<D>::Simulation(const SphCase& c, Solver<D>&& solver, std::string out_dir,
                          std::optional<std::string> restart_from)
    : c_(c),
      solver_(std::move(solver)),
      dir_(std::move(out_dir)),
      restart_from_(std::move(restart_from)),
      wall_start_(common::wall_seconds()),
      fields_(dir_, "particles") {}

template <int D>
std::vector<typename Simulation<D>::Column> Simulation<D>::history_columns() const {
  std::vector<Column> cols{{"t", "s"}, {"kinetic_energy", D == 2 ? "J/m" : "J"}, {"max_velocity", "m/s"}, {"dt", "s"}};
  if (c_.surge_front.enabled) cols.push_back({"front_x", "m"});
  if (c_.hydrostatic.enabled) cols.push_back({"surface_level", "m"});
  // Each wave maker's stroke and its rate (issue 13: the paddle's motion beside the waves it makes).
  for (const auto& m : c_.motions)
    if (m.type == WallMotion::Type::piston_wave) {
      cols.push_back({m.name + ".stroke", "m"});
      cols.push_back({m.name + ".stroke_rate", "m/s"});
    }
  // Before the transient the probes are not bound yet: their columns come from a set bound now.
  const auto probe_cols = probes_ ? probes_->columns() : ProbeSet<D>(c_, solver_).columns();
  cols.insert(cols.end(), probe_cols.begin(), probe_cols.end());
  return cols;
}

template <int D>
void Simulation<D>::open_history(const std::vector<Column>& extra) {
  auto cols = history_columns();
  cols.insert(cols.end(), extra.begin(), extra.end());
  history_.emplace(dir_ + "/history.csv", cols);
}

template <int D>
void Simulation<D>::begin_transient() {
  probes_.emplace(c_, solver_);
  probes_->open_probe_file(dir_);
  probes_->sample(solver_, /*all=*/true);

  // Hydrostatic bookkeeping: time-averaged pressure of each fluid particle (by id).
  const std::size_t nf = solver_.fluid_count();
  p_sum_.assign(nf, 0.0);
  excluded_.assign(nf, 0);
  p_samples_ = 0;
  surface0_ = surface_level(solver_.particles(), c_.dp);
  if (c_.hydrostatic.enabled) {
    // Exclude a band of 2h below the free surface and the first particle layer next to the walls
    // (FORMULAS.md 1, long-time stability criteria).
    const auto& p = solver_.particles();
    Vec<D> lo = Vec<D>::Constant(1e300), hi = Vec<D>::Constant(-1e300);
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.is_fluid(i)) {
        lo = lo.cwiseMin(p.x0[i]);
        hi = hi.cwiseMax(p.x0[i]);
      }
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.is_fluid(i)) continue;
      const auto id = static_cast<std::size_t>(p.id[i]);
      bool ex = p.x0[i][D - 1] > surface0_ - 2 * c_.h() || p.x0[i][D - 1] < lo[D - 1] + 0.75 * c_.dp;
      for (int d = 0; d < D - 1; ++d) ex = ex || p.x0[i][d] < lo[d] + 0.75 * c_.dp || p.x0[i][d] > hi[d] - 0.75 * c_.dp;
      excluded_[id] = ex;
    }
  }
}

template <int D>
void Simulation<D>::step(std::int64_t dt_ticks) {
  solver_.step(dt_ticks);
  if (probes_) probes_->sample(solver_);
  ++steps_;
  particle_steps_ += solver_.particles().size();
}

template <int D>
std::vector<double> Simulation<D>::history_values() {
  const auto& p = solver_.particles();
  double vmax = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) vmax = std::max(vmax, p.v[i].norm());
  std::vector<double> row{solver_.clock().time(), solver_.kinetic_energy(), vmax, solver_.stable_time_step()};
  const bool transient = in_transient();
  if (transient) hist_t_.push_back(solver_.clock().time());
  if (c_.surge_front.enabled) {
    row.push_back(front_position(p, c_.dp, c_.surge_front.back_wall));
    if (transient) hist_front_.push_back(row.back());
  }
  if (c_.hydrostatic.enabled) {
    row.push_back(surface_level(p, c_.dp));
    if (transient) {
      hist_surface_.push_back(row.back());
      if (solver_.clock().time() >= c_.hydrostatic.average_from - 1e-12) {
        for (std::size_t i = 0; i < p.size(); ++i)
          if (p.is_fluid(i)) p_sum_[static_cast<std::size_t>(p.id[i])] += p.p[i];
        ++p_samples_;
      }
    }
  }
  for (const auto& m : c_.motions)
    if (m.type == WallMotion::Type::piston_wave) {
      row.push_back(m.wave.stroke(solver_.clock().time()));
      row.push_back(m.wave.stroke_rate(solver_.clock().time()));
    }
  if (transient) {
    for (double v : probes_->values(solver_)) row.push_back(v);
  } else {
    row.insert(row.end(), c_.probes.size(), std::numeric_limits<double>::quiet_NaN());
  }
  return row;
}

template <int D>
void Simulation<D>::write_history_row(const std::vector<double>& shared, const std::vector<double>& extra) {
  std::vector<double> row = shared;
  row.insert(row.end(), extra.begin(), extra.end());
  history_->row(row);
}

template <int D>
void Simulation<D>::write_fields() {
  fields_.write(particle_frame(solver_));
}

template <int D>
void Simulation<D>::write_restart(const std::string& kind) const {
  if (kind == "relaxed") {
    sph::write_restart<D>(solver_, dir_ + "/relaxed.h5", kind);
    sph::write_restart<D>(solver_, dir_ + "/restart.h5", kind);
  } else if (kind == "failed") {
    sph::write_restart<D>(solver_, dir_ + "/failed_state.h5", kind);
  } else {
    sph::write_restart<D>(solver_, dir_ + "/restart.h5", kind);
  }
}

template <int D>
void Simulation<D>::analysis_metrics(json& summary, json& plots) {
  // The case analyses and the probes describe the transient: a run that never began it has none.
  if (!probes_) return;
  const double g = c_.gravity_magnitude();
  if (c_.surge_front.enabled) {
    const auto& f = c_.surge_front;
    auto m = surge_front_metrics(f, g, hist_t_, hist_front_);
    metrics_.insert(metrics_.end(), m.begin(), m.end());
    const auto ref = common::CsvTable::read(f.reference);
    std::vector<double> T, Z;
    for (std::size_t k = 0; k < hist_t_.size(); ++k) {
      T.push_back(hist_t_[k] * std::sqrt(2 * g / f.column_width));
      Z.push_back(hist_front_[k] / f.column_width);
    }
    summary["reference_data"] = f.reference;
    plots.push_back({{"file", "surge_front.png"},
                     {"title", c_.name + ": surge front vs Martin & Moyce (1952)"},
                     {"xlabel", "T = t sqrt(2g/a)"},
                     {"ylabel", "Z = x/a"},
                     {"series",
                      {common::plot_series("wavestrike-sph", T, Z, "line"),
                       common::plot_series("Martin & Moyce 1952 (n^2 = 2)", ref.column("T"), ref.column("Z"), "points")}}});
  }
  if (c_.hydrostatic.enabled) {
    const auto& p = solver_.particles();
    std::vector<double> depth, pres, all_depth, all_p;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.is_fluid(i)) continue;
      const auto id = static_cast<std::size_t>(p.id[i]);
      const double pm = p_samples_ ? p_sum_[id] / p_samples_ : p.p[i];
      const double d = surface0_ - p.x[i][D - 1];
      all_depth.push_back(d);
      all_p.push_back(pm);
      if (excluded_[id]) continue;
      depth.push_back(d);
      pres.push_back(pm);
    }
    const double height = surface0_ - [&] {
      double zmin = 1e300;
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.is_fluid(i)) zmin = std::min(zmin, p.x0[i][D - 1] - 0.5 * c_.dp);
      return zmin;
    }();
    const auto [l2, linf] = hydrostatic_pressure_errors(solver_.eos(), g, height, depth, pres);
    double drift = 0;
    for (double y : hist_surface_) drift = std::max(drift, std::abs(y - surface0_) / c_.dp);
    const auto& h = c_.hydrostatic;
    const std::string src = "Tait-EOS compressible hydrostatic profile (FORMULAS.md 1), normalised by rho0 g H";
    metrics_.push_back({"pressure_l2_error", l2, 0.0, h.l2_tolerance, l2 <= h.l2_tolerance, "-", src});
    metrics_.push_back({"pressure_max_error", linf, 0.0, h.max_tolerance, linf <= h.max_tolerance, "-", src});
    metrics_.push_back({"surface_drift_dp", drift, 0.0, h.drift_tolerance_dp, drift <= h.drift_tolerance_dp, "dp",
                        "largest |free-surface level - initial level| over the run, in particle spacings"});
    // The pressure probes, time-averaged over the same window, against the same profile at their depth
    // below the initial free surface.
    std::vector<double> probe_depth, probe_p;
    for (std::size_t k = 0; k < c_.probes.size(); ++k) {
      if (c_.probes[k].type != ProbeSpec::Type::pressure) continue;
      ProbeMetricSpec mean;
      mean.kind = "mean";
      mean.window_start = h.average_from;
      probe_depth.push_back(surface0_ - c_.probes[k].position[D - 1]);
      probe_p.push_back(series_statistic(mean, probes_->series(k).t, probes_->series(k).value));
    }
    if (!probe_depth.empty()) {
      const double e = hydrostatic_pressure_errors(solver_.eos(), g, height, probe_depth, probe_p).first;
      metrics_.push_back({"probe_pressure_l2_error", e, 0.0, h.probe_l2_tolerance,
                          std::isfinite(e) && e <= h.probe_l2_tolerance, "-",
                          "L2 over the pressure probes (time-averaged for t >= average_from) of the error against the " + src});
    }
    summary["hydrostatic"] = {{"height", height}, {"samples", depth.size()}, {"averaged_outputs", p_samples_}};
    std::vector<double> ref_d, ref_p;
    for (int k = 0; k <= 50; ++k) {
      ref_d.push_back(height * k / 50.0);
      ref_p.push_back(solver_.eos().hydrostatic_pressure(ref_d.back(), g));
    }
    plots.push_back({{"file", "pressure_depth.png"},
                     {"title", c_.name + ": pressure against depth"},
                     {"xlabel", "depth below the initial free surface [m]"},
                     {"ylabel", "pressure [Pa]"},
                     {"series",
                      {common::plot_series("wavestrike-sph (time-averaged particles)", all_depth, all_p, "points"),
                       common::plot_series("Tait hydrostatic (exact)", ref_d, ref_p, "line")}}});
    plots.push_back({{"file", "surface_level.png"},
                     {"title", c_.name + ": free-surface level"},
                     {"xlabel", "t [s]"},
                     {"ylabel", "surface level [m]"},
                     {"series", {common::plot_series("wavestrike-sph", hist_t_, hist_surface_, "line")}}});
  }
  auto m = probes_->metrics(c_.name, plots);
  metrics_.insert(metrics_.end(), m.begin(), m.end());
}

template <int D>
json Simulation<D>::summary(const std::string& status) {
  const double wall = common::wall_seconds() - wall_start_;
  json s;
  s["case"] = c_.name;
  s["case_file"] = c_.file;
  s["program"] = "wavestrike-sph";
  s["dimension"] = D;
  s["threads"] = omp_get_max_threads();
  s["particles"] = solver_.particles().size();
  s["fluid_particles"] = solver_.fluid_count();
  s["wall_particles"] = solver_.wall_count();
  s["numerics"] = {{"kernel", kernel_name(c_.kernel)},
                   {"dp", c_.dp},
                   {"h", c_.h()},
                   {"c0", c_.c0},
                   {"artificial_viscosity", c_.alpha},
                   {"density_diffusion", c_.delta},
                   {"wall_viscosity", c_.wall_viscosity},
                   {"cfl", c_.cfl},
                   {"time_integration", "two-step Verlet, Euler step every 40 (Crespo et al. 2015)"},
                   {"walls", "dummy particles with Adami (2012) pressure extrapolation"}};
  if (restart_from_) s["restart_from"] = *restart_from_;
  s["status"] = status;
  s["wall_s"] = wall;
  s["steps"] = steps_;
  s["t_end"] = solver_.clock().time();
  s["particle_steps_per_s"] = wall > 0 ? particle_steps_ / wall : 0.0;
  if (status != "ok") return s;
  metrics_.clear();
  json plots = json::array();
  analysis_metrics(s, plots);
  bool all_pass = true;
  for (const auto& m : metrics_) all_pass = all_pass && m.pass;
  s["metrics"] = common::metrics_to_json(metrics_);
  s["metrics_pass"] = all_pass;
  s["mean_neighbours"] = solver_.mean_neighbours();
  s["bytes_per_particle"] = static_cast<double>(solver_.bytes()) / solver_.particles().size();
  s["plots"] = plots;
  return s;
}

template <int D>
void Simulation<D>::write_summary(const json& summary) const {
  common::write_text_atomic(dir_ + "/summary.json", summary.dump(2) + "\n");
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace wavestrike::sph
