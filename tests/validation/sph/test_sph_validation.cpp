// Validation cases of the SPH program (issue 2), each against an independent reference:
//  - dam break 2D: Martin & Moyce (1952) surge front, and the converged-solver band at T = 2;
//  - hydrostatic 2D/3D: the exact hydrostatic profile of the Tait fluid (FORMULAS.md 1).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

nlohmann::json run_case(const std::string& name) {
  const std::string out = std::string(WAVESTRIKE_TEST_OUT) + "/out_" + name;
  std::filesystem::remove_all(out);
  const std::string cmd = std::string(WAVESTRIKE_SPH_PROGRAM) + " " + WAVESTRIKE_CASES_DIR + "/" + name +
                          "/case.yaml --out " + out + " --threads 1 > " + out + ".log 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd << " (log: " << out << ".log)";
  std::ifstream f(out + "/summary.json");
  EXPECT_TRUE(f.good()) << "no summary.json in " << out;
  nlohmann::json j;
  if (f.good()) f >> j;
  return j;
}

double metric(const nlohmann::json& s, const std::string& name) {
  EXPECT_TRUE(s.contains("metrics") && s["metrics"].contains(name)) << "metric " << name << " missing";
  if (!s.contains("metrics") || !s["metrics"].contains(name) || s["metrics"][name]["value"].is_null()) return NAN;
  return s["metrics"][name]["value"].get<double>();
}

}  // namespace

// Martin & Moyce (1952), n^2 = 2: Z_sim - Z_ref in [-0.10, +0.45] for T <= 2.5, RMS <= 0.30, and
// Z(T = 2) in 2.45-2.70 (converged interFoam gives 2.58; the experiment 2.29 lags because of the gate).
TEST(SphValidation, Dambreak2D) {
  const auto s = run_case("dambreak_2d");
  ASSERT_EQ(s.value("status", ""), "ok");
  EXPECT_LE(metric(s, "front_rms_error"), 0.30);
  EXPECT_GE(metric(s, "front_error_min"), -0.10);
  EXPECT_LE(metric(s, "front_error_max"), 0.45);
  const double z2 = metric(s, "front_z_at_T2");
  EXPECT_GE(z2, 2.45);
  EXPECT_LE(z2, 2.70);
  EXPECT_TRUE(std::filesystem::exists(std::string(WAVESTRIKE_TEST_OUT) + "/out_dambreak_2d/particles.xdmf"));
}

// Tait hydrostatic profile: L2 error <= 1 %, max <= 2 % of rho0 g H away from the free surface; the free
// surface within 0.5 dp of its start over 5 s.
TEST(SphValidation, Hydrostatic2D) {
  const auto s = run_case("hydrostatic_2d");
  ASSERT_EQ(s.value("status", ""), "ok");
  ASSERT_GE(s.value("t_end", 0.0), 5.0 - 1e-9);
  EXPECT_LE(metric(s, "pressure_l2_error"), 0.01);
  EXPECT_LE(metric(s, "pressure_max_error"), 0.02);
  EXPECT_LE(metric(s, "surface_drift_dp"), 0.5);
}

TEST(SphValidation, Hydrostatic3D) {
  const auto s = run_case("hydrostatic_3d");
  ASSERT_EQ(s.value("status", ""), "ok");
  EXPECT_LE(metric(s, "pressure_l2_error"), 0.01);
  EXPECT_LE(metric(s, "pressure_max_error"), 0.02);
  EXPECT_LE(metric(s, "surface_drift_dp"), 0.5);
}
