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
