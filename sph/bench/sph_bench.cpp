// Benchmark of the whole SPH step (sort, EOS, wall pressure, rates, integration, checks) in FP64 on a
// dam break of about N particles, in 2D or 3D. Prints one CSV line:
//   dim,threads,particles,fluid,steps,wall_s,particle_steps_per_s,fluid_steps_per_s,mean_neighbours,
//   solver_bytes_per_particle,peak_rss_bytes_per_particle
// particle_steps_per_s counts every particle (fluid and wall), as DualSPHysics reports it; fluid_steps_per_s
// counts the fluid alone.
// Memory: the solver's own arrays (exact) and the peak resident set of the process above its baseline
// (includes the setup), both divided by the particle count.
#include <omp.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/sph/solver.hpp"

namespace {

long rss_kb() {
  std::ifstream f("/proc/self/status");
  std::string key;
  long value = 0;
  while (f >> key) {
    if (key == "VmRSS:") {
      f >> value;
      return value;
    }
    f.ignore(1 << 12, '\n');
  }
  return 0;
}

long peak_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

/// Particle spacing that gives about `particles` fluid + wall particles: solves
/// (V_fluid + V_walls(dp)) / dp^D = N by bisection, the walls being 3 layers around the open tank.
double spacing_for(int dim, double particles) {
  auto count = [&](double dp) {
    const double t = 3 * dp;
    if (dim == 2) return (2.0 + (4 + 2 * t) * (2.5 + t) - 4 * 2.5) / (dp * dp);
    return (0.4 * 0.67 * 0.3 + (1.6 + 2 * t) * (0.67 + 2 * t) * (0.5 + t) - 1.6 * 0.67 * 0.5) / (dp * dp * dp);
  };
  double lo = 1e-5, hi = 1.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = std::sqrt(lo * hi);
    (count(mid) > particles ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

std::string scene(int dim, double particles) {
  char buf[2048];
  const double dp = spacing_for(dim, particles);
  if (dim == 2) {
    // Martin & Moyce column a x 2a (a = 1 m) in a 4a x 2.5a tank.
    std::snprintf(buf, sizeof buf, R"(name: bench_dambreak_2d
dimension: 2
time: {end: 10.0, output_interval: 1.0}
fluid: {density: 1000, sound_speed: 62.6, gravity: [0, -9.81]}
numerics: {particle_spacing: %.17g}
geometry:
  domain: {min: [-0.2, -0.2], max: [4.2, 4.0]}
  fluid: [{box: {min: [0, 0], max: [1, 2]}}]
  walls: [{tank: {min: [0, 0], max: [4, 2.5], layers: 3}}]
)",
                  dp);
  } else {
    // Column 0.4 x 0.67 x 0.3 m in a 1.6 x 0.67 x 0.5 m tank (cases/dambreak_3d).
    std::snprintf(buf, sizeof buf, R"(name: bench_dambreak_3d
dimension: 3
time: {end: 10.0, output_interval: 1.0}
fluid: {density: 1000, sound_speed: 36.0, gravity: [0, 0, -9.81]}
numerics: {particle_spacing: %.17g}
geometry:
  domain: {min: [-0.1, -0.1, -0.1], max: [1.7, 0.77, 0.9]}
  fluid: [{box: {min: [0, 0, 0], max: [0.4, 0.67, 0.3]}}]
  walls: [{tank: {min: [0, 0, 0], max: [1.6, 0.67, 0.5], layers: 3}}]
)",
                  dp);
  }
  return buf;
}

template <int D>
int run(const wavestrike::sph::SphCase& c, int steps, int warmup, int repeats, int threads, long base_kb) {
  using namespace wavestrike;
  sph::Solver<D> s(c, sph::build_particles<D>(c));
  for (int k = 0; k < warmup; ++k) s.step(common::SimClock::to_ticks_floor(s.stable_time_step()));
  // The best of `repeats` timed runs: on a shared machine the fastest run is the one least disturbed.
  double wall = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) s.step(common::SimClock::to_ticks_floor(s.stable_time_step()));
    wall = std::min(wall, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const double n = static_cast<double>(s.particles().size());
  std::printf("%d,%d,%.0f,%zu,%d,%.4f,%.4g,%.4g,%.2f,%.1f,%.1f\n", D, threads, n, s.fluid_count(), steps, wall,
              n * steps / wall, s.fluid_count() * steps / wall, s.mean_neighbours(), s.bytes() / n,
              (peak_rss_kb() - base_kb) * 1024.0 / n);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wavestrike-sph-bench: particle-steps per second of the SPH step on a dam break"};
  int dim = 2, threads = 1, steps = 50, warmup = 5, repeats = 3;
  double particles = 1e4;
  bool header = false;
  app.add_option("--dim", dim, "2 or 3")->check(CLI::IsMember({2, 3}));
  app.add_option("--particles", particles, "about this many particles (fluid + wall)")->check(CLI::Range(1e2, 1e8));
  app.add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 256));
  app.add_option("--steps", steps, "timed steps")->check(CLI::Range(1, 1000000));
  app.add_option("--warmup", warmup, "untimed steps first")->check(CLI::Range(0, 1000000));
  app.add_option("--repeats", repeats, "timed runs of --steps steps; the fastest is reported")->check(CLI::Range(1, 1000));
  app.add_flag("--header", header, "print the CSV header first");
  CLI11_PARSE(app, argc, argv);
  omp_set_num_threads(threads);
  if (header)
    std::printf("dim,threads,particles,fluid,steps,wall_s,particle_steps_per_s,fluid_steps_per_s,mean_neighbours,"
                "solver_bytes_per_particle,peak_rss_bytes_per_particle\n");
  const long base_kb = rss_kb();
  const auto c = wavestrike::sph::parse_sph_case(wavestrike::common::CaseNode::load_string(scene(dim, particles), "bench"));
  return dim == 2 ? run<2>(c, steps, warmup, repeats, threads, base_kb)
                  : run<3>(c, steps, warmup, repeats, threads, base_kb);
}
