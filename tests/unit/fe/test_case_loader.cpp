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
  const auto path = std::filesystem::temp_directory_path() / "wavestrike_shared_keys_case.yaml";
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
