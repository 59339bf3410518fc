// Shell element-steps per second (issue 3 benchmark; not a timed test). An elastic-plastic (J2) square plate
// of n x n Belytschko-Tsay shells with 5 integration points, simply supported, stepped at its stable step; 1 and
// 2 OpenMP threads; two regimes reported apart (issue 12): elastic (1 % of the yield-line collapse load) and in
// plastic flow (five times it, timed once half the shells yield every step; the column `yielding` is the
// measured fraction of shells with a plastic increment per step). Prints a table; the time of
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
static int max_pre_steps = 3000;
static double plastic_gravity = 2000.0;

/// CPU time of the process, all threads [s]: on a shared machine, time spent descheduled does not count
/// (OpenMP threads spinning at a barrier do).
static double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Timed run of one regime. elastic: the load is 1 % of the collapse load (no point yields: checked by the
/// plastic work staying 0); plastic: five times the collapse load, stepped untimed until at least half the
/// shells yield in one step (at most --max-pre-steps steps), then timed. `yielding` is the fraction of the shells with a
/// plastic increment per step, measured over 20 untimed steps after the timed ones (a per-step scan inside the
/// timed loop would slow what it measures).
static double run(int n, int threads, long long element_steps, bool plastic_regime, long long& steps, double& plastic,
                  double& cpu, double& yielding) {
  omp_set_num_threads(threads);
  // simply supported square plate (edges: z fixed) under a body load five times its yield-line collapse load
  // (24 M0 / L^2, M0 = sigma_y t^2 / 4): it yields in bending within a few hundred steps
  // 1 % of the collapse load (about 400 m/s2) and, by default, five times it (--plastic-gravity)
  const std::string g = plastic_regime ? std::to_string(-plastic_gravity) : "-4.0";
  const std::string text = "case: bench\ndimension: 3\ntime: {end: 1.0, output_interval: 1.0}\ngravity: [0, 0, " + g + "]\n"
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
  const auto& sh = s.model().shells;
  std::vector<double> work_before(sh.size());
  auto yielding_fraction = [&]() {  // fraction of shells with a plastic increment in one step
    for (std::size_t e = 0; e < sh.size(); ++e) work_before[e] = sh.plastic_work[e];
    s.step_ticks(s.stable_step_ticks());
    std::size_t k = 0;
    for (std::size_t e = 0; e < sh.size(); ++e) k += sh.plastic_work[e] != work_before[e];
    return static_cast<double>(k) / static_cast<double>(sh.size());
  };
  for (int k = 0; k < 5; ++k) s.step_ticks(s.stable_step_ticks());  // warm-up
  int pre_steps = 0;
  if (plastic_regime)
    for (; pre_steps < max_pre_steps && yielding_fraction() < 0.5; ++pre_steps) {
    }
  if (print_energies) std::printf("# %d untimed steps before the timed ones\n", pre_steps);
  const double c0 = cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  for (long long k = 0; k < steps; ++k) s.step_ticks(s.stable_step_ticks());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  cpu = cpu_seconds() - c0;
  plastic = s.energies().plastic;
  yielding = 0;
  for (int k = 0; k < 20; ++k) yielding += yielding_fraction() / 20;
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
  app.add_option("--max-pre-steps", max_pre_steps, "plastic regime: at most this many untimed steps to reach half the "
                 "shells yielding per step (default 3000)")->check(CLI::Range(0, 10000000));
  app.add_option("--plastic-gravity", plastic_gravity, "plastic regime: the body load [m/s2] (default 2000, five times "
                 "the yield-line collapse load; larger loads spread the plastic flow over the plate)")->check(CLI::Range(1.0, 1e9));
  CLI11_PARSE(app, argc, argv);
  std::printf("# Belytschko-Tsay shells, J2 (linear hardening), 5 integration points; element-steps per second\n");
  std::printf("%8s %10s %8s %8s %16s %16s %12s %10s %16s\n", "regime", "elements", "threads", "steps", "elem-steps/s",
              "per thread", "plastic_J", "yielding", "per cpu-second");
  for (const bool plastic_regime : {false, true}) {
    for (int n : sides) {
      for (int threads : thread_counts) {
        long long steps;
        double plastic, cpu, yielding;
        const double rate =
            run(n, threads, static_cast<long long>(element_steps), plastic_regime, steps, plastic, cpu, yielding);
        std::printf("%8s %10d %8d %8lld %16.3e %16.3e %12.3e %10.3f %16.3e\n", plastic_regime ? "plastic" : "elastic",
                    n * n, threads, steps, rate, rate / threads, plastic, yielding,
                    static_cast<double>(n) * n * steps / cpu);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
