// wavestrike-coupler: the coupler program of a coupled MPMD job (see README.md).
//   mpirun -np 1 wavestrike-coupler CASE --out DIR/coupler : -np Ns wavestrike-sph CASE --out DIR/sph
//          : -np 1 wavestrike-fe CASE --out DIR/fe
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/logging.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/coupler/coupler.hpp"
#include "wavestrike/coupler/coupling_case.hpp"
#include "wavestrike/coupling/mpi/job.hpp"

int main(int argc, char** argv) {
  using namespace wavestrike;
  CLI::App app{"wavestrike-coupler: schedule, sub-cycling, phases and failure handling of a coupled SPH-FE job"};
  std::string case_file, out_dir;
  bool verbose = false;
  app.add_option("case", case_file, "case file (YAML)")->required();
  app.add_option("--out", out_dir, "output folder of the coupler (history.csv, summary.json, progress.json)")
      ->required();
  app.add_flag("-v,--verbose", verbose, "log every window");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : common::kExitBadInput;  // mpirun then stops the rest of the job
  }
  common::setup_logging("coupler", verbose);

  // Connect first: the participants are already waiting in their collective start-up, and a bad case
  // file must stop them too (abort_job), not leave them hanging.
  coupling::mpi::JobComms comms = coupling::mpi::connect(coupling::Role::coupler, &argc, &argv);
  try {
    const coupler::CouplingCase c = coupler::CouplingCase::load(case_file);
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
