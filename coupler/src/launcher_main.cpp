// wavestrike: the launcher. `wavestrike run CASE --out DIR [--sph-ranks N]` validates the case, builds
// the job's command line (launch_plan.hpp), starts it, shows one progress line read from the
// coupler's progress.json, forwards the programs' output (naming the role of any rank mpirun
// mentions) and writes DIR/summary.json for a coupled run. Exit code: the job's.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/logging.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/coupler/coupling_case.hpp"
#include "wavestrike/coupler/launch_plan.hpp"
#include "wavestrike/coupler/run_summary.hpp"
#include "wavestrike/coupler/sweep.hpp"

namespace {
using namespace wavestrike;

std::string own_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

pid_t g_child = -1;
void forward_signal(int sig) {
  if (g_child > 0) kill(g_child, sig);
}

/// Starts argv with stdout and stderr into a pipe; returns the pid and the read end.
pid_t spawn(const std::vector<std::string>& argv, int& read_fd) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    close(fds[0]);
    close(fds[1]);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    std::fprintf(stderr, "wavestrike: cannot start %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  close(fds[1]);
  read_fd = fds[0];
  return pid;
}

/// `program --check CASE` for every program that can validate its part of the case, before anything
/// starts: a bad structure or fluid section is then exit 2 with the program's own file:line:key message,
/// not an aborted MPI job. Returns false (and has printed why) if one of them refuses the case.
bool preflight(const coupler::LaunchPlan& plan, const std::string& case_file) {
  for (const std::string& program : plan.preflight) {
    const std::string cmd = "'" + program + "' --check '" + case_file + "' 2>&1";
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe) return true;  // cannot check: the job itself will report
    std::string out;
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
    const int status = pclose(pipe);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::fprintf(stderr, "wavestrike: %s --check refused the case:\n%s",
                   std::filesystem::path(program).filename().c_str(), out.c_str());
      return false;
    }
  }
  return true;
}

int run(const coupler::CouplingCase& c, const coupler::LaunchPlan& plan) {
  const double start = common::wall_seconds();
  int fd = -1;
  g_child = spawn(plan.argv, fd);
  signal(SIGINT, forward_signal);
  signal(SIGTERM, forward_signal);

  common::ProgressLine progress(common::SimClock::seconds(c.end_ticks + (plan.restarted ? 0 : c.relaxation_ticks)), 2.0);
  const std::string progress_file = plan.coupled ? plan.coupler_out + "/progress.json" : "";
  std::string partial;
  char buffer[4096];
  int status = 0;
  bool exited = false, eof = false;
  while (!exited || !eof) {
    if (!eof) {
      pollfd p{fd, POLLIN, 0};
      if (poll(&p, 1, 250) > 0) {
        const ssize_t n = read(fd, buffer, sizeof buffer);
        if (n <= 0) {
          eof = true;
        } else {
          partial.append(buffer, static_cast<std::size_t>(n));
          std::size_t nl;
          while ((nl = partial.find('\n')) != std::string::npos) {
            const std::string line = coupler::annotate_ranks(partial.substr(0, nl), plan);
            std::fprintf(stderr, "%s\n", line.c_str());
            partial.erase(0, nl + 1);
          }
        }
      }
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (!exited && waitpid(g_child, &status, WNOHANG) == g_child) exited = true;
    if (!progress_file.empty()) {
      std::ifstream in(progress_file);
      if (in) {
        try {
          const auto j = nlohmann::json::parse(in);
          progress.update(j.at("t").get<double>(), j.at("window").get<long long>(),
                          "n_sub " + std::to_string(j.at("n_sub").get<int>()) + "  " + j.at("phase").get<std::string>());
        } catch (const std::exception&) {
          // written atomically, but it may not exist yet: try again next time
        }
      }
    }
  }
  if (!partial.empty()) std::fprintf(stderr, "%s\n", coupler::annotate_ranks(partial, plan).c_str());
  close(fd);
  g_child = -1;
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  const double wall = common::wall_seconds() - start;

  if (plan.coupled) {
    const auto summary = coupler::combine_summaries(c, plan, code, wall);
    common::write_text_atomic(std::filesystem::path(plan.coupler_out).parent_path().string() + "/summary.json",
                              summary.dump(2) + "\n");
    if (code == 0)
      std::fprintf(stderr, "wavestrike: done in %.2f s: %s windows, mean n_sub %s; summary in %s/summary.json\n", wall,
                   summary["windows"].dump().c_str(), summary["mean_n_sub"].dump().c_str(),
                   std::filesystem::path(plan.coupler_out).parent_path().c_str());
  }
  if (code != 0) {
    std::string layout = plan.coupled ? "world ranks: 0 coupler, 1" +
                                            (plan.sph_ranks > 1 ? "-" + std::to_string(plan.sph_ranks) : "") +
                                            " sph, " + std::to_string(plan.sph_ranks + 1) + " fe"
                                      : "all ranks sph";
    std::fprintf(stderr, "wavestrike: the job failed with exit code %d after %.1f s (%s); command: %s\n", code, wall,
                 layout.c_str(), plan.command_line().c_str());
  }
  return code;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wavestrike: run a water-impact case (SPH water, FE structure, coupler)"};
  app.require_subcommand(1);
  auto* run_cmd = app.add_subcommand("run", "run a case: coupled (the case has `structure:`) or fluid-only");
  coupler::LaunchOptions o;
  bool dry_run = false;
  o.slots = coupler::machine_slots();
  o.cores = o.slots;
  run_cmd->add_option("case", o.case_file, "case file (YAML)")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("--out", o.out_dir, "output folder")->required();
  run_cmd->add_option("--sph-ranks", o.sph_ranks, "MPI ranks of wavestrike-sph")->check(CLI::PositiveNumber);
  run_cmd->add_option("--cores", o.cores, "cores the job may use (default: every core of this machine, as mpirun counts them)")
      ->check(CLI::PositiveNumber);
  run_cmd->add_option("--timeout", o.timeout_s, "hard wall-clock limit of the job in seconds (mpirun --timeout; 0: none)")
      ->check(CLI::NonNegativeNumber);
  run_cmd->add_option("--sph-program", o.sph_program, "the SPH program (a name next to wavestrike, or a path; tests)");
  run_cmd->add_option("--mpiexec", o.mpiexec, "the MPI launcher");
  run_cmd->add_flag("--dry-run", dry_run, "print the command line and exit");
  run_cmd->add_option("--restart", o.restart_dir,
                      "start the transient from an earlier job's relaxed state (its output folder: sph/relaxed.h5, "
                      "fe/relaxed.h5); the relaxation is skipped");
  run_cmd->add_option("--resume", o.resume_dir,
                      "go on with an earlier job's transient from its last periodic restart (its output folder: "
                      "sph/restart.h5, fe/restart.h5, written every coupling.restart_interval); write into a new --out");
  coupler::sweep::Options sweep_options;
  auto* sweep_cmd = coupler::sweep::add_command(app, sweep_options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints the help or the error
    return rc == 0 ? 0 : common::kExitBadInput;  // a bad command line is bad input: exit 2, as every program
  }
  if (sweep_cmd->parsed()) {
    sweep_options.launcher = own_dir() + "/wavestrike";
    return coupler::sweep::run_sweep(sweep_options);
  }

  o.bin_dir = own_dir();
  o.as_root = geteuid() == 0;
  coupler::CouplingCase c;
  coupler::LaunchPlan plan;
  try {
    c = coupler::CouplingCase::load(o.case_file);
    if (!o.resume_dir.empty()) {
      if (std::filesystem::exists(o.out_dir) && std::filesystem::equivalent(o.out_dir, o.resume_dir))
        throw std::runtime_error("--resume " + o.resume_dir + " --out " + o.out_dir +
                                 ": write the resumed job into a new folder (the restart files are read from the old one)");
      o.resume_ticks = coupler::resume_point(o.resume_dir);
      c.relaxation_ticks = 0;  // the progress line counts the transient only
    }
    plan = coupler::plan_launch(c, o);
    for (const auto& p : plan.programs)
      if (!std::filesystem::exists(p))
        throw std::runtime_error("cannot find " + p + " (the programs of a job are expected next to " + o.bin_dir +
                                 "/wavestrike; is it built?)");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wavestrike: %s\n", e.what());
    return common::kExitBadInput;
  }
  if (dry_run) {
    std::printf("%s\n", plan.command_line().c_str());
    return 0;
  }
  for (const auto& w : plan.warnings) std::fprintf(stderr, "wavestrike: warning: %s\n", w.c_str());
  if (!preflight(plan, o.case_file)) return common::kExitBadInput;
  try {
    common::make_output_dir(o.out_dir);
    std::fprintf(stderr, "wavestrike: %s: %s, %d sph rank%s x %d thread%s%s on %d core%s%s\n", c.name.c_str(),
                 plan.coupled ? ("coupled with back end '" + c.backend + "'").c_str() : "fluid only", o.sph_ranks,
                 o.sph_ranks > 1 ? "s" : "", plan.sph_threads, plan.sph_threads > 1 ? "s" : "",
                 plan.sph_threads_min < plan.sph_threads
                     ? fmt::format(" (or {}, whichever runs faster)", plan.sph_threads_min).c_str()
                     : "",
                 o.cores, o.cores > 1 ? "s" : "", plan.oversubscribe ? ", oversubscribed" : "");
    return run(c, plan);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wavestrike: %s\n", e.what());
    return common::kExitRunFailed;
  }
}
