// The `wavestrike sweep` command line (coupler/README.md "Sweeps").
#include <CLI/CLI.hpp>
#include <thread>

#include "wavestrike/coupler/sweep.hpp"

namespace wavestrike::coupler::sweep {

CLI::App* add_command(CLI::App& app, Options& o) {
  auto* cmd = app.add_subcommand("sweep", "run a case over a grid of settings: sweep.csv and sweep.png (speed "
                                          "against accuracy, and which settings fail and why)");
  o.cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
#ifdef WAVESTRIKE_PLOT_SWEEP_SCRIPT
  o.plot_script = WAVESTRIKE_PLOT_SWEEP_SCRIPT;
#endif
  cmd->add_option("case", o.case_file, "case file (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--vary", o.vary,
                  "KEY=v1,v2,... (a dotted key of the case); K1,K2=a1:b1,a2:b2 ties keys; +KEY adds a key the "
                  "case does not have; repeat for a grid")
      ->required()
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--out", o.out_dir, "output folder (one subfolder per run; resumable)")->required();
  cmd->add_option("--metric", o.metrics, "a metric to plot (repeatable; default: every metric)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--timeout", o.timeout_s, "wall-clock limit of each run in seconds (0: none)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--cores", o.cores, "cores each run may use (wavestrike run --cores)")->check(CLI::PositiveNumber);
  cmd->add_option("--sph-ranks", o.sph_ranks, "MPI ranks of wavestrike-sph (wavestrike run --sph-ranks)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--sph-program", o.sph_program, "wavestrike run --sph-program (tests)");
  cmd->add_option("--plot-script", o.plot_script, "the script that draws sweep.png");
  cmd->add_flag("--dry-run", o.dry_run, "list the runs (kept from before, or to run) and write nothing");
  cmd->add_flag_callback("--no-plot", [&o]() { o.plot = false; }, "do not draw sweep.png");
  return cmd;
}

}  // namespace wavestrike::coupler::sweep
