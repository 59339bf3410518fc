#include "wavestrike/sph/run.hpp"

#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/field_output.hpp"
#include "wavestrike/common/logging.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/sph/analysis.hpp"
#include "wavestrike/sph/particle_frame.hpp"
#include "wavestrike/sph/probes.hpp"
#include "wavestrike/sph/restart_io.hpp"
#include "wavestrike/sph/solver.hpp"

namespace wavestrike::sph {

namespace {

using common::SimClock;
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

template <int D>
int run_dim(const SphCase& c, const RunOptions& opt) {
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();
  const double g = c.gravity_magnitude();

  // Everything that can fail on bad input happens before the output folder is created.
  std::optional<Solver<D>> solver;
  try {
    if (opt.restart) {
      solver.emplace(read_restart<D>(c, *opt.restart));
    } else {
      solver.emplace(c, build_particles<D>(c));
    }
  } catch (const SphFailure& f) {
    spdlog::error("{}: {} (particle {} at {})", c.file, f.what(), f.particle, f.where);
    return common::kExitBadInput;
  } catch (const std::runtime_error& e) {
    spdlog::error("{}", e.what());
    return common::kExitBadInput;
  }
  Solver<D>& s = *solver;
  const std::int64_t end_ticks = SimClock::to_ticks_nearest(c.t_end);
  if (s.clock().ticks() >= end_ticks) {
    spdlog::error("{}: the restart time {} s is not before time.end = {} s", c.file, s.clock().time(), c.t_end);
    return common::kExitBadInput;
  }
  const double dt0 = s.stable_time_step();
  const double mach_height = [&] {
    double zmax = -1e300, zmin = 1e300;
    for (std::size_t i = 0; i < s.particles().size(); ++i)
      if (s.particles().is_fluid(i)) {
        zmax = std::max(zmax, s.particles().x[i][D - 1]);
        zmin = std::min(zmin, s.particles().x[i][D - 1]);
      }
    return zmax - zmin + c.dp;
  }();
  spdlog::info("case '{}' ({}D): {} fluid + {} wall particles, dp = {} m, h = {} m, c0 = {} m/s, dt0 = {:.3g} s",
               c.name, D, s.fluid_count(), s.wall_count(), c.dp, c.h(), c.c0, dt0);
  for (const auto& w : c.warnings) spdlog::warn("{}: {}", c.file, w);
  if (opt.check_only) {
    const double steps = (c.t_end - s.clock().time()) / dt0;
    std::printf("case: %s (%s)\n", c.name.c_str(), c.file.c_str());
    std::printf("dimension: %d\nfluid particles: %zu\nwall particles: %zu\n", D, s.fluid_count(), s.wall_count());
    std::printf("particle spacing dp: %g m\nsmoothing length h: %g m (%g dp)\nkernel: %s\n", c.dp, c.h(),
                c.h_over_dp, c.kernel == KernelType::cubic_spline ? "cubic_spline" : "wendland_c2");
    std::printf("sound speed c0: %g m/s (Mach of free fall sqrt(2 g H)/c0 = %.3f)\n", c.c0,
                g > 0 ? std::sqrt(2 * g * mach_height) / c.c0 : 0.0);
    std::printf("initial stable time step: %.4g s\nend time: %g s (about %.0f steps, %.3g particle-steps)\n", dt0,
                c.t_end, steps, steps * s.particles().size());
    std::printf("relaxation: %s\n", c.relaxation.enabled && !opt.restart ? "yes" : "no");
    if (c.contact.enabled)
      std::printf("contact layer: K = %.4g Pa, exponent %g; holds up to %.4g Pa (force peak at %.3g dp)%s\n",
                  c.contact.stiffness, c.contact.exponent, c.contact_capacity.max_pressure,
                  c.contact_capacity.peak_distance / c.dp,
                  c.contact.stiffness_from_gap() ? fmt::format(", gap {:g} dp at {:g} Pa", c.contact.gap,
                                                               c.contact.design_pressure).c_str() : "");
    std::printf("check: ok\n");
    return 0;
  }

  common::make_output_dir(opt.out_dir);
  const std::string dir = opt.out_dir;
  std::filesystem::remove(dir + "/failed_state.h5");  // a stale one from an earlier run would mislead
  const double wall_start = common::wall_seconds();
  long long steps_done = 0;
  double particle_steps = 0;
  json summary;
  summary["case"] = c.name;
  summary["case_file"] = c.file;
  summary["program"] = "wavestrike-sph";
  summary["dimension"] = D;
  summary["threads"] = threads;
  summary["particles"] = s.particles().size();
  summary["fluid_particles"] = s.fluid_count();
  summary["wall_particles"] = s.wall_count();
  summary["numerics"] = {{"kernel", c.kernel == KernelType::cubic_spline ? "cubic_spline" : "wendland_c2"},
                         {"dp", c.dp},
                         {"h", c.h()},
                         {"c0", c.c0},
                         {"artificial_viscosity", c.alpha},
                         {"density_diffusion", c.delta},
                         {"wall_viscosity", c.wall_viscosity},
                         {"cfl", c.cfl},
                         {"time_integration", "two-step Verlet, Euler step every 40 (Crespo et al. 2015)"},
                         {"walls", "dummy particles with Adami (2012) pressure extrapolation"}};
  if (opt.restart) summary["restart_from"] = *opt.restart;

  auto write_summary = [&](const std::string& status) {
    const double wall = common::wall_seconds() - wall_start;
    summary["status"] = status;
    summary["wall_s"] = wall;
    summary["steps"] = steps_done;
    summary["t_end"] = s.clock().time();
    summary["particle_steps_per_s"] = wall > 0 ? particle_steps / wall : 0.0;
    common::write_text_atomic(dir + "/summary.json", summary.dump(2) + "\n");
  };

  common::FieldSeriesWriter fields(dir, "particles");
  try {
    // ---- dynamic relaxation: damped run to rest, then the clock restarts at zero ----
    if (c.relaxation.enabled && !opt.restart) {
      const auto& rx = c.relaxation;
      s.set_damping(rx.damping);
      double fluid_mass = 0;
      for (std::size_t i = 0; i < s.particles().size(); ++i)
        if (s.particles().is_fluid(i)) fluid_mass += s.particles().mass[i];
      const double ke_scale = fluid_mass * std::max(g, 1e-12) * mach_height;
      const std::int64_t relax_end = SimClock::to_ticks_nearest(rx.max_time);
      double ke_ratio = 0;
      spdlog::info("dynamic relaxation: damping {} 1/s, until E_k/(M g H) < {} or {} s", rx.damping,
                   rx.kinetic_energy_tolerance, rx.max_time);
      while (s.clock().ticks() < relax_end) {
        const std::int64_t dt = std::min(SimClock::to_ticks_floor(s.stable_time_step()), relax_end - s.clock().ticks());
        s.step(dt);
        ++steps_done;
        particle_steps += s.particles().size();
        if (s.clock().step() % 20 == 0) {
          ke_ratio = s.kinetic_energy() / ke_scale;
          if (ke_ratio < rx.kinetic_energy_tolerance && s.clock().time() > 0.05 * rx.max_time) break;
        }
      }
      ke_ratio = s.kinetic_energy() / ke_scale;
      summary["relaxation"] = {{"time", s.clock().time()},
                               {"steps", s.clock().step()},
                               {"kinetic_energy_ratio", ke_ratio},
                               {"converged", ke_ratio < rx.kinetic_energy_tolerance}};
      spdlog::info("relaxation ended at t = {:.4g} s after {} steps, E_k/(M g H) = {:.3g}", s.clock().time(),
                   s.clock().step(), ke_ratio);
      s.reset_after_relaxation();
      write_restart<D>(s, dir + "/relaxed.h5", "relaxed");
      write_restart<D>(s, dir + "/restart.h5", "relaxed");
    }

    // ---- transient ----
    std::vector<common::HistoryWriter::Column> cols{{"t", "s"}, {"kinetic_energy", D == 2 ? "J/m" : "J"},
                                                    {"max_velocity", "m/s"}, {"dt", "s"}};
    if (c.surge_front.enabled) cols.push_back({"front_x", "m"});
    if (c.hydrostatic.enabled) cols.push_back({"surface_level", "m"});
    ProbeSet<D> probes(c, s);
    for (const auto& col : probes.columns()) cols.push_back(col);
    probes.open_probe_file(dir);
    common::HistoryWriter history(dir + "/history.csv", cols);
    std::vector<double> hist_t, hist_front, hist_surface;

    const std::int64_t out_ticks = SimClock::to_ticks_nearest(c.output_interval);
    const std::int64_t fields_ticks = SimClock::to_ticks_nearest(c.fields_interval);
    const std::int64_t restart_ticks = SimClock::to_ticks_nearest(c.restart_interval);
    auto next_multiple = [](std::int64_t t, std::int64_t every) { return (t / every + 1) * every; };

    // Hydrostatic bookkeeping: time-averaged pressure of each fluid particle (by id).
    const std::size_t nf = s.fluid_count();
    std::vector<double> p_sum(nf, 0.0), depth_ref(nf, 0.0);
    std::vector<char> excluded(nf, 0);
    int p_samples = 0;
    const double surface0 = surface_level(s.particles(), c.dp);
    if (c.hydrostatic.enabled) {
      // Exclude a band of 2h below the free surface and the first particle layer next to the walls
      // (FORMULAS.md 1, long-time stability criteria).
      const auto& p = s.particles();
      Vec<D> lo = Vec<D>::Constant(1e300), hi = Vec<D>::Constant(-1e300);
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.is_fluid(i)) {
          lo = lo.cwiseMin(p.x0[i]);
          hi = hi.cwiseMax(p.x0[i]);
        }
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (!p.is_fluid(i)) continue;
        const auto id = static_cast<std::size_t>(p.id[i]);
        bool ex = p.x0[i][D - 1] > surface0 - 2 * c.h() || p.x0[i][D - 1] < lo[D - 1] + 0.75 * c.dp;
        for (int d = 0; d < D - 1; ++d)
          ex = ex || p.x0[i][d] < lo[d] + 0.75 * c.dp || p.x0[i][d] > hi[d] - 0.75 * c.dp;
        excluded[id] = ex;
      }
    }

    common::ProgressLine progress(c.t_end);
    auto record = [&]() {
      const auto& p = s.particles();
      double vmax = 0;
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.is_fluid(i)) vmax = std::max(vmax, p.v[i].norm());
      std::vector<double> row{s.clock().time(), s.kinetic_energy(), vmax, s.stable_time_step()};
      hist_t.push_back(s.clock().time());
      if (c.surge_front.enabled) {
        hist_front.push_back(front_position(p, c.dp, c.surge_front.back_wall));
        row.push_back(hist_front.back());
      }
      if (c.hydrostatic.enabled) {
        hist_surface.push_back(surface_level(p, c.dp));
        row.push_back(hist_surface.back());
        if (s.clock().time() >= c.hydrostatic.average_from - 1e-12) {
          for (std::size_t i = 0; i < p.size(); ++i)
            if (p.is_fluid(i)) p_sum[static_cast<std::size_t>(p.id[i])] += p.p[i];
          ++p_samples;
        }
      }
      for (double v : probes.values(s)) row.push_back(v);
      history.row(row);
    };

    probes.sample(s, /*all=*/true);
    record();
    fields.write(particle_frame(s));
    // A last good state exists on disk from the first step on.
    if (!std::filesystem::exists(dir + "/restart.h5") || opt.restart) write_restart<D>(s, dir + "/restart.h5", "transient");
    std::int64_t next_out = next_multiple(s.clock().ticks(), out_ticks);
    std::int64_t next_fields = next_multiple(s.clock().ticks(), fields_ticks);
    std::int64_t next_restart = next_multiple(s.clock().ticks(), restart_ticks);
    const long long transient_first_step = s.clock().step();
    while (s.clock().ticks() < end_ticks) {
      if (opt.max_steps >= 0 && s.clock().step() - transient_first_step >= opt.max_steps) break;
      const std::int64_t t = s.clock().ticks();
      std::int64_t dt = SimClock::to_ticks_floor(s.stable_time_step());
      dt = std::min({dt, next_out - t, end_ticks - t});  // land exactly on output times
      // ... and on probe sample times (a case without probes: INT64_MAX, its steps stay as they were)
      dt = std::min(dt, probes.next_due_ticks() - t);
      s.step(dt);
      probes.sample(s);
      ++steps_done;
      particle_steps += s.particles().size();
      const std::int64_t now = s.clock().ticks();
      if (now >= next_out || now >= end_ticks) {
        record();
        next_out = next_multiple(now, out_ticks);
      }
      if (now >= next_fields || now >= end_ticks) {
        fields.write(particle_frame(s));
        next_fields = next_multiple(now, fields_ticks);
      }
      if (now >= next_restart || now >= end_ticks) {
        write_restart<D>(s, dir + "/restart.h5", "transient");
        next_restart = next_multiple(now, restart_ticks);
      }
      progress.update(s.clock().time(), s.clock().step());
    }
    progress.finish(s.clock().time(), s.clock().step());
    write_restart<D>(s, dir + "/restart.h5", "transient");

    // ---- metrics ----
    std::vector<common::Metric> metrics;
    json plots = json::array();
    if (c.surge_front.enabled) {
      const auto& f = c.surge_front;
      auto m = surge_front_metrics(f, g, hist_t, hist_front);
      metrics.insert(metrics.end(), m.begin(), m.end());
      const auto ref = common::CsvTable::read(f.reference);
      std::vector<double> T, Z;
      for (std::size_t k = 0; k < hist_t.size(); ++k) {
        T.push_back(hist_t[k] * std::sqrt(2 * g / f.column_width));
        Z.push_back(hist_front[k] / f.column_width);
      }
      summary["reference_data"] = f.reference;
      plots.push_back({{"file", "surge_front.png"},
                       {"title", c.name + ": surge front vs Martin & Moyce (1952)"},
                       {"xlabel", "T = t sqrt(2g/a)"},
                       {"ylabel", "Z = x/a"},
                       {"series",
                        {common::plot_series("wavestrike-sph", T, Z, "line"),
                         common::plot_series("Martin & Moyce 1952 (n^2 = 2)", ref.column("T"), ref.column("Z"), "points")}}});
    }
    if (c.hydrostatic.enabled) {
      const auto& p = s.particles();
      std::vector<double> depth, pres, all_depth, all_p;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (!p.is_fluid(i)) continue;
        const auto id = static_cast<std::size_t>(p.id[i]);
        const double pm = p_samples ? p_sum[id] / p_samples : p.p[i];
        const double d = surface0 - p.x[i][D - 1];
        all_depth.push_back(d);
        all_p.push_back(pm);
        if (excluded[id]) continue;
        depth.push_back(d);
        pres.push_back(pm);
      }
      const double height = surface0 - [&] {
        double zmin = 1e300;
        for (std::size_t i = 0; i < p.size(); ++i)
          if (p.is_fluid(i)) zmin = std::min(zmin, p.x0[i][D - 1] - 0.5 * c.dp);
        return zmin;
      }();
      const auto [l2, linf] = hydrostatic_pressure_errors(s.eos(), g, height, depth, pres);
      double drift = 0;
      for (double y : hist_surface) drift = std::max(drift, std::abs(y - surface0) / c.dp);
      const auto& h = c.hydrostatic;
      const std::string src = "Tait-EOS compressible hydrostatic profile (FORMULAS.md 1), normalised by rho0 g H";
      metrics.push_back({"pressure_l2_error", l2, 0.0, h.l2_tolerance, l2 <= h.l2_tolerance, "-", src});
      metrics.push_back({"pressure_max_error", linf, 0.0, h.max_tolerance, linf <= h.max_tolerance, "-", src});
      metrics.push_back({"surface_drift_dp", drift, 0.0, h.drift_tolerance_dp, drift <= h.drift_tolerance_dp, "dp",
                         "largest |free-surface level - initial level| over the run, in particle spacings"});
      // The pressure probes, time-averaged over the same window, against the same profile at their depth
      // below the initial free surface.
      std::vector<double> probe_depth, probe_p;
      for (std::size_t k = 0; k < c.probes.size(); ++k) {
        if (c.probes[k].type != ProbeSpec::Type::pressure) continue;
        ProbeMetricSpec mean;
        mean.kind = "mean";
        mean.window_start = h.average_from;
        probe_depth.push_back(surface0 - c.probes[k].position[D - 1]);
        probe_p.push_back(series_statistic(mean, probes.series(k).t, probes.series(k).value));
      }
      if (!probe_depth.empty()) {
        const double e = hydrostatic_pressure_errors(s.eos(), g, height, probe_depth, probe_p).first;
        metrics.push_back({"probe_pressure_l2_error", e, 0.0, h.probe_l2_tolerance,
                           std::isfinite(e) && e <= h.probe_l2_tolerance, "-",
                           "L2 over the pressure probes (time-averaged for t >= average_from) of the error against the " + src});
      }
      summary["hydrostatic"] = {{"height", height}, {"samples", depth.size()}, {"averaged_outputs", p_samples}};
      std::vector<double> ref_d, ref_p;
      for (int k = 0; k <= 50; ++k) {
        ref_d.push_back(height * k / 50.0);
        ref_p.push_back(s.eos().hydrostatic_pressure(ref_d.back(), g));
      }
      plots.push_back({{"file", "pressure_depth.png"},
                       {"title", c.name + ": pressure against depth"},
                       {"xlabel", "depth below the initial free surface [m]"},
                       {"ylabel", "pressure [Pa]"},
                       {"series",
                        {common::plot_series("wavestrike-sph (time-averaged particles)", all_depth, all_p, "points"),
                         common::plot_series("Tait hydrostatic (exact)", ref_d, ref_p, "line")}}});
      plots.push_back({{"file", "surface_level.png"},
                       {"title", c.name + ": free-surface level"},
                       {"xlabel", "t [s]"},
                       {"ylabel", "surface level [m]"},
                       {"series", {common::plot_series("wavestrike-sph", hist_t, hist_surface, "line")}}});
    }
    {
      auto m = probes.metrics(c.name, plots);
      metrics.insert(metrics.end(), m.begin(), m.end());
    }
    bool all_pass = true;
    for (const auto& m : metrics) all_pass = all_pass && m.pass;
    summary["metrics"] = common::metrics_to_json(metrics);
    summary["metrics_pass"] = all_pass;
    summary["mean_neighbours"] = s.mean_neighbours();
    summary["bytes_per_particle"] = static_cast<double>(s.bytes()) / s.particles().size();
    summary["plots"] = plots;
    write_summary("ok");
    for (const auto& m : metrics)
      spdlog::info("metric {} = {:.4g} (reference {}, tolerance {}): {}", m.name, m.value,
                   m.reference ? fmt::format("{:.4g}", *m.reference) : "-",
                   m.tolerance ? fmt::format("{:.4g}", *m.tolerance) : "-", m.pass ? "pass" : "FAIL");
    spdlog::info("wall {:.2f} s, {} steps, {:.3g} particle-steps/s on {} threads", summary["wall_s"].get<double>(),
                 steps_done, summary["particle_steps_per_s"].get<double>(), threads);
    if (opt.plots && !plots.empty()) common::render_plots(dir);
    return 0;
  } catch (const SphFailure& f) {
    spdlog::error("run stopped at t = {:.6g} s (step {}): {}{}", f.t, f.step, f.what(),
                  f.particle >= 0 ? fmt::format(" (particle {} at {})", f.particle, f.where) : "");
    spdlog::error("the last good state is {}/restart.h5; the failed state is {}/failed_state.h5", dir, dir);
    summary["failure"] = {{"reason", f.what()}, {"particle", f.particle}, {"position", f.where},
                          {"t", f.t},           {"step", f.step}};
    try {
      write_restart<D>(s, dir + "/failed_state.h5", "failed");
    } catch (const std::exception& e) {
      spdlog::error("could not write the failed state: {}", e.what());
    }
    write_summary("failed");
    return common::kExitRunFailed;
  }
}

}  // namespace

int run_case(const SphCase& c, const RunOptions& options) {
  if (options.restart) {
    try {
      const int d = restart_dimension(*options.restart);
      if (d != c.dim) {
        spdlog::error("{}: restart file is {}D but the case is {}D", *options.restart, d, c.dim);
        return common::kExitBadInput;
      }
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      return common::kExitBadInput;
    }
  }
  return c.dim == 2 ? run_dim<2>(c, options) : run_dim<3>(c, options);
}

}  // namespace wavestrike::sph
