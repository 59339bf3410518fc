// Validation cases of wavestrike-fe (issue 3). Each test runs the program on cases/<name>/case.yaml and
// compares summary.json metrics with a reference computed here from the closed form or read from the
// reference CSV in the case folder, with the tolerance stated next to it.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "wavestrike/common/run_output.hpp"
#include "wavestrike/fe/io/probes.hpp"

namespace {

const std::string kSource = WAVESTRIKE_SOURCE_DIR;

/// Runs wavestrike-fe on cases/NAME/case.yaml (1 thread: the CI machine is shared) and returns summary.json.
nlohmann::json run_case(const std::string& name, int expected_rc = 0) {
  const std::string out = std::string(WAVESTRIKE_TEST_OUT) + "/" + name;
  std::filesystem::remove_all(out);
  const std::string cmd = std::string(WAVESTRIKE_FE_EXE) + " " + kSource + "/cases/" + name +
                          "/case.yaml --threads 1 --out " + out + " > " + out + ".log 2>&1";
  std::filesystem::create_directories(std::string(WAVESTRIKE_TEST_OUT));
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), expected_rc) << cmd;
  std::ifstream in(out + "/summary.json");
  EXPECT_TRUE(in.good()) << "no summary.json for " << name;
  if (!in.good()) return {};
  return nlohmann::json::parse(in);
}

double metric(const nlohmann::json& s, const std::string& name) {
  if (!s.contains("metrics") || !s["metrics"].contains(name)) {
    ADD_FAILURE() << "metric " << name << " missing";
    return std::nan("");
  }
  return s["metrics"][name]["value"].get<double>();
}

void expect_all_pass(const nlohmann::json& s) {
  ASSERT_TRUE(s.contains("metrics"));
  for (auto it = s["metrics"].begin(); it != s["metrics"].end(); ++it)
    EXPECT_TRUE((*it)["pass"].get<bool>()) << it.key() << " = " << (*it)["value"] << " (reference "
                                           << (*it).value("reference", 0.0) << ")";
  EXPECT_EQ(s["status"], "ok");
}

}  // namespace

// Free fall: x = x0 + u0 t, y = y0 + v0 t - g t^2 / 2, angle = omega0 t (exact for central difference).
TEST(FeValidation, RigidFreeFall2D) {
  const auto s = run_case("fe_rigid_free_fall_2d");
  expect_all_pass(s);
  const double t = 1.0, g = 9.81;
  EXPECT_NEAR(metric(s, "y_cg_final"), 7.95 * t - 0.5 * g * t * t, 1e-9);
  EXPECT_NEAR(metric(s, "x_cg_final"), 2.0 * t, 1e-9);
  EXPECT_NEAR(metric(s, "angle_final"), 90.0 * t, 1e-9);
  EXPECT_LE(metric(s, "energy_balance_error"), 0.01);
}

// Torque-free asymmetric top: |L| and its components conserved to 1e-10, kinetic energy to 1e-6, 1e4 steps.
TEST(FeValidation, RigidSpin3D) {
  const auto s = run_case("fe_rigid_spin_3d");
  expect_all_pass(s);
  EXPECT_EQ(s["steps"].get<long long>(), 10000);
  EXPECT_LE(metric(s, "angular_momentum_drift"), 1e-10);
  EXPECT_LE(metric(s, "kinetic_energy_drift"), 1e-6);
  EXPECT_LE(metric(s, "energy_balance_error"), 0.01);
}

// Hanging cable relaxed to the elastic catenary (Irvine 1981; FORMULAS.md 8c): both ends at the same height,
// span S, unstretched length L, weight w per unstretched length, axial stiffness EA. By symmetry V = wL/2 at
// each end; H solves S = (2H/w) asinh(wL/(2H)) + HL/EA. End tension within 1 %, sag within 0.5 % of the span.
TEST(FeValidation, Catenary) {
  const auto s = run_case("fe_catenary");
  expect_all_pass(s);
  const double w = 7850.0 * 1e-3 * 9.81, ea = 1e9 * 1e-3, len = 12.0, span = 10.0;
  auto span_of = [&](double h) { return 2 * h / w * std::asinh(w * len / (2 * h)) + h * len / ea; };
  double lo = 1.0, hi = 1e6;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (span_of(mid) > span ? hi : lo) = mid;
  }
  const double h = 0.5 * (lo + hi), v = 0.5 * w * len;
  const double tension = std::hypot(h, v);
  const double sag = h / w * (std::sqrt(1 + std::pow(v / h, 2)) - 1) + w * len * len / (8 * ea);
  EXPECT_NEAR(metric(s, "end_tension"), tension, 0.01 * tension);
  EXPECT_NEAR(-metric(s, "horizontal_tension"), h, 0.01 * h);
  EXPECT_NEAR(-metric(s, "sag"), sag, 0.005 * span);
  EXPECT_TRUE(s["relaxation"]["converged"].get<bool>());
  EXPECT_LE(metric(s, "energy_balance_error"), 0.01);
}

namespace {
// Steel cantilever of the beam cases: L = 1 m, 10 x 10 mm.
constexpr double kE = 2.1e11, kRho = 7850.0, kB = 0.01, kH = 0.01, kL = 1.0;
constexpr double kI = kB * kH * kH * kH / 12, kA = kB * kH;
}  // namespace

// Small tip load: static tip deflection by dynamic relaxation within 1 % of Euler-Bernoulli PL^3/(3EI);
// then free vibration from the static shape: f1 = (1.875104)^2/(2 pi L^2) sqrt(EI/(rho A)) within 2 %
// (FORMULAS.md 8a; lumped mass).
TEST(FeValidation, CantileverBeam2D) {
  const auto s = run_case("fe_cantilever_beam_2d");
  expect_all_pass(s);
  const double p = 1.0, delta = p * kL * kL * kL / (3 * kE * kI);
  EXPECT_NEAR(-metric(s, "static_tip_deflection"), delta, 0.01 * delta);
  const double f1 = std::pow(1.875104, 2) / (2 * M_PI * kL * kL) * std::sqrt(kE * kI / (kRho * kA));
  EXPECT_NEAR(metric(s, "first_frequency"), f1, 0.02 * f1);
  EXPECT_LE(metric(s, "energy_balance_error"), 0.01);
}

// The case's tip deflection and shortening at P L^2/EI = 3 within 2 % of the elastica table copied into
// its folder (cantilever_elastica_tip_load.csv, from reference-data/fe_structural), energy balance <= 1 %.
namespace {
void check_elastica_case(const std::string& name) {
  const auto s = run_case(name);
  expect_all_pass(s);
  const auto table = wavestrike::common::CsvTable::read(kSource + "/cases/" + name + "/cantilever_elastica_tip_load.csv");
  const auto load = table.column("P_L2_over_EI"), w = table.column("tip_vertical_deflection_over_L"),
             u = table.column("tip_horizontal_shortening_over_L");
  std::size_t row = 0;
  while (row < load.size() && load[row] != 3.0) ++row;
  ASSERT_LT(row, load.size());
  EXPECT_NEAR(-metric(s, "tip_deflection_over_L"), w[row], 0.02 * w[row]);
  EXPECT_NEAR(-metric(s, "tip_shortening_over_L"), u[row], 0.02 * u[row]);
  EXPECT_LE(metric(s, "energy_balance_error"), 0.01);
}
}  // namespace

// Large tip load P L^2/EI = 3: tip deflection and shortening within 2 % of the elastica table
// (cases/fe_cantilever_elastica_2d/cantilever_elastica_tip_load.csv, from reference-data/fe_structural).
TEST(FeValidation, CantileverElastica2D) {
  check_elastica_case("fe_cantilever_elastica_2d");
}

// Turek & Hron (2006) CSM3 under gravity: amplitude and frequency of Uy at point A over 0-10 s against
// cases/fe_turek_hron_csm3/turek_hron_csm3_pointA_reference.csv (FEATFLOW, via TrixiParticles.jl), evaluated
// here with the same definitions (half peak-to-peak; zero crossings about the mean). Amplitude 5 %,
// frequency 2 % (issue 3).
TEST(FeValidation, TurekHronCsm3) {
  const auto s = run_case("fe_turek_hron_csm3");
  expect_all_pass(s);
  const auto ref = wavestrike::common::CsvTable::read(kSource + "/cases/fe_turek_hron_csm3/turek_hron_csm3_pointA_reference.csv");
  wavestrike::fe::Series uy{ref.column("time"), ref.column("Uy")};
  const double amp = wavestrike::fe::series_amplitude(uy, 0.0, 10.0);
  const double freq = wavestrike::fe::series_frequency(uy, 0.0, 10.0);
  EXPECT_NEAR(metric(s, "uy_amplitude"), amp, 0.05 * amp);
  EXPECT_NEAR(metric(s, "uy_frequency"), freq, 0.02 * freq);
  EXPECT_LE(metric(s, "energy_balance_error"), 0.01);
}

namespace {
// Shell strip of the 3D cantilever cases: L = 1 m, b = 0.05 m, t = 0.01 m, nu = 0 (EI = E b t^3 / 12).
constexpr double kShellB = 0.05, kShellT = 0.01;
constexpr double kShellI = kShellB * kShellT * kShellT * kShellT / 12;
}  // namespace

// Belytschko-Tsay shell strip: static tip deflection within 1 % of PL^3/(3EI), f1 within 2 % of
// Euler-Bernoulli (FORMULAS.md 8a).
TEST(FeValidation, CantileverShell3D) {
  const auto s = run_case("fe_cantilever_shell_3d");
  expect_all_pass(s);
  const double delta = 1.0 / (3 * kE * kShellI);
  EXPECT_NEAR(-metric(s, "static_tip_deflection"), delta, 0.01 * delta);
  const double f1 = std::pow(1.875104, 2) / (2 * M_PI) * std::sqrt(kE * kShellI / (kRho * kShellB * kShellT));
  EXPECT_NEAR(metric(s, "first_frequency"), f1, 0.02 * f1);
  EXPECT_LE(metric(s, "energy_balance_error"), 0.01);
}

// The shell strip under P L^2/EI = 3: within 2 % of the elastica table.
TEST(FeValidation, CantileverElasticaShell3D) {
  check_elastica_case("fe_cantilever_elastica_shell_3d");
}

// Bad case files: exit 2, a message naming file, line and key (with the allowed values), nothing written.
TEST(FeProgram, BadCaseFilesExit2AndWriteNothing) {
  const std::string dir = std::string(WAVESTRIKE_TEST_OUT) + "/bad_cases";
  std::filesystem::create_directories(dir);
  struct Bad {
    std::string name, text, expect;
  };
  const std::string head = "case: bad\ndimension: 2\ntime: {end: 1.0, output_interval: 0.1, max_step: 1.0e-3}\n";
  const std::string body = "parts:\n  - {name: b, type: rigid, mass: 1.0, shape: {circle: {centre: [0, 0], radius: 1.0, node_spacing: 0.5}}}\n";
  const std::vector<Bad> cases{
      {"unknown_key", head + body + "gravty: [0, -9.81]\n", "bad_unknown_key.yaml:6: key 'gravty'"},
      {"bad_choice", head + "parts:\n  - {name: b, type: solid, mass: 1.0}\n", "rigid, cable, beam, shell"},
      {"negative_mass", head + "parts:\n  - {name: b, type: rigid, mass: -1.0, shape: {circle: {centre: [0, 0], radius: 1.0, node_spacing: 0.5}}}\n",
       "key 'parts[0].mass'"},
      {"no_node_at_point", head + body + "probes:\n  - {name: p, node: {at: [5, 5]}, quantity: velocity, component: x}\n",
       "no node at this point"},
      {"missing_time", "case: bad\ndimension: 2\n" + body, "key 'time'"},
  };
  for (const auto& c : cases) {
    const std::string file = dir + "/bad_" + c.name + ".yaml", out = dir + "/out_" + c.name;
    std::filesystem::remove_all(out);
    std::ofstream(file) << c.text;
    const std::string cmd = std::string(WAVESTRIKE_FE_EXE) + " " + file + " --out " + out + " > " + out + ".log 2>&1";
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(WEXITSTATUS(status), 2) << c.name;
    std::ifstream log(out + ".log");
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find(c.expect), std::string::npos) << c.name << ": " << text;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.name << ": output written for a bad case";
  }
}


// A run that destroys its mesh (a 1e10 N corner load on a 1 mm plate) stops with exit 3; the summary names
// the element, the time and the reason; the field file holds the frames written before the failure.
TEST(FeProgram, FailureStopsWithExit3AndNamesTheElement) {
  const std::string base = std::string(WAVESTRIKE_TEST_OUT) + "/failure";
  std::filesystem::remove_all(base);
  std::filesystem::create_directories(base);
  std::ofstream(base + "/case.yaml")
      << "case: fail\ndimension: 3\ntime: {end: 0.01, output_interval: 1.0e-4}\n"
         "materials:\n  steel: {type: elastic, density: 7850.0, youngs_modulus: 2.1e11, poisson_ratio: 0.3}\n"
         "parts:\n  - {name: plate, type: shell, material: steel, thickness: 0.001,\n"
         "     plate: {corner: [0, 0, 0], edge1: [1, 0, 0], edge2: [0, 1, 0], elements: [2, 2]}}\n"
         "boundary:\n  - {box: {min: [0, 0, 0], max: [0, 1, 0]}, fix: [x, y, z, rx, ry, rz]}\n"
         "loads:\n  - {at: [1, 1, 0], force: [-1.0e10, -1.0e10, 0]}\n";
  const std::string cmd = std::string(WAVESTRIKE_FE_EXE) + " " + base + "/case.yaml --threads 1 --out " + base +
                          "/out > " + base + "/log 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 3);
  std::ifstream in(base + "/out/summary.json");
  ASSERT_TRUE(in.good());
  const auto s = nlohmann::json::parse(in);
  EXPECT_EQ(s["status"], "failed");
  ASSERT_TRUE(s.contains("failure"));
  EXPECT_EQ(s["failure"]["kind"], "shell");
  EXPECT_GE(s["failure"]["id"].get<long long>(), 0);
  EXPECT_GT(s["failure"]["time_s"].get<double>(), 0.0);
  EXPECT_TRUE(std::filesystem::exists(base + "/out/shells.xdmf"));
}
