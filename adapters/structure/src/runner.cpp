// The generic structure back-end runner (backend.hpp): command line, coupling loop, restart names.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/logging.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/coupling/participant.hpp"
#include "wavestrike/structure/backend.hpp"

namespace wavestrike::structure {

namespace {
double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

/// The window loop of one back end (the Participant has joined the job).
int run_job(coupling::Participant& part, Backend& b, const RunContext& ctx) {
  if (!ctx.restart.empty()) {
    // A transient from the relaxed state of an earlier job (wavestrike run --restart): the state at the
    // end of its relaxation, then what the uninterrupted job does when the relaxation ends. Or the
    // transient of an earlier job resumed from its periodic restart.h5 (wavestrike run --resume).
    try {
      if (b.read_restart(ctx.restart) == Phase::relaxation) b.set_relaxation(false);
    } catch (const std::exception& e) {
      part.abort(std::string("restart failed: ") + e.what());
    }
  }
  InterfaceNodes nodes;
  try {
    nodes = b.interface_nodes();
  } catch (const std::exception& e) {
    part.abort(e.what());
  }
  if (nodes.ids.empty()) part.abort(ctx.case_file + ": the structure has no interface nodes");
  const int dim = nodes.dim;
  part.set_interface_nodes(std::move(nodes.ids), std::move(nodes.positions), std::move(nodes.areas), dim);
  if (!nodes.facets.empty()) part.set_interface_facets(std::move(nodes.facets));
  part.initialize();

  const bool root = part.rank() == 0;
  // Every call into the back end: an exception it throws stops the job with its reason.
  auto guarded = [&](auto&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      part.abort(e.what());
    }
  };
  std::vector<double> pos, vel;
  std::vector<std::uint8_t> facet_active;
  std::int64_t windows = 0, sub_steps = 0;
  Phase phase = part.setup().relaxation_ticks > 0 ? Phase::relaxation : Phase::transient;
  double dt_fe_sent = 0;
  guarded([&] {
    b.start();
    if (phase == Phase::relaxation) b.set_relaxation(true);
    b.interface_state(pos, vel);
    b.facet_mask(facet_active);
    dt_fe_sent = b.stable_time_step();
  });
  for (;;) {
    // Outside the guard: a test's injected exception must escape as a real one would (Participant's
    // terminate handler then stops the job).
    if (b.before_exchange(part) && !pos.empty()) pos[0] = std::nan("");
    auto w = part.exchange_structure(pos, vel, dt_fe_sent, facet_active);
    if (!w) break;
    // Never step past the stable step this window was planned with (Window::sub_step_violation).
    if (const std::string bad = w->sub_step_violation(dt_fe_sent); !bad.empty()) part.abort(bad);
    std::int64_t clock = 0;
    guarded([&] {
      if (w->phase != phase) {
        phase = w->phase;
        b.set_relaxation(false);
      }
      b.advance(*w, part.forces());
      clock = b.time_ticks();
    });
    if (clock != w->t_ticks + w->dt_ticks)
      part.abort(fmt::format("window {}: the back end's clock reads t = {:.12g} s after the window's sub-steps, not "
                             "its end t + dt = {:.12g} s ({} ticks off)",
                             w->index, common::SimClock::seconds(clock), w->t_end(), clock - (w->t_ticks + w->dt_ticks)));
    ++windows;
    sub_steps += w->n_sub;
    const bool transient = phase == Phase::transient;
    guarded([&] {
      dt_fe_sent = b.stable_time_step();
      b.interface_state(pos, vel);
      b.facet_mask(facet_active);
      if (w->write_output || w->ends_phase || w->ends_run) b.output(*w);
      // At the relaxation's end (relaxed.h5 too), periodically in the transient, and at the end:
      // restart.h5 is then a state the job can be resumed from (wavestrike run --resume).
      if (root && (w->write_restart || w->ends_run)) {
        const RestartStamp stamp{w->t_ticks + w->dt_ticks, phase, w->index};
        const std::string restart = ctx.out_dir + "/restart.h5", relaxed = ctx.out_dir + "/relaxed.h5";
        b.write_restart(restart);
        stamp.write(restart);
        if (w->write_restart && !transient) {
          b.write_restart(relaxed);
          stamp.write(relaxed);
        }
      }
    });
  }
  if (root)
    guarded([&] {
      nlohmann::json j = b.summary();
      j["coupled"] = true;
      j["windows"] = windows;
      j["sub_steps"] = sub_steps;
      j["mean_n_sub"] = windows ? static_cast<double>(sub_steps) / static_cast<double>(windows) : 0.0;
      if (const double wi = b.energies().interface_work; std::isfinite(wi)) j["interface_work"] = wi;
      common::write_text_atomic(ctx.out_dir + "/summary.json", j.dump(2) + "\n");
    });
  // CPU and wall time spent in finalize(), which waits for every program of the job to end.
  const double wall0 = common::wall_seconds(), cpu0 = cpu_seconds();
  part.finalize();
  if (root) {
    try {
      b.after_finalize(common::wall_seconds() - wall0, cpu_seconds() - cpu0);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "[%s] warning: %s\n", ctx.case_file.c_str(), e.what());
    }
  }
  return 0;
}
}  // namespace

void RestartStamp::write(const std::string& restart_file) const {
  const nlohmann::json j{{"ticks", ticks}, {"phase", coupling::phase_name(phase)}, {"window", window}};
  common::write_text_atomic(path_of(restart_file), j.dump() + "\n");
}

RestartStamp RestartStamp::read(const std::string& restart_file) {
  const std::string f = path_of(restart_file);
  std::ifstream in(f);
  if (!in) throw std::runtime_error(f + ": cannot open (the time stamp the back-end runner writes beside " +
                                    restart_file + ")");
  try {
    const auto j = nlohmann::json::parse(in);
    RestartStamp s;
    s.ticks = j.at("ticks").get<std::int64_t>();
    const std::string phase = j.at("phase").get<std::string>();
    if (phase != "relaxation" && phase != "transient") throw std::runtime_error("phase '" + phase + "'");
    s.phase = phase == "relaxation" ? Phase::relaxation : Phase::transient;
    s.window = j.at("window").get<std::int64_t>();
    return s;
  } catch (const std::exception& e) {
    throw std::runtime_error(f + ": " + e.what());
  }
}

int run_backend(int argc, char** argv, const BackendProgram& program) {
  CLI::App app{program.name + " (a structure back end of a coupled wavestrike job)"};
  RunContext ctx;
  bool check = false;
  app.add_option("case", ctx.case_file, "the case file (YAML)")->required();
  app.add_flag("--check", check, "validate the case's structure section and exit (0 ok, 2 bad input)");
  app.add_option("--out", ctx.out_dir, "the back end's output folder");
  app.add_option("--restart", ctx.restart, "start from this restart file (relaxed.h5 or restart.h5 of an earlier job)");
  app.add_option("--threads", ctx.threads, "threads of the structure solver");
  app.allow_extras();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : common::kExitBadInput;
  }
  if (check) {
    // The launcher's preflight: validate the structure section of a coupled case, without MPI.
    try {
      std::printf("%s\ncheck: ok\n", program.check(ctx.case_file).c_str());
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "[%s] error: %s\n", program.name.c_str(), e.what());
      return common::kExitBadInput;
    }
  }
  if (ctx.out_dir.empty()) {
    std::fprintf(stderr, "[%s] error: --out DIR is required\n", program.name.c_str());
    return common::kExitBadInput;
  }
  // Join the job first (collective: the other programs wait in their own handshakes), then set up: a
  // failed set-up then stops the whole job with its reason instead of leaving the others waiting.
  coupling::Participant part(coupling::Role::fe, ctx.case_file, argc, argv);
  ctx.rank = part.rank();
  ctx.size = part.size();
  std::unique_ptr<Backend> b;
  try {
    b = program.make(ctx);
  } catch (const std::exception& e) {
    part.abort(e.what());
  }
  if (!b) part.abort(program.name + ": the back end was not made");
  return run_job(part, *b, ctx);
}

}  // namespace wavestrike::structure
