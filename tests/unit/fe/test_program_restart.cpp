// The stand-alone wavestrike-fe's periodic restart (issue 10): a run stopped part-way (as if killed) leaves
// restart.h5 at its last periodic restart time, and `--restart` from it goes on to time.end as the
// uninterrupted run does: the same outputs, bit for bit, and the same final state. Also: a restart that
// cannot continue (its time is not before time.end) is refused before the output folder is made.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "wavestrike/common/run_output.hpp"

namespace fs = std::filesystem;

namespace {

// A steel cantilever (20 co-rotational beams) under a tip load from t = 0: it bends and oscillates, so every
// node's state changes every step and a restart that lost or shifted anything would show in the history.
const char* kCantilever = R"(case: fe_restart_cantilever
dimension: 2
time: {end: 0.1, output_interval: 0.005, restart_interval: 0.03}
output: {fields: false}
materials:
  steel: {type: elastic, density: 7850.0, youngs_modulus: 2.1e11, poisson_ratio: 0.3}
parts:
  - name: beam
    type: beam
    material: steel
    line: {from: [0, 0], to: [1, 0], elements: 20}
    thickness: 0.01
    width: 0.01
boundary:
  - {at: [0, 0], fix: [x, y, rz]}
loads:
  - {at: [1, 0], force: [0, -10.0]}
probes:
  - {name: tip_y, node: {at: [1, 0]}, quantity: displacement, component: y}
)";

std::string work_dir() {
  const fs::path d = fs::temp_directory_path() / "wavestrike_fe_program_restart";
  return d.string();
}

int run_fe(const std::string& args) {
  const std::string cmd = std::string(WAVESTRIKE_FE_EXE) + " " + args + " --no-plots > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

nlohmann::json summary(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(FeProgram, PeriodicRestartGoesOnAsTheUninterruptedRun) {
  const std::string root = work_dir();
  fs::remove_all(root);
  fs::create_directories(root);
  const std::string case_file = root + "/cantilever.yaml";
  std::ofstream(case_file) << kCantilever;

  // The uninterrupted run.
  ASSERT_EQ(run_fe(case_file + " --out " + root + "/full"), 0);
  const auto full = wavestrike::common::CsvTable::read(root + "/full/history.csv");
  ASSERT_EQ(full.rows.size(), 21u);  // t = 0, 0.005, ..., 0.1
  EXPECT_NEAR(summary(root + "/full")["restart_time_s"].get<double>(), 0.1, 1e-12);

  // The same run stopped at about 70 % of its steps: its restart.h5 is the periodic one at 0.06 s.
  const auto steps = summary(root + "/full")["steps"].get<long long>();
  ASSERT_GT(steps, 100);
  ASSERT_EQ(run_fe(case_file + " --out " + root + "/stopped --stop-after-steps " + std::to_string(steps * 7 / 10)), 0);
  const auto stopped = summary(root + "/stopped");
  EXPECT_EQ(stopped["status"], "stopped");
  EXPECT_NEAR(stopped["restart_time_s"].get<double>(), 0.06, 1e-12);
  EXPECT_FALSE(fs::exists(root + "/stopped/final_state.h5"));

  // Resumed from it: the outputs from 0.06 s on are the uninterrupted run's, bit for bit.
  ASSERT_EQ(run_fe(case_file + " --out " + root + "/resumed --restart " + root + "/stopped/restart.h5"), 0);
  const auto resumed = wavestrike::common::CsvTable::read(root + "/resumed/history.csv");
  ASSERT_EQ(resumed.header, full.header);
  ASSERT_EQ(resumed.rows.size(), 9u);  // t = 0.06, 0.065, ..., 0.1
  for (std::size_t r = 0; r < resumed.rows.size(); ++r)
    for (std::size_t c = 0; c < full.header.size(); ++c)
      EXPECT_EQ(resumed.rows[r][c], full.rows[12 + r][c]) << full.header[c] << " at row " << r;
  EXPECT_EQ(summary(root + "/resumed")["steps"], summary(root + "/full")["steps"]);

  // A finished run's restart.h5 (t = time.end) cannot go on: refused with exit 2, no output folder.
  EXPECT_EQ(run_fe(case_file + " --out " + root + "/refused --restart " + root + "/full/restart.h5"), 2);
  EXPECT_FALSE(fs::exists(root + "/refused"));
  fs::remove_all(root);
}
