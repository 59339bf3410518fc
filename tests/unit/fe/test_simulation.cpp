// Simulation<D>: the FE driver both loops use (issue 10). A rigid box in free fall, checked against the
// closed form y(t) = y0 + v0 t - g t^2 / 2 and energy conservation, and the shared files: the
// summary keys both runs write, the energy balance metric, and the coupled history's own columns.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "wavestrike/common/run_output.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/fe/case_spec.hpp"
#include "wavestrike/fe/simulation.hpp"

using namespace wavestrike::fe;
using wavestrike::common::SimClock;

namespace {

const char* kFreeFall = R"(case: free_fall
dimension: 2
time: {end: 1.0, output_interval: 0.1, max_step: 1.0e-3}
gravity: [0, -9.81]
parts:
  - name: box
    type: rigid
    shape:
      polygon: {points: [[-0.5, -0.25], [0.5, -0.25], [0.5, 0.25], [-0.5, 0.25]], node_spacing: 0.1}
    mass: 100.0
    velocity: [0.0, 7.95]
probes:
  - {name: y_cg, body: box, quantity: position, component: y}
metrics:
  - {name: y_cg_final, probe: y_cg, kind: final, reference: 3.045, tolerance: 1.0e-9, unit: m}
)";

std::string fresh_dir(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("wavestrike_fe_sim_" + name)).string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Advances to t_end in steps of at most the stable step and records an output every 0.1 s.
void run_to(Simulation<2>& sim, double t_end, bool transient) {
  auto& s = sim.solver();
  const std::int64_t out = SimClock::to_ticks_nearest(0.1), end = SimClock::to_ticks_nearest(t_end);
  while (s.time_ticks() < end) {
    const std::int64_t next = std::min(end, (s.time_ticks() / out + 1) * out);
    while (s.time_ticks() < next) s.step_ticks(std::min(s.stable_step_ticks(), next - s.time_ticks()));
    sim.record(1e-3, transient, transient ? 1.0 : 0.0, 1.0);
  }
}

}  // namespace

TEST(FeSimulation, StandAloneSummaryHasTheSharedKeysTheClosedFormAndTheEnergyBalance) {
  const CaseSpec spec = load_case_string(kFreeFall, "free_fall.yaml");
  const std::string dir = fresh_dir("standalone");
  Simulation<2> sim(spec, dir, /*coupled=*/false, std::nan(""));
  sim.open_history();
  sim.record(1e-3, true);
  run_to(sim, 1.0, true);
  const auto s = sim.summary("ok");
  for (const char* key : {"case", "program", "dimension", "threads", "nodes", "elements", "rigid_bodies",
                          "interface_nodes", "status", "wall_s", "steps", "element_steps", "element_steps_per_s",
                          "t_end_s", "energies", "metrics", "metrics_pass", "plots"})
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_EQ(s["rigid_bodies"], 1);
  EXPECT_EQ(s["status"], "ok");
  // y0 + v0 t - g t^2 / 2 at t = 1 s; the central difference is exact for a constant acceleration.
  EXPECT_NEAR(s["metrics"]["y_cg_final"]["value"].get<double>(), 3.045, 1e-9);
  // Energy is conserved in free fall: the balance metric is there and passes its 1 % tolerance.
  const auto& eb = s["metrics"]["energy_balance_error"];
  EXPECT_GE(eb["value"].get<double>(), 0.0);
  EXPECT_LE(eb["value"].get<double>(), 0.01);
  EXPECT_TRUE(eb["pass"].get<bool>());
  EXPECT_TRUE(s["metrics_pass"].get<bool>());
  const auto h = wavestrike::common::CsvTable::read(dir + "/history.csv");
  EXPECT_EQ(h.rows.size(), 11u);  // t = 0, 0.1, ..., 1
  EXPECT_EQ(std::count(h.header.begin(), h.header.end(), "phase"), 0);
}

TEST(FeSimulation, CoupledHistoryAddsPhaseAndNSubAndTheRelaxationStaysOutOfTheSeries) {
  const CaseSpec spec = load_case_string(kFreeFall, "free_fall.yaml");
  const std::string dir = fresh_dir("coupled");
  Simulation<2> sim(spec, dir, /*coupled=*/true, 0.0);
  sim.open_history();
  run_to(sim, 0.5, /*transient=*/false);  // rows of a (coupler's) relaxation phase
  EXPECT_EQ(sim.max_balance_error(), 0.0);  // the balance metric covers the transient only
  run_to(sim, 1.0, /*transient=*/true);
  const auto s = sim.summary("ok");
  // The final value comes from the transient's series: y at t = 1 s.
  EXPECT_NEAR(s["metrics"]["y_cg_final"]["value"].get<double>(), 3.045, 1e-9);
  const auto h = wavestrike::common::CsvTable::read(dir + "/history.csv");
  EXPECT_EQ(h.rows.size(), 10u);
  const auto phase = h.column("phase"), n_sub = h.column("n_sub");
  EXPECT_EQ(phase.front(), 0.0);
  EXPECT_EQ(phase.back(), 1.0);
  EXPECT_EQ(n_sub.back(), 1.0);
}
