// The `wavestrike run` launcher driving the coupler and the fakes: the combined summary, a killed
// participant named by role, and a bad case file stopped before anything runs.
#include <gtest/gtest.h>

#include "job_runner.hpp"

using namespace wavestrike::test;

namespace {
std::string launcher_case(const std::string& fault = "") {
  return "time: {end: 0.005}\n"
         "structure:\n  backend: fake\n  fake: {dim: 3, nodes: 6, origin: [0.0, 0.0, 1.0], spacing: [0.1, 0.0, 0.0], "
         "velocity: [0.0, 0.0, -10.0], area: 1.0e-4, dt: 2.0e-5" +
         fault +
         "}\n"
         "fake_sph: {dt: 1.0e-4, stiffness: 1.0e6, surface: 0.98}\n"
         "coupling: {window_timeout_s: 10, output_interval: 0.001}\n";
}

JobResult launch(const std::string& dir, const std::string& case_file, int sph_ranks, const std::string& extra = "") {
  return run_command(std::string(WAVESTRIKE_LAUNCHER_EXE) + " run " + case_file + " --out " + dir + "/out --sph-ranks " +
                     std::to_string(sph_ranks) + " --sph-program wavestrike-fake-sph --timeout 30 " + extra);
}
}  // namespace

TEST(Launcher, RunsTheJobAndWritesTheCombinedSummary) {
  const std::string dir = test_dir("launcher_run");
  const std::string c = write_file(dir + "/case.yaml", launcher_case());
  const JobResult r = launch(dir, c, 2);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(dir + "/out/summary.json");
  EXPECT_EQ(s["status"], "ok");
  EXPECT_EQ(s["windows"], 50);  // 0.005 s / 1e-4 s
  EXPECT_EQ(s["mean_n_sub"], 5.0);  // 1e-4 / 2e-5
  EXPECT_EQ(s["sph_ranks"], 2);
  for (const char* k : {"sph_compute_s", "sph_wait_s", "fe_compute_s", "fe_wait_s", "coupler_wait_s"})
    EXPECT_TRUE(s["wall"][k].is_number()) << k;
  EXPECT_TRUE(s["metrics"]["sph"]["max_node_force"]["value"].is_number());
  EXPECT_TRUE(s["metrics"]["fe"]["contact_work"]["value"].is_number());
  EXPECT_NE(s["command"].get<std::string>().find("--oversubscribe"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/coupler/history.csv"));
  EXPECT_NE(r.output.find("wavestrike: done in"), std::string::npos) << r.output;
}

TEST(Launcher, KilledParticipantEndsTheJobQuicklyNamingItsRole) {
  const std::string dir = test_dir("launcher_kill");
  const std::string c = write_file(dir + "/case.yaml", launcher_case(", fault: {window: 10, mode: kill}"));
  const JobResult r = launch(dir, c, 1);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_LT(r.wall_s, 10.0) << r.output;
  EXPECT_NE(r.output.find("exited on signal 9 (Killed). [rank 2 = fe]"), std::string::npos) << r.output;
  EXPECT_EQ(read_json(dir + "/out/summary.json")["status"], "failed");
}

TEST(Launcher, BadCaseStopsBeforeAnythingRuns) {
  const std::string dir = test_dir("launcher_bad_case");
  const std::string bad =
      write_file(dir + "/bad.yaml", "time: {end: 0.005}\nstructure: {backend: fake}\ncoupling:\n  max_nsub: 3\n");
  const JobResult r = launch(dir, bad, 1);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:4: key 'coupling.max_nsub': unknown key"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
}
