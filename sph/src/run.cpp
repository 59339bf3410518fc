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
#include "wavestrike/sph/relaxation.hpp"
#include "wavestrike/sph/restart_io.hpp"
#include "wavestrike/sph/simulation.hpp"
#include "wavestrike/sph/solver.hpp"

namespace wavestrike::sph {

namespace {

using common::SimClock;
using nlohmann::json;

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
  const Solver<D>& s0 = *solver;  // moved into the Simulation below
  const std::int64_t end_ticks = SimClock::to_ticks_nearest(c.t_end);
  if (s0.clock().ticks() >= end_ticks) {
    spdlog::error("{}: the restart time {} s is not before time.end = {} s", c.file, s0.clock().time(), c.t_end);
    return common::kExitBadInput;
  }
  const double dt0 = s0.stable_time_step();
  const double mach_height = fluid_height(s0.particles(), c);
  spdlog::info("case '{}' ({}D): {} fluid + {} wall particles, dp = {} m, h = {} m, c0 = {} m/s, dt0 = {:.3g} s",
               c.name, D, s0.fluid_count(), s0.wall_count(), c.dp, c.h(), c.c0, dt0);
  for (const auto& w : c.warnings) spdlog::warn("{}: {}", c.file, w);
  for (const auto& m : c.motions)
    if (m.type == WallMotion::Type::piston_wave) spdlog::info("wave maker '{}': {}", m.name, m.wave.description);
  if (opt.check_only) {
    const double steps = (c.t_end - s0.clock().time()) / dt0;
    std::printf("case: %s (%s)\n", c.name.c_str(), c.file.c_str());
    std::printf("dimension: %d\nfluid particles: %zu\nwall particles: %zu\n", D, s0.fluid_count(), s0.wall_count());
    std::printf("particle spacing dp: %g m\nsmoothing length h: %g m (%g dp)\nkernel: %s\n", c.dp, c.h(),
                c.h_over_dp, c.kernel == KernelType::cubic_spline ? "cubic_spline" : "wendland_c2");
    std::printf("sound speed c0: %g m/s (Mach of free fall sqrt(2 g H)/c0 = %.3f)\n", c.c0,
                g > 0 ? std::sqrt(2 * g * mach_height) / c.c0 : 0.0);
    std::printf("initial stable time step: %.4g s\nend time: %g s (about %.0f steps, %.3g particle-steps)\n", dt0,
                c.t_end, steps, steps * s0.particles().size());
    std::printf("relaxation: %s\n", c.relaxation.enabled && !opt.restart ? "yes" : "no");
    if (c.contact.enabled)
      std::printf("contact layer: K = %.4g Pa, exponent %g; holds up to %.4g Pa (force peak at %.3g dp)%s\n",
                  c.contact.stiffness, c.contact.exponent, c.contact_capacity.max_pressure,
                  c.contact_capacity.peak_distance / c.dp,
                  c.contact.stiffness_from_gap() ? fmt::format(", gap {:g} dp at {:g} Pa", c.contact.gap,
                                                               c.contact.design_pressure).c_str() : "");
    for (const auto& m : c.motions)
      if (m.type == WallMotion::Type::piston_wave) std::printf("wave maker %s: %s\n", m.name.c_str(), m.wave.description.c_str());
    for (const auto& z : c.damping_zones)
      std::printf("damping zone: from (%g, %g, %g) to (%g, %g, %g), strength %g 1/s\n", z.from[0], z.from[1], z.from[2],
                  z.to[0], z.to[1], z.to[2], z.strength);
    std::printf("check: ok\n");
    return 0;
  }

  common::make_output_dir(opt.out_dir);
  const std::string dir = opt.out_dir;
  std::filesystem::remove(dir + "/failed_state.h5");  // a stale one from an earlier run would mislead
  Simulation<D> sim(c, std::move(*solver), dir, opt.restart);
  solver.reset();
  Solver<D>& s = sim.solver();
  json extra = json::object();  // what only this loop reports: its relaxation, a failure

  try {
    // ---- dynamic relaxation: damped run to rest, then the clock restarts at zero ----
    if (c.relaxation.enabled && !opt.restart) {
      const auto& rx = c.relaxation;
      s.set_damping(rx.damping);
      const double ke_scale = relaxation_energy_scale(s.particles(), c);
      const std::int64_t relax_end = SimClock::to_ticks_nearest(rx.max_time);
      double ke_ratio = 0;
      spdlog::info("dynamic relaxation: damping {} 1/s, until E_k/(M g H) < {} or {} s", rx.damping,
                   rx.kinetic_energy_tolerance, rx.max_time);
      while (s.clock().ticks() < relax_end) {
        const std::int64_t dt = std::min(SimClock::to_ticks_floor(s.stable_time_step()), relax_end - s.clock().ticks());
        sim.step(dt);
        if (s.clock().step() % 20 == 0) {
          ke_ratio = s.kinetic_energy() / ke_scale;
          if (relaxation_converged(rx, ke_ratio, s.clock().time())) break;
        }
      }
      ke_ratio = s.kinetic_energy() / ke_scale;
      extra["relaxation"] = relaxation_report(rx, s.clock().time(), s.clock().step(), ke_ratio);
      s.reset_after_relaxation();
      sim.write_restart("relaxed");
    }

    // ---- transient ----
    sim.begin_transient();
    sim.open_history();
    const ProbeSet<D>& probes = *sim.probes();

    const std::int64_t out_ticks = SimClock::to_ticks_nearest(c.output_interval);
    const std::int64_t fields_ticks = SimClock::to_ticks_nearest(c.fields_interval);
    const std::int64_t restart_ticks = SimClock::to_ticks_nearest(c.restart_interval);
    auto next_multiple = [](std::int64_t t, std::int64_t every) { return (t / every + 1) * every; };

    common::ProgressLine progress(c.t_end);
    sim.record_history();
    sim.write_fields();
    // A last good state exists on disk from the first step on.
    if (!std::filesystem::exists(dir + "/restart.h5") || opt.restart) sim.write_restart("transient");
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
      sim.step(dt);
      const std::int64_t now = s.clock().ticks();
      if (now >= next_out || now >= end_ticks) {
        sim.record_history();
        next_out = next_multiple(now, out_ticks);
      }
      if (now >= next_fields || now >= end_ticks) {
        sim.write_fields();
        next_fields = next_multiple(now, fields_ticks);
      }
      if (now >= next_restart || now >= end_ticks) {
        sim.write_restart("transient");
        next_restart = next_multiple(now, restart_ticks);
      }
      progress.update(s.clock().time(), s.clock().step());
    }
    progress.finish(s.clock().time(), s.clock().step());
    sim.write_restart("transient");

    // ---- summary with the metrics ----
    json summary = sim.summary("ok");
    summary.update(extra);
    sim.write_summary(summary);
    for (const auto& m : sim.metrics())
      spdlog::info("metric {} = {:.4g} (reference {}, tolerance {}): {}", m.name, m.value,
                   m.reference ? fmt::format("{:.4g}", *m.reference) : "-",
                   m.tolerance ? fmt::format("{:.4g}", *m.tolerance) : "-", m.pass ? "pass" : "FAIL");
    spdlog::info("wall {:.2f} s, {} steps, {:.3g} particle-steps/s on {} threads", summary["wall_s"].get<double>(),
                 sim.steps(), summary["particle_steps_per_s"].get<double>(), threads);
    if (opt.plots && !summary["plots"].empty()) common::render_plots(dir);
    return 0;
  } catch (const SphFailure& f) {
    spdlog::error("run stopped at t = {:.6g} s (step {}): {}{}", f.t, f.step, f.what(),
                  f.particle >= 0 ? fmt::format(" (particle {} at {})", f.particle, f.where) : "");
    spdlog::error("the last good state is {}/restart.h5; the failed state is {}/failed_state.h5", dir, dir);
    extra["failure"] = {{"reason", f.what()}, {"particle", f.particle}, {"position", f.where},
                        {"t", f.t},           {"step", f.step}};
    try {
      sim.write_restart("failed");
    } catch (const std::exception& e) {
      spdlog::error("could not write the failed state: {}", e.what());
    }
    json summary = sim.summary("failed");
    summary.update(extra);
    sim.write_summary(summary);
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
