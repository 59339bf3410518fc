// The pure parts of `wavestrike sweep` (coupler/include/wavestrike/coupler/sweep.hpp): the --vary
// grammar, the grid, run names, the case copy (keys set, absent keys refused, relative paths kept
// pointing at their files), reading a run's metrics and failure reason, and the csv.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "wavestrike/coupler/sweep.hpp"

namespace fs = std::filesystem;
using namespace wavestrike::coupler::sweep;

TEST(Sweep, ParsesOneKeyTiedKeysAndAddedKeys) {
  const Parameter p = parse_vary("numerics.cfl=0.2, 0.4,0.8");
  ASSERT_EQ(p.keys, std::vector<std::string>{"numerics.cfl"});
  ASSERT_EQ(p.levels.size(), 3u);
  EXPECT_EQ(p.levels[1][0], "0.4");
  EXPECT_FALSE(p.add[0]);

  const Parameter t = parse_vary("numerics.particle_spacing,contact.dp_avg,+a.b=0.1:0.1:1,0.05:0.05:2");
  ASSERT_EQ(t.keys.size(), 3u);
  EXPECT_EQ(t.keys[2], "a.b");
  EXPECT_TRUE(t.add[2]);
  ASSERT_EQ(t.levels.size(), 2u);
  EXPECT_EQ(t.levels[1], (std::vector<std::string>{"0.05", "0.05", "2"}));

  // commas inside brackets belong to the value
  const Parameter l = parse_vary("geometry.domain.max=[1, 2],[3, 4]");
  ASSERT_EQ(l.levels.size(), 2u);
  EXPECT_EQ(l.levels[0][0], "[1, 2]");
}

TEST(Sweep, RejectsMalformedVary) {
  EXPECT_THROW(parse_vary("numerics.cfl"), std::invalid_argument);
  EXPECT_THROW(parse_vary("numerics.cfl="), std::invalid_argument);
  EXPECT_THROW(parse_vary("a,b=1:2,3"), std::invalid_argument);  // a level without b's value
  EXPECT_THROW(parse_vary("a..b=1"), std::invalid_argument);
  EXPECT_THROW(parse_vary("a,a=1:2"), std::invalid_argument);
  EXPECT_THROW(parse_vary("a=1,,2"), std::invalid_argument);
}

TEST(Sweep, GridIsTheProductFirstParameterSlowest) {
  const std::vector<Parameter> ps{parse_vary("a=1,2"), parse_vary("b=x,y,z")};
  const auto g = grid(ps);
  ASSERT_EQ(g.size(), 6u);
  EXPECT_EQ(g[0], (std::vector<std::size_t>{0, 0}));
  EXPECT_EQ(g[2], (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(g[3], (std::vector<std::size_t>{1, 0}));
}

TEST(Sweep, RunNamesAreSafeAndDistinct) {
  const std::vector<Parameter> ps{parse_vary("numerics.particle_spacing=0.01"), parse_vary("numerics.cfl=0.4"),
                                  parse_vary("geometry.fluid.0.box.max=[1, 2]")};
  EXPECT_EQ(run_name(ps, {0, 0, 0}), "particle_spacing-0.01_cfl-0.4_max-_1__2_");
  // two parameters whose keys end alike get their full keys
  const std::vector<Parameter> same{parse_vary("a.gap=1"), parse_vary("b.gap=2")};
  EXPECT_EQ(run_name(same, {0, 0}), "a.gap-1_b.gap-2");
  // a list index is named with its list
  EXPECT_EQ(run_name({parse_vary("walls.0=3")}, {0}), "walls.0-3");
  // tied keys: the first key's value names the level, or all values where the first repeats
  EXPECT_EQ(run_name({parse_vary("a.dp,b.dp_avg=0.1:0.1,0.05:0.05")}, {1}), "dp-0.05");
  EXPECT_EQ(run_name({parse_vary("f.window,f.mode=5:abort,5:kill")}, {1}), "window-5-kill");
}

namespace {
const char* kCase = R"(name: t
numerics:
  particle_spacing: 0.01
  cfl: 0.2
geometry:
  fluid:
    - box: {min: [0, 0], max: [1, 1]}
analysis:
  surge_front: {reference: ref.csv, column_width: 1}
structure:
  case: ref          # a name, not a file (no file 'ref' next to the case)
)";
}

TEST(Sweep, CaseCopySetsKeysAndRefusesAbsentOnes) {
  const fs::path dir = fs::temp_directory_path() / "wavestrike_test_sweep_copy";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "ref.csv") << "t,x\n0,0\n";
  std::ofstream(dir / "case.yaml") << kCase;
  const YAML::Node original = YAML::LoadFile((dir / "case.yaml").string());
  const std::string file = (dir / "case.yaml").string();

  const std::vector<Parameter> ps{parse_vary("numerics.particle_spacing,geometry.fluid.0.box.max=0.02:[2, 2]"),
                                  parse_vary("+checks.density_band=0.5")};
  const YAML::Node copy = YAML::Load(case_copy(original, file, ps, {0, 0}));
  EXPECT_EQ(copy["numerics"]["particle_spacing"].as<double>(), 0.02);
  EXPECT_EQ(copy["numerics"]["cfl"].as<double>(), 0.2);  // untouched
  EXPECT_EQ(copy["geometry"]["fluid"][0]["box"]["max"][0].as<double>(), 2.0);
  EXPECT_EQ(copy["checks"]["density_band"].as<double>(), 0.5);  // added with '+'
  // the relative reference is now absolute and names the same file; a mere name is left alone
  EXPECT_EQ(fs::path(copy["analysis"]["surge_front"]["reference"].as<std::string>()), fs::absolute(dir / "ref.csv"));
  EXPECT_EQ(copy["structure"]["case"].as<std::string>(), "ref");
  // the original is not modified
  EXPECT_EQ(original["numerics"]["particle_spacing"].as<double>(), 0.01);
  EXPECT_EQ(original["analysis"]["surge_front"]["reference"].as<std::string>(), "ref.csv");

  // an absent key names itself and how to add it; a section or a bad index is refused
  try {
    case_copy(original, file, {parse_vary("numerics.cfll=0.4")}, {0});
    FAIL() << "an absent key was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'numerics.cfll' does not exist"), std::string::npos) << m;
    EXPECT_NE(m.find("particle_spacing, cfl"), std::string::npos) << m;
    EXPECT_NE(m.find("+numerics.cfll"), std::string::npos) << m;
  }
  EXPECT_THROW(case_copy(original, file, {parse_vary("numerics=1")}, {0}), std::invalid_argument);
  EXPECT_THROW(case_copy(original, file, {parse_vary("geometry.fluid.3.box=1")}, {0}), std::invalid_argument);
  EXPECT_THROW(case_copy(original, file, {parse_vary("geometry.fluid.x=1")}, {0}), std::invalid_argument);
  EXPECT_THROW(case_copy(original, file, {parse_vary("numerics.cfl.x=1")}, {0}), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(Sweep, ReadsFluidOnlyAndCoupledMetrics) {
  const auto fluid = nlohmann::json::parse(R"({"status": "ok", "metrics": {
      "z_at_t2": {"value": 2.6, "reference": 2.5, "tolerance": 0.2, "pass": true},
      "rms": {"value": 0.1, "reference": null, "tolerance": 0.3, "pass": true}}})");
  const auto m = read_metrics(fluid);
  ASSERT_EQ(m.size(), 2u);
  const auto& z = m[0].name == "z_at_t2" ? m[0] : m[1];
  const auto& rms = m[0].name == "rms" ? m[0] : m[1];
  ASSERT_TRUE(z.error.has_value());
  EXPECT_NEAR(*z.error, 0.1, 1e-12);
  EXPECT_FALSE(rms.error.has_value());

  const auto coupled = nlohmann::json::parse(R"({"status": "ok", "participants": {}, "metrics": {
      "sph": {"force": {"value": 1, "reference": 2, "pass": false}},
      "fe": {"force": {"value": 3, "reference": 2, "pass": true}, "peak": {"value": 2.4, "reference": 2.45}}}})");
  const auto c = read_metrics(coupled);
  ASSERT_EQ(c.size(), 3u);
  std::vector<std::string> names;
  for (const auto& x : c) names.push_back(x.name);
  EXPECT_NE(std::find(names.begin(), names.end(), "sph.force"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "fe.force"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "peak"), names.end());
}

TEST(Sweep, FailureReasonPrefersTheSummaryThenTheMostSpecificLogLine) {
  const fs::path dir = fs::temp_directory_path() / "wavestrike_test_sweep_reason";
  fs::remove_all(dir);
  fs::create_directories(dir / "sph");
  const std::string log =
      "[wavestrike-sph] info: step 10\n"
      "[wavestrike-sph] error: something generic\n"
      "x.yaml:12: key 'numerics.cfl': 0.8 is above the stability limit 0.5\n";
  EXPECT_EQ(failure_reason(dir.string(), 2, log), "x.yaml:12: key 'numerics.cfl': 0.8 is above the stability limit 0.5");
  EXPECT_EQ(failure_reason(dir.string(), 3, "[wavestrike-sph] error: something generic\n"), "something generic");
  EXPECT_EQ(failure_reason(dir.string(), 3,
                           "[wavestrike-sph] error: x\nwavestrike-coupling: fe rank 0, window 5: sub-step too long\n"),
            "fe rank 0, window 5: sub-step too long");
  // The coupler's relay of a participant's abort and the participant's own line reach the log in either
  // order (two processes, one mpirun): the participant's own reason wins either way.
  const std::string relayed =
      "wavestrike-coupling: coupler rank 0, window 5: fe rank 0 stopped the job in window 5: fault injected\n";
  const std::string own = "wavestrike-coupling: fe rank 0, window 5: fault injected\n";
  EXPECT_EQ(failure_reason(dir.string(), 3, relayed + own), "fe rank 0, window 5: fault injected");
  EXPECT_EQ(failure_reason(dir.string(), 3, own + relayed), "fe rank 0, window 5: fault injected");
  EXPECT_EQ(failure_reason(dir.string(), 3, relayed),
            "coupler rank 0, window 5: fe rank 0 stopped the job in window 5: fault injected");
  EXPECT_EQ(failure_reason(dir.string(), 137, "nothing useful\n"), "exit code 137");
  EXPECT_EQ(failure_reason(dir.string(), 137,
                           "mpirun noticed that process rank 2 with PID 0 on node vm exited on signal 9 (Killed). "
                           "[rank 2 = fe]\n"),
            "process rank 2 with PID 0 on node vm exited on signal 9 (Killed). [rank 2 = fe]");
  std::ofstream(dir / "sph" / "summary.json") << R"({"status": "failed", "failure": {"reason": "density out"}})";
  EXPECT_EQ(failure_reason(dir.string(), 3, log), "density out");
  fs::remove_all(dir);
}

TEST(Sweep, FinishedRunsAreKeptInterruptedOnesAndShortTimeoutsAreNot) {
  const fs::path dir = fs::temp_directory_path() / "wavestrike_test_sweep_finished";
  fs::remove_all(dir);
  fs::create_directories(dir);
  EXPECT_FALSE(is_finished(dir.string(), 0));
  std::ofstream(dir / "summary.json") << R"({"status": "running"})";
  EXPECT_FALSE(is_finished(dir.string(), 0));
  std::ofstream(dir / "summary.json") << R"({"status": "failed"})";
  EXPECT_TRUE(is_finished(dir.string(), 0));
  fs::remove(dir / "summary.json");
  RunRecord r;
  r.status = "timeout";
  r.timeout_s = 10;
  std::ofstream(dir / "sweep_run.json") << r.to_json().dump();
  EXPECT_TRUE(is_finished(dir.string(), 10));
  EXPECT_FALSE(is_finished(dir.string(), 20));
  EXPECT_FALSE(is_finished(dir.string(), 0));
  r.status = "refused";
  std::ofstream(dir / "sweep_run.json") << r.to_json().dump();
  EXPECT_TRUE(is_finished(dir.string(), 0));
  fs::remove_all(dir);
}

TEST(Sweep, CsvHasParametersStatusReasonWallAndEveryMetric) {
  const std::vector<Parameter> ps{parse_vary("a,b=1:2,3:4")};
  RunRecord ok;
  ok.status = "ok";
  ok.wall_s = 1.5;
  MetricValue m;
  m.name = "z";
  m.value = 2.0;
  m.reference = 2.5;
  m.error = 0.5;
  m.pass = false;
  ok.metrics = {m};
  RunRecord bad;
  bad.status = "failed";
  bad.exit_code = 3;
  bad.reason = "density 900, \"low\"";
  const std::string csv = csv_table(ps, grid(ps), {"r1", "r2"}, {ok, bad});
  EXPECT_EQ(csv,
            "a,b,run,status,reason,exit_code,wall_s,z,z_reference,z_error,z_pass\n"
            "1,2,r1,ok,,0,1.500,2,2.5,0.5,false\n"
            "3,4,r2,failed,\"density 900, \"\"low\"\"\",3,0.000,,,,\n");
}
