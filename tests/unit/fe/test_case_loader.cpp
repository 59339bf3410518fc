// Case loading: good cases load; malformed ones raise CaseError naming file, line, key and allowed values.
#include <gtest/gtest.h>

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
