// wavestrike-sph: the weakly compressible SPH program, run alone on a fluid case.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdlib>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/logging.hpp"
#include "wavestrike/sph/case_config.hpp"
#include "coupled_run.hpp"
#include "distributed_run.hpp"
#include "wavestrike/sph/run.hpp"

int main(int argc, char** argv) {
  namespace common = wavestrike::common;
  CLI::App app{"wavestrike-sph: weakly compressible SPH (2D and 3D) for water impact and free-surface flows"};
  std::string case_file;
  wavestrike::sph::RunOptions opt;
  std::string restart;
  bool verbose = false, no_plots = false;
  app.add_option("case", case_file, "case file (YAML)")->required();
  app.add_option("--out", opt.out_dir, "output folder (summary.json, history.csv, particles.h5/.xdmf, restart.h5)");
  app.add_option("--threads", opt.threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--threads-min", opt.threads_min,
                 "coupled runs: the fewest threads to try; the SPH times its first windows at each count from "
                 "--threads down to this and keeps the fastest (the launcher sets it)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--restart", restart, "start from this restart file (e.g. OUT/restart.h5 or OUT/relaxed.h5)");
  app.add_flag("--check", opt.check_only, "validate the case, print what would run, and exit");
  app.add_flag("--no-plots", no_plots, "do not render PNG plots");
  app.add_option("--max-steps", opt.max_steps, "stop after this many transient steps (for tests)");
  app.add_flag("-v,--verbose", verbose, "debug logging");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : common::kExitBadInput;
  }
  common::setup_logging("wavestrike-sph", verbose);
  if (!restart.empty()) opt.restart = restart;
  opt.plots = !no_plots;
  if (!opt.check_only && opt.out_dir.empty()) {
    spdlog::error("--out DIR is required (or use --check)");
    return common::kExitBadInput;
  }
  wavestrike::sph::SphCase c;
  try {
    c = wavestrike::sph::load_sph_case(case_file);
  } catch (const common::CaseError& e) {
    if (std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr) {
      // Inside a coupled job: join it so that the coupler learns of the error and the job stops.
      return wavestrike::sph::run_coupled(case_file, opt, argc, argv);
    }
    spdlog::error("{}", e.what());
    return common::kExitBadInput;
  }
  if (c.coupled && !opt.check_only) {
    if (std::getenv("OMPI_COMM_WORLD_SIZE") == nullptr) {
      spdlog::error("{}: the case has a structure; run the coupled job with `wavestrike run {} --out DIR`", case_file,
                    case_file);
      return common::kExitBadInput;
    }
    return wavestrike::sph::run_coupled(case_file, opt, argc, argv);
  }
  // A fluid-only case started on several ranks (mpirun -np N, `wavestrike run --sph-ranks N`): decomposed.
  if (const char* n = std::getenv("OMPI_COMM_WORLD_SIZE"); n != nullptr && std::atoi(n) > 1)
    return wavestrike::sph::run_distributed(c, opt, argc, argv);
  try {
    return wavestrike::sph::run_case(c, opt);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
