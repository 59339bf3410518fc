// RestartData: write/read round trip (doubles bitwise, int64, text) and an atomic write.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>

#include "wavestrike/common/restart_file.hpp"

namespace {
namespace fs = std::filesystem;
using wavestrike::common::RestartData;

std::string out_dir(const std::string& name) {
  const std::string d = std::string(WAVESTRIKE_TEST_OUT) + "/" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(RestartData, RoundTripIsBitwise) {
  const std::string dir = out_dir("restart");
  RestartData r;
  r.reals["x"] = {0.1, -0.0, 1.0 / 3.0, std::nextafter(1.0, 2.0), 5e-324, std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::infinity()};
  r.reals["empty"] = {};
  r.reals["scalar"] = {2.5};
  r.integers["id"] = {0, -1, std::numeric_limits<std::int64_t>::max(), std::numeric_limits<std::int64_t>::min()};
  r.integers["step"] = {123456789012345LL};
  r.texts["program"] = "wavestrike-sph";
  r.texts["phase"] = "relaxed state: \xc3\xa9t\xc3\xa9";
  r.write(dir + "/restart.h5");
  EXPECT_TRUE(fs::exists(dir + "/restart.h5"));
  EXPECT_FALSE(fs::exists(dir + "/restart.h5.tmp"));

  const RestartData q = RestartData::read(dir + "/restart.h5");
  EXPECT_EQ(q.source, dir + "/restart.h5");
  ASSERT_EQ(q.real_array("x").size(), r.reals["x"].size());
  for (std::size_t i = 0; i < r.reals["x"].size(); ++i) EXPECT_TRUE(same_bits(q.real_array("x")[i], r.reals["x"][i])) << i;
  EXPECT_TRUE(q.real_array("empty").empty());
  EXPECT_EQ(q.real_scalar("scalar"), 2.5);
  EXPECT_EQ(q.integer_array("id"), r.integers["id"]);
  EXPECT_EQ(q.integer_scalar("step"), 123456789012345LL);
  EXPECT_EQ(q.text("program"), "wavestrike-sph");
  EXPECT_EQ(q.text("phase"), r.texts["phase"]);
  EXPECT_EQ(q.reals.size(), r.reals.size());
  EXPECT_EQ(q.integers.size(), r.integers.size());
  EXPECT_EQ(q.texts.size(), r.texts.size());
  EXPECT_THROW(q.real_array("nope"), std::runtime_error);
  EXPECT_THROW(q.real_scalar("x"), std::runtime_error);
  EXPECT_THROW(q.text("nope"), std::runtime_error);
}

TEST(RestartData, OverwriteIsAtomicAndComplete) {
  const std::string dir = out_dir("restart_atomic");
  const std::string path = dir + "/restart.h5";
  RestartData a;
  a.reals["x"] = std::vector<double>(1000, 1.0);
  a.write(path);
  RestartData b;
  b.reals["x"] = {2.0};
  b.write(path);  // replaces the old file in one rename
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const RestartData q = RestartData::read(path);
  EXPECT_EQ(q.real_array("x"), (std::vector<double>{2.0}));
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename(), "restart.h5");
}

TEST(RestartData, ReadErrorsNameTheFile) {
  const std::string dir = out_dir("restart_err");
  try {
    RestartData::read(dir + "/missing.h5");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/missing.h5"), std::string::npos);
  }
  { FILE* f = std::fopen((dir + "/junk.h5").c_str(), "w"); std::fputs("not hdf5", f); std::fclose(f); }
  try {
    RestartData::read(dir + "/junk.h5");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("junk.h5"), std::string::npos);
  }
}

}  // namespace
