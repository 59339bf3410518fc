// Simulation<D> (sph/simulation.hpp), the one driver object of the stand-alone and the coupled loop:
//  - history.csv leads with the shared columns (t, kinetic_energy, max_velocity, dt, the case analysis,
//    the probes) and a loop's own columns come after them;
//  - a row before the transient (a coupled relaxation) has NaN probe values; at rest in the hydrostatic
//    initial state the kinetic energy and the largest speed are 0 and the pressure probe reads the Tait
//    profile (FORMULAS.md 1) within the interpolation error of test_probes.cpp;
//  - step() counts steps and samples the probes only in the transient;
//  - restart kinds go to the files the loops expect, with the kind as the phase;
//  - summary.json has the shared keys, and the metrics only for status "ok".
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/restart_file.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/sph/case_config.hpp"
#include "wavestrike/sph/simulation.hpp"

namespace {

using namespace wavestrike;
using namespace wavestrike::sph;

const char* kTank = R"(
name: simulation_tank_2d
dimension: 2
time: {end: 1.0, output_interval: 0.01}
fluid: {density: 1000, sound_speed: 20, gravity: [0, -9.81]}
numerics: {kernel: cubic_spline, particle_spacing: 0.01, h_over_dp: 1.3, cfl: 0.2}
geometry:
  fluid:
    - box: {min: [0, 0], max: [0.4, 0.3]}
  walls:
    - tank: {min: [0, 0], max: [0.4, 0.5], layers: 3}
      name: tank
analysis:
  hydrostatic: {l2_tolerance: 0.01, max_tolerance: 0.02, drift_tolerance_dp: 0.5, average_from: 0.0}
probes:
  - {name: p_mid, type: pressure, position: [0.2, 0.1]}
  - {name: f_tank_y, type: force, wall: tank, component: y}
)";

std::string fresh_dir(const std::string& name) {
  const std::string dir = "simulation_test_out/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(Simulation, SharedHistoryColumnsLeadAndALoopsOwnFollow) {
  const SphCase c = parse_sph_case(common::CaseNode::load_string(kTank, "simulation_tank.yaml"));
  const std::string dir = fresh_dir("columns");
  Simulation<2> sim(c, Solver<2>(c, build_particles<2>(c)), dir, std::nullopt);
  std::vector<std::string> names;
  for (const auto& col : sim.history_columns()) names.push_back(col.name);
  EXPECT_EQ(names, (std::vector<std::string>{"t", "kinetic_energy", "max_velocity", "dt", "surface_level", "p_mid",
                                             "f_tank_y"}));
  sim.open_history({{"phase", "-"}});

  // Before the transient (a coupled relaxation): the probes read NaN.
  sim.record_history({0.0});
  sim.begin_transient();
  const std::vector<double> row = sim.history_values();
  sim.write_history_row(row, {1.0});
  ASSERT_EQ(row.size(), names.size());
  EXPECT_EQ(row[1], 0.0);  // the fluid starts at rest
  EXPECT_EQ(row[2], 0.0);
  EXPECT_NEAR(row[4], 0.3, 1e-12);  // the initial free surface (the top of the fluid box)
  // Tait hydrostatic pressure at 0.2 m depth (FORMULAS.md 1); the kernel interpolation near the wall-free
  // middle of the tank is within 1 % (test_probes.cpp bounds it tighter per kernel).
  const double p_exact = sim.solver().eos().hydrostatic_pressure(0.2, 9.81);
  EXPECT_NEAR(row[5], p_exact, 0.01 * p_exact);
  // The tank carries about the water's weight at the unrelaxed initial state (5 %, as in test_probes.cpp).
  EXPECT_NEAR(row[6], -1000 * 0.4 * 0.3 * 9.81, 0.05 * 1000 * 0.4 * 0.3 * 9.81);

  const auto h = common::CsvTable::read(dir + "/history.csv");
  ASSERT_EQ(h.rows.size(), 2u);
  EXPECT_EQ(h.column("phase"), (std::vector<double>{0.0, 1.0}));
  EXPECT_TRUE(std::isnan(h.column("p_mid")[0]));
  EXPECT_FALSE(std::isnan(h.column("p_mid")[1]));
}

TEST(Simulation, StepsRestartsAndSummary) {
  const SphCase c = parse_sph_case(common::CaseNode::load_string(kTank, "simulation_tank.yaml"));
  const std::string dir = fresh_dir("summary");
  Simulation<2> sim(c, Solver<2>(c, build_particles<2>(c)), dir, std::nullopt);
  const auto dt = common::SimClock::to_ticks_floor(sim.solver().stable_time_step());
  sim.step(dt);  // before the transient: no probes
  EXPECT_EQ(sim.probes(), nullptr);
  sim.write_restart("relaxed");
  EXPECT_EQ(common::RestartData::read(dir + "/relaxed.h5").text("phase"), "relaxed");
  EXPECT_EQ(common::RestartData::read(dir + "/restart.h5").text("phase"), "relaxed");
  sim.begin_transient();
  sim.open_history();
  sim.record_history();
  for (int k = 0; k < 3; ++k) sim.step(dt);
  sim.record_history();
  EXPECT_EQ(sim.steps(), 4);
  ASSERT_NE(sim.probes(), nullptr);
  // The pressure probe samples at its interval (the output interval): its first sample only so far.
  EXPECT_EQ(sim.probes()->series(0).t.size(), 1u);
  sim.write_restart("transient");
  EXPECT_EQ(common::RestartData::read(dir + "/restart.h5").text("phase"), "transient");
  sim.write_restart("failed");
  EXPECT_TRUE(std::filesystem::exists(dir + "/failed_state.h5"));

  const auto failed = sim.summary("failed");
  EXPECT_FALSE(failed.contains("metrics"));
  const auto s = sim.summary("ok");
  for (const char* key : {"case", "case_file", "program", "dimension", "threads", "particles", "fluid_particles",
                          "wall_particles", "numerics", "status", "wall_s", "steps", "t_end", "particle_steps_per_s",
                          "mean_neighbours", "bytes_per_particle", "metrics", "metrics_pass", "plots", "hydrostatic"})
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_EQ(s["steps"], 4);
  EXPECT_TRUE(s["metrics"].contains("pressure_l2_error"));
  sim.write_summary(s);
  EXPECT_TRUE(std::filesystem::exists(dir + "/summary.json"));
}

}  // namespace
