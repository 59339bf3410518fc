// wavestrike-fake-fe: a structure back end with prescribed motion, for tests of the coupling
// (`structure: {backend: fake, fake: {...}}`). Its interface nodes lie on a line and move at a constant
// velocity whatever the forces; it sub-cycles exactly as a real explicit FE program would (n_sub
// steps of the window's sub_step_dt) and checks the sub-steps, so a test can compare the sub-steps it
// took with the coupler's schedule. Writes DIR/summary.json with its metrics.
//
//   structure:
//     backend: fake
//     fake:
//       dim: 2                    # 2 or 3
//       nodes: 4                  # interface nodes, ids 100, 101, ...
//       origin: [0.0, 1.0]        # first node, m
//       spacing: [0.1, 0.0]       # between nodes, m
//       velocity: [0.0, -0.5]     # prescribed, m/s
//       volume: 1.0e-4            # per node
//       dt: 1.5e-5                # the stable step it proposes, s
//       dt_variation: 0.0         # relative: dt * (1 + a sin(window)), to exercise a varying n_sub
//       fault: {window: 5, mode: abort}   # optional, tests (see fault.hpp)
#include <sys/resource.h>

#include <CLI/CLI.hpp>

#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "fault.hpp"
#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/logging.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/coupling/participant.hpp"

namespace {
using namespace wavestrike;

double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

struct FakeStructure {
  int dim = 2;
  int nodes = 4;
  std::vector<double> origin, spacing, velocity;
  double volume = 1e-4, dt = 1.5e-5, dt_variation = 0.0;
  double ramp = 0.0;  ///< [s] the speed rises as (1 - cos(pi t / ramp)) / 2 to `velocity` (0: at once)
  fake::Fault fault;

  static FakeStructure load(const std::string& file) {
    const auto root = common::CaseNode::load_file(file);
    const auto s = root.map("structure").map("fake");
    s.allow_keys({"dim", "nodes", "origin", "spacing", "velocity", "ramp", "volume", "dt", "dt_variation", "fault"});
    FakeStructure f;
    f.dim = static_cast<int>(s.integer("dim", common::Bounds::closed(2, 3)));
    f.nodes = static_cast<int>(s.integer_or("nodes", 4, common::Bounds::closed(1, 1e7)));
    f.origin = s.reals("origin", f.dim);
    f.spacing = s.reals_or("spacing", std::vector<double>(f.dim, 0.1), f.dim);
    f.velocity = s.reals_or("velocity", std::vector<double>(f.dim, 0.0), f.dim);
    f.ramp = s.real_or("ramp", 0.0, common::Bounds::non_negative());
    f.volume = s.real_or("volume", 1e-4, common::Bounds::positive());
    f.dt = s.real("dt", common::Bounds::positive());
    f.dt_variation = s.real_or("dt_variation", 0.0, common::Bounds::closed(0.0, 0.9));
    f.fault = fake::Fault::from(s);
    return f;
  }
};
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wavestrike-fake-fe: prescribed-motion structure back end for coupling tests"};
  std::string case_file, out_dir;
  app.add_option("case", case_file)->required();
  app.add_option("--out", out_dir)->required();
  CLI11_PARSE(app, argc, argv);

  coupling::Participant p(coupling::Role::fe, case_file, argc, argv);
  FakeStructure f;
  try {
    f = FakeStructure::load(case_file);
    if (p.rank() == 0) common::make_output_dir(out_dir);
  } catch (const std::exception& e) {
    p.abort(e.what());
  }
  const std::size_t n = static_cast<std::size_t>(f.nodes) * f.dim;
  std::vector<std::int64_t> ids(f.nodes);
  std::vector<double> x0(n), x(n), v(n), volumes(f.nodes, f.volume);
  for (int i = 0; i < f.nodes; ++i) {
    ids[i] = 100 + i;
    for (int d = 0; d < f.dim; ++d) {
      x0[i * f.dim + d] = f.origin[d] + i * f.spacing[d];
      v[i * f.dim + d] = f.velocity[d];
    }
  }
  x = x0;
  // The prescribed motion: speed factor and distance travelled (in units of `velocity`) at time t. A
  // smooth start keeps the water from an impulsive (acoustic) load that no explicit scheme resolves well.
  auto speed_factor = [&](double t) { return f.ramp > 0 && t < f.ramp ? 0.5 * (1 - std::cos(M_PI * t / f.ramp)) : 1.0; };
  auto travel = [&](double t) {
    if (f.ramp <= 0) return t;
    if (t >= f.ramp) return t - 0.5 * f.ramp;
    return 0.5 * t - f.ramp / (2 * M_PI) * std::sin(M_PI * t / f.ramp);
  };
  for (std::size_t i = 0; i < n; ++i) v[i] = f.velocity[i % f.dim] * speed_factor(0.0);
  p.set_interface_nodes(ids, x0, volumes, f.dim);
  p.initialize();

  // Time of the prescribed motion: elapsed ticks over all phases (counted, never accumulated).
  std::int64_t elapsed_ticks = 0, sub_steps = 0, windows = 0, outputs = 0, restarts = 0;
  double impulse[3] = {0, 0, 0}, work = 0.0;
  auto dt_fe_of = [&](std::int64_t window) {
    return f.dt * (1.0 + f.dt_variation * std::sin(0.7 * static_cast<double>(window)));
  };
  for (;;) {
    const double dt_fe = dt_fe_of(p.window_index());
    std::vector<double> x_sent = x;
    if (f.fault.due(p) && f.fault.trigger(p, "fake fe")) x_sent[0] = std::nan("");
    auto w = p.exchange_structure(x_sent, v, dt_fe);
    if (!w) break;
    const auto& force = p.forces();
    if (force.size() != n) p.abort("forces of " + std::to_string(force.size()) + " values on FE rank " + std::to_string(p.rank()));
    const std::int64_t dt_fe_ticks = common::SimClock::to_ticks_floor(dt_fe);
    for (int k = 0; k < w->n_sub; ++k) {
      const std::int64_t len = w->sub_step_end_ticks(k + 1) - w->sub_step_end_ticks(k);
      if (len > dt_fe_ticks || len < 1)
        p.abort("sub-step " + std::to_string(k) + " of " + std::to_string(w->n_sub) + " is " + std::to_string(len) +
                " ticks, dt_fe is " + std::to_string(dt_fe_ticks) + " ticks");
      ++sub_steps;
    }
    if (w->sub_step_end_ticks(w->n_sub) != w->t_ticks + w->dt_ticks) p.abort("sub-steps do not end on t + dt");
    elapsed_ticks += w->dt_ticks;
    const double t = common::SimClock::seconds(elapsed_ticks);
    for (std::size_t i = 0; i < n; ++i) {
      const double x_new = x0[i] + f.velocity[i % f.dim] * travel(t);
      v[i] = f.velocity[i % f.dim] * speed_factor(t);
      work += force[i] * (x_new - x[i]);
      impulse[i % f.dim] += force[i] * w->dt();
      x[i] = x_new;
    }
    ++windows;
    outputs += w->write_output;
    restarts += w->write_restart;
  }
  nlohmann::json s;
  s["program"] = "wavestrike-fake-fe";
  s["status"] = "ok";
  s["windows"] = windows;
  s["sub_steps"] = sub_steps;
  s["outputs"] = outputs;
  s["restarts"] = restarts;
  s["t_elapsed"] = common::SimClock::seconds(elapsed_ticks);
  s["t_elapsed_ticks"] = elapsed_ticks;
  s["ranks"] = p.size();
  std::vector<common::Metric> metrics;
  metrics.push_back({"contact_work", work, {}, {}, true, "J", "sum of F . dx over the windows, as the FE applied it"});
  metrics.push_back({"impulse_x", impulse[0], {}, {}, true, "N s", "sum of F_x dt"});
  metrics.push_back({"impulse_y", impulse[1], {}, {}, true, "N s", "sum of F_y dt"});
  s["metrics"] = common::metrics_to_json(metrics);
  if (p.rank() == 0) common::write_text_atomic(out_dir + "/summary.json", s.dump(2) + "\n");
  // CPU and wall time spent in finalize(), which waits for every program of the job to end: a test
  // checks that waiting there does not burn a core.
  const double wall0 = common::wall_seconds(), cpu0 = cpu_seconds();
  const int rank = p.rank();
  p.finalize();
  if (rank == 0) {
    nlohmann::json f{{"wall_s", common::wall_seconds() - wall0}, {"cpu_s", cpu_seconds() - cpu0}};
    common::write_text_atomic(out_dir + "/finalize.json", f.dump() + "\n");
  }
  return 0;
}
