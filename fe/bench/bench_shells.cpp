// Shell element-steps per second (issue 3 benchmark; not a timed test). An elastic-plastic (J2) square plate
// of n x n Belytschko-Tsay shells with 5 integration points, simply supported, under a body load five times
// its yield-line collapse load, stepped at its stable step; 1 and 2 OpenMP threads. Prints a table; the time of
// the whole step (element kernels, gather, nodal update, energies) counts. "per cpu-second" divides by the
// process CPU time instead of the wall time (on a shared machine it leaves out the time other jobs had the core).
#include <omp.h>

#include <CLI/CLI.hpp>
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "wavestrike/fe/case_spec.hpp"
#include "wavestrike/fe/solver.hpp"

using namespace wavestrike::fe;

static bool print_energies = false;

/// CPU time of the process, all threads [s]: on a shared machine, time spent descheduled does not count
/// (OpenMP threads spinning at a barrier do).
static double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

static double run(int n, int threads, long long element_steps, long long& steps, double& plastic, double& cpu) {
  omp_set_num_threads(threads);
  // simply supported square plate (edges: z fixed) under a body load five times its yield-line collapse load
  // (24 M0 / L^2, M0 = sigma_y t^2 / 4): it yields in bending within a few hundred steps
  const std::string text = "case: bench\ndimension: 3\ntime: {end: 1.0, output_interval: 1.0}\ngravity: [0, 0, -2000.0]\n"
                           "materials:\n  mild: {type: j2, density: 7850.0, youngs_modulus: 2.1e11, poisson_ratio: 0.3,"
                           " yield_stress: 2.5e8, hardening_modulus: 1.0e9}\n"
                           "parts:\n  - {name: plate, type: shell, material: mild, thickness: 0.002,\n"
                           "     plate: {corner: [0, 0, 0], edge1: [1, 0, 0], edge2: [0, 1, 0], elements: [" +
                           std::to_string(n) + ", " + std::to_string(n) + "]}}\n"
                           "boundary:\n  - {box: {min: [0, 0, 0], max: [0, 1, 0]}, fix: [x, y, z]}\n"
                           "  - {box: {min: [1, 0, 0], max: [1, 1, 0]}, fix: [z]}\n"
                           "  - {box: {min: [0, 0, 0], max: [1, 0, 0]}, fix: [y, z]}\n"
                           "  - {box: {min: [0, 1, 0], max: [1, 1, 0]}, fix: [z]}\n";
  const auto spec = load_case_string(text, "bench.yaml");
  Solver<3> s(spec);
  const double dt = s.stable_time_step();
  const long long elem = static_cast<long long>(s.model().elements());
  steps = std::max<long long>(20, element_steps / elem);  // ~element_steps per run (min 20 steps)
  (void)dt;
  for (int k = 0; k < 5; ++k) s.step_ticks(s.stable_step_ticks());  // warm-up
  const double c0 = cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  for (long long k = 0; k < steps; ++k) s.step_ticks(s.stable_step_ticks());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  cpu = cpu_seconds() - c0;
  plastic = s.energies().plastic;
  if (print_energies) {
    const auto& en = s.energies();
    std::printf("# %d shells, %d threads: plastic %.17g internal %.17g kinetic %.17g hourglass %.17g external %.17g\n",
                n * n, threads, en.plastic, en.internal, en.kinetic, en.hourglass, en.external_work);
  }
  return elem * steps / wall;
}

int main(int argc, char** argv) {
  CLI::App app{"wavestrike-fe-bench: element-steps per second of the explicit FE step on a J2 shell plate"};
  std::vector<int> sides{32, 100, 316}, thread_counts{1, 2};
  double element_steps = 1e7;
  app.add_option("--sides", sides, "plates of n x n shells (default 32 100 316)")->check(CLI::Range(2, 4000));
  app.add_option("--threads", thread_counts, "OpenMP thread counts (default 1 2)")->check(CLI::Range(1, 256));
  app.add_option("--element-steps", element_steps, "timed element-steps per run (default 1e7; min 20 steps)")
      ->check(CLI::Range(1e3, 1e12));
  app.add_flag("--energies", print_energies, "print the energies at the end of each run to 17 digits (to check that a "
               "change leaves the results bitwise the same)");
  CLI11_PARSE(app, argc, argv);
  std::printf("# Belytschko-Tsay shells, J2 (linear hardening), 5 integration points; element-steps per second\n");
  std::printf("%10s %8s %8s %16s %16s %12s %16s\n", "elements", "threads", "steps", "elem-steps/s", "per thread",
              "plastic_J", "per cpu-second");
  for (int n : sides) {
    for (int threads : thread_counts) {
      long long steps;
      double plastic, cpu;
      const double rate = run(n, threads, static_cast<long long>(element_steps), steps, plastic, cpu);
      std::printf("%10d %8d %8lld %16.3e %16.3e %12.3e %16.3e\n", n * n, threads, steps, rate, rate / threads, plastic,
                  static_cast<double>(n) * n * steps / cpu);
      std::fflush(stdout);
    }
  }
  return 0;
}
