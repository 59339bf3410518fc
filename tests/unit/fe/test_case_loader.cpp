// Case loading: good cases load; malformed ones raise CaseError naming file, line, key and allowed values.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "case_error.hpp"
#include "wavestrike/common/case_file.hpp"
#include "wavestrike/fe/case_spec.hpp"

using wavestrike::common::CaseError;
using wavestrike::fe::load_case_string;

namespace {
const char* kGood = R"(case: t
dimension: 2
time: {end: 1.0, output_interval: 0.1, max_step: 1.0e-3}
gravity: [0, -9.81]
materials:
  steel: {type: elastic, density: 7850, youngs_modulus: 2.1e11, poisson_ratio: 0.3}
parts:
  - {name: beam, type: beam, material: steel, line: {from: [0, 0], to: [1, 0], elements: 4}, thickness: 0.01}
)";

using wavestrike::fe::test::error_of;
}  // namespace

TEST(CaseLoader, GoodCase) {
  const auto c = load_case_string(kGood, "good.yaml");
  EXPECT_EQ(c.dimension, 2);
  ASSERT_EQ(c.parts.size(), 1u);
  EXPECT_EQ(c.parts[0].line.elements, 4);
  EXPECT_DOUBLE_EQ(c.gravity[1], -9.81);
}

TEST(CaseLoader, UnknownKeyNamesAllowed) {
  std::string t = kGood;
  t += "damping: 3\n";
  const auto e = error_of(t);
  EXPECT_NE(e.find("bad.yaml:9"), std::string::npos) << e;
  EXPECT_NE(e.find("damping"), std::string::npos) << e;
  EXPECT_NE(e.find("relaxation"), std::string::npos) << e;  // one of the allowed keys
}

TEST(CaseLoader, UnknownMaterial) {
  std::string t = kGood;
  t.replace(t.find("material: steel"), 15, "material: stel");
  const auto e = error_of(t);
  EXPECT_NE(e.find("unknown material 'stel'"), std::string::npos) << e;
  EXPECT_NE(e.find("steel"), std::string::npos) << e;
  EXPECT_NE(e.find("bad.yaml:8"), std::string::npos) << e;
}

TEST(CaseLoader, BadChoiceListsChoices) {
  std::string t = kGood;
  t.replace(t.find("type: beam"), 10, "type: shel");
  const auto e = error_of(t);
  EXPECT_NE(e.find("rigid"), std::string::npos) << e;
  EXPECT_NE(e.find("cable"), std::string::npos) << e;
}

TEST(CaseLoader, NegativeDensity) {
  std::string t = kGood;
  t.replace(t.find("density: 7850"), 13, "density: -1");
  const auto e = error_of(t);
  EXPECT_NE(e.find("materials.steel.density"), std::string::npos) << e;
  EXPECT_NE(e.find("bad.yaml:6"), std::string::npos) << e;
}

TEST(CaseLoader, BeamIn3DRejected) {
  std::string t = kGood;
  t.replace(t.find("dimension: 2"), 12, "dimension: 3");
  const auto e = error_of(t);
  EXPECT_FALSE(e.empty());
}

TEST(CaseLoader, UnknownDof) {
  std::string t = kGood;
  t += "boundary:\n  - {at: [0, 0], fix: [x, y, rx]}\n";
  const auto e = error_of(t);
  EXPECT_NE(e.find("unknown dof 'rx'"), std::string::npos) << e;
  EXPECT_NE(e.find("rz"), std::string::npos) << e;
}

namespace {
std::string write_coupled(const std::string& text) {
  // One file per test: ctest runs the tests of this file side by side.
  const auto path = std::filesystem::temp_directory_path() /
                    (std::string("wavestrike_shared_keys_") +
                     ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}
const char* kCoupledTop = R"(name: c
dimension: 2
gravity: [0, -9.81]
time: {end: 0.25, output_interval: 0.01}
fluid: {density: 1000}
structure:
  backend: fe
  case: c_structure
)";
const char* kCoupledParts = R"(  time: {max_step: 1.0e-4}
  materials:
    steel: {type: elastic, density: 7850, youngs_modulus: 2.1e11, poisson_ratio: 0.3}
  parts:
    - {name: beam, type: beam, material: steel, line: {from: [0, 0], to: [1, 0], elements: 4}, thickness: 0.01}
)";
}  // namespace

TEST(CaseLoader, CoupledStructureTakesTheSharedKeysFromTheTop) {
  const auto c = wavestrike::fe::load_structure_case(write_coupled(std::string(kCoupledTop) + kCoupledParts));
  EXPECT_EQ(c.dimension, 2);
  EXPECT_DOUBLE_EQ(c.gravity[1], -9.81);
  EXPECT_DOUBLE_EQ(c.end_time, 0.25);
  EXPECT_DOUBLE_EQ(c.output_interval, 0.01);
}

TEST(CaseLoader, CoupledStructureRepeatingASharedKeyWithAnotherValueNamesBothLines) {
  const std::string file = write_coupled(std::string(kCoupledTop) + "  dimension: 3\n" + kCoupledParts);
  try {
    wavestrike::fe::load_structure_case(file);
    FAIL() << "structure.dimension 3 against dimension 2 was accepted";
  } catch (const CaseError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.line(), 9);
    EXPECT_EQ(e.key(), "structure.dimension");
    EXPECT_NE(what.find("differs from 'dimension' = 2 at line 2"), std::string::npos) << what;
  }
  const std::string late = write_coupled(std::string(kCoupledTop) + "  time: {end: 0.5, max_step: 1.0e-4}\n" +
                                         std::string(kCoupledParts).substr(std::string(kCoupledParts).find('\n') + 1));
  try {
    wavestrike::fe::load_structure_case(late);
    FAIL() << "structure.time.end 0.5 against time.end 0.25 was accepted";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.key(), "structure.time.end");
    EXPECT_NE(std::string(e.what()).find("'time.end' = 0.25 at line 4"), std::string::npos) << e.what();
  }
}

namespace {
// A case in a temporary folder beside a reference CSV (rms_error metrics and plots read it on load).
std::string case_dir_with_csv(const std::string& csv) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("wavestrike_fe_ref_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                    ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "ref.csv") << csv;
  return dir.string();
}
std::string with_rms_metric(const std::string& extra = "tolerance: 0.01") {
  return std::string(kGood) +
         "probes:\n  - {name: tip_y, node: {at: [1, 0]}, quantity: displacement, component: y}\n"
         "metrics:\n  - {name: err, probe: tip_y, kind: rms_error, reference_file: ref.csv, " + extra + "}\n";
}
std::string load_error(const std::string& text, const std::string& dir) {
  try {
    load_case_string(text, dir + "/case.yaml");
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(CaseLoader, RmsErrorMetricReadsItsReferenceRelativeToTheCase) {
  const auto dir = case_dir_with_csv("# source: a test\nt [s],u [m]\n0.1, 0.5\n0.2, 0.7\n");
  const auto c = load_case_string(with_rms_metric(), dir + "/case.yaml");
  ASSERT_EQ(c.metrics.size(), 1u);
  ASSERT_TRUE(c.metrics[0].reference_series);
  EXPECT_EQ(c.metrics[0].reference_series->t, (std::vector<double>{0.1, 0.2}));
  EXPECT_EQ(c.metrics[0].reference_series->value, (std::vector<double>{0.5, 0.7}));
  EXPECT_EQ(*c.metrics[0].tolerance, 0.01);
}

TEST(CaseLoader, RmsErrorMetricRefusesBadReferences) {
  const auto dir = case_dir_with_csv("t,u\n0.2, 0.5\n0.1, 0.7\n");
  EXPECT_NE(load_error(with_rms_metric(), dir).find("increase strictly"), std::string::npos);
  EXPECT_NE(load_error(with_rms_metric("tolerance: 0.01, reference: 0"), dir).find("reference_file"),
            std::string::npos);
  const auto no_tol = load_error(with_rms_metric("unit: m"), dir);
  EXPECT_NE(no_tol.find("needs a 'tolerance'"), std::string::npos) << no_tol;
  const auto missing = load_error(std::string(with_rms_metric()).replace(with_rms_metric().find("ref.csv"), 7, "no.csv"), dir);
  EXPECT_NE(missing.find("metrics[0].reference_file"), std::string::npos) << missing;
  EXPECT_NE(missing.find("no.csv"), std::string::npos) << missing;
  const auto dir2 = case_dir_with_csv("t,u\n0.1, x\n");
  const auto nan = load_error(with_rms_metric(), dir2);
  EXPECT_NE(nan.find("ref.csv:2"), std::string::npos) << nan;  // the CSV's own line
}

TEST(CaseLoader, PlotNamesKnownProbes) {
  const auto dir = case_dir_with_csv("t,u\n0.1, 0.5\n");
  const std::string base = std::string(kGood) +
                           "probes:\n  - {name: tip_y, node: {at: [1, 0]}, quantity: displacement, component: y}\n";
  const auto c = load_case_string(
      base + "plots:\n  - {file: tip.png, probes: [tip_y], references: [{file: ref.csv, label: exp}]}\n",
      dir + "/case.yaml");
  ASSERT_EQ(c.plots.size(), 1u);
  EXPECT_EQ(c.plots[0].references[0].style, "points");
  EXPECT_EQ(c.plots[0].references[0].series.value, std::vector<double>{0.5});
  const auto e = load_error(base + "plots:\n  - {file: tip.png, probes: [tip_x]}\n", dir);
  EXPECT_NE(e.find("unknown probe 'tip_x'"), std::string::npos) << e;
  EXPECT_NE(load_error(base + "plots:\n  - {file: tip.svg, probes: [tip_y]}\n", dir).find(".png"), std::string::npos);
}
