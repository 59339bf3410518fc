// `wavestrike sweep` end to end on a tiny fluid-only case (the Martin & Moyce dam break at a/10 and a/8,
// ~1 s a run): a 2 x 2 grid with one setting forced to fail, the csv's columns, a relative reference
// path that must still resolve from the case copies, resuming (finished runs kept, an interrupted one
// rerun), and refusals: an absent key (nothing run) and a CFL above the integrator's limit.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <algorithm>

namespace fs = std::filesystem;

namespace {

const fs::path kRoot = fs::path(WAVESTRIKE_TEST_TMP) / "sweep";

struct Result {
  int code;
  std::string log;
};

Result sweep(const std::string& args, const std::string& tag) {
  fs::create_directories(kRoot);
  const std::string log = (kRoot / (tag + ".log")).string();
  const std::string cmd = std::string(WAVESTRIKE_LAUNCHER_EXE) + " sweep " + args + " > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::stringstream s;
  s << std::ifstream(log).rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
}

/// The dam break of cases/dambreak_2d (a = 0.05715 m) at a coarse spacing, with its reference CSV next
/// to it under a relative path.
fs::path write_case() {
  const fs::path dir = kRoot / "case";
  fs::create_directories(dir);
  fs::copy_file(fs::path(WAVESTRIKE_SOURCE_DIR) / "cases/dambreak_2d/martin_moyce1952_table_n2_2_front.csv",
                dir / "front.csv", fs::copy_options::overwrite_existing);
  std::ofstream(dir / "case.yaml") << R"(name: sweep_dambreak
dimension: 2
time: {end: 0.1404, output_interval: 0.002}
fluid: {density: 1000, sound_speed: 15.0, gravity: [0, -9.81]}
numerics: {particle_spacing: 0.005715, cfl: 0.2}
geometry:
  domain: {min: [-0.03, -0.03], max: [0.32, 0.2]}
  fluid:
    - box: {min: [0, 0], max: [0.05715, 0.1143]}
  walls:
    - tank: {min: [0, 0], max: [0.2858, 0.15], layers: 3, open_top: true}
analysis:
  surge_front: {column_width: 0.05715, reference: front.csv}
)";
  return dir / "case.yaml";
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  // The reasons may be quoted (commas); the fields this test reads are not.
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::string cur;
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"') quoted = !quoted;
      else if (ch == ',' && !quoted) {
        row.push_back(cur);
        cur.clear();
      } else {
        cur += ch;
      }
    }
    row.push_back(cur);
    rows.push_back(row);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << "no column " << name;
  return static_cast<std::size_t>(it - header.begin());
}

}  // namespace

TEST(Sweep, GridWithAFailingSettingThenResume) {
  const fs::path c = write_case();
  const fs::path out = kRoot / "grid";
  fs::remove_all(out);
  const std::string args = c.string() +
                           " --vary numerics.particle_spacing=0.005715,0.0071438"
                           " --vary +checks.min_dt_ratio=0.001,0.99 --cores 1 --timeout 120 --out " + out.string();
  Result r = sweep(args, "grid1");
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_NE(r.log.find("4 runs (4 run now, 0 kept from before), 2 ok"), std::string::npos) << r.log;

  const auto rows = read_csv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 5u);
  const auto& h = rows[0];
  const std::vector<std::string> first{"numerics.particle_spacing", "checks.min_dt_ratio", "run", "status", "reason",
                                       "exit_code", "wall_s"};
  ASSERT_GE(h.size(), first.size() + 4);
  EXPECT_EQ(std::vector<std::string>(h.begin(), h.begin() + 7), first);
  const std::size_t status = column(h, "status"), reason = column(h, "reason"), code = column(h, "exit_code"),
                    rms = column(h, "front_rms_error"), rms_err = column(h, "front_rms_error_error");
  column(h, "front_z_at_T2_pass");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    ASSERT_EQ(row.size(), h.size());
    if (row[1] == "0.001") {
      // the relative reference resolved from DIR/<run>/case.yaml: the run finished with its metrics
      EXPECT_EQ(row[status], "ok") << row[reason];
      EXPECT_FALSE(row[rms].empty());
      EXPECT_EQ(row[rms], row[rms_err]);  // the RMS error's reference is 0: error = |value - 0|
    } else {
      // the step dt = cfl h / (c0 + |v|) falls below 0.99 of the first one as soon as the front moves at
      // 1 % of c0 (0.15 m/s, within 0.02 s): the run stops with the time-step-collapse check
      EXPECT_EQ(row[status], "failed");
      EXPECT_EQ(row[code], "3");
      EXPECT_NE(row[reason].find("checks.min_dt_ratio"), std::string::npos) << row[reason];
      EXPECT_TRUE(row[rms].empty());
    }
  }
  EXPECT_TRUE(fs::exists(out / "particle_spacing-0.005715_min_dt_ratio-0.001" / "case.yaml"));
  EXPECT_TRUE(fs::exists(out / "sweep.png"));

  // Resume: nothing is run again.
  const fs::path kept_log = out / "particle_spacing-0.005715_min_dt_ratio-0.001" / "run.log";
  const auto mtime = fs::last_write_time(kept_log);
  r = sweep(args, "grid2");
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_NE(r.log.find("4 runs (0 run now, 4 kept from before), 2 ok"), std::string::npos) << r.log;
  EXPECT_EQ(fs::last_write_time(kept_log), mtime);
  EXPECT_EQ(read_csv(out / "sweep.csv"), rows);

  // --dry-run lists the runs and what a resume would do, and writes nothing
  const Result dry = sweep(args + " --dry-run", "grid_dry");
  EXPECT_EQ(dry.code, 0) << dry.log;
  EXPECT_NE(dry.log.find("particle_spacing-0.0071438_min_dt_ratio-0.99  kept"), std::string::npos) << dry.log;
  const Result dry_new = sweep(c.string() + " --vary numerics.cfl=0.1 --dry-run --out " + (kRoot / "dry").string(), "dry");
  EXPECT_NE(dry_new.log.find("cfl-0.1  to run"), std::string::npos) << dry_new.log;
  EXPECT_FALSE(fs::exists(kRoot / "dry"));

  // A run interrupted before it wrote its result (no sweep_run.json, no summary.json) is run again.
  const fs::path interrupted = out / "particle_spacing-0.0071438_min_dt_ratio-0.001";
  fs::remove(interrupted / "sweep_run.json");
  fs::remove(interrupted / "summary.json");
  // A run that ended (summary.json written) after the sweep was stopped, before its record: kept, as failed.
  const fs::path ended = out / "particle_spacing-0.005715_min_dt_ratio-0.99";
  fs::remove(ended / "sweep_run.json");
  r = sweep(args, "grid3");
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_NE(r.log.find("4 runs (1 run now, 3 kept from before), 2 ok"), std::string::npos) << r.log;
  EXPECT_TRUE(fs::exists(interrupted / "summary.json"));
  const auto again = read_csv(out / "sweep.csv");
  ASSERT_EQ(again.size(), rows.size());
  EXPECT_EQ(again[2], rows[2]);  // the failed run read back from its summary: same status, reason, code
}

TEST(Sweep, AnAbsentKeyIsRefusedBeforeAnythingRuns) {
  const fs::path c = write_case();
  const fs::path out = kRoot / "absent";
  fs::remove_all(out);
  const Result r = sweep(c.string() + " --vary numerics.cfll=0.1,0.2 --out " + out.string(), "absent");
  EXPECT_EQ(r.code, 2) << r.log;
  EXPECT_NE(r.log.find("--vary key 'numerics.cfll' does not exist"), std::string::npos) << r.log;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Sweep, ACflAboveTheIntegratorsLimitIsRefusedByCheck) {
  const fs::path c = write_case();
  const fs::path out = kRoot / "cfl";
  fs::remove_all(out);
  const Result r = sweep(c.string() + " --vary numerics.cfl=0.9 --no-plot --cores 1 --timeout 60 --out " + out.string(),
                         "cfl");
  ASSERT_EQ(r.code, 0) << r.log;
  const auto rows = read_csv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 2u);
  const auto& h = rows[0];
  EXPECT_EQ(rows[1][column(h, "status")], "refused");
  EXPECT_EQ(rows[1][column(h, "exit_code")], "2");
  const std::string reason = rows[1][column(h, "reason")];
  EXPECT_NE(reason.find("numerics.cfl"), std::string::npos) << reason;
  EXPECT_NE(reason.find("0.9"), std::string::npos) << reason;
  EXPECT_NE(reason.find("limit"), std::string::npos) << reason;
}

TEST(Sweep, ARunPastItsTimeoutIsStoppedAndRecorded) {
  const fs::path c = write_case();
  const fs::path out = kRoot / "timeout";
  fs::remove_all(out);
  // a/40: ~10 s on one core, far past the 1 s limit
  const std::string args =
      c.string() + " --vary numerics.particle_spacing=0.00142875 --no-plot --cores 1 --timeout 1 --out " + out.string();
  Result r = sweep(args, "timeout1");
  ASSERT_EQ(r.code, 0) << r.log;
  auto rows = read_csv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 2u);
  const auto& h = rows[0];
  EXPECT_EQ(rows[1][column(h, "status")], "timeout");
  EXPECT_EQ(rows[1][column(h, "reason")], "no result within --timeout 1 s");
  const double wall = std::stod(rows[1][column(h, "wall_s")]);
  EXPECT_GE(wall, 1.0);
  EXPECT_LT(wall, 12.0);  // SIGTERM stopped it (SIGKILL follows 10 s later)
  // kept under the same limit
  r = sweep(args, "timeout2");
  EXPECT_NE(r.log.find("(0 run now, 1 kept from before)"), std::string::npos) << r.log;
}

// A coupled case (the fake participants, ~1-2 s a job): the metrics come from the participants'
// summaries, and a failed job's reason from the coupling library's line or mpirun's.
TEST(Sweep, CoupledJobsWithFailuresInjectedByTheFakeFe) {
  const fs::path out = kRoot / "coupled";
  fs::remove_all(out);
  const std::string c = std::string(WAVESTRIKE_SOURCE_DIR) + "/tests/integration/coupler/cases/fake_coupled.yaml";
  const Result r = sweep(c + " --vary coupling.n_sub=auto,3"
                             " --vary +structure.fake.fault.window,+structure.fake.fault.mode=100000:abort,5:abort,5:kill"
                             " --sph-program " WAVESTRIKE_FAKE_SPH_EXE " --cores 2 --timeout 60 --no-plot --out " +
                             out.string(),
                         "coupled");
  ASSERT_EQ(r.code, 0) << r.log;
  const auto rows = read_csv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 7u);
  const auto& h = rows[0];
  const std::size_t status = column(h, "status"), reason = column(h, "reason"), code = column(h, "exit_code"),
                    work = column(h, "contact_work"), mode = column(h, "structure.fake.fault.mode"),
                    window = column(h, "structure.fake.fault.window");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    if (row[window] == "100000") {  // never reached: no fault
      EXPECT_EQ(row[status], "ok") << row[reason];
      EXPECT_FALSE(row[work].empty());
    } else if (row[mode] == "abort") {
      EXPECT_EQ(row[status], "failed");
      EXPECT_EQ(row[reason], "fe rank 0, window 5: fault injected by the test case (fake fe, mode abort)");
    } else {
      EXPECT_EQ(row[status], "failed");
      EXPECT_EQ(row[code], "137");
      EXPECT_NE(row[reason].find("exited on signal 9"), std::string::npos) << row[reason];
      EXPECT_NE(row[reason].find("= fe]"), std::string::npos) << row[reason];
    }
  }
  EXPECT_TRUE(fs::exists(out / "n_sub-3_window-5-kill" / "case.yaml"));
}
