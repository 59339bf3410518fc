// HistoryWriter + CsvTable round trip; write_text_atomic; make_output_dir.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "wavestrike/common/run_output.hpp"

namespace {
namespace fs = std::filesystem;
using namespace wavestrike::common;

std::string out_dir(const std::string& name) {
  const std::string d = std::string(WAVESTRIKE_TEST_OUT) + "/" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(HistoryWriter, CsvRoundTrip) {
  const std::string path = out_dir("history") + "/history.csv";
  const std::vector<std::vector<double>> rows{{0.0, 1.5, -2.25}, {0.001, 1e-12, 123456.789}, {0.002, -0.5, 3.0}};
  {
    HistoryWriter w(path, {{"t", "s"}, {"kinetic_energy", "J/m"}, {"front_x", "m"}});
    EXPECT_TRUE(w.is_open());
    EXPECT_EQ(w.columns(), 3u);
    for (const auto& r : rows) w.row(r);
    EXPECT_THROW(w.row({1.0}), std::logic_error);
  }
  EXPECT_EQ(slurp(path).substr(0, slurp(path).find('\n')), "t [s],kinetic_energy [J/m],front_x [m]");
  const CsvTable t = CsvTable::read(path);
  ASSERT_EQ(t.header.size(), 3u);
  EXPECT_EQ(t.header[1], "kinetic_energy [J/m]");
  ASSERT_EQ(t.rows.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < 3; ++j)  // %.10g: 10 significant digits
      EXPECT_NEAR(t.rows[i][j], rows[i][j], 1e-10 * std::abs(rows[i][j]) + 1e-300) << i << "," << j;
  EXPECT_EQ(t.column("front_x"), (std::vector<double>{-2.25, 123456.789, 3.0}));
  EXPECT_EQ(t.column("front_x [m]").size(), 3u);
  EXPECT_THROW(t.column("nope"), std::runtime_error);
}

TEST(HistoryWriter, AppendKeepsHeaderOnce) {
  const std::string path = out_dir("history_append") + "/h.csv";
  { HistoryWriter w(path, {{"t", "s"}}); w.row({1.0}); }
  { HistoryWriter w(path, {{"t", "s"}}, /*append=*/true); w.row({2.0}); }
  const CsvTable t = CsvTable::read(path);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1][0], 2.0);
}

TEST(CsvTable, CommentsTabsAndErrors) {
  const std::string dir = out_dir("csv");
  { std::ofstream(dir + "/a.csv") << "# comment\nT\tZ\n0.5\t1.25\r\n# mid\n1.0\t2.0\n"; }
  const CsvTable t = CsvTable::read(dir + "/a.csv");
  EXPECT_EQ(t.header, (std::vector<std::string>{"T", "Z"}));
  EXPECT_EQ(t.column("Z"), (std::vector<double>{1.25, 2.0}));
  { std::ofstream(dir + "/b.csv") << "x,y\n1,zz\n"; }
  try {
    CsvTable::read(dir + "/b.csv");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("b.csv:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CsvTable::read(dir + "/missing.csv"), std::runtime_error);
}

TEST(RunOutput, WriteTextAtomicLeavesNoTmp) {
  const std::string dir = out_dir("atomic");
  write_text_atomic(dir + "/summary.json", "{\"a\": 1}\n");
  write_text_atomic(dir + "/summary.json", "{\"a\": 2}\n");
  EXPECT_EQ(slurp(dir + "/summary.json"), "{\"a\": 2}\n");
  EXPECT_FALSE(fs::exists(dir + "/summary.json.tmp"));
  make_output_dir(dir + "/x/y/z");
  EXPECT_TRUE(fs::is_directory(dir + "/x/y/z"));
}

TEST(RunOutput, MetricsToJson) {
  std::vector<Metric> m{{"err", 0.1, 0.0, 0.2, true, "-", "note"}, {"v", NAN, std::nullopt, std::nullopt, false, "", ""}};
  const auto j = metrics_to_json(m);
  EXPECT_EQ(j["err"]["value"].get<double>(), 0.1);
  EXPECT_EQ(j["err"]["tolerance"].get<double>(), 0.2);
  EXPECT_TRUE(j["err"]["pass"].get<bool>());
  EXPECT_TRUE(j["v"]["value"].is_null());
  EXPECT_TRUE(j["v"]["reference"].is_null());
}

}  // namespace
