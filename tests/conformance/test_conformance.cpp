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

#ifdef WAVESTRIKE_HAVE_CCX
/// Rows of a CSV file as numbers, after `skip` header lines.
std::vector<std::vector<double>> read_csv_rows(const std::string& file, int skip = 1) {
  std::ifstream in(file);
  std::string line;
  for (int k = 0; k < skip; ++k) std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> vals;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) vals.push_back(std::stod(cell));
    rows.push_back(std::move(vals));
  }
  return rows;
}

// CalculiX's energies through the seam: a free elastic block (the suite's plane-strain slab of one C3D8,
// 1 m across z) whose upper nodes start at +v and lower nodes at -v along y (*INITIAL CONDITIONS,
// TYPE=VELOCITY; no load, no gravity) vibrates in its stretching mode. Conservation law: kinetic +
// internal energy stays the initial kinetic energy, (1/2) M v^2 per metre (ccx's explicit dynamics lumps
// the mass on the nodes, and every node moves at |v|). The explicit central difference conserves a
// shadow energy, not this one exactly: the tolerance 1 % allows its O((omega h)^2) oscillation (here
// omega h ~ 0.1); the run must also turn most of the energy into strain (a stalled block would pass).
// History (docs/notes/issue-14.md, Sessions 4 and 5): with ccx's own energy[1], the kinetic energy of the
// consistent mass matrix (a third of the lumped one for this linear velocity field, while ccx's explicit
// dynamics integrates with the lumped masses), the largest |KE + IE - E0| / E0 was 0.671. wavestrike-ccx now
// computes the kinetic energy from the lumped masses ccx integrates with (hook wavestrike_ccx_mass: adb by
// equation), and the conservation law is the check. The deck's ALPHA=0.: ccx's default alpha -0.05 makes its
// explicit scheme's gamma 0.5 - alpha = 0.55 (nonlingeo.c), a numerically dissipative one (with it KE + IE fell
// steadily, to 0.980 E0 at 0.2 s; largest |KE + IE - E0| / E0 0.026); alpha 0 is the central difference, whose
// shadow energy this is (measured: 0.0067).
TEST(CalculixEnergies, VibratingBlockConservesKineticPlusInternalEnergy) {
  const double mass = 2.0, v0 = 0.1;  // kg per metre, m/s
  const std::string d = test_dir("calculix_energies");
  const std::string deck = write_file(
      d + "/block.inp",
      "*HEADING\nwavestrike conformance: a vibrating elastic block (plane-strain slab of one C3D8)\n"
      "*NODE, NSET=NALL\n1, 0.45, 0.95, 0.\n2, 0.55, 0.95, 0.\n3, 0.55, 1.05, 0.\n4, 0.45, 1.05, 0.\n"
      "5, 0.45, 0.95, 1.\n6, 0.55, 0.95, 1.\n7, 0.55, 1.05, 1.\n8, 0.45, 1.05, 1.\n"
      "*NSET, NSET=LOWER\n1, 2, 5, 6\n*NSET, NSET=UPPER\n3, 4, 7, 8\n"
      "*ELEMENT, TYPE=C3D8, ELSET=EALL\n1, 1, 2, 3, 4, 5, 6, 7, 8\n"
      "*MATERIAL, NAME=BLOCK\n*ELASTIC\n1.0e6, 0.3\n*DENSITY\n" + fmt_real(mass / 0.01) + "\n"
      "*SOLID SECTION, ELSET=EALL, MATERIAL=BLOCK\n*BOUNDARY\nNALL, 3, 3\n"
      "*INITIAL CONDITIONS, TYPE=VELOCITY\nUPPER, 2, " + fmt_real(v0) + "\nLOWER, 2, " + fmt_real(-v0) + "\n"
      "*STEP, NLGEOM, INC=100000000\n*DYNAMIC, EXPLICIT, ALPHA=0.\n1.0e-4, 1.0\n"
      "*CLOAD\nNALL, 1, 0.\nNALL, 2, 0.\n*EL PRINT, ELSET=EALL, FREQUENCY=100000\nELSE, ELKE\n*END STEP\n");
  const std::string c = write_file(
      d + "/case.yaml", "name: conformance_calculix_energies\ndimension: 2\ngravity: [0, 0]\n"
                        "time: {end: 0.2, output_interval: 0.001}\nconformance_sph: {dt: 1.0e-4, force: [0, 0]}\n"
                        "structure:\n  backend: calculix\n  deck: " + deck + "\n  interface: NALL\n"
                        "coupling: {n_sub: auto, window_timeout_s: 20}\n");
  const JobResult r = launch(c, d + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = read_csv_rows(d + "/out/fe/energies.csv");  // t, kinetic, internal, external_work
  ASSERT_GT(rows.size(), 100u);
  const double e0 = 0.5 * mass * v0 * v0;
  EXPECT_TRUE(std::isnan(rows.front()[1])) << "t = 0: before ccx's first increment its energies are unknown";
  double worst = 0, most_internal = 0;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const auto& row = rows[k];
    ASSERT_EQ(row.size(), 4u);
    EXPECT_TRUE(std::isfinite(row[1]) && std::isfinite(row[2])) << "t = " << row[0];
    EXPECT_NEAR(row[1] + row[2], e0, 0.01 * e0) << "t = " << row[0];
    worst = std::max(worst, std::abs(row[1] + row[2] - e0) / e0);
    most_internal = std::max(most_internal, row[2] / e0);
  }
  EXPECT_GE(most_internal, 0.5) << "the block must vibrate (strain energy up to most of the initial energy)";
  std::printf("[calculix] vibrating block: %zu samples to t = %.3g s, largest |KE + IE - E0| / E0 = %.3g, "
              "largest IE / E0 = %.3f (E0 = %.4g J/m)\n", rows.size(), rows.back()[0], worst, most_internal, e0);
}

// Shells on the interface: a free square S4R plate (0.4 m x 0.4 m, 4 x 4 elements, t = 0.02 m, rho 1000;
// CalculiX expands each into a C3D8R through the thickness) in a 3D job under gravity and a held force F_z
// on each of its N = 25 shell nodes (no *CLOAD: the forces enter on the expanded nodes). The handshake
// declares the shell nodes with the shells' tributary areas (summing to the plate's area) at the
// mid-surface. Conservation of linear momentum: the mass centre of the nodes (the lumped masses: an
// element's eighth on each of its 8 nodes, so a shell node weighs 1, 1/2, 1/4 of an interior one inside, on
// an edge, at a corner) moves as z0 + (N F / M - g) t^2 / 2, M = rho a^2 t, whatever the plate's
// deformation (the same F on nodes of unequal mass bends it). The suite's rounding tolerance.
TEST(CalculixShells, FreeS4RPlateDeclaresItsShellNodesAndItsMassCentreMovesAsNFOverMMinusG) {
  const double g = 9.81, z0 = -0.0125, a = 0.4, t = 0.02, rho = 1000, fz = 0.5;
  const int n = 4;
  const std::string d = test_dir("calculix_shell_plate");
  std::ostringstream deck;
  deck.precision(17);
  deck << "*HEADING\nwavestrike conformance: a free S4R plate\n*NODE, NSET=WET\n";
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) deck << 1 + i + (n + 1) * j << ", " << a * i / n << ", " << a * j / n << ", " << z0 << "\n";
  deck << "*ELEMENT, TYPE=S4R, ELSET=EALL\n";
  for (int j = 0, e = 1; j < n; ++j)
    for (int i = 0; i < n; ++i, ++e) {
      const int c = 1 + i + (n + 1) * j;
      deck << e << ", " << c << ", " << c + 1 << ", " << c + n + 2 << ", " << c + n + 1 << "\n";
    }
  deck << "*MATERIAL, NAME=SOFT\n*ELASTIC\n1.0e6, 0.3\n*DENSITY\n" << rho << "\n*SHELL SECTION, ELSET=EALL, MATERIAL=SOFT\n"
       << t << "\n*STEP, NLGEOM, INC=100000000\n*DYNAMIC, EXPLICIT\n1.0e-5, 1.0\n*DLOAD\nEALL, GRAV, " << fmt_real(g)
       << ", 0., 0., -1.\n*END STEP\n";
  const std::string deck_file = write_file(d + "/plate.inp", deck.str());
  const std::string c = write_file(
      d + "/case.yaml", "name: conformance_calculix_shells\ndimension: 3\ngravity: [0, 0, " + fmt_real(-g) + "]\n"
                        "time: {end: 0.01, output_interval: 0.0025}\nconformance_sph: {dt: 1.0e-4, force: [0, 0, " +
                        fmt_real(fz) + "]}\nstructure:\n  backend: calculix\n  deck: " + deck_file +
                        "\n  interface: WET\ncoupling: {n_sub: auto, window_timeout_s: 20}\n");
  const JobResult r = launch(c, d + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto setup = read_json(d + "/out/sph/setup.json");
  EXPECT_EQ(setup["dim"], 3);
  const auto ids = setup["node_ids"].get<std::vector<long long>>();
  const std::size_t nn = ids.size();
  ASSERT_EQ(nn, 25u);
  double area = 0;
  for (double x : setup["node_areas"].get<std::vector<double>>()) area += x;
  EXPECT_NEAR(area, a * a, 1e-12);
  const auto x0 = setup["initial_positions"].get<std::vector<double>>();
  std::vector<double> w(nn);  // lumped mass weights: 1 inside, 1/2 on an edge, 1/4 at a corner
  double wsum = 0;
  for (std::size_t k = 0; k < nn; ++k) {
    EXPECT_NEAR(x0[3 * k + 2], z0, 1e-15) << "the mid-surface";
    const long long id = ids[k] - 1, i = id % (n + 1), j = id / (n + 1);
    w[k] = (i == 0 || i == n ? 0.5 : 1.0) * (j == 0 || j == n ? 0.5 : 1.0);
    wsum += w[k];
  }
  const double az = static_cast<double>(nn) * fz / (rho * a * a * t) - g;
  // states.csv: window, phase, t_ticks, then x (n*3) and v (n*3)
  const auto rows = read_csv_rows(d + "/out/sph/states.csv", 0);
  ASSERT_GT(rows.size(), 50u);
  double worst = 0;
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 3 + 6 * nn);
    const double time = row[2] * kTick, disp = 0.5 * az * time * time;
    double zc = 0, vc = 0;
    for (std::size_t k = 0; k < nn; ++k) {
      zc += w[k] * row[3 + 3 * k + 2] / wsum;
      vc += w[k] * row[3 + 3 * nn + 3 * k + 2] / wsum;
    }
    EXPECT_NEAR(zc, z0 + disp, 1e-9 * std::abs(disp) + 1e-12) << "t = " << time;
    EXPECT_NEAR(vc, az * time, 1e-9 * std::abs(az * time) + 1e-12) << "t = " << time;
    worst = std::max(worst, std::abs(zc - z0 - disp));
  }
  std::printf("[calculix] free S4R plate: %zu states to t = %.3g s, mass centre %.4g m down, largest error %.3g m\n",
              rows.size(), rows.back()[2] * kTick, -0.5 * az * std::pow(rows.back()[2] * kTick, 2), worst);
}

// The coupled relaxation with CalculiX (wavestrike-ccx damps the velocities and holds a node set; ccx has
// no relaxation of its own): the suite's block as a *RIGID BODY (REF NODE 100 moves in x, y; ROT NODE 101,
// set ROT, turns about z), a held force F on each of its N = 4 twins along x and a moment Mz on the ROT
// NODE (a *CLOAD of the deck), no gravity. coupling.relaxation 0.01 s with constraints no_rotation,
// structure.relaxation {damping: c, hold: ROT}; then 0.01 s of transient. Closed forms:
//   relaxation: no rotation (every node moves the same); v' = a - c v, a = N F / M: v = (a / c)(1 - e^{-ct}),
//     x - x0 = (a / c)(t - (1 - e^{-ct}) / c). ccx's increment takes the full acceleration, then the damping
//     e^{-ch} (an operator split, first order in c h): both within c h of the ODE's values (c h = 1e-3);
//   transient (its clock from 0): velocities zeroed at the start, then the translation a t^2 / 2 and the
//     rotation theta = alpha t^2 / 2 about the moving reference node, alpha = Mz / I with I the lumped
//     corner masses' M (0.05^2 + 0.05^2) (a rigid body's inertia in ccx's explicit dynamics, Session 3).
//     Constant force and moment: exact for the integrator up to rounding and the rigid MPCs' update.
TEST(CalculixRelaxation, RigidBlockIsDampedAndHeldThenReleasedToTurnAsMzOverI) {
  const double mass = 2.0, f = 0.5, mz = 0.01, c = 10.0, h = 1e-4;
  const double a = 4 * f / mass, inertia = mass * 0.005, alpha = mz / inertia;
  const std::string d = test_dir("calculix_relaxation");
  const std::string deck = write_file(
      d + "/rigid.inp",
      "*HEADING\nwavestrike conformance: a rigid block (plane-strain slab of one C3D8, *RIGID BODY)\n"
      "*NODE, NSET=NALL\n1, 0.45, 0.95, 0.\n2, 0.55, 0.95, 0.\n3, 0.55, 1.05, 0.\n4, 0.45, 1.05, 0.\n"
      "5, 0.45, 0.95, 1.\n6, 0.55, 0.95, 1.\n7, 0.55, 1.05, 1.\n8, 0.45, 1.05, 1.\n"
      "*NODE, NSET=REF\n100, 0.5, 1.0, 0.5\n*NODE, NSET=ROT\n101, 0.5, 1.0, 0.5\n"
      "*ELEMENT, TYPE=C3D8, ELSET=EALL\n1, 1, 2, 3, 4, 5, 6, 7, 8\n"
      "*MATERIAL, NAME=BLOCK\n*ELASTIC\n1.0e6, 0.3\n*DENSITY\n" + fmt_real(mass / 0.01) + "\n"
      "*SOLID SECTION, ELSET=EALL, MATERIAL=BLOCK\n*RIGID BODY, NSET=NALL, REF NODE=100, ROT NODE=101\n"
      "*BOUNDARY\n100, 3, 3\n101, 1, 2\n*STEP, NLGEOM, INC=100000000\n*DYNAMIC, EXPLICIT\n1.0e-4, 1.0\n"
      "*CLOAD\nNALL, 1, 0.\nNALL, 2, 0.\n101, 3, " + fmt_real(mz) + "\n*END STEP\n");
  const std::string cf = write_file(
      d + "/case.yaml", "name: conformance_calculix_relaxation\ndimension: 2\ngravity: [0, 0]\n"
                        "time: {end: 0.01, output_interval: 0.0025}\nconformance_sph: {dt: " + fmt_real(h) +
                        ", force: [" + fmt_real(f) + ", 0]}\nstructure:\n  backend: calculix\n  deck: " + deck +
                        "\n  interface: NALL\n  relaxation: {damping: " + fmt_real(c) + ", hold: ROT}\n"
                        "coupling: {n_sub: auto, window_timeout_s: 20, relaxation: {duration: 0.01, constraints: no_rotation}}\n");
  const JobResult r = launch(cf, d + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = read_states(d + "/out/sph/states.csv", 4);
  ASSERT_GT(rows.size(), 150u);
  const State& s0 = rows.front();
  // the transient's first state: the first row of phase transient (after the relaxation's last window)
  std::size_t k0 = 0;
  while (k0 < rows.size() && rows[k0].phase == rows.front().phase) ++k0;
  ASSERT_LT(k0, rows.size()) << "no transient rows";
  double worst_relax_v = 0, worst_turn = 0, worst_rot = 0;
  for (std::size_t k = 0; k < k0; ++k) {
    const State& s = rows[k];
    const double t = static_cast<double>(s.t_ticks) * kTick, e = std::exp(-c * t);
    const double v_ref = a / c * (1 - e), x_ref = a / c * (t - (1 - e) / c);
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_NEAR(s.v[2 * i], v_ref, c * h * v_ref + 1e-12) << "relaxation t = " << t;
      EXPECT_NEAR(s.x[2 * i] - s0.x[2 * i], x_ref, c * h * x_ref + 1e-12) << "relaxation t = " << t;
      // held: no rotation, every node moves as node 0
      EXPECT_NEAR(s.x[2 * i + 1] - s0.x[2 * i + 1], 0.0, 1e-14) << "relaxation t = " << t;
      EXPECT_NEAR(s.v[2 * i + 1], 0.0, 1e-12) << "relaxation t = " << t;
      worst_relax_v = std::max(worst_relax_v, std::abs(s.v[2 * i] - v_ref) / std::max(v_ref, 1e-30));
      worst_rot = std::max(worst_rot, std::abs(s.x[2 * i + 1] - s0.x[2 * i + 1]));
    }
  }
  // The transient's first state (t = 0 on its clock) is the relaxed one, sent before the runner learns
  // that the next window starts the transient (its velocities are the relaxation's; they are zeroed then).
  const State& s1 = rows[k0];
  const double t1 = static_cast<double>(s1.t_ticks) * kTick;
  ASSERT_EQ(s1.t_ticks, 0) << "the transient's clock starts at 0";
  const auto expected = [&](const State& ref, double t_ref, double t, std::size_t i, double out[4]) {
    // ref: a transient state at t_ref; the rigid motion from rest at t = 0 (centre c0, offsets r0)
    const double th_ref = 0.5 * alpha * t_ref * t_ref, th = 0.5 * alpha * t * t;
    double cx = 0, cy = 0;
    for (std::size_t j = 0; j < 4; ++j) cx += ref.x[2 * j] / 4, cy += ref.x[2 * j + 1] / 4;
    const double c0x = cx - 0.5 * a * t_ref * t_ref, c0y = cy;
    const double rx = ref.x[2 * i] - cx, ry = ref.x[2 * i + 1] - cy;  // offset at t_ref: rotate back
    const double r0x = std::cos(th_ref) * rx + std::sin(th_ref) * ry, r0y = -std::sin(th_ref) * rx + std::cos(th_ref) * ry;
    const double w = alpha * t;
    const double px = std::cos(th) * r0x - std::sin(th) * r0y, py = std::sin(th) * r0x + std::cos(th) * r0y;
    out[0] = c0x + 0.5 * a * t * t + px;
    out[1] = c0y + py;
    out[2] = a * t - w * py;
    out[3] = w * px;
  };
  for (std::size_t k = k0; k < rows.size(); ++k) {
    const State& s = rows[k];
    const double t = static_cast<double>(s.t_ticks) * kTick;
    for (std::size_t i = 0; i < 4; ++i) {
      double e[4];
      expected(s1, t1, t, i, e);
      const double turn = 0.07 * 0.5 * alpha * t * t;  // the rotation's displacement of a corner
      EXPECT_NEAR(s.x[2 * i], e[0], 1e-6 * turn + 1e-12) << "transient t = " << t << " node " << i;
      EXPECT_NEAR(s.x[2 * i + 1], e[1], 1e-6 * turn + 1e-12) << "transient t = " << t << " node " << i;
      if (k > k0) {
        EXPECT_NEAR(s.v[2 * i], e[2], 1e-6 * a * t + 1e-12) << "transient t = " << t << " node " << i;
        EXPECT_NEAR(s.v[2 * i + 1], e[3], 1e-6 * 0.07 * alpha * t + 1e-12) << "transient t = " << t << " node " << i;
      }
      worst_turn = std::max(worst_turn, std::hypot(s.x[2 * i] - e[0], s.x[2 * i + 1] - e[1]));
    }
  }
  const State& last = rows.back();
  const double tl = static_cast<double>(last.t_ticks) * kTick;
  std::printf("[calculix] relaxation: %zu relaxation states (largest relative velocity error %.3g against the ODE, "
              "c h = %.3g; largest rotation %.3g m), %zu transient states to t = %.4g s (turned %.4g rad; largest "
              "position error %.3g m)\n", k0, worst_relax_v, c * h, worst_rot, rows.size() - k0, tl,
              0.5 * alpha * tl * tl, worst_turn);
}
#endif

}  // namespace
