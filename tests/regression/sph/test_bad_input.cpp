// Bad input through the real wavestrike-sph program (DESIGN.md "Units and conventions"): every malformed
// case file or command line exits with code 2, stderr names the file, the offending key and the line,
// and nothing is written (the --out folder is not created).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::string exe() {
  const char* e = std::getenv("WAVESTRIKE_SPH_EXE");
  return e && *e ? e : WAVESTRIKE_SPH_EXE_DEFAULT;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Result {
  int rc;
  std::string out, err;
};

Result run(const std::string& args, const std::string& work) {
  const std::string cmd = "'" + exe() + "' " + args + " > '" + work + "/stdout.txt' 2> '" + work + "/stderr.txt'";
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(work + "/stdout.txt"), slurp(work + "/stderr.txt")};
}

std::string work_dir(const std::string& name) {
  const std::string d = std::string(WAVESTRIKE_TEST_OUT) + "/" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A valid 2D case; the line numbers in the table below refer to it.
const char* kBase =
    "name: bad_input_base\n"                             // 1
    "dimension: 2\n"                                     // 2
    "time:\n"                                            // 3
    "  end: 0.01\n"                                      // 4
    "  output_interval: 0.001\n"                         // 5
    "fluid:\n"                                           // 6
    "  density: 1000\n"                                  // 7
    "  sound_speed: 15\n"                                // 8
    "  gravity: [0, -9.81]\n"                            // 9
    "numerics:\n"                                        // 10
    "  kernel: cubic_spline\n"                           // 11
    "  particle_spacing: 0.005\n"                        // 12
    "  cfl: 0.2\n"                                       // 13
    "motions:\n"                                         // 14
    "  piston: {type: linear, velocity: [0.1, 0]}\n"     // 15
    "geometry:\n"                                        // 16
    "  fluid:\n"                                         // 17
    "    - box: {min: [0, 0], max: [0.05, 0.1]}\n"       // 18
    "  walls:\n"                                         // 19
    "    - tank: {min: [0, 0], max: [0.2, 0.15], layers: 3}\n"  // 20
    "    - box: {min: [0.15, 0], max: [0.16, 0.1]}\n"    // 21
    "      motion: piston\n";                            // 22

const char* k3D =
    "name: bad_input_3d\n"                               // 1
    "dimension: 3\n"                                     // 2
    "time: {end: 0.01, output_interval: 0.001}\n"        // 3
    "fluid: {density: 1000, sound_speed: 15, gravity: [0, 0, -9.81]}\n"  // 4
    "numerics: {particle_spacing: 0.01}\n"               // 5
    "geometry:\n"                                        // 6
    "  fluid:\n"                                         // 7
    "    - circle: {center: [0.1, 0.1, 0.1], radius: 0.05}\n";  // 8

struct BadCase {
  std::string name;
  std::string from, to;  // replace `from` (must occur in the base) by `to`; from empty: append `to`
  std::string key;       // the dotted key stderr must name
  int line;              // the line stderr must name ("FILE:LINE"); 0: no line check
  std::string text = kBase;
};

std::string apply(const BadCase& c) {
  std::string s = c.text;
  if (c.from.empty()) return s + c.to;
  const auto pos = s.find(c.from);
  EXPECT_NE(pos, std::string::npos) << c.name << ": '" << c.from << "' is not in the base case";
  if (pos != std::string::npos) s.replace(pos, c.from.size(), c.to);
  return s;
}

std::vector<BadCase> bad_cases() {
  return {
      {"unknown_top_level_key", "", "colour: blue\n", "colour", 23},
      {"unknown_nested_key", "  density: 1000\n", "  densty: 1000\n", "fluid.densty", 7},
      {"missing_required_key", "  density: 1000\n", "", "fluid.density", 7},
      {"wrong_type", "sound_speed: 15", "sound_speed: abc", "fluid.sound_speed", 8},
      {"negative_particle_spacing", "particle_spacing: 0.005", "particle_spacing: -0.005",
       "numerics.particle_spacing", 12},
      {"dimension_4", "dimension: 2", "dimension: 4", "dimension", 2},
      {"gravity_wrong_length", "gravity: [0, -9.81]", "gravity: [0, 0, -9.81]", "fluid.gravity", 9},
      {"kernel_quintic", "kernel: cubic_spline", "kernel: quintic", "numerics.kernel", 11},
      {"box_max_below_min", "max: [0.05, 0.1]", "max: [0.05, -0.1]", "geometry.fluid[0].box.max", 18},
      {"sound_speed_too_low", "sound_speed: 15", "sound_speed: 3", "fluid.sound_speed", 8},
      {"circle_in_3d", "", "", "geometry.fluid[0].circle", 8, k3D},
      {"unknown_motion_name", "motion: piston", "motion: pistn", "geometry.walls[1].motion", 22},
      {"reference_csv_missing", "", "analysis:\n  surge_front: {column_width: 0.05, reference: no_such_file.csv}\n",
       "analysis.surge_front.reference", 24},
      {"output_interval_above_end", "output_interval: 0.001", "output_interval: 0.5", "time.output_interval", 5},
      {"empty_fluid_list", "  fluid:\n    - box: {min: [0, 0], max: [0.05, 0.1]}\n", "  fluid: []\n", "geometry.fluid",
       17},
      {"cfl_out_of_range", "cfl: 0.2", "cfl: 0.9", "numerics.cfl", 13},
      {"cfl_above_stability_limit", "cfl: 0.2", "cfl: 0.3", "numerics.cfl", 13},
      {"contact_gap_inside_force_peak", "", "contact: {exponent: 4, gap: 0.3, design_pressure: 1000}\n",
       "contact.gap", 23},
      {"unknown_shape_key", "layers: 3", "layrs: 3", "geometry.walls[0].tank.layrs", 20},
      {"unknown_motion_type", "type: linear", "type: spiral", "motions.piston.type", 15},
      {"motion_named_fixed", "  piston: {type: linear", "  fixed: {type: linear", "motions.fixed", 15},
      {"two_shapes_in_one_item", "    - box: {min: [0, 0], max: [0.05, 0.1]}\n",
       "    - box: {min: [0, 0], max: [0.05, 0.1]}\n      circle: {center: [0, 0], radius: 0.1}\n",
       "geometry.fluid[0]", 18},
      {"h_over_dp_out_of_range", "  cfl: 0.2\n", "  cfl: 0.2\n  h_over_dp: 7\n", "numerics.h_over_dp", 14},
      // probes: and metrics: (appended after line 22)
      {"probe_unknown_key", "", "probes:\n  - {name: p, type: pressure, position: [0.02, 0.05], colour: red}\n",
       "probes[0].colour", 24},
      {"probe_unknown_type", "", "probes:\n  - {name: p, type: temperature, position: [0.02, 0.05]}\n", "probes[0].type", 24},
      {"probe_missing_position", "", "probes:\n  - {name: p, type: pressure}\n", "probes[0].position", 24},
      {"probe_position_wrong_length", "", "probes:\n  - {name: p, type: velocity, position: [0.02, 0.05, 0.1]}\n",
       "probes[0].position", 24},
      {"probe_interval_negative", "", "probes:\n  - {name: p, type: pressure, position: [0.02, 0.05], interval: -1}\n",
       "probes[0].interval", 24},
      {"probe_interval_mistyped", "", "probes:\n  - {name: p, type: pressure, position: [0.02, 0.05], interval: often}\n",
       "probes[0].interval", 24},
      {"probe_interval_and_every_step", "",
       "probes:\n  - {name: p, type: pressure, position: [0.02, 0.05], interval: 0.001, every_step: true}\n",
       "probes[0].every_step", 24},
      {"probe_velocity_z_in_2d", "", "probes:\n  - {name: u, type: velocity, position: [0.02, 0.05], component: z}\n",
       "probes[0].component", 24},
      {"probe_duplicate_name", "",
       "probes:\n  - {name: p, type: pressure, position: [0.02, 0.05]}\n  - {name: p, type: pressure, position: [0.02, 0.06]}\n",
       "probes[1].name", 25},
      {"probe_force_unknown_wall", "", "probes:\n  - {name: f, type: force, wall: gate}\n", "probes[0].wall", 24},
      {"probe_sensor_zero_normal", "",
       "probes:\n  - {name: p, type: pressure, position: [0.2, 0.05], sensor: {diameter: 0.01, normal: [0, 0]}}\n",
       "probes[0].sensor.normal", 24},
      {"wall_duplicate_name", "      motion: piston\n", "      motion: piston\n      name: tank\n", "geometry.walls[1].name", 24,
       std::string(kBase).replace(std::string(kBase).find("layers: 3}\n"), 11, "layers: 3}\n      name: tank\n")},
      {"metric_unknown_probe", "",
       "probes:\n  - {name: p, type: pressure, position: [0.02, 0.05]}\nmetrics:\n  - {name: m, probe: q, kind: max}\n",
       "metrics[0].probe", 26},
      {"metric_unknown_kind", "",
       "probes:\n  - {name: p, type: pressure, position: [0.02, 0.05]}\nmetrics:\n  - {name: m, probe: p, kind: median}\n",
       "metrics[0].kind", 26},
      {"metric_first_peak_without_threshold", "",
       "probes:\n  - {name: p, type: pressure, position: [0.02, 0.05]}\nmetrics:\n  - {name: m, probe: p, kind: first_peak}\n",
       "metrics[0].threshold", 26},
      {"metric_rms_without_reference_data", "",
       "probes:\n  - {name: p, type: pressure, position: [0.02, 0.05]}\nmetrics:\n  - {name: m, probe: p, kind: rms_error}\n",
       "metrics[0].kind", 26},
      {"metric_tolerance_without_reference", "",
       "probes:\n  - {name: p, type: pressure, position: [0.02, 0.05]}\nmetrics:\n  - {name: m, probe: p, kind: max, tolerance: 1}\n",
       "metrics[0].tolerance", 26},
      {"metric_window_reversed", "",
       "probes:\n  - {name: p, type: pressure, position: [0.02, 0.05]}\nmetrics:\n  - {name: m, probe: p, kind: mean, window: [2, 1]}\n",
       "metrics[0].window", 26},
      {"metric_reference_file_missing", "",
       "probes:\n  - {name: p, type: pressure, position: [0.02, 0.05]}\nmetrics:\n  - {name: m, probe: p, kind: max,\n"
       "     reference_data: {file: no_such.csv, time: time, value: P1}}\n",
       "metrics[0].reference_data.file", 27},
      {"metric_reference_column_missing", "",
       std::string("probes:\n  - {name: p, type: pressure, position: [0.02, 0.05]}\nmetrics:\n  - {name: m, probe: p, kind: max,\n"
                   "     reference_data: {file: ") + WAVESTRIKE_CASES_DIR +
           "/dambreak_pressure_2d/buchner2002_exp_pressure_P1_nondim.csv, time: time, value: P9}}\n",
       "metrics[0].reference_data.value", 27},
      {"metric_duplicate_name", "",
       "probes:\n  - {name: p, type: pressure, position: [0.02, 0.05]}\nmetrics:\n  - {name: m, probe: p, kind: max}\n"
       "  - {name: m, probe: p, kind: min}\n",
       "metrics[1].name", 27},
  };
}

class BadCaseFile : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadCaseFile, ExitsWithCode2NamingFileKeyAndLineAndWritesNothing) {
  const BadCase& c = GetParam();
  const std::string dir = work_dir("case_" + c.name);
  const std::string file = dir + "/case.yaml";
  { std::ofstream(file) << apply(c); }
  const std::string out = dir + "/out";
  const Result r = run("'" + file + "' --no-plots --out '" + out + "'", dir);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << "stderr does not name the file:\n" << r.err;
  EXPECT_NE(r.err.find("'" + c.key + "'"), std::string::npos) << "stderr does not name key " << c.key << ":\n" << r.err;
  if (c.line > 0)
    EXPECT_NE(r.err.find(file + ":" + std::to_string(c.line) + ":"), std::string::npos)
        << "stderr does not give line " << c.line << ":\n" << r.err;
  EXPECT_FALSE(fs::exists(out)) << "the output folder was created for a bad case";
  // --check rejects it the same way.
  const Result chk = run("'" + file + "' --check", dir);
  EXPECT_EQ(chk.rc, 2) << chk.err;
  EXPECT_EQ(chk.out.find("check: ok"), std::string::npos);
}

// Method limits (issue 10): a setting past what the method can take is refused by --check, naming the
// key, the value and the limit, or (where it may still work) warned about.
double number_after(const std::string& text, const std::string& before) {
  const auto p = text.find(before);
  if (p == std::string::npos) return -1;
  return std::stod(text.substr(p + before.size()));
}

TEST(MethodLimits, CflAboveTheStabilityLimitNamesKeyValueAndLimit) {
  const std::string dir = work_dir("limit_cfl");
  const std::string file = dir + "/case.yaml";
  std::string text = kBase;
  text.replace(text.find("cfl: 0.2"), 8, "cfl: 0.3");
  { std::ofstream(file) << text; }
  const Result r = run("'" + file + "' --check", dir);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("key 'numerics.cfl': 0.3 is above the stability limit 0.25"), std::string::npos) << r.err;
  // the limit itself is accepted
  text.replace(text.find("cfl: 0.3"), 8, "cfl: 0.25");
  { std::ofstream(file) << text; }
  const Result ok = run("'" + file + "' --check", dir);
  EXPECT_EQ(ok.rc, 0) << ok.err;
}

// The contact force of a flat wall, F(d) = K n/W(dp_avg)^n INT W^(n-1) |W'| d/r dA (contact.hpp), peaks at
// d = 0.3985 dp for n = 4, cubic spline, h = 1.3 dp, and F_peak / F(0.45 dp) = 1.01515 (scipy quad +
// bounded minimisation of the same integral, independent of the C++ midpoint sum).
TEST(MethodLimits, ContactGapInsideTheForcePeakIsRefused) {
  const std::string dir = work_dir("limit_contact_gap");
  const std::string file = dir + "/case.yaml";
  { std::ofstream(file) << kBase << "contact: {exponent: 4, gap: 0.3, design_pressure: 1000}\n"; }
  const Result r = run("'" + file + "' --check", dir);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("key 'contact.gap': 0.3 dp is not beyond the peak"), std::string::npos) << r.err;
  EXPECT_NEAR(number_after(r.err, "peak of the contact force at "), 0.3985, 0.002) << r.err;
  EXPECT_NE(r.err.find("passes through the structure"), std::string::npos) << r.err;
}

TEST(MethodLimits, ContactLayerTooSoftForTheWaterDepthIsWarned) {
  const std::string dir = work_dir("limit_contact_soft");
  const std::string file = dir + "/case.yaml";
  // 0.1 m of water: rho g H = 981 Pa at the bottom; a layer set to hold 500 Pa at 0.45 dp holds at most
  // 500 x 1.01515 = 507.6 Pa anywhere.
  { std::ofstream(file) << kBase << "contact: {exponent: 4, gap: 0.45, design_pressure: 500}\n"; }
  const Result r = run("'" + file + "' --check", dir);
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NEAR(number_after(r.err, "the layer holds at most "), 507.6, 1.0) << r.err;
  EXPECT_NEAR(number_after(r.err, "rho0 g H = "), 981, 30) << r.err;  // H: the box, give or take dp/2
  EXPECT_NE(r.out.find("holds up to 507"), std::string::npos) << r.out;
  // a stiff enough layer is not warned about
  { std::ofstream(file) << kBase << "contact: {exponent: 4, gap: 0.45, design_pressure: 2000}\n"; }
  const Result stiff = run("'" + file + "' --check", dir);
  EXPECT_EQ(stiff.rc, 0) << stiff.err;
  EXPECT_EQ(stiff.err.find("holds at most"), std::string::npos) << stiff.err;
}

INSTANTIATE_TEST_SUITE_P(Sph, BadCaseFile, ::testing::ValuesIn(bad_cases()),
                         [](const ::testing::TestParamInfo<BadCase>& i) { return i.param.name; });

TEST(BadInput, YamlSyntaxErrorReportsItsLine) {
  const std::string dir = work_dir("yaml_syntax");
  const std::string file = dir + "/case.yaml";
  std::string text = kBase;
  text.replace(text.find("  sound_speed: 15\n"), 18, "  sound_speed: [15\n");  // unclosed flow sequence, line 8
  { std::ofstream(file) << text; }
  const Result r = run("'" + file + "' --no-plots --out '" + dir + "/out'", dir);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("YAML syntax error"), std::string::npos) << r.err;
  // yaml-cpp notices an unclosed '[' where the flow ends; the line must be the one of the error or the
  // next one, never 0 or the start of the file.
  const bool line8 = r.err.find(file + ":8:") != std::string::npos;
  const bool line9 = r.err.find(file + ":9:") != std::string::npos;
  EXPECT_TRUE(line8 || line9) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

TEST(BadInput, MissingCaseFile) {
  const std::string dir = work_dir("missing_file");
  const std::string file = dir + "/no_such_case.yaml";
  const Result r = run("'" + file + "' --out '" + dir + "/out'", dir);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not found"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

TEST(BadInput, RestartFileDoesNotExist) {
  const std::string dir = work_dir("missing_restart");
  const std::string file = dir + "/case.yaml";
  { std::ofstream(file) << kBase; }
  const std::string restart = dir + "/nowhere/restart.h5";
  const Result r = run("'" + file + "' --no-plots --restart '" + restart + "' --out '" + dir + "/out'", dir);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find(restart), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

TEST(BadInput, RestartFileIsNotHdf5) {
  const std::string dir = work_dir("junk_restart");
  const std::string file = dir + "/case.yaml";
  { std::ofstream(file) << kBase; }
  const std::string restart = dir + "/restart.h5";
  { std::ofstream(restart) << "not an HDF5 file"; }
  const Result r = run("'" + file + "' --no-plots --restart '" + restart + "' --out '" + dir + "/out'", dir);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find(restart), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

TEST(BadInput, ThreadsZeroIsACommandLineError) {
  const std::string dir = work_dir("threads0");
  const std::string file = dir + "/case.yaml";
  { std::ofstream(file) << kBase; }
  const Result r = run("'" + file + "' --threads 0 --out '" + dir + "/out'", dir);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("--threads"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

TEST(BadInput, OutIsRequiredWithoutCheck) {
  const std::string dir = work_dir("no_out");
  const std::string file = dir + "/case.yaml";
  { std::ofstream(file) << kBase; }
  const Result r = run("'" + file + "'", dir);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

TEST(BadInput, FluidOutsideTheGivenDomain) {
  const std::string dir = work_dir("outside_domain");
  const std::string file = dir + "/case.yaml";
  std::string text = kBase;
  text.replace(text.find("geometry:\n"), 10, "geometry:\n  domain: {min: [-0.02, -0.02], max: [0.03, 0.2]}\n");
  { std::ofstream(file) << text; }
  const Result r = run("'" + file + "' --no-plots --out '" + dir + "/out'", dir);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("geometry.domain"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

TEST(GoodInput, CheckPrintsOkAndCreatesNoFolder) {
  const std::string dir = work_dir("check_ok");
  const std::string file = dir + "/case.yaml";
  { std::ofstream(file) << kBase; }
  const Result r = run("'" + file + "' --check --out '" + dir + "/out'", dir);
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("check: ok"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir + "/out"));
  // The shipped cases pass --check too.
  for (const char* name : {"dambreak_2d", "hydrostatic_2d", "dambreak_pressure_2d"}) {
    const Result s = run(std::string("'") + WAVESTRIKE_CASES_DIR + "/" + name + "/case.yaml' --check", dir);
    EXPECT_EQ(s.rc, 0) << name << ": " << s.err;
    EXPECT_NE(s.out.find("check: ok"), std::string::npos) << name;
  }
}

TEST(GoodInput, HelpExitsZero) {
  const std::string dir = work_dir("help");
  const Result r = run("--help", dir);
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("--out"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--restart"), std::string::npos) << r.out;
}

}  // namespace
