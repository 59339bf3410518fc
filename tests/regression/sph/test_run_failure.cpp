// A run that goes bad stops with exit code 3, says what failed, for which particle, where and when,
// and leaves its last good state (restart.h5) and the failed state (failed_state.h5) on disk, with
// summary.json status "failed" (issue 2, "Instability and bad states stop the run").
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

std::string program() {
  const char* e = std::getenv("WAVESTRIKE_SPH_EXE");
  return e && *e ? e : WAVESTRIKE_SPH_EXE_DEFAULT;
}

// The dam-break column of cases/dambreak_2d with a changed key, written to OUT/NAME.yaml.
std::string write_case(const std::string& name, const std::string& domain, const std::string& walls,
                       const std::string& checks, const std::string& fluid = "{min: [0, 0], max: [0.05715, 0.1143]}") {
  std::filesystem::create_directories(WAVESTRIKE_TEST_OUT);
  const std::string path = std::string(WAVESTRIKE_TEST_OUT) + "/" + name + ".yaml";
  std::ofstream(path) << "name: " << name << R"(
dimension: 2
time: {end: 0.1, output_interval: 0.001, restart_interval: 0.004}
fluid: {density: 1000, sound_speed: 15.0, gravity: [0, -9.81]}
numerics: {particle_spacing: 0.0028575}
geometry:
  domain: )" << domain << R"(
  fluid:
    - box: )" << fluid << R"(
  walls:
)" << walls << checks;
  return path;
}

struct Run {
  int code;
  std::string log;
  nlohmann::json summary;
};

Run run(const std::string& name, const std::string& case_file) {
  const std::string out = std::string(WAVESTRIKE_TEST_OUT) + "/out_" + name;
  std::filesystem::remove_all(out);
  const std::string cmd = program() + " " + case_file + " --out " + out + " --threads 1 --no-plots > " + out +
                          ".log 2>&1";
  const int status = std::system(cmd.c_str());
  Run r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, "", {}};
  std::stringstream s;
  s << std::ifstream(out + ".log").rdbuf();
  r.log = s.str();
  std::ifstream f(out + "/summary.json");
  if (f) f >> r.summary;
  return r;
}

void expect_failure_files(const std::string& name) {
  const std::string out = std::string(WAVESTRIKE_TEST_OUT) + "/out_" + name;
  EXPECT_TRUE(std::filesystem::exists(out + "/restart.h5")) << "no last good state";
  EXPECT_TRUE(std::filesystem::exists(out + "/failed_state.h5"));
  EXPECT_TRUE(std::filesystem::exists(out + "/particles.xdmf"));
}

}  // namespace

// A floor that ends inside a domain that ends at x = 0.1 m: the surge front (there at about t = 0.04 s)
// runs off the floor and out of the domain, which must stop the run.
TEST(RunFailure, ParticleLeavingTheDomainStopsTheRun) {
  const auto r = run("leaves_domain", write_case("leaves_domain", "{min: [-0.02, -0.02], max: [0.1, 0.2]}",
                                                 "    - box: {min: [-0.0086, -0.0086], max: [0.095, 0]}\n"
                                                 "    - box: {min: [-0.0086, 0], max: [0, 0.15]}\n",
                                                 ""));
  EXPECT_EQ(r.code, 3) << r.log;
  EXPECT_NE(r.log.find("left the domain"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("particle "), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("t = "), std::string::npos) << r.log;
  ASSERT_TRUE(r.summary.is_object());
  EXPECT_EQ(r.summary.value("status", ""), "failed");
  const double t = r.summary["failure"]["t"].get<double>();
  EXPECT_GT(t, 0.01);
  EXPECT_LT(t, 0.1);
  expect_failure_files("leaves_domain");
}

// A block of water dropped 5 cm onto the floor hits it at about 1 m/s: the water-hammer compression
// rho0 v / c0 is about 7 %, far beyond a band of 0.7 % (the hydrostatic start, 0.2 %, is within it).
TEST(RunFailure, DensityOutOfItsBandStopsTheRun) {
  const auto r = run("density_band", write_case("density_band", "{min: [-0.02, -0.02], max: [0.32, 0.2]}",
                                                "    - tank: {min: [0, 0], max: [0.2858, 0.15], layers: 3}\n",
                                                "checks: {density_band: 0.007}\n",
                                                "{min: [0, 0.05], max: [0.05715, 0.1]}"));
  EXPECT_EQ(r.code, 3) << r.log;
  EXPECT_NE(r.log.find("density"), std::string::npos) << r.log;
  // the message names the band and the time-step setting with its limit (a sweep's failure reason)
  EXPECT_NE(r.log.find("(checks.density_band)"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("(numerics.cfl = 0.2, limit 0.25)"), std::string::npos) << r.log;
  ASSERT_TRUE(r.summary.is_object());
  EXPECT_EQ(r.summary.value("status", ""), "failed");
  EXPECT_NE(r.summary["failure"]["reason"].get<std::string>().find("checks.density_band"), std::string::npos);
  EXPECT_GE(r.summary["failure"]["particle"].get<long long>(), 0);
  expect_failure_files("density_band");
}
