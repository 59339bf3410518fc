#include "wavestrike/fe/io/program.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/logging.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/fe/simulation.hpp"

namespace wavestrike::fe {

namespace {

struct Options {
  std::string case_file, out_dir, restart;
  int threads = 0;
  std::int64_t stop_after_steps = -1;  ///< stop the transient after this many steps, as if killed (tests)
  bool check = false;
  bool plots = true;  ///< render the summary's plots as PNG at the end (/usr/bin/python3 + matplotlib)
};

template <int D>
int run_case(const CaseSpec& spec, const Options& opt) {
  // may throw CaseError (mesh-level references): nothing written yet
  Simulation<D> sim(spec, opt.out_dir, /*coupled=*/false, /*relaxed_default=*/std::nan(""));
  Solver<D>& solver = sim.solver();
  if (opt.check) {
    std::cout << spec.file << ": ok (" << solver.model().nodes() << " nodes, " << solver.model().elements()
              << " elements, " << solver.model().bodies.size() << " rigid bodies, stable step "
              << solver.stable_time_step() << " s)\n";
    return 0;
  }
  const std::int64_t end_ticks = common::SimClock::to_ticks_nearest(spec.end_time);
  if (!opt.restart.empty()) {
    // Read before the output folder exists: a restart that cannot continue this case writes nothing.
    if (!std::filesystem::exists(opt.restart)) {
      spdlog::error("--restart {}: no such file", opt.restart);
      return common::kExitBadInput;
    }
    try {
      solver.read_restart(opt.restart);
    } catch (const common::CaseError&) {
      throw;  // another case's state: exit 2 from run_program
    } catch (const std::exception& e) {
      spdlog::error("--restart {}: {}", opt.restart, e.what());
      return common::kExitBadInput;
    }
    // time.end is the run's end time, as in the SPH: a state from a periodic restart.h5 goes on to it, a
    // relaxed one (t = 0) runs the whole transient.
    if (solver.time_ticks() >= end_ticks && spec.end_time > 0) {
      spdlog::error("{}: the restart time {} s of {} is not before time.end = {} s", spec.file, solver.time(),
                    opt.restart, spec.end_time);
      return common::kExitBadInput;
    }
  }
  common::make_output_dir(opt.out_dir);
  const std::string dir = opt.out_dir;
  nlohmann::json relaxation, failure;
  std::string status = "ok", reason;
  int exit_code = 0;
  double last_restart_s = std::nan("");  ///< time of the state in DIR/restart.h5
  try {
    if (!opt.restart.empty()) {
      spdlog::info("restarted from {} at t = {} s", opt.restart, solver.time());
    } else if (spec.relaxation.enabled) {
      common::HistoryWriter relax_hist(dir + "/relaxation.csv",
                                       {{"pseudo_time", "s"}, {"step", "-"}, {"kinetic", "J"}, {"internal", "J"},
                                        {"external_work", "J"}, {"damping_work", "J"}, {"energy_balance_error", "-"}});
      common::ProgressLine progress(spec.relaxation.max_time);
      const std::int64_t every = 100;
      double relax_balance_error = 0;
      const auto r = solver.relax(spec.relaxation, [&](double t, std::int64_t k, Real ke) {
        const auto& e = solver.energies();
        if (k % every == 0) relax_hist.row({t, double(k), ke, e.internal, e.external_work, e.damping_work, e.balance_error()});
        if (k > 10) relax_balance_error = std::max(relax_balance_error, e.balance_error());
        progress.update(t, k, "relaxation");
      });
      sim.note_balance_error(relax_balance_error);
      relaxation = {{"converged", r.converged}, {"energy_balance_error", relax_balance_error}, {"pseudo_time_s", r.pseudo_time}, {"steps", r.steps},
                    {"peak_kinetic_J", r.peak_kinetic}, {"final_kinetic_J", r.final_kinetic}};
      sim.write_restart("relaxed.h5");  // stays when the periodic restart.h5 moves on
      sim.write_restart("restart.h5");
      sim.sample_relaxed();
      if (!r.converged) {
        status = "failed";
        reason = "dynamic relaxation did not converge in " + std::to_string(spec.relaxation.max_time) +
                 " s (KE " + std::to_string(r.final_kinetic) + " J, peak " + std::to_string(r.peak_kinetic) + " J)";
        exit_code = common::kExitRunFailed;
      }
      spdlog::info("relaxation: {} after {} steps, pseudo-time {} s", r.converged ? "converged" : "NOT converged",
                   r.steps, r.pseudo_time);
    }
    // ---- transient ----
    sim.open_history();
    auto output = [&](double dt) {
      sim.record(dt, /*transient=*/true);
      sim.write_fields();
    };
    if (exit_code == 0) {
      const std::int64_t out_ticks = common::SimClock::to_ticks_nearest(spec.output_interval);
      const std::int64_t restart_ticks = std::max<std::int64_t>(
          1, common::SimClock::to_ticks_nearest(spec.restart_interval.value_or(spec.end_time / 4)));
      auto next_multiple = [](std::int64_t t, std::int64_t every) { return (t / every + 1) * every; };
      // A periodic restart lands on an output time, so a resumed run's outputs and steps are the ones the
      // uninterrupted run takes from there (the steps depend only on the state and the next output time).
      std::int64_t next_out = next_multiple(solver.time_ticks(), out_ticks);
      std::int64_t next_restart = next_multiple(solver.time_ticks(), restart_ticks);
      common::ProgressLine progress(common::SimClock::seconds(end_ticks));
      // The history's dt column: a run resumed mid-transient goes on with its restart's last step; a run
      // starting the transient (t = 0, relaxed or not) shows the stable step it starts with.
      double dt_last = solver.time_ticks() > 0 && solver.last_step() > 0 ? solver.last_step() : solver.stable_time_step();
      output(dt_last);
      // A last good state on disk from the first step on.
      sim.write_restart("restart.h5");
      last_restart_s = solver.time();
      const std::int64_t first_step = solver.steps();
      while (solver.time_ticks() < end_ticks) {
        if (opt.stop_after_steps >= 0 && solver.steps() - first_step >= opt.stop_after_steps) {
          // As if the run were killed here: nothing more is written but the summary; restart.h5 holds the
          // last periodic state.
          status = "stopped";
          reason = fmt::format("--stop-after-steps {} at t = {} s", opt.stop_after_steps, solver.time());
          spdlog::warn("{}; the last good state is {}/restart.h5 at t = {} s", reason, dir, last_restart_s);
          break;
        }
        // Equal steps up to the next output time instead of one clipped step: the central difference with a
        // long-short-long step sequence near the critical step is unstable (seen on the cantilever at a
        // safety factor of 0.8), so the interval is cut into n = ceil(remaining / dt_stable) equal steps.
        const std::int64_t stable = solver.stable_step_ticks();
        const std::int64_t remaining = std::min(next_out, end_ticks) - solver.time_ticks();
        const std::int64_t n_left = (remaining + stable - 1) / stable;
        std::int64_t dt = (remaining + n_left - 1) / n_left;
        if (dt > stable) dt = remaining / (n_left + 1) + 1;
        dt = std::min(dt, remaining);
        solver.step_ticks(dt);
        dt_last = common::SimClock::seconds(dt);
        if (solver.time_ticks() >= next_out || solver.time_ticks() >= end_ticks) {
          output(dt_last);
          while (next_out <= solver.time_ticks()) next_out += out_ticks;
          if (solver.time_ticks() >= next_restart || solver.time_ticks() >= end_ticks) {
            sim.write_restart("restart.h5");
            last_restart_s = solver.time();
            next_restart = next_multiple(solver.time_ticks(), restart_ticks);
          }
        }
        progress.update(solver.time(), solver.steps());
      }
      progress.finish(solver.time(), solver.steps());
      if (status != "stopped") sim.write_restart("final_state.h5");
    }
  } catch (const SolverFailure& f) {
    status = "failed";
    reason = f.what();
    failure = {{"kind", f.kind}, {"id", f.id}, {"time_s", f.time}, {"reason", f.reason}};
    exit_code = common::kExitRunFailed;
    spdlog::error("run stopped: {} (the last good output frame is on disk{})", f.what(),
                  std::isnan(last_restart_s) ? std::string()
                                             : fmt::format("; the last good state is {}/restart.h5 at t = {} s",
                                                           dir, last_restart_s));
  } catch (const common::CaseError&) {
    throw;  // bad input found late (restart of another case): exit 2 from run_program
  } catch (const std::exception& f) {
    status = "failed";
    reason = f.what();
    exit_code = common::kExitRunFailed;
    spdlog::error("run stopped: {}", f.what());
  }
  nlohmann::json summary = sim.summary(status, reason);
  if (!relaxation.is_null()) summary["relaxation"] = relaxation;
  if (!failure.is_null()) summary["failure"] = failure;
  if (!opt.restart.empty()) summary["restart_from"] = opt.restart;
  if (!std::isnan(last_restart_s)) summary["restart_time_s"] = last_restart_s;
  sim.write_summary(summary);
  spdlog::info("{}: {} in {:.2f} s, {} steps; metrics {}", spec.name, status, summary["wall_s"].get<double>(),
               solver.steps(), summary["metrics_pass"].get<bool>() ? "pass" : "FAIL");
  // The same pictures as a coupled run's (each metric's probe against its reference, the case's plots:).
  if (opt.plots && summary.contains("plots") && !summary["plots"].empty()) common::render_plots(opt.out_dir);
  return exit_code;
}

}  // namespace

int run_program(int argc, char** argv) {
  CLI::App app{"wavestrike-fe: explicit finite elements (rigid bodies, cables, beams) for water-impact structures"};
  Options opt;
  app.add_option("case", opt.case_file, "case file (YAML)")->required();
  app.add_option("--out", opt.out_dir, "output folder (summary.json, history.csv, *.h5/*.xdmf, restart.h5)");
  app.add_option("--threads", opt.threads, "OpenMP threads (default: OMP_NUM_THREADS)")->check(CLI::PositiveNumber);
  app.add_option("--restart", opt.restart, "start from this restart file (skips relaxation): a relaxed state runs the transient, a periodic restart.h5 goes on to time.end");
  app.add_flag("--check", opt.check, "validate the case and exit");
  app.add_option("--stop-after-steps", opt.stop_after_steps,
                 "stop the transient after N steps as if the run were killed (tests of the periodic restart)")
      ->check(CLI::NonNegativeNumber);
  bool no_plots = false;
  app.add_flag("--no-plots", no_plots, "do not render the PNG plots");
  try {
    app.parse(argc, argv);
    opt.plots = !no_plots;
    if (!opt.check && opt.out_dir.empty()) throw CLI::RequiredError("--out");
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : common::kExitBadInput;
  }
  common::setup_logging("wavestrike-fe");
#ifdef _OPENMP
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
#endif
  try {
    const CaseSpec spec = load_case(opt.case_file);
    return spec.dimension == 2 ? run_case<2>(spec, opt) : run_case<3>(spec, opt);
  } catch (const common::CaseError& e) {
    std::cerr << e.what() << "\n";
    return common::kExitBadInput;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return common::kExitRunFailed;
  }
}

}  // namespace wavestrike::fe
