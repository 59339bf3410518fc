// wavestrike-coupler: the coupler program of a coupled MPMD job (see README.md).
//   mpirun -np 1 wavestrike-coupler CASE --out DIR/coupler : -np Ns wavestrike-sph CASE --out DIR/sph
//          : -np 1 wavestrike-fe CASE --out DIR/fe
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/logging.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/coupler/coupler.hpp"
#include "wavestrike/coupler/coupling_case.hpp"
#include "wavestrike/coupling/mpi/job.hpp"

int main(int argc, char** argv) {
  using namespace wavestrike;
  CLI::App app{"wavestrike-coupler: schedule, sub-cycling, phases and failure handling of a coupled SPH-FE job"};
  std::string case_file, out_dir;
  bool verbose = false;
  app.add_option("case", case_file, "case file (YAML)")->required();
  app.add_option("--out", out_dir, "output folder of the coupler (history.csv, summary.json, progress.json)");
  app.add_flag("-v,--verbose", verbose, "log every window");
  bool check_only = false, from_relaxed = false;
  app.add_flag("--from-relaxed", from_relaxed,
               "the participants start from their relaxed.h5 files: skip the case's relaxation (wavestrike run --restart)");
  long long resume_ticks = -1;
  app.add_option("--resume-ticks", resume_ticks,
                 "the participants resume the transient from restart files written at this time [1e-12 s ticks]: "
                 "no relaxation (wavestrike run --resume)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--check", check_only, "validate the case's coupling section, print the schedule settings, exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : common::kExitBadInput;  // mpirun then stops the rest of the job
  }
  common::setup_logging("coupler", verbose);
  if (check_only) {  // no MPI: a case check runs anywhere
    try {
      const coupler::CouplingCase c = coupler::CouplingCase::load(case_file);
      using common::SimClock;
      std::printf("%s: %s\n", case_file.c_str(), c.coupled() ? "coupled" : "fluid only (no coupler)");
      if (c.coupled()) {
        std::printf("  structure back end: %s\n", c.backend.c_str());
        if (c.relaxation_ticks > 0)
          std::printf("  relaxation: %g s, constraints %s\n", SimClock::seconds(c.relaxation_ticks),
                      c.relaxation_constraints.c_str());
        std::printf("  transient: 0 .. %g s, windows end on every %g s\n", SimClock::seconds(c.end_ticks),
                    SimClock::seconds(c.output_interval_ticks));
        if (c.n_sub.fixed)
          std::printf("  n_sub: fixed %d\n", c.n_sub.n_sub);
        else
          std::printf("  n_sub: auto = ceil(dt / dt_fe), at most %d\n", c.n_sub.max_n_sub);
        std::printf("  window timeout: %g s\n", c.window_timeout_s);
      }
      return 0;
    } catch (const common::CaseError& e) {
      spdlog::error("{}", e.what());
      return common::kExitBadInput;
    }
  }
  if (out_dir.empty()) {
    spdlog::error("--out DIR is required (or use --check)");
    return common::kExitBadInput;
  }

  // Connect first: the participants are already waiting in their collective start-up, and a bad case
  // file must stop them too (abort_job), not leave them hanging.
  coupling::mpi::JobComms comms = coupling::mpi::connect(coupling::Role::coupler, &argc, &argv);
  try {
    coupler::CouplingCase c = coupler::CouplingCase::load(case_file);
    if (from_relaxed) {
      spdlog::info("participants restart from the end of the relaxation: the transient starts at t = 0");
      c.relaxation_ticks = 0;
    }
    if (resume_ticks >= 0) {
      if (resume_ticks >= c.end_ticks)
        throw common::CaseError(case_file, 0, "time.end",
                                fmt::format("the restart files are at t = {:g} s, not before time.end = {:g} s",
                                            common::SimClock::seconds(resume_ticks), common::SimClock::seconds(c.end_ticks)));
      spdlog::info("participants resume the transient at t = {:g} s", common::SimClock::seconds(resume_ticks));
      c.relaxation_ticks = 0;
      c.start_ticks = resume_ticks;
    }
    if (!c.coupled())
      throw common::CaseError(case_file, 0, "structure",
                              "a fluid-only case (no `structure:` section) runs without the coupler: "
                              "wavestrike run CASE, or wavestrike-sph CASE");
    common::make_output_dir(out_dir);
    coupler::run_coupler(c, comms, out_dir);
  } catch (const common::CaseError& e) {
    coupling::mpi::abort_job(comms, -1, e.what(), common::kExitBadInput);
  } catch (const std::exception& e) {
    coupling::mpi::abort_job(comms, -1, e.what());
  }
  coupling::mpi::disconnect(comms);
  return 0;
}
