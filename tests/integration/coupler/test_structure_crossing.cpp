// Issue 12: fluid particles through a structure (metric particles_through_structure, sph/crossing.hpp),
// with the real wavestrike-sph and wavestrike-fe through `wavestrike run`. A thin rigid plate driven
// into a water layer far faster than its contact layer can hold (dynamic pressure 300 x the layer's
// design pressure) must be crossed, counted in the history and the summary, and stop the job when the
// case makes a crossing fatal; the same plate driven slowly, with a layer sized for it, must not be.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "job_runner.hpp"
#include "wavestrike/common/run_output.hpp"

using namespace wavestrike::test;

namespace {
const std::string kCases = std::string(WAVESTRIKE_SOURCE_DIR) + "/tests/integration/coupler/cases/";

JobResult launch(const std::string& case_file, const std::string& out) {
  return run_command(std::string(WAVESTRIKE_LAUNCHER_EXE) + " run " + case_file + " --out " + out + " --timeout 120");
}
}  // namespace

TEST(StructureCrossing, FastPlateIsCrossedAndCounted) {
  const std::string dir = test_dir("crossing_fast");
  const JobResult r = launch(kCases + "crossing_fast_plate.yaml", dir + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(dir + "/out/summary.json");
  const auto& m = s["metrics"]["sph"]["particles_through_structure"];
  const double n = m["value"].get<double>();
  EXPECT_GT(n, 0) << "a plate at 300 x the layer's design pressure went through the water uncounted";
  EXPECT_FALSE(m["pass"].get<bool>());
  EXPECT_EQ(m["reference"].get<double>(), 0.0);
  // the history column is the running count: never falls, ends at the metric
  const auto h = wavestrike::common::CsvTable::read(dir + "/out/sph/history.csv");
  const auto c = h.column("particles_through_structure");
  ASSERT_FALSE(c.empty());
  for (std::size_t k = 1; k < c.size(); ++k) EXPECT_GE(c[k], c[k - 1]);
  EXPECT_EQ(c.back(), n);
  EXPECT_NE(r.output.find("crossed the structure"), std::string::npos) << r.output;
}

TEST(StructureCrossing, FatalCrossingStopsTheJobNamingParticlePlaceAndTime) {
  const std::string dir = test_dir("crossing_fatal");
  std::ifstream in(kCases + "crossing_fast_plate.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string fatal = std::regex_replace(text.str(), std::regex("density_band: 0.9"),
                                               "density_band: 0.9\n  structure_crossing: fatal");
  ASSERT_NE(fatal, text.str());
  const std::string file = write_file(dir + "/crossing_fatal.yaml", fatal);
  const JobResult r = launch(file, dir + "/out");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex("t = [0-9.e-]+ s \\(window [0-9]+\\): fluid particle [0-9]+ crossed the "
                                                     "structure at \\([0-9.e-]+, [0-9.e-]+\\) m through the facet of FE nodes")))
      << r.output;
  EXPECT_NE(r.output.find("checks.structure_crossing is 'fatal'"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/sph/failed_state.h5"));
}

TEST(StructureCrossing, SlowPlateWithAFittingLayerIsNotCrossed) {
  const std::string dir = test_dir("crossing_slow");
  const JobResult r = launch(kCases + "crossing_slow_plate.yaml", dir + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(dir + "/out/summary.json");
  const auto& m = s["metrics"]["sph"]["particles_through_structure"];
  EXPECT_EQ(m["value"].get<double>(), 0.0) << r.output;
  EXPECT_TRUE(m["pass"].get<bool>());
  // the plate did enter the water (4 cm by the end): the water pushed on it
  const auto h = wavestrike::common::CsvTable::read(dir + "/out/sph/history.csv");
  double peak = 0;
  for (double f : h.column("contact_force_y")) peak = std::max(peak, std::abs(f));
  EXPECT_GT(peak, 50.0) << "the plate never met the water";
}

// Issue 12, element erosion: a soft, brittle shell panel driven by its edges into water erodes; the eroded
// shells' facets leave the SPH's interface (the FE sends the facet mask each window), the water flows
// through the opening and the run counts it as particles through openings, not as a failure.
TEST(StructureCrossing, TornPanelLetsTheWaterThroughAndCountsIt) {
  const std::string dir = test_dir("crossing_tear");
  const JobResult r = launch(kCases + "tearing_panel_3d.yaml", dir + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto fe = read_json(dir + "/out/fe/summary.json");
  const auto eroded = fe["shells"]["eroded"].get<double>();
  EXPECT_GT(eroded, 0) << "the panel did not tear";
  const auto sph = read_json(dir + "/out/sph/summary.json");
  const auto& sc = sph["structure_crossing"];
  // every eroded shell's facet is out of the interface (one facet per shell of the contact part)
  EXPECT_EQ(sc["failed_facets"].get<double>(), eroded);
  EXPECT_GT(sc["particles_through_openings"].get<double>(), 0) << "no water went through the tear";
  const auto h = wavestrike::common::CsvTable::read(dir + "/out/sph/history.csv");
  const auto c = h.column("particles_through_openings");
  ASSERT_FALSE(c.empty());
  for (std::size_t k = 1; k < c.size(); ++k) EXPECT_GE(c[k], c[k - 1]);
  EXPECT_EQ(c.back(), sc["particles_through_openings"].get<double>());
  EXPECT_NE(r.output.find("failed (eroded): out of the interface"), std::string::npos) << r.output;
}
