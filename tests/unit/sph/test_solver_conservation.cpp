// Solver conservation laws. References: Newton's third law for the pairwise-antisymmetric momentum
// equation (sum_i m_i a_i = 0 without gravity and walls), conservation of momentum through the time
// integration, and of fluid mass (fluid particle masses are constant: exact, bitwise).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/solver.hpp"

namespace {

using namespace wavestrike;
using namespace wavestrike::sph;
using common::CaseNode;
using common::SimClock;

const char* kFluidOnly2D = R"(
name: fluid_only_2d
dimension: 2
time: {end: 1.0, output_interval: 0.01}
fluid: {density: 1000, sound_speed: 20, gravity: [0, 0], artificial_viscosity: 0.1, density_diffusion: 0.1}
numerics: {kernel: KERNEL, particle_spacing: 0.01, h_over_dp: 1.3, cfl: 0.2}
geometry:
  fluid:
    - box: {min: [0, 0], max: [0.2, 0.15]}
)";

const char* kFluidOnly3D = R"(
name: fluid_only_3d
dimension: 3
time: {end: 1.0, output_interval: 0.01}
fluid: {density: 1000, sound_speed: 20, gravity: [0, 0, 0], artificial_viscosity: 0.1, density_diffusion: 0.1}
numerics: {kernel: KERNEL, particle_spacing: 0.01, h_over_dp: 1.3, cfl: 0.2}
geometry:
  fluid:
    - box: {min: [0, 0, 0], max: [0.1, 0.08, 0.1]}
)";

const char* kTank2D = R"(
name: tank_2d
dimension: 2
time: {end: 1.0, output_interval: 0.01}
fluid: {density: 1000, sound_speed: 15, gravity: [0, -9.81]}
numerics: {kernel: KERNEL, particle_spacing: 0.004, h_over_dp: 1.3, cfl: 0.2}
geometry:
  fluid:
    - box: {min: [0, 0], max: [0.06, 0.1]}
  walls:
    - tank: {min: [0, 0], max: [0.2, 0.15], layers: 3}
)";

const char* kTank3D = R"(
name: tank_3d
dimension: 3
time: {end: 1.0, output_interval: 0.01}
fluid: {density: 1000, sound_speed: 15, gravity: [0, 0, -9.81]}
numerics: {kernel: KERNEL, particle_spacing: 0.01, h_over_dp: 1.3, cfl: 0.2}
geometry:
  fluid:
    - box: {min: [0, 0, 0], max: [0.05, 0.04, 0.08]}
  walls:
    - tank: {min: [0, 0, 0], max: [0.12, 0.04, 0.1], layers: 3}
)";

SphCase load_case(std::string text, const std::string& kernel) {
  omp_set_num_threads(1);  // conservation does not depend on threads (test_determinism checks that); 1 is faster on a shared machine
  text.replace(text.find("KERNEL"), 6, kernel);
  return parse_sph_case(CaseNode::load_string(text, "inline_case.yaml"));
}

template <int D>
ParticleSet<D> perturbed(const SphCase& c, unsigned seed) {
  ParticleSet<D> p = build_particles<D>(c);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    for (int d = 0; d < D; ++d) p.v[i][d] = 0.2 * u(rng);
    p.rho[i] *= 1.0 + 0.005 * u(rng);  // unequal pressures and densities (mass stays rho0 dp^D)
  }
  return p;
}

template <int D>
void check_momentum_balance(const Solver<D>& s) {
  const auto& p = s.particles();
  Vec<D> sum = Vec<D>::Zero();
  double scale = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    sum += p.mass[i] * p.a[i];
    scale += p.mass[i] * p.a[i].norm();
  }
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(sum.norm() / scale, 1e-12) << "|sum m a| = " << sum.norm() << ", sum |m a| = " << scale;
}

// Fluid masses in id order, and their sum in id order (so that the sort order does not enter the sum).
template <int D>
std::vector<double> fluid_masses_by_id(const ParticleSet<D>& p) {
  std::vector<double> m(p.size(), -1.0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) m[static_cast<std::size_t>(p.id[i])] = p.mass[i];
  std::vector<double> out;
  for (double v : m)
    if (v >= 0) out.push_back(v);
  return out;
}

double sum_in_order(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s;
}

template <int D>
void run_fluid_only(const char* text, const std::string& kernel) {
  const SphCase c = load_case(text, kernel);
  Solver<D> s(c, perturbed<D>(c, 7));
  ASSERT_EQ(s.wall_count(), 0u);
  check_momentum_balance<D>(s);
  const auto m0 = fluid_masses_by_id<D>(s.particles());
  Vec<D> mom0 = Vec<D>::Zero();
  double mom_scale = 0;
  for (std::size_t i = 0; i < s.particles().size(); ++i) {
    mom0 += s.particles().mass[i] * s.particles().v[i];
    mom_scale += s.particles().mass[i] * s.particles().v[i].norm();
  }
  for (int k = 0; k < 50; ++k) {
    s.step(SimClock::to_ticks_floor(s.stable_time_step()));
    check_momentum_balance<D>(s);
  }
  const auto m1 = fluid_masses_by_id<D>(s.particles());
  ASSERT_EQ(m0.size(), m1.size());
  for (std::size_t i = 0; i < m0.size(); ++i) ASSERT_EQ(m0[i], m1[i]) << "particle id " << i;
  EXPECT_EQ(sum_in_order(m0), sum_in_order(m1));
  // Momentum: each step changes it by dt * sum m a = round-off.
  Vec<D> mom1 = Vec<D>::Zero();
  for (std::size_t i = 0; i < s.particles().size(); ++i) mom1 += s.particles().mass[i] * s.particles().v[i];
  EXPECT_LT((mom1 - mom0).norm() / mom_scale, 1e-11);
}

TEST(SolverConservation, MomentumBalanceAndMassFluidOnly2DCubic) { run_fluid_only<2>(kFluidOnly2D, "cubic_spline"); }
TEST(SolverConservation, MomentumBalanceAndMassFluidOnly2DWendland) { run_fluid_only<2>(kFluidOnly2D, "wendland_c2"); }
TEST(SolverConservation, MomentumBalanceAndMassFluidOnly3DCubic) { run_fluid_only<3>(kFluidOnly3D, "cubic_spline"); }
TEST(SolverConservation, MomentumBalanceAndMassFluidOnly3DWendland) { run_fluid_only<3>(kFluidOnly3D, "wendland_c2"); }

template <int D>
void run_with_walls(const char* text) {
  const SphCase c = load_case(text, "cubic_spline");
  Solver<D> s(c, build_particles<D>(c));
  ASSERT_GT(s.wall_count(), 0u);
  const std::size_t n_fluid = s.fluid_count();
  const auto m0 = fluid_masses_by_id<D>(s.particles());
  ASSERT_EQ(m0.size(), n_fluid);
  for (int k = 0; k < 50; ++k) s.step(SimClock::to_ticks_floor(s.stable_time_step()));
  EXPECT_EQ(s.fluid_count(), n_fluid);
  const auto m1 = fluid_masses_by_id<D>(s.particles());
  ASSERT_EQ(m1.size(), n_fluid);
  for (std::size_t i = 0; i < m0.size(); ++i) ASSERT_EQ(m0[i], m1[i]) << "particle id " << i;
  EXPECT_EQ(sum_in_order(m0), sum_in_order(m1));
}

TEST(SolverConservation, FluidMassExactWithGravityAndWalls2D) { run_with_walls<2>(kTank2D); }
TEST(SolverConservation, FluidMassExactWithGravityAndWalls3D) { run_with_walls<3>(kTank3D); }

// Diagnostics against brute force over all pairs: mean neighbour count (within 2h, self excluded, fluid
// particles) and kinetic energy.
TEST(SolverDiagnostics, MeanNeighboursAndKineticEnergyMatchBruteForce) {
  const SphCase c = load_case(kTank2D, "cubic_spline");
  Solver<2> s(c, perturbed<2>(c, 11));
  const auto& p = s.particles();
  const double s2 = 4 * c.h() * c.h();
  long long pairs = 0;
  std::size_t nf = 0;
  double ek = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    ++nf;
    ek += 0.5 * p.mass[i] * p.v[i].squaredNorm();
    for (std::size_t j = 0; j < p.size(); ++j) pairs += (i != j && (p.x[i] - p.x[j]).squaredNorm() < s2);
  }
  EXPECT_EQ(s.mean_neighbours(), static_cast<double>(pairs) / static_cast<double>(nf));
  EXPECT_NEAR(s.kinetic_energy(), ek, 1e-12 * ek);
  EXPECT_EQ(s.fluid_count(), nf);
}

// Initial state: fluid mass = rho_hydrostatic(depth) dp^D per particle, so the total is the integral of
// the Tait hydrostatic density over the column (FORMULAS.md 1), summed independently here.
TEST(SolverConservation, InitialHydrostaticMass2D) {
  const SphCase c = load_case(kTank2D, "cubic_spline");
  const auto p = build_particles<2>(c);
  const TaitEquationOfState eos(c.rho0, c.c0, c.gamma);
  const double dp = c.dp, H = 0.1;
  const int nx = static_cast<int>(std::lround(0.06 / dp)), ny = static_cast<int>(std::lround(H / dp));
  double expected = 0;
  for (int j = 0; j < ny; ++j) expected += nx * eos.hydrostatic_density(H - (j + 0.5) * dp, 9.81) * dp * dp;
  double total = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) {
      total += p.mass[i];
      ++n;
    }
  EXPECT_EQ(n, static_cast<std::size_t>(nx * ny));
  EXPECT_NEAR(total, expected, 1e-12 * expected);
}

}  // namespace

// Relaxation damping (issue 11, item 4), measured: one free particle, no forces, damping c. The two-step
// Verlet takes v^{n+1} from v^{n-1} and Solver::step multiplies it by exp(-c dt) once per step, so each
// of the two leapfrog chains loses exp(-c dt) per 2 dt: the velocity decays at c/2, not at the stated c (the FE's relaxation damps at c). This checks the
// known shortfall; the fix, exp(-c (dt_prev + dt)) on the Verlet steps, waits for the float cases to be
// re-validated with it (their relaxation durations were set at today's rate).
namespace {
// One free particle, no forces (no gravity, nothing within its support): every velocity change is the
// damping's. Returns the measured decay rate -ln(v/v0)/t over `steps` steps of 1e-4 s.
double measured_free_particle_damping(const std::string& extra_yaml, double relaxation_rate) {
  const std::string text = R"(
name: damping
dimension: 2
time: {end: 1.0, output_interval: 0.01}
fluid: {density: 1000, sound_speed: 20, gravity: [0, 0]}
numerics: {particle_spacing: 0.01}
geometry:
  domain: {min: [-0.1, -0.1], max: [0.1, 0.1]}
  fluid:
    - box: {min: [0, 0], max: [0.01, 0.01]}
)" + extra_yaml;
  const SphCase c = parse_sph_case(CaseNode::load_string(text, "damping.yaml"));
  Solver<2> s(c, build_particles<2>(c));
  EXPECT_EQ(s.particles().size(), 1u);
  // A slow drift (1 mm/s over 0.04 s: 0.04 mm) keeps the particle inside its zone.
  s.mutable_particles().v[0] = Vec<2>(1e-3, 0.0);
  s.mutable_particles().v_prev[0] = Vec<2>(1e-3, 0.0);
  if (relaxation_rate > 0) s.set_damping(relaxation_rate);
  const std::int64_t dt = SimClock::to_ticks_nearest(1e-4);
  const int steps = 400;
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(1);  // one particle: the parallel regions' start-up would be the whole cost
  for (int k = 0; k < steps; ++k) s.step(dt);
  omp_set_num_threads(threads_before);
  return -std::log(s.particles().v[0][0] / 1e-3) / (steps * 1e-4);
}
}  // namespace

// The relaxation damping decays a free particle's velocity as exp(-c t), the rate the case states. The
// two-step Verlet takes v^{n+1} from v^{n-1}, so the factor must span both steps: exp(-c dt) per step
// gave c/2 (0.5005 c measured before the fix, docs/notes/issue-11.md).
TEST(SolverRelaxation, DampingDecaysAtTheStatedRate) {
  const double rate = 10.0;
  const double measured = measured_free_particle_damping("", rate);
  EXPECT_NEAR(measured / rate, 1.0, 0.01) << "measured damping rate " << measured << " 1/s for c = " << rate;
}

// A particle at the far end of a damping zone (xi = 1) decays at the zone's strength, exp(-beta t).
TEST(SolverRelaxation, DampingZoneDecaysAtItsStrengthAtTheFarEnd) {
  const double beta = 4.0;
  // The zone runs from x = -0.1 to x = 0.005: the particle (x = 0.005) sits at its end, xi = 1.
  const double measured = measured_free_particle_damping(
      "damping_zones:\n  - {from: [-0.1, 0], to: [0.005, 0], strength: 4.0}\n", 0.0);
  EXPECT_NEAR(measured / beta, 1.0, 0.01) << "measured zone damping " << measured << " 1/s for strength " << beta;
}
