#include "wavestrike/coupler/launch_plan.hpp"

#include <fmt/format.h>
#include <sched.h>

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <stdexcept>
#include <thread>

#include "wavestrike/common/restart_file.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/coupler/backends.hpp"

namespace wavestrike::coupler {

namespace {
std::string program_path(const std::string& bin_dir, const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  return bin_dir.empty() ? name : bin_dir + "/" + name;
}

std::string quote(const std::string& s) {
  if (!s.empty() && s.find_first_of(" \t\"'\\$`;&|<>()*?[]{}~#!") == std::string::npos) return s;
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}
}  // namespace

std::string LaunchPlan::role_of_rank(int r) const {
  if (!coupled) return "sph";
  if (r == 0) return "coupler";
  if (r <= sph_ranks) return "sph";
  return "fe";
}

std::string LaunchPlan::command_line() const {
  std::string s;
  for (const auto& a : argv) {
    if (!s.empty()) s += ' ';
    s += quote(a);
  }
  return s;
}

LaunchPlan plan_launch(const CouplingCase& c, const LaunchOptions& o) {
  if (o.sph_ranks < 1) throw std::invalid_argument("--sph-ranks must be >= 1");
  const bool real_sph = o.sph_program == LaunchOptions{}.sph_program;
  // Fluid-only and coupled cases alike are decomposed over the SPH ranks (issue 15: sph/distributed_run.cpp,
  // sph/coupled_run.cpp); the results do not depend on the rank count.
  LaunchPlan p;
  p.coupled = c.coupled();
  p.sph_ranks = o.sph_ranks;
  const int cores = std::max(1, o.cores);
  const int slots = o.slots > 0 ? o.slots : cores;
  const std::string sph = program_path(o.bin_dir, o.sph_program);
  const std::string case_file = c.file;
  if (cores > slots)
    p.warnings.push_back(fmt::format("--cores {} is more than the {} core{} of this machine: the job is oversubscribed "
                                     "and its threads share cores",
                                     cores, slots, slots > 1 ? "s" : ""));

  // Threads: the SPH takes every core. The coupler sleeps in its waits, and the FE back end's sub-steps
  // run while the SPH steps: when they are light (a rigid body: microseconds per window) a core kept
  // for the FE would idle, and the SPH on 1 of 2 cores runs at half speed; when they are heavy (a beam
  // at n_sub ~ 100) an SPH thread that shares the FE's core holds up every parallel loop of its team.
  // So the SPH may drop to one thread fewer per rank (--threads-min), and measures both over its first
  // windows, keeping the faster (sph/coupled_run.cpp); its results do not depend on the thread count.
  p.sph_threads = std::max(1, cores / o.sph_ranks);
  p.sph_threads_min = p.coupled ? std::max(1, (cores - 1) / o.sph_ranks) : p.sph_threads;
  const int ranks = o.sph_ranks + (p.coupled ? 2 : 0);
  p.oversubscribe = ranks > slots;
  p.spin_waits = p.coupled && p.sph_threads * o.sph_ranks + 2 <= slots;
  const std::string omp = "OMP_NUM_THREADS=" + std::to_string(p.sph_threads);
  // glibc returns freed blocks above its mmap/trim thresholds to the kernel, so a program that frees
  // and reallocates multi-MB arrays every window (interface messages, particle arrays) pays the page
  // faults again each time: 100k interface nodes cost 200 ms per window on a VM, 26 ms with memory
  // kept (docs/notes/issue-4.md). Every program of the job keeps its freed memory.
  const std::string keep_mmap = "MALLOC_MMAP_THRESHOLD_=33554432", keep_trim = "MALLOC_TRIM_THRESHOLD_=268435456";

  auto mpirun = [&] {
    std::vector<std::string> a{o.mpiexec};
    if (o.as_root) a.push_back("--allow-run-as-root");
    if (p.oversubscribe) a.push_back("--oversubscribe");
    if (o.timeout_s > 0) {
      a.push_back("--timeout");
      a.push_back(std::to_string(static_cast<long long>(std::ceil(o.timeout_s))));
    }
    // Waiting ranks yield the core instead of spinning (DESIGN.md: waiting must not burn a core).
    for (const char* s : {"--mca", "mpi_yield_when_idle", "1"}) a.push_back(s);
    return a;
  };

  if (!p.coupled) {
    if (!o.restart_dir.empty() || !o.resume_dir.empty())
      throw std::invalid_argument("--restart and --resume are for coupled cases; a fluid-only case restarts with "
                                  "wavestrike-sph CASE --out DIR --restart FILE");
    p.sph_out = o.out_dir;
    p.programs = {sph};
    if (o.sph_ranks == 1) {
      p.argv = {"env", omp, keep_mmap, keep_trim, sph, case_file, "--out", o.out_dir};
    } else {
      p.argv = mpirun();
      for (const std::string& s : {std::string("-np"), std::to_string(o.sph_ranks), std::string("env"), omp, keep_mmap,
                                   keep_trim, sph, case_file, std::string("--out"), o.out_dir})
        p.argv.push_back(s);
    }
    return p;
  }

  const Backend* backend = find_backend(c.backend);
  if (!backend) throw std::invalid_argument(fmt::format("unknown structure back end '{}'", c.backend));
  const std::string coupler = program_path(o.bin_dir, "wavestrike-coupler");
  const std::string fe = program_path(o.bin_dir, backend->program);
  p.programs = {coupler, sph, fe};
  if (real_sph) p.preflight.push_back(sph);
  if (backend->has_check) p.preflight.push_back(fe);
  p.coupler_out = o.out_dir + "/coupler";
  p.sph_out = o.out_dir + "/sph";
  p.fe_out = o.out_dir + "/fe";
  p.argv = mpirun();
  std::vector<std::string> contexts[] = {
      {"-np", "1", "env", keep_mmap, keep_trim, coupler, case_file, "--out", p.coupler_out},
      {"-np", std::to_string(o.sph_ranks), "env", omp, keep_mmap, keep_trim, sph, case_file, "--out", p.sph_out},
      {"-np", "1", "env", "OMP_NUM_THREADS=1", keep_mmap, keep_trim, fe, case_file, "--out", p.fe_out},
  };
  if (p.spin_waits)  // 0.1 s of polling before a wait starts to sleep: in practice every wait spins
    for (auto& ctx : contexts) ctx.insert(ctx.begin() + 3, "WAVESTRIKE_COUPLING_SPIN_US=100000");
  if (real_sph && p.sph_threads_min < p.sph_threads)
    contexts[1].insert(contexts[1].end(), {"--threads-min", std::to_string(p.sph_threads_min)});
  if (!o.restart_dir.empty() && !o.resume_dir.empty())
    throw std::invalid_argument("--restart and --resume: one or the other (a relaxed state, or a transient to go on with)");
  if (!o.resume_dir.empty()) {
    contexts[0].insert(contexts[0].end(), {"--resume-ticks", std::to_string(o.resume_ticks)});
    p.restarted = true;
    contexts[1].insert(contexts[1].end(), {"--restart", o.resume_dir + "/sph/restart.h5"});
    contexts[2].insert(contexts[2].end(), {"--restart", o.resume_dir + "/fe/restart.h5"});
  }
  if (!o.restart_dir.empty()) {
    for (const char* role : {"sph", "fe"}) {
      const std::string f = o.restart_dir + "/" + role + "/relaxed.h5";
      if (!std::filesystem::exists(f))
        throw std::invalid_argument("--restart " + o.restart_dir + ": no " + f +
                                    " (the folder of a coupled job that finished its relaxation)");
    }
    contexts[0].push_back("--from-relaxed");
    p.restarted = true;
    contexts[1].insert(contexts[1].end(), {"--restart", o.restart_dir + "/sph/relaxed.h5"});
    contexts[2].insert(contexts[2].end(), {"--restart", o.restart_dir + "/fe/relaxed.h5"});
  }
  for (std::size_t i = 0; i < 3; ++i) {
    if (i) p.argv.push_back(":");
    p.argv.insert(p.argv.end(), contexts[i].begin(), contexts[i].end());
  }
  return p;
}

std::int64_t resume_point(const std::string& dir) {
  const std::string sph = dir + "/sph/restart.h5", fe = dir + "/fe/restart.h5";
  for (const auto& f : {sph, fe})
    if (!std::filesystem::exists(f))
      throw std::invalid_argument("--resume " + dir + ": no " + f + " (the folder of a coupled job that wrote a restart)");
  common::RestartData s;
  try {
    s = common::RestartData::read(sph);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("--resume ") + dir + ": " + e.what());
  }
  if (s.texts.count("phase") && s.text("phase") != "transient")
    throw std::invalid_argument(fmt::format("--resume {}: {} holds the {} state, not a transient one (use --restart {} "
                                            "to start the transient from the relaxed state)",
                                            dir, sph, s.text("phase"), dir));
  const std::int64_t sph_ticks = s.integer_scalar("ticks");
  // The structure's time: the stamp the back-end runner writes beside every restart file (FILE.json,
  // adapters/structure/backend.hpp: RestartStamp), whatever the back end's own format.
  const std::string stamp = fe + ".json";
  std::int64_t fe_ticks = 0;
  try {
    std::ifstream in(stamp);
    if (!in) throw std::runtime_error("cannot open it");
    const auto j = nlohmann::json::parse(in);
    if (j.at("phase").get<std::string>() != "transient")
      throw std::invalid_argument(fmt::format("--resume {}: {} holds a relaxation state, not a transient one", dir, fe));
    fe_ticks = j.at("ticks").get<std::int64_t>();
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    throw std::invalid_argument(fmt::format("--resume {}: {}: {} (the time stamp of {})", dir, stamp, e.what(), fe));
  }
  if (fe_ticks != sph_ticks)
    throw std::invalid_argument(fmt::format("--resume {}: the restart files are of different times ({} at t = {:.12g} s, "
                                            "{} at t = {:.12g} s): the job stopped between two writes",
                                            dir, sph, common::SimClock::seconds(sph_ticks), fe,
                                            common::SimClock::seconds(fe_ticks)));
  return sph_ticks;
}

int machine_slots() {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  const bool have_mask = sched_getaffinity(0, sizeof allowed, &allowed) == 0;
  std::ifstream in("/proc/cpuinfo");
  std::set<std::pair<int, int>> cores;  // (physical id, core id)
  int processor = -1, physical = 0;
  std::string line;
  auto key_value = [](const std::string& l, const char* key, int& value) {
    if (l.rfind(key, 0) != 0) return false;
    const auto colon = l.find(':');
    if (colon == std::string::npos) return false;
    try {
      value = std::stoi(l.substr(colon + 1));
    } catch (const std::exception&) {
      return false;
    }
    return true;
  };
  while (std::getline(in, line)) {
    int v = 0;
    if (key_value(line, "processor", v)) {
      processor = v;
      physical = 0;
    } else if (key_value(line, "physical id", v)) {
      physical = v;
    } else if (key_value(line, "core id", v) && processor >= 0 &&
               (!have_mask || (processor < CPU_SETSIZE && CPU_ISSET(processor, &allowed)))) {
      cores.emplace(physical, v);
    }
  }
  if (!cores.empty()) return static_cast<int>(cores.size());
  if (have_mask) return std::max(1, CPU_COUNT(&allowed));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

std::string annotate_ranks(const std::string& line, const LaunchPlan& plan) {
  // Open MPI 4.1: "process rank 3 with PID", "MPI_ABORT was invoked on rank 3", "Process name: [[5,1],3]".
  static const std::regex patterns[] = {std::regex(R"(process rank (\d+))"), std::regex(R"(invoked on rank (\d+))"),
                                        std::regex(R"(\[\[\d+,\d+\],(\d+)\])")};
  for (const auto& re : patterns) {
    std::smatch m;
    if (std::regex_search(line, m, re)) {
      const int r = std::stoi(m[1].str());
      std::string out = line;
      while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
      return out + " [rank " + std::to_string(r) + " = " + plan.role_of_rank(r) + "]";
    }
  }
  return line;
}

}  // namespace wavestrike::coupler
