// The real wavestrike-sph coupled to the fake FE back end through `wavestrike run`: a wall of interface
// nodes pushed at 0.3 m/s (smooth 0.1 s start) into water. Checked against physics, not earlier output:
// the force on the wall starts at the hydrostatic 1/2 rho g H^2 and grows; and on a free block with no
// gravity or walls the fluid's momentum change equals minus the impulse on the wall (Newton's third
// law through the contact potential, summed over the windows), and the force the SPH history reports
// integrates to the impulse the structure received.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numeric>
#include <regex>

#include "job_runner.hpp"
#include "wavestrike/common/run_output.hpp"

using namespace wavestrike::test;

namespace {
JobResult launch_real(const std::string& case_file, const std::string& out) {
  return run_command(std::string(WAVESTRIKE_LAUNCHER_EXE) + " run " + case_file + " --out " + out + " --timeout 120");
}

double mean_over(const std::vector<double>& t, const std::vector<double>& f, double t0, double t1) {
  double s = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) {
      s += f[i];
      ++n;
    }
  return n ? s / n : std::nan("");
}
}  // namespace

TEST(RealSph, WallPushedIntoStillWaterFeelsHydrostaticThenGrowingForce) {
  const std::string dir = test_dir("real_sph_wall_push");
  const JobResult r = launch_real(std::string(WAVESTRIKE_SOURCE_DIR) + "/cases/wall_push_2d/case.yaml", dir + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto h = wavestrike::common::CsvTable::read(dir + "/out/sph/history.csv");
  const auto t = h.column("t"), f = h.column("contact_force_x");
  const double rho = 1000, g = 9.81, depth = 0.15;
  const double hydrostatic = 0.5 * rho * g * depth * depth;  // 110.4 N/m
  // Before the wall has moved (speed < 3 % of full at t = 0.01 s), the water only leans on it.
  const double early = mean_over(t, f, 0.002, 0.01);
  EXPECT_NEAR(early, hydrostatic, 0.15 * hydrostatic) << "early force " << early;
  // Pushing: dynamic pressure and water piling up in front of the wall add to it.
  const double middle = mean_over(t, f, 0.10, 0.15), late = mean_over(t, f, 0.25, 0.30);
  EXPECT_GT(late, middle) << "force did not grow: " << middle << " -> " << late;
  EXPECT_GT(late, 1.3 * hydrostatic) << late;
  const auto s = read_json(dir + "/out/summary.json");
  EXPECT_EQ(s["status"], "ok");
  EXPECT_EQ(s["participants"]["sph"], "ok");
  // The particle fields every time.fields_interval (0.025 s), not at every output time (0.005 s): the start's
  // frame and one at each multiple to 0.3 s, at the case's times (output windows land on them exactly).
  std::ifstream xdmf(dir + "/out/sph/particles.xdmf");
  const std::string frames((std::istreambuf_iterator<char>(xdmf)), std::istreambuf_iterator<char>());
  const std::regex time_value(R"re(<Time Value="([^"]+)")re");
  std::vector<double> frame_t;
  for (auto it = std::sregex_iterator(frames.begin(), frames.end(), time_value); it != std::sregex_iterator(); ++it)
    frame_t.push_back(std::stod((*it)[1]));
  ASSERT_EQ(frame_t.size(), 13u) << frames.substr(0, 2000);
  for (std::size_t k = 0; k < frame_t.size(); ++k) EXPECT_NEAR(frame_t[k], 0.025 * k, 1e-9) << "frame " << k;
}

TEST(RealSph, FluidMomentumChangeEqualsImpulse) {
  const std::string dir = test_dir("real_sph_free_block");
  const JobResult r = launch_real(std::string(WAVESTRIKE_SOURCE_DIR) +
                                      "/tests/integration/coupler/cases/wall_push_free_block.yaml",
                                  dir + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto h = wavestrike::common::CsvTable::read(dir + "/out/sph/history.csv");
  const auto px = h.column("fluid_momentum_x"), py = h.column("fluid_momentum_y");
  const auto fe = read_json(dir + "/out/fe/summary.json");
  const double jx = fe["metrics"]["impulse_x"]["value"], jy = fe["metrics"]["impulse_y"]["value"];
  ASSERT_GT(std::abs(jx), 1.0) << "the wall barely touched the water";
  // The fluid started at rest; the contact is the only external force on it.
  EXPECT_NEAR(px.back(), -jx, 0.01 * std::abs(jx));
  EXPECT_NEAR(py.back(), -jy, 0.01 * std::abs(jx));
  // The force in the SPH history is the one the structure received: its time integral (trapezoid over
  // the output rows, from zero force at the start) is the FE's impulse. A row that paired the moved
  // particles with the nodes of the window's start integrated to 1.6 % less here (n = 12 is steep).
  const auto t = h.column("t"), fx = h.column("contact_force_x");
  double reported = 0, t_prev = 0, f_prev = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    reported += 0.5 * (fx[i] + f_prev) * (t[i] - t_prev);
    t_prev = t[i];
    f_prev = fx[i];
  }
  EXPECT_NEAR(reported, jx, 0.01 * std::abs(jx));
}

// The launcher runs `wavestrike-sph --check` and `wavestrike-fe --check` before the job: a bad structure
// section is exit 2 with the FE's file:line:key message, and nothing is started or written.
TEST(RealSph, BadStructureSectionIsRefusedBeforeTheJobStarts) {
  const std::string dir = test_dir("real_sph_bad_structure");
  std::ifstream in(std::string(WAVESTRIKE_SOURCE_DIR) + "/cases/float_rectangle/case.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("mass: 2.5");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 9, "mass: -2.5");
  const std::string c = write_file(dir + "/case.yaml", text);
  const JobResult r = launch_real(c, dir + "/out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("key 'structure.parts[0].mass'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("wavestrike-fe --check refused the case"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
  EXPECT_LT(r.wall_s, 10.0);
}

// Coupled restart: a job relaxes and runs its transient; a second job starts the same transient from the
// first one's relaxed.h5 files (`wavestrike run --restart DIR`, the relaxation skipped). The reference is
// the uninterrupted job itself: the float's height and vertical speed and the fluid's kinetic energy at
// the end must agree to round-off (the state is restored bitwise; only sums that are zero by symmetry,
// ~1e-15, differ in their last digits).
TEST(RealSph, TransientFromTheRelaxedFilesMatchesTheUninterruptedJob) {
  const std::string dir = test_dir("real_sph_restart");
  std::ifstream in(std::string(WAVESTRIKE_SOURCE_DIR) + "/cases/float_square_half/case.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Cut both phases to 0.03 s (the fluid's and the structure's end times, and the relaxation).
  text = std::regex_replace(text, std::regex(R"(end: [0-9.]+)"), "end: 0.03");
  text = std::regex_replace(text, std::regex(R"(duration: [0-9.]+,)"), "duration: 0.03,");
  ASSERT_NE(text.find("duration: 0.03,"), std::string::npos);
  const std::string c = write_file(dir + "/case.yaml", text);
  const JobResult a = launch_real(c, dir + "/full");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const JobResult b = run_command(std::string(WAVESTRIKE_LAUNCHER_EXE) + " run " + c + " --out " + dir +
                                  "/restarted --restart " + dir + "/full --timeout 120");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_EQ(read_json(dir + "/restarted/summary.json")["windows_relaxation"], 0);
  const auto fa = wavestrike::common::CsvTable::read(dir + "/full/fe/history.csv");
  const auto fb = wavestrike::common::CsvTable::read(dir + "/restarted/fe/history.csv");
  const auto sa = wavestrike::common::CsvTable::read(dir + "/full/sph/history.csv");
  const auto sb = wavestrike::common::CsvTable::read(dir + "/restarted/sph/history.csv");
  ASSERT_DOUBLE_EQ(fa.column("t").back(), fb.column("t").back());
  EXPECT_NEAR(fb.column("float.y").back(), fa.column("float.y").back(), 1e-12);
  EXPECT_NEAR(fb.column("float.vy").back(), fa.column("float.vy").back(), 1e-9 * std::abs(fa.column("float.vy").back()));
  EXPECT_NEAR(sb.column("kinetic_energy").back(), sa.column("kinetic_energy").back(),
              1e-9 * sa.column("kinetic_energy").back());
  // A missing relaxed state is bad input, before anything runs.
  const JobResult bad = run_command(std::string(WAVESTRIKE_LAUNCHER_EXE) + " run " + c + " --out " + dir +
                                    "/none --restart " + dir + "/nowhere");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("relaxed.h5"), std::string::npos) << bad.output;
}

// Resume: a job stopped at an output time (its last restart.h5 from both participants) goes on with
// `wavestrike run --resume DIR`; the reference is the uninterrupted job: the float's height and vertical
// speed and the fluid's kinetic energy at the end agree to round-off.
TEST(RealSph, ResumedTransientMatchesTheUninterruptedJob) {
  const std::string dir = test_dir("real_sph_resume");
  std::ifstream in(std::string(WAVESTRIKE_SOURCE_DIR) + "/cases/float_square_half/case.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = std::regex_replace(text, std::regex(R"(duration: [0-9.]+,)"), "duration: 0.01,");
  ASSERT_NE(text.find("duration: 0.01,"), std::string::npos);
  // The whole job to 0.04 s; the first part ends at the output time 0.02 s (windows of the whole job end
  // there too, so both see the same windows).
  const std::string whole = write_file(dir + "/whole.yaml", std::regex_replace(text, std::regex(R"(end: [0-9.]+)"), "end: 0.04"));
  const std::string part = write_file(dir + "/part.yaml", std::regex_replace(text, std::regex(R"(end: [0-9.]+)"), "end: 0.02"));
  const JobResult a = launch_real(whole, dir + "/whole");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const JobResult b = launch_real(part, dir + "/part");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const JobResult c = run_command(std::string(WAVESTRIKE_LAUNCHER_EXE) + " run " + whole + " --out " + dir +
                                  "/resumed --resume " + dir + "/part --timeout 120");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_EQ(read_json(dir + "/resumed/summary.json")["windows_relaxation"], 0);
  const auto fa = wavestrike::common::CsvTable::read(dir + "/whole/fe/history.csv");
  const auto fc = wavestrike::common::CsvTable::read(dir + "/resumed/fe/history.csv");
  const auto sa = wavestrike::common::CsvTable::read(dir + "/whole/sph/history.csv");
  const auto sc = wavestrike::common::CsvTable::read(dir + "/resumed/sph/history.csv");
  EXPECT_GT(fc.column("t").front(), 0.02);  // the resumed history goes on after the restart time
  ASSERT_DOUBLE_EQ(fa.column("t").back(), fc.column("t").back());
  EXPECT_NEAR(fc.column("float.y").back(), fa.column("float.y").back(), 1e-12);
  EXPECT_NEAR(fc.column("float.vy").back(), fa.column("float.vy").back(), 1e-9 * std::abs(fa.column("float.vy").back()));
  EXPECT_NEAR(sc.column("kinetic_energy").back(), sa.column("kinetic_energy").back(),
              1e-9 * sa.column("kinetic_energy").back());
  // A relaxed state is not a transient to go on with; the resumed job must not overwrite its source.
  const JobResult relaxed_only = run_command(std::string(WAVESTRIKE_LAUNCHER_EXE) + " run " + whole + " --out " + dir +
                                             "/bad --resume " + dir + "/nowhere");
  EXPECT_EQ(relaxed_only.exit_code, 2) << relaxed_only.output;
  EXPECT_NE(relaxed_only.output.find("no " + dir + "/nowhere/sph/restart.h5"), std::string::npos) << relaxed_only.output;
  const JobResult same = run_command(std::string(WAVESTRIKE_LAUNCHER_EXE) + " run " + whole + " --out " + dir +
                                     "/part --resume " + dir + "/part");
  EXPECT_EQ(same.exit_code, 2) << same.output;
}
