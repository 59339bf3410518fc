#include "wavestrike/coupler/launch_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <regex>
#include <stdexcept>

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
  LaunchPlan p;
  p.coupled = c.coupled();
  p.sph_ranks = o.sph_ranks;
  const int cores = std::max(1, o.cores);
  const std::string sph = program_path(o.bin_dir, o.sph_program);
  const std::string case_file = c.file;

  // Threads: the processes that compute must fit the cores. The coupler mostly sleeps in its waits
  // and the FE back end is one thread, so SPH gets what is left, shared by its ranks.
  const int busy_others = p.coupled ? 1 : 0;
  p.sph_threads = std::max(1, (cores - busy_others) / o.sph_ranks);
  const int ranks = o.sph_ranks + (p.coupled ? 2 : 0);
  p.oversubscribe = ranks > cores;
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
    if (!o.restart_dir.empty())
      throw std::invalid_argument("--restart is for coupled cases; a fluid-only case restarts with "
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
  if (o.sph_program == LaunchOptions{}.sph_program) p.preflight.push_back(sph);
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
