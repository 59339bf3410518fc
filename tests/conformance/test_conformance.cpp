// The structure back-end conformance suite (issue 14): one set of tests that every back end passes, each
// a real coupled job (`wavestrike run`) with the back end and a fluid stand-in that applies a known held
// force (probe_sph_main.cpp), compared with closed forms:
//   - the handshake declares the interface nodes (ids, tributary areas, initial positions);
//   - a free body of mass M under a held force F on each of its N nodes moves as x0 + (N F / M) t^2 / 2;
//   - a rigid body falls as x0 - g t^2 / 2 under gravity alone;
//   - with a fixed n_sub of 7 (uneven sub-steps: 1e-4 s / 7 is not a whole number of ticks) every window
//     ends exactly on its end (the runner checks the back end's clock each window) and the fall is the same;
//   - a job resumed from a restart written half-way continues the uninterrupted job, bitwise;
//   - a solver failure (the back end's own: an overflowing force, or a failure the fixture asks for) stops
//     the job naming the FE rank and the back end's reason;
//   - bad input in the back end's section is refused before the job starts (exit 2, file:line:key, no files).
// The tolerances: a force held constant over each window is a constant acceleration, which the central
// difference / velocity Verlet integrators of these back ends reproduce exactly in exact arithmetic, so
// the comparison allows rounding only: 1e-9 of the displacement (about 1e5 ulp over ~1000 steps) + 1e-12 m.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "job_runner.hpp"

namespace {
using namespace wavestrike::test;

/// One back end as the suite drives it: the structure section of a free 2D body of total mass M, its
/// interface, its bad input and what its failure looks like.
struct Fixture {
  std::string name;
  /// Structure section (YAML, starting "structure:") of a body of total mass `mass` whose interface nodes lie
  /// around (0.5, 1.0); `gravity` the y component. `extra` goes into the back end's own mapping (bad input).
  std::function<std::string(double mass, double gravity, const std::string& extra)> structure;
  std::size_t nodes;          ///< interface nodes of that body
  double wetted_area;         ///< sum of their tributary areas, m^2 per metre
  std::string failure_extra;  ///< into its own section: make it fail (empty: the overflowing force does)
  std::string failure_reason; ///< a fragment of the reason it gives
  /// The velocities it sends are the central difference's mid-step ones, v^{n-1/2} (wavestrike-fe:
  /// Solver::velocities): under a constant acceleration they are exactly v0 + a (t - h/2), h the last
  /// sub-step. false: velocities at t, exactly v0 + a t.
  bool mid_step_velocity = false;
};

void PrintTo(const Fixture& f, std::ostream* os) { *os << f.name; }

std::string fmt_real(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

#ifdef WAVESTRIKE_HAVE_CCX
/// A CalculiX deck of a free elastic block 0.1 m x 0.1 m around (0.5, 1.0), a plane-strain slab of one
/// C3D8 element 1 m across z (u_z = 0 on all nodes): mass `mass` kg per metre, gravity `gravity` along y,
/// explicit dynamics with NLGEOM over a period of 1 s (longer than every job here), zero *CLOAD entries on
/// the interface set NALL (all 8 nodes: 4 twins, the outline 0.4 m long). A free body translating
/// uniformly has no strain, so it moves as the closed forms whatever the material.
std::string ccx_block_deck(double mass, double gravity) {
  const std::string dir = std::string(WAVESTRIKE_TEST_TMP) + "/calculix_decks";
  std::filesystem::create_directories(dir);
  std::string grav;
  if (gravity != 0)
    grav = "*DLOAD\nEALL, GRAV, " + fmt_real(std::abs(gravity)) + ", 0., " + (gravity < 0 ? "-1." : "1.") + ", 0.\n";
  const std::string text =
      "*HEADING\nwavestrike conformance: a free elastic block (plane-strain slab of one C3D8)\n"
      "*NODE, NSET=NALL\n1, 0.45, 0.95, 0.\n2, 0.55, 0.95, 0.\n3, 0.55, 1.05, 0.\n4, 0.45, 1.05, 0.\n"
      "5, 0.45, 0.95, 1.\n6, 0.55, 0.95, 1.\n7, 0.55, 1.05, 1.\n8, 0.45, 1.05, 1.\n"
      "*ELEMENT, TYPE=C3D8, ELSET=EALL\n1, 1, 2, 3, 4, 5, 6, 7, 8\n"
      "*MATERIAL, NAME=BLOCK\n*ELASTIC\n1.0e6, 0.3\n*DENSITY\n" + fmt_real(mass / 0.01) + "\n"
      "*SOLID SECTION, ELSET=EALL, MATERIAL=BLOCK\n*BOUNDARY\nNALL, 3, 3\n"
      "*STEP, NLGEOM, INC=100000000\n*DYNAMIC, EXPLICIT\n1.0e-4, 1.0\n"
      "*CLOAD\nNALL, 1, 0.\nNALL, 2, 0.\n" + grav +
      "*NODE FILE, FREQUENCY=100\nU, V\n*END STEP\n";
  std::ostringstream name;
  name << dir << "/block_" << std::hash<std::string>{}(text) << ".inp";
  if (!std::filesystem::exists(name.str())) std::ofstream(name.str()) << text;
  return name.str();
}
#endif

const std::vector<Fixture>& fixtures() {
  static const std::vector<Fixture> all = {
      {"fe",
       [](double mass, double /*gravity: the top-level key, which the FE inherits*/, const std::string& extra) {
         // A rigid square of side 0.1 m, nodes at most 0.025 m apart on its outline (0.02 m: 20), gravity
         // from the top.
         return "structure:\n  backend: fe\n  case: conformance_body\n  time: {max_step: 1.0e-4}\n" + extra +
                "  parts:\n    - name: body\n      type: rigid\n      shape:\n"
                "        polygon: {points: [[0.45, 0.95], [0.55, 0.95], [0.55, 1.05], [0.45, 1.05]], "
                "node_spacing: 0.025}\n      mass: " +
                fmt_real(mass) + "\n";
       },
       20, 0.4, "", "non-finite position", true},
      {"fake",
       [](double mass, double g, const std::string& extra) {
         return "structure:\n  backend: fake\n  fake:\n    dim: 2\n    nodes: 4\n    origin: [0.45, 1.0]\n"
                "    spacing: [0.025, 0.0]\n    area: 0.025\n    dt: 1.0e-4\n    mass: " +
                fmt_real(mass / 4) + "\n    gravity: [0.0, " + fmt_real(g) + "]\n" + (extra.empty() ? "" : "  " + extra);
       },
       4, 0.1, "  fail_at: 2.0e-4\n", "the fake solver failed as the case asked"},
      {"c_example",
       [](double mass, double g, const std::string& extra) {
         return "structure:\n  backend: c_example\n  c_example:\n    dim: 2\n    nodes: 4\n    origin: [0.45, 1.0]\n"
                "    spacing: [0.025, 0.0]\n    area: 0.025\n    dt: 1.0e-4\n    mass: " +
                fmt_real(mass / 4) + "\n    gravity: [0.0, " + fmt_real(g) + "]\n" + (extra.empty() ? "" : "  " + extra);
       },
       4, 0.1, "  fail_at: 2.0e-4\n", "the point-mass solver failed as the case asked"},
#ifdef WAVESTRIKE_HAVE_CCX
      {"calculix",
       [](double mass, double g, const std::string& extra) {
         return "structure:\n  backend: calculix\n  deck: " + ccx_block_deck(mass, g) + "\n  interface: NALL\n" + extra;
       },
       4, 0.4, "", "non-finite position", false},
#endif
  };
  return all;
}

struct Job {
  double mass = 2.0, gravity = 0.0, end = 0.02;
  double fx = 0.0, fy = 0.0;
  long long force_from_window = 0;
  std::string n_sub = "auto";
  std::string extra;  ///< into the back end's own section
};

std::string case_text(const Fixture& f, const Job& j) {
  return "name: conformance_" + f.name + "\ndimension: 2\ngravity: [0, " + fmt_real(j.gravity) + "]\ntime: {end: " +
         fmt_real(j.end) + ", output_interval: " + fmt_real(j.end / 4) + "}\n" +
         "conformance_sph: {dt: 1.0e-4, force: [" + fmt_real(j.fx) + ", " + fmt_real(j.fy) +
         "], force_from_window: " + std::to_string(j.force_from_window) + "}\n" + f.structure(j.mass, j.gravity, j.extra) +
         "coupling: {n_sub: " + j.n_sub + ", window_timeout_s: 20}\n";
}

JobResult launch(const std::string& case_file, const std::string& out, const std::string& more = "") {
  return run_command(std::string(WAVESTRIKE_LAUNCHER_EXE) + " run " + case_file + " --out " + out +
                     " --sph-program " + WAVESTRIKE_CONFORMANCE_SPH_EXE + " --timeout 60 " + more);
}

/// The rows of states.csv: window, phase, t_ticks, then x (n*2) and v (n*2).
struct State {
  long long window = 0, t_ticks = 0;
  int phase = 1;
  std::vector<double> x, v;
};

std::vector<State> read_states(const std::string& file, std::size_t nodes) {
  std::ifstream in(file);
  std::vector<State> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> vals;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) vals.push_back(std::stod(cell));
    if (vals.size() != 3 + 4 * nodes) throw std::runtime_error(file + ": a row of " + std::to_string(vals.size()) + " values");
    State s;
    s.window = static_cast<long long>(vals[0]);
    s.phase = static_cast<int>(vals[1]);
    s.t_ticks = static_cast<long long>(vals[2]);
    s.x.assign(vals.begin() + 3, vals.begin() + 3 + 2 * nodes);
    s.v.assign(vals.begin() + 3 + 2 * nodes, vals.end());
    rows.push_back(std::move(s));
  }
  return rows;
}

constexpr double kTick = 1e-12;

class Conformance : public ::testing::TestWithParam<Fixture> {
 protected:
  std::string dir(const std::string& test) { return test_dir(GetParam().name + "_" + test); }

  /// Runs `j` and checks every recorded state against x0 + v0 t + a t^2 / 2, v0 + a t.
  void expect_constant_acceleration(const std::string& test, const Job& j, double ax, double ay, int n_sub = 1) {
    const Fixture& f = GetParam();
    const std::string d = dir(test);
    const std::string c = write_file(d + "/case.yaml", case_text(f, j));
    const JobResult r = launch(c, d + "/out");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto rows = read_states(d + "/out/sph/states.csv", f.nodes);
    ASSERT_GT(rows.size(), 10u);
    const State& s0 = rows.front();
    ASSERT_EQ(s0.t_ticks, 0);
    // The last sub-step of a 1e-4 s window cut in n_sub: its end minus floor((n_sub - 1) dt / n_sub) ticks.
    const long long dt_ticks = 100'000'000;
    const double h_last = static_cast<double>(dt_ticks - (n_sub - 1) * dt_ticks / n_sub) * kTick;
    double worst = 0;
    for (const State& s : rows) {
      const double t = static_cast<double>(s.t_ticks) * kTick;
      const double t_v = f.mid_step_velocity && s.t_ticks > 0 ? t - 0.5 * h_last : t;
      for (std::size_t i = 0; i < f.nodes; ++i) {
        const double a[2] = {ax, ay};
        for (int k = 0; k < 2; ++k) {
          const double disp = 0.5 * a[k] * t * t;
          const double x_ref = s0.x[2 * i + k] + s0.v[2 * i + k] * t + disp;
          const double v_ref = s0.v[2 * i + k] + a[k] * t_v;
          const double tol_x = 1e-9 * std::abs(disp) + 1e-12, tol_v = 1e-9 * std::abs(a[k] * t_v) + 1e-12;
          EXPECT_NEAR(s.x[2 * i + k], x_ref, tol_x) << "node " << i << " axis " << k << " t = " << t;
          EXPECT_NEAR(s.v[2 * i + k], v_ref, tol_v) << "node " << i << " axis " << k << " t = " << t;
          worst = std::max(worst, std::abs(s.x[2 * i + k] - x_ref));
        }
      }
    }
    const double t_last = static_cast<double>(rows.back().t_ticks) * kTick;
    std::printf("[%s] %s: %zu states to t = %.6g s, largest position error %.3g m (displacement %.4g, %.4g m)\n",
                f.name.c_str(), test.c_str(), rows.size(), t_last, worst, 0.5 * ax * t_last * t_last,
                0.5 * ay * t_last * t_last);
    last_dir_ = d;
  }
  std::string last_dir_;
};

TEST_P(Conformance, HandshakeDeclaresTheInterfaceNodes) {
  const Fixture& f = GetParam();
  const std::string d = dir("handshake");
  const std::string c = write_file(d + "/case.yaml", case_text(f, Job{}));
  const JobResult r = launch(c, d + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto setup = read_json(d + "/out/sph/setup.json");
  EXPECT_EQ(setup["dim"], 2);
  const auto ids = setup["node_ids"].get<std::vector<long long>>();
  ASSERT_EQ(ids.size(), f.nodes);
  EXPECT_EQ(std::set<long long>(ids.begin(), ids.end()).size(), ids.size()) << "ids must be unique";
  double area = 0;
  for (double a : setup["node_areas"].get<std::vector<double>>()) {
    EXPECT_GT(a, 0.0);
    area += a;
  }
  EXPECT_NEAR(area, f.wetted_area, 1e-12) << "the tributary areas sum to the wetted length x 1 m";
  // The state of the first window is the one the handshake declared.
  const auto rows = read_states(d + "/out/sph/states.csv", f.nodes);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.front().x, setup["initial_positions"].get<std::vector<double>>());
  const auto fe = read_json(d + "/out/fe/summary.json");
  EXPECT_EQ(fe["status"], "ok");
  EXPECT_EQ(fe["coupled"], true);
  EXPECT_EQ(fe["windows"], 200);  // 0.02 s / 1e-4 s
}

TEST_P(Conformance, HeldForceAcceleratesAFreeMassAsFOverM) {
  Job j;
  j.fx = 3.0;
  j.fy = -2.0;
  j.end = 0.05;
  const double n = static_cast<double>(GetParam().nodes);
  expect_constant_acceleration("held_force", j, n * j.fx / j.mass, n * j.fy / j.mass);
}

TEST_P(Conformance, RigidBodyFallsAsGTSquaredOverTwo) {
  Job j;
  j.gravity = -9.81;
  j.end = 0.1;
  expect_constant_acceleration("free_fall", j, 0.0, j.gravity);
}

TEST_P(Conformance, FixedSubSteppingEndsEveryWindowOnItsEnd) {
  Job j;
  j.gravity = -9.81;
  j.end = 0.05;
  j.n_sub = "7";
  expect_constant_acceleration("n_sub_7", j, 0.0, j.gravity, 7);
  const auto fe = read_json(last_dir_ + "/out/fe/summary.json");
  EXPECT_EQ(fe["windows"], 500);
  EXPECT_EQ(fe["sub_steps"], 7 * 500);
  EXPECT_EQ(fe["mean_n_sub"], 7.0);
}

TEST_P(Conformance, ResumedRunContinuesTheSameRun) {
  const Fixture& f = GetParam();
  Job j;
  j.gravity = -9.81;
  j.fx = 1.5;
  j.end = 0.04;
  const std::string d = dir("resume");
  const std::string full = write_file(d + "/full.yaml", case_text(f, j));
  ASSERT_EQ(launch(full, d + "/full").exit_code, 0);
  Job half = j;
  half.end = 0.02;
  // The first half as its own job (it writes its restart files at its end), then the second half resumed
  // from them with the full case.
  const std::string first = write_file(d + "/first.yaml", case_text(f, half));
  const JobResult r1 = launch(first, d + "/first");
  ASSERT_EQ(r1.exit_code, 0) << r1.output;
  ASSERT_TRUE(std::filesystem::exists(d + "/first/fe/restart.h5.json"));
  const JobResult r2 = run_command(std::string(WAVESTRIKE_LAUNCHER_EXE) + " run " + full + " --out " + d +
                                   "/second --resume " + d + "/first --sph-program " + WAVESTRIKE_CONFORMANCE_SPH_EXE +
                                   " --timeout 60");
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  const auto a = read_states(d + "/full/sph/states.csv", f.nodes);
  const auto b = read_states(d + "/second/sph/states.csv", f.nodes);
  ASSERT_FALSE(b.empty());
  EXPECT_EQ(b.front().t_ticks, 20'000'000'000LL) << "the resumed job starts where the first half ended";
  std::size_t compared = 0;
  for (const State& s : b)
    for (const State& u : a)
      if (u.t_ticks == s.t_ticks) {
        EXPECT_EQ(s.x, u.x) << "t = " << s.t_ticks * kTick;
        EXPECT_EQ(s.v, u.v) << "t = " << s.t_ticks * kTick;
        ++compared;
      }
  EXPECT_EQ(compared, b.size()) << "every state of the resumed job has its twin in the uninterrupted one";
  EXPECT_EQ(compared, 200u);
}

TEST_P(Conformance, SolverFailureEndsTheJobWithItsReason) {
  const Fixture& f = GetParam();
  Job j;
  j.fy = 1e308;  // the FE's sum over the nodes overflows (the fixture's own failure may come first)
  j.force_from_window = 3;
  j.extra = f.failure_extra;
  const std::string d = dir("failure");
  const std::string c = write_file(d + "/case.yaml", case_text(f, j));
  const JobResult r = launch(c, d + "/out");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("wavestrike-coupling: fe rank 0, window"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(f.failure_reason), std::string::npos) << r.output;
  EXPECT_EQ(read_json(d + "/out/summary.json")["status"], "failed");
}

TEST_P(Conformance, BadInputIsRefusedBeforeTheJobStarts) {
  const Fixture& f = GetParam();
  Job j;
  j.extra = "  bogus_key: 1\n";
  const std::string d = dir("bad_input");
  const std::string c = write_file(d + "/case.yaml", case_text(f, j));
  const JobResult r = launch(c, d + "/out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--check refused the case"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("case.yaml:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bogus_key"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(d + "/out")) << "nothing is written before the job starts";
}

INSTANTIATE_TEST_SUITE_P(Backends, Conformance, ::testing::ValuesIn(fixtures()),
                         [](const ::testing::TestParamInfo<Fixture>& i) { return i.param.name; });

}  // namespace
