// CaseNode / CaseError / Bounds: every error names the file, the line, the dotted key and what is allowed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <cmath>
#include <vector>
#include <string>

#include "wavestrike/common/case_file.hpp"

namespace {

using wavestrike::common::Bounds;
using wavestrike::common::CaseError;
using wavestrike::common::CaseNode;

const char* kDoc =
    "name: demo\n"          // 1
    "fluid:\n"              // 2
    "  density: 1000\n"     // 3
    "  densty: 5\n"         // 4
    "  speed: abc\n"        // 5
    "  gravity: [0, -9.81]\n"  // 6
    "  kind: cubic\n"       // 7
    "list:\n"               // 8
    "  - {a: 1}\n"          // 9
    "  - {a: -2}\n";        // 10

template <class F>
CaseError catch_error(F&& f) {
  try {
    f();
  } catch (const CaseError& e) {
    return e;
  }
  ADD_FAILURE() << "no CaseError thrown";
  return CaseError("", 0, "", "");
}

TEST(CaseFile, UnknownKeyNamesFileLineKeyAndAllowedKeys) {
  const CaseNode root = CaseNode::load_string(kDoc, "dir/demo.yaml");
  const CaseNode fluid = root.map("fluid");
  const CaseError e = catch_error([&] { fluid.allow_keys({"density", "speed", "gravity", "kind"}); });
  EXPECT_EQ(e.file(), "dir/demo.yaml");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "fluid.densty");
  const std::string w = e.what();
  EXPECT_NE(w.find("dir/demo.yaml:4"), std::string::npos) << w;
  EXPECT_NE(w.find("'fluid.densty'"), std::string::npos) << w;
  EXPECT_NE(w.find("density, speed, gravity, kind"), std::string::npos) << w;
}

TEST(CaseFile, WrongTypeMissingKeyAndRange) {
  const CaseNode root = CaseNode::load_string(kDoc, "demo.yaml");
  const CaseNode fluid = root.map("fluid");
  EXPECT_EQ(fluid.real("density", Bounds::positive()), 1000.0);
  CaseError e = catch_error([&] { fluid.real("speed"); });
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.key(), "fluid.speed");
  EXPECT_NE(std::string(e.what()).find("'abc'"), std::string::npos) << e.what();

  e = catch_error([&] { fluid.real("viscosity", Bounds::positive()); });
  EXPECT_EQ(e.key(), "fluid.viscosity");
  EXPECT_EQ(e.line(), fluid.line());  // a missing key: the line of its parent mapping
  EXPECT_GT(e.line(), 0);
  EXPECT_NE(std::string(e.what()).find("missing required key"), std::string::npos) << e.what();

  e = catch_error([&] { fluid.real("density", Bounds::closed(0, 10)); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("in [0, 10]"), std::string::npos) << e.what();

  e = catch_error([&] { fluid.reals("gravity", 3); });
  EXPECT_EQ(e.line(), 6);
  EXPECT_EQ(e.key(), "fluid.gravity");
  EXPECT_NE(std::string(e.what()).find("expected 3 numbers"), std::string::npos) << e.what();
  EXPECT_EQ(fluid.reals("gravity", 2), (std::vector<double>{0.0, -9.81}));

  e = catch_error([&] { fluid.choice("kind", {"cubic_spline", "wendland_c2"}); });
  EXPECT_EQ(e.line(), 7);
  EXPECT_NE(std::string(e.what()).find("cubic_spline, wendland_c2"), std::string::npos) << e.what();
}

TEST(CaseFile, SequenceItemsCarryIndexedPaths) {
  const CaseNode root = CaseNode::load_string(kDoc, "demo.yaml");
  const auto items = root.sequence("list");
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[1].path(), "list[1]");
  const CaseError e = catch_error([&] { items[1].real("a", Bounds::positive()); });
  EXPECT_EQ(e.key(), "list[1].a");
  EXPECT_EQ(e.line(), 10);
  EXPECT_NE(std::string(e.what()).find("> 0"), std::string::npos) << e.what();
}

TEST(CaseFile, YamlSyntaxErrorHasLine) {
  const CaseError e = catch_error([] { CaseNode::load_string("a: 1\nb: [1, 2\nc: 3\n", "bad.yaml"); });
  EXPECT_EQ(e.file(), "bad.yaml");
  EXPECT_GT(e.line(), 0);
  EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos) << e.what();
}

TEST(CaseFile, MissingFileAndNonMapping) {
  CaseError e = catch_error([] { CaseNode::load_file("/nonexistent/dir/case.yaml"); });
  EXPECT_EQ(e.file(), "/nonexistent/dir/case.yaml");
  EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos);
  e = catch_error([] { CaseNode::load_string("- 1\n- 2\n", "list.yaml"); });
  EXPECT_EQ(e.line(), 1);
}

TEST(CaseFile, ResolvePathIsRelativeToTheCaseFile) {
  const CaseNode root = CaseNode::load_string("a: 1\n", "/cases/x/case.yaml");
  EXPECT_EQ(root.resolve_path("ref.csv"), "/cases/x/ref.csv");
  EXPECT_EQ(root.resolve_path("../y/ref.csv"), "/cases/y/ref.csv");
  EXPECT_EQ(root.resolve_path("/abs/ref.csv"), "/abs/ref.csv");
}

TEST(Bounds, DescribeAndContains) {
  EXPECT_EQ(Bounds::any().describe(), "a finite number");
  EXPECT_EQ(Bounds::positive().describe(), "> 0");
  EXPECT_EQ(Bounds::non_negative().describe(), ">= 0");
  EXPECT_EQ(Bounds::closed(0, 1).describe(), "in [0, 1]");
  EXPECT_EQ(Bounds::at_least(2.5).describe(), ">= 2.5");
  EXPECT_EQ((Bounds{0.0, 0.5, true, false}).describe(), "in (0, 0.5]");
  EXPECT_EQ((Bounds{std::nullopt, 3.0, false, true}).describe(), "< 3");

  EXPECT_TRUE(Bounds::any().contains(-1e300));
  EXPECT_FALSE(Bounds::any().contains(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(Bounds::any().contains(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(Bounds::positive().contains(0.0));
  EXPECT_TRUE(Bounds::positive().contains(1e-300));
  EXPECT_TRUE(Bounds::non_negative().contains(0.0));
  EXPECT_FALSE(Bounds::non_negative().contains(-1e-300));
  EXPECT_TRUE(Bounds::closed(0, 1).contains(0.0));
  EXPECT_TRUE(Bounds::closed(0, 1).contains(1.0));
  EXPECT_FALSE(Bounds::closed(0, 1).contains(std::nextafter(1.0, 2.0)));
  const Bounds half_open{0.0, 0.5, true, false};
  EXPECT_FALSE(half_open.contains(0.0));
  EXPECT_TRUE(half_open.contains(0.5));
  const Bounds upper_open{std::nullopt, 3.0, false, true};
  EXPECT_FALSE(upper_open.contains(3.0));
  EXPECT_TRUE(upper_open.contains(-10.0));
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string dir = std::string(WAVESTRIKE_TEST_OUT);
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(CaseFile, HashFileDependsOnEveryByte) {
  const auto a = wavestrike::common::hash_file(write_file("hash_a.txt", "name: x\nb: 1\n"));
  const auto b = wavestrike::common::hash_file(write_file("hash_b.txt", "name: x\nb: 2\n"));
  const auto a2 = wavestrike::common::hash_file(write_file("hash_a2.txt", "name: x\nb: 1\n"));
  EXPECT_EQ(a, a2);
  EXPECT_NE(a, b);
}

// BUG (adapters/common/src/case_file.cpp, hash_file(), line `unsigned long long h = 1469598103934665603ull;`):
// the FNV-1a 64-bit offset basis is 14695981039346656037 (0xcbf29ce484222325); the code has lost the last
// digit. The hash is still deterministic, but it is not FNV-1a as case_file.hpp documents, so any other
// implementation of the coupler's case-hash handshake (a Python launcher, an external FE adapter) disagrees.
// Fix: `unsigned long long h = 14695981039346656037ull;`. Reference: published FNV-1a 64 test vectors
// ("" -> 0xcbf29ce484222325, "a" -> 0xaf63dc4c8601ec8c).
TEST(CaseFile, HashFileIsFnv1a) {
  EXPECT_EQ(wavestrike::common::hash_file(write_file("hash_empty.txt", "")), 0xcbf29ce484222325ull);
  EXPECT_EQ(wavestrike::common::hash_file(write_file("hash_1.txt", "a")), 0xaf63dc4c8601ec8cull);
}

}  // namespace

// Shared keys of a coupled case (dimension, gravity, time.end) are written once at the top; a section
// takes them from there, and a repeated one must agree.
TEST(CaseNodeShared, SectionInheritsAMissingKeyWithItsLine) {
  const CaseNode root = CaseNode::load_string(
      "dimension: 2\n"               // 1
      "gravity: [0, -9.81]\n"        // 2
      "time: {end: 0.5}\n"           // 3
      "structure:\n"                 // 4
      "  case: s\n",                 // 5
      "c.yaml");
  const CaseNode s = root.map("structure");
  s.inherit("dimension", root, "dimension");
  s.inherit("gravity", root, "gravity");
  s.map_or_empty("time").inherit("end", root.map("time"), "end");
  EXPECT_EQ(s.integer("dimension"), 2);
  EXPECT_EQ(s.reals("gravity", 2)[1], -9.81);
  EXPECT_EQ(s.map("time").real("end"), 0.5);
  // An error about the inherited value names the line it was written on.
  const CaseError e = catch_error([&] { s.integer("dimension", Bounds::closed(3, 3)); });
  EXPECT_EQ(e.line(), 1);
  s.inherit("nothing", root, "absent");  // nothing to inherit
  EXPECT_FALSE(s.has("nothing"));
}

TEST(CaseNodeShared, ARepeatedKeyMustAgreeAndTheErrorNamesBothLines) {
  const CaseNode root = CaseNode::load_string(
      "dimension: 2\n"                  // 1
      "gravity: [0, -9.81]\n"           // 2
      "structure:\n"                    // 3
      "  dimension: 2.0\n"              // 4: the same number
      "  gravity: [0, -9.8]\n",         // 5: differs
      "c.yaml");
  const CaseNode s = root.map("structure");
  EXPECT_NO_THROW(s.inherit("dimension", root, "dimension"));
  const CaseError e = catch_error([&] { s.inherit("gravity", root, "gravity"); });
  EXPECT_EQ(e.file(), "c.yaml");
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.key(), "structure.gravity");
  const std::string what = e.what();
  EXPECT_NE(what.find("[0, -9.8] differs from 'gravity' = [0, -9.81] at line 2"), std::string::npos) << what;
}
