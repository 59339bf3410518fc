// wavestrike-fake-sph: a stand-in for wavestrike-sph in the coupling tests. It answers each window with
// a penalty force pushing the interface nodes up out of a "water" surface, F_up = k V max(0, s - x_up),
// and a proposed dt_sph (constant, or varying with the window). With Ns ranks each rank contributes
// F / Ns and its own dt (rank r: dt (1 + 0.1 r)), so the client's sum and minimum over ranks are
// exercised. It reports the work of the reaction on the "fluid" over each window, -F . v dt (exact for
// nodes moving at constant velocity, as the fake FE's do), so the coupler's fluid work must equal minus
// its structure work.
//
//   fake_sph:
//     dt: 1.0e-4           # s
//     dt_variation: 0.0    # relative: dt (1 + a sin(1.3 window))
//     stiffness: 1.0e6     # k, N/m^4 (force per volume per depth)
//     dp: 1.0              # contact layer thickness, m: a node's volume is its tributary area x dp (the real
//                          # SPH takes contact.dp_avg)
//     surface: 0.95        # s, m (up axis: y in 2D, z in 3D)
//     busy_s: 0.0          # wall seconds of busy computing per window (a stand-in for the SPH step)
//     linger_s: 0.0        # seconds of sleep after the run, before finalize() (writing final output)
//     fault: {window: 5, rank: 0, mode: kill}   # optional (see adapters/fake_fe/fault.hpp)
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <thread>
#include <cmath>
#include <nlohmann/json.hpp>

#include "fault.hpp"
#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/coupling/participant.hpp"

int main(int argc, char** argv) {
  using namespace wavestrike;
  CLI::App app{"wavestrike-fake-sph: fake SPH participant for coupling tests"};
  std::string case_file, out_dir;
  app.add_option("case", case_file)->required();
  app.add_option("--out", out_dir)->required();
  CLI11_PARSE(app, argc, argv);

  coupling::Participant p(coupling::Role::sph, case_file, argc, argv);
  double dt = 0, dt_variation = 0, stiffness = 0, surface = 0, busy_s = 0, linger_s = 0, dp = 1.0;
  fake::Fault fault;
  try {
    const auto s = common::CaseNode::load_file(case_file).map("fake_sph");
    s.allow_keys({"dt", "dt_variation", "stiffness", "surface", "dp", "busy_s", "linger_s", "fault"});
    dp = s.real_or("dp", 1.0, common::Bounds::positive());
    linger_s = s.real_or("linger_s", 0.0, common::Bounds::closed(0.0, 10.0));
    busy_s = s.real_or("busy_s", 0.0, common::Bounds::closed(0.0, 10.0));
    dt = s.real("dt", common::Bounds::positive());
    dt_variation = s.real_or("dt_variation", 0.0, common::Bounds::closed(0.0, 0.9));
    stiffness = s.real_or("stiffness", 1e6, common::Bounds::non_negative());
    surface = s.real_or("surface", 0.0, common::Bounds::any());
    fault = fake::Fault::from(s);
    if (p.rank() == 0) common::make_output_dir(out_dir);
  } catch (const std::exception& e) {
    p.abort(e.what());
  }
  p.initialize();
  const int dim = p.setup().dim;
  std::vector<double> volumes;
  for (double a : p.setup().node_areas) volumes.push_back(a * dp);
  const double share = 1.0 / p.size();

  double work_previous = NAN, max_force = 0.0;
  long long windows = 0, outputs = 0, restarts = 0, relaxation_windows = 0;
  while (auto nodes = p.receive_interface()) {
    std::vector<double> force(nodes->positions.size(), 0.0);
    for (std::size_t i = 0; i < volumes.size(); ++i) {
      const double depth = surface - nodes->positions[i * dim + dim - 1];
      force[i * dim + dim - 1] = stiffness * volumes[i] * std::max(0.0, depth);
      max_force = std::max(max_force, force[i * dim + dim - 1]);
    }
    const double my_dt = dt * (1.0 + dt_variation * std::sin(1.3 * static_cast<double>(nodes->window))) *
                         (1.0 + 0.1 * p.rank());
    std::vector<double> my_force = force;
    for (double& v : my_force) v *= share;
    if (fault.due(p) && fault.trigger(p, "fake sph")) my_force[0] = std::nan("");
    const coupling::Window w = p.send_forces(my_force, my_dt, work_previous);
    if (busy_s > 0) {  // the SPH step, overlapping the FE sub-steps
      const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(busy_s);
      volatile double sink = 0;
      while (std::chrono::steady_clock::now() < until) sink = sink + 1.0;
    }
    if (w.dt_ticks > common::SimClock::to_ticks_floor(my_dt) && p.rank() == 0)
      p.abort("the coupler's window (" + std::to_string(w.dt_ticks) + " ticks) is longer than dt_sph");
    work_previous = 0.0;
    for (std::size_t i = 0; i < force.size(); ++i) work_previous -= my_force[i] * nodes->velocities[i] * w.dt();
    ++windows;
    outputs += w.write_output;
    restarts += w.write_restart;
    relaxation_windows += w.phase == coupling::Phase::relaxation;
  }
  if (p.rank() == 0) {
    nlohmann::json s;
    s["program"] = "wavestrike-fake-sph";
    s["status"] = "ok";
    s["ranks"] = p.size();
    s["windows"] = windows;
    s["relaxation_windows"] = relaxation_windows;
    s["outputs"] = outputs;
    s["restarts"] = restarts;
    std::vector<common::Metric> metrics;
    metrics.push_back({"max_node_force", max_force, {}, {}, true, "N", "largest penalty force on a node"});
    s["metrics"] = common::metrics_to_json(metrics);
    common::write_text_atomic(out_dir + "/summary.json", s.dump(2) + "\n");
  }
  if (linger_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(linger_s));
  p.finalize(work_previous);
  return 0;
}
