// Determinism: the particle state after N steps does not depend on the thread count, and a run restarted
// from a restart file continues bitwise identical to the uninterrupted run. Reference: the same run in
// another configuration (1 thread; no interruption), compared bit for bit in particle-id order.
#include <gtest/gtest.h>
#include <omp.h>
#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/restart_file.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/restart_io.hpp"
#include "wavestrike/sph/solver.hpp"

namespace {

namespace fs = std::filesystem;
using namespace wavestrike;
using namespace wavestrike::sph;
using common::SimClock;

// A small dam break (2D): a 0.05 x 0.1 column in a 0.2 x 0.15 tank, dp = 2.5 mm.
const char* kDamBreak2D = R"(
name: small_dambreak_2d
dimension: 2
time: {end: 0.012, output_interval: 0.001, fields_interval: 0.004, restart_interval: 0.004}
fluid: {density: 1000, sound_speed: 15, gravity: [0, -9.81], artificial_viscosity: 0.02, density_diffusion: 0.1}
numerics: {kernel: cubic_spline, particle_spacing: 0.0025, h_over_dp: 1.3, cfl: 0.2}
geometry:
  domain: {min: [-0.02, -0.02], max: [0.22, 0.2]}
  fluid:
    - box: {min: [0, 0], max: [0.05, 0.1]}
  walls:
    - tank: {min: [0, 0], max: [0.2, 0.15], layers: 3, open_top: true}
)";

// A small 3D dam break with the Wendland kernel and a moving wall (piston), so that the wall-motion path
// is covered too.
const char* kDamBreak3D = R"(
name: small_dambreak_3d
dimension: 3
time: {end: 0.01, output_interval: 0.001}
fluid: {density: 1000, sound_speed: 12, gravity: [0, 0, -9.81]}
numerics: {kernel: wendland_c2, particle_spacing: 0.008, h_over_dp: 1.3, cfl: 0.2}
motions:
  piston: {type: sinusoidal, amplitude: [0.005, 0, 0], period: 0.5}
geometry:
  fluid:
    - box: {min: [0, 0, 0], max: [0.048, 0.04, 0.072]}
  walls:
    - tank: {min: [0, 0, 0], max: [0.12, 0.04, 0.09], layers: 2}
    - box: {min: [0.09, 0.0, 0.0], max: [0.1, 0.04, 0.08]}
      motion: piston
)";

std::string test_dir(const std::string& name) {
  const std::string d = std::string(WAVESTRIKE_TEST_OUT) + "/" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

SphCase parse(const char* text, const std::string& file = "inline_case.yaml") {
  return parse_sph_case(common::CaseNode::load_string(text, file));
}

// The state that must be reproduced: x, v, rho (and a, drho, the rates of the step) by particle id.
struct State {
  std::vector<std::uint64_t> bits;
  std::int64_t ticks = 0, step = 0;
};

template <int D>
State state_of(const Solver<D>& s) {
  const auto& p = s.particles();
  const std::size_t n = p.size();
  const std::size_t per = 4 * D + 2;
  State st;
  st.bits.assign(n * per, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto id = static_cast<std::size_t>(p.id[i]);
    EXPECT_LT(id, n);
    std::vector<double> v;
    for (int d = 0; d < D; ++d) v.push_back(p.x[i][d]);
    for (int d = 0; d < D; ++d) v.push_back(p.v[i][d]);
    for (int d = 0; d < D; ++d) v.push_back(p.a[i][d]);
    for (int d = 0; d < D; ++d) v.push_back(p.v_prev[i][d]);
    v.push_back(p.rho[i]);
    v.push_back(p.drho[i]);
    std::memcpy(&st.bits[id * per], v.data(), per * sizeof(double));
  }
  st.ticks = s.clock().ticks();
  st.step = s.clock().step();
  return st;
}

template <int D>
void advance(Solver<D>& s, int steps) {
  for (int k = 0; k < steps; ++k) s.step(SimClock::to_ticks_floor(s.stable_time_step()));
}

template <int D>
State run_with_threads(const SphCase& c, int threads, int steps) {
  omp_set_num_threads(threads);
  Solver<D> s(c, build_particles<D>(c));
  advance<D>(s, steps);
  return state_of<D>(s);
}

void expect_same(const State& a, const State& b) {
  EXPECT_EQ(a.ticks, b.ticks);
  EXPECT_EQ(a.step, b.step);
  ASSERT_EQ(a.bits.size(), b.bits.size());
  std::size_t differ = 0, first = a.bits.size();
  for (std::size_t k = 0; k < a.bits.size(); ++k)
    if (a.bits[k] != b.bits[k]) {
      ++differ;
      first = std::min(first, k);
    }
  EXPECT_EQ(differ, 0u) << "first differing value at index " << first;
}

class Determinism : public ::testing::Test {
 protected:
  void TearDown() override { omp_set_num_threads(saved_); }
  int saved_ = omp_get_max_threads();
};

TEST_F(Determinism, ThreadCountIndependent2D) {
  const SphCase c = parse(kDamBreak2D);
  const State one = run_with_threads<2>(c, 1, 200);
  const State two = run_with_threads<2>(c, 2, 200);
  const State three = run_with_threads<2>(c, 3, 200);  // uneven split of the cells
  expect_same(one, two);
  expect_same(one, three);
  EXPECT_EQ(one.step, 200);
}

TEST_F(Determinism, ThreadCountIndependent3D) {
  const SphCase c = parse(kDamBreak3D);
  const State one = run_with_threads<3>(c, 1, 200);
  const State two = run_with_threads<3>(c, 2, 200);
  expect_same(one, two);
}

template <int D>
void restart_continues_bitwise(const char* text, const std::string& dir_name) {
  const SphCase c = parse(text);
  omp_set_num_threads(2);
  Solver<D> full(c, build_particles<D>(c));
  advance<D>(full, 200);
  const State expected = state_of<D>(full);

  const std::string dir = test_dir(dir_name);
  Solver<D> first(c, build_particles<D>(c));
  advance<D>(first, 100);
  write_restart<D>(first, dir + "/restart.h5", "transient");
  EXPECT_FALSE(fs::exists(dir + "/restart.h5.tmp"));
  EXPECT_EQ(restart_dimension(dir + "/restart.h5"), D);
  Solver<D> resumed = read_restart<D>(c, dir + "/restart.h5");
  expect_same(state_of<D>(first), state_of<D>(resumed));  // the file holds the whole state
  EXPECT_EQ(resumed.previous_dt(), first.previous_dt());
  EXPECT_EQ(resumed.stable_time_step(), first.stable_time_step());
  advance<D>(resumed, 100);
  expect_same(expected, state_of<D>(resumed));
  EXPECT_EQ(resumed.clock().step(), 200);
}

TEST_F(Determinism, RestartAtStep100ContinuesBitwise2D) { restart_continues_bitwise<2>(kDamBreak2D, "restart_2d"); }
TEST_F(Determinism, RestartAtStep100ContinuesBitwise3D) { restart_continues_bitwise<3>(kDamBreak3D, "restart_3d"); }

TEST_F(Determinism, RestartOfTheWrongDimensionIsRejected) {
  const std::string dir = test_dir("restart_dim");
  const SphCase c2 = parse(kDamBreak2D);
  Solver<2> s(c2, build_particles<2>(c2));
  write_restart<2>(s, dir + "/r2.h5", "transient");
  EXPECT_THROW(read_restart<3>(parse(kDamBreak3D), dir + "/r2.h5"), std::runtime_error);
}

// BUG (sph/src/restart_io.cpp, read_restart()): restart_io.hpp promises to throw "when it does not fit the
// case (dimension, particle count)", but only the dimension (and the wall-motion indices) are checked. A
// restart file of another case of the same dimension (here: a different particle spacing, so a different
// particle count) is loaded silently and the run continues with the wrong particles, masses and spacing.
// Fix: after reading `n`, compare it with the particle count the case builds and with the case name, e.g.
//   if (r.text("case") != c.name) throw std::runtime_error(path + ": restart file is of case '" + ... + "'");
//   const std::size_t expected = build_particles<D>(c).size();
//   if (n != expected) throw std::runtime_error(path + ": restart file has " + std::to_string(n) +
//                                               " particles but the case builds " + std::to_string(expected));
// (run_case() already turns a std::runtime_error from read_restart into exit code 2 before writing anything.)
TEST_F(Determinism, RestartOfAnotherCaseIsRejected) {
  const std::string dir = test_dir("restart_other_case");
  const SphCase a = parse(kDamBreak2D);
  Solver<2> s(a, build_particles<2>(a));
  write_restart<2>(s, dir + "/r.h5", "transient");
  std::string other = kDamBreak2D;
  other.replace(other.find("particle_spacing: 0.0025"), 24, "particle_spacing: 0.004");
  const SphCase b = parse(other.c_str());
  ASSERT_NE(build_particles<2>(b).size(), s.particles().size());
  EXPECT_THROW(read_restart<2>(b, dir + "/r.h5"), std::runtime_error);
}

// ---- end to end, through the program ----

std::string exe() {
  const char* e = std::getenv("WAVESTRIKE_SPH_EXE");
  return e && *e ? e : WAVESTRIKE_SPH_EXE_DEFAULT;
}

int run(const std::string& args, const std::string& log) {
  const std::string cmd = "'" + exe() + "' " + args + " > '" + log + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

void expect_same_restart(const std::string& a, const std::string& b) {
  const auto ra = common::RestartData::read(a), rb = common::RestartData::read(b);
  EXPECT_EQ(ra.integer_scalar("ticks"), rb.integer_scalar("ticks"));
  EXPECT_EQ(ra.integer_scalar("step"), rb.integer_scalar("step"));
  const auto& ida = ra.integer_array("id");
  const auto& idb = rb.integer_array("id");
  ASSERT_EQ(ida.size(), idb.size());
  // Both were sorted by cell from the same state, but compare by id to not depend on it.
  std::vector<std::size_t> pos_b(idb.size());
  for (std::size_t k = 0; k < idb.size(); ++k) pos_b[static_cast<std::size_t>(idb[k])] = k;
  for (const char* name : {"x", "v", "rho"}) {
    const auto& va = ra.real_array(name);
    const auto& vb = rb.real_array(name);
    ASSERT_EQ(va.size(), vb.size()) << name;
    const std::size_t per = va.size() / ida.size();
    std::size_t differ = 0;
    for (std::size_t k = 0; k < ida.size(); ++k)
      for (std::size_t d = 0; d < per; ++d)
        differ += std::memcmp(&va[k * per + d], &vb[pos_b[static_cast<std::size_t>(ida[k])] * per + d],
                              sizeof(double)) != 0;
    EXPECT_EQ(differ, 0u) << name;
  }
}

TEST(ProgramEndToEnd, MaxStepsAndRestartThroughTheProgram) {
  const std::string dir = test_dir("program");
  const std::string case_file = dir + "/case.yaml";
  { std::ofstream(case_file) << kDamBreak2D; }
  const std::string args = "'" + case_file + "' --no-plots --threads 2 --out ";

  // A: 200 steps only.
  ASSERT_EQ(run(args + "'" + dir + "/A' --max-steps 200", dir + "/A.log"), 0);
  const auto sa = read_json(dir + "/A/summary.json");
  EXPECT_EQ(sa["status"], "ok");
  EXPECT_EQ(sa["steps"].get<long long>(), 200);
  EXPECT_TRUE(fs::exists(dir + "/A/history.csv"));
  EXPECT_TRUE(fs::exists(dir + "/A/particles.xdmf"));
  const auto ra = common::RestartData::read(dir + "/A/restart.h5");
  EXPECT_EQ(ra.integer_scalar("step"), 200);

  // U: the uninterrupted run to time.end (about 280 steps); B: a run restarted from A's step 200.
  ASSERT_EQ(run(args + "'" + dir + "/U'", dir + "/U.log"), 0);
  const auto su = read_json(dir + "/U/summary.json");
  EXPECT_EQ(su["status"], "ok");
  ASSERT_GT(su["steps"].get<long long>(), 200) << "the case should run past step 200";
  ASSERT_EQ(run(args + "'" + dir + "/B' --restart '" + dir + "/A/restart.h5'", dir + "/B.log"), 0);
  const auto sb = read_json(dir + "/B/summary.json");
  EXPECT_EQ(sb["status"], "ok");
  EXPECT_EQ(sb["steps"].get<long long>() + 200, su["steps"].get<long long>());
  EXPECT_EQ(sb["t_end"].get<double>(), su["t_end"].get<double>());
  expect_same_restart(dir + "/U/restart.h5", dir + "/B/restart.h5");

  // The same run on 1 thread ends in the same state as on 2.
  ASSERT_EQ(run("'" + case_file + "' --no-plots --threads 1 --out '" + dir + "/U1'", dir + "/U1.log"), 0);
  expect_same_restart(dir + "/U/restart.h5", dir + "/U1/restart.h5");
}

}  // namespace

namespace {

// BUG (sph/src/run.cpp:171, summary["numerics"]): summary.json reports
//   "time_integration": "kick-drift-kick velocity Verlet"
// but the solver integrates with the two-step Verlet scheme of DualSPHysics (solver.hpp explains that
// kick-drift-kick is unstable here and was replaced). The machine-readable record of the run is wrong.
// Fix: `{"time_integration", "two-step Verlet (Crespo et al. 2015), Euler step every 40 steps"}`.
TEST(ProgramEndToEnd, SummaryNamesTheTimeIntegrationUsed) {
  const std::string dir = test_dir("program_summary");
  const std::string case_file = dir + "/case.yaml";
  { std::ofstream(case_file) << kDamBreak2D; }
  ASSERT_EQ(run("'" + case_file + "' --no-plots --max-steps 1 --out '" + dir + "/S'", dir + "/S.log"), 0);
  const auto s = read_json(dir + "/S/summary.json");
  const std::string ti = s["numerics"]["time_integration"];
  EXPECT_NE(ti.find("two-step Verlet"), std::string::npos) << ti;
}

}  // namespace
