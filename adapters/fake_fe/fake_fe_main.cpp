// wavestrike-fake-fe: a structure back end with prescribed motion or free point masses, for tests of
// the coupling and of the back-end seam (`structure: {backend: fake, fake: {...}}`). Its interface nodes
// lie on a line. Without `mass` they move at a prescribed velocity whatever the forces; with `mass` each
// node is a free point mass under the held interface force and gravity (velocity Verlet: exact for a
// force constant over a window). It sub-cycles exactly as a real explicit FE program would (n_sub steps
// of the window's sub-step ticks) and checks the sub-steps, so a test can compare the sub-steps it took
// with the coupler's schedule. Writes DIR/summary.json with its metrics. It runs through the structure
// back-end runner (adapters/structure/backend.hpp) like every back end.
//
//   structure:
//     backend: fake
//     fake:
//       dim: 2                    # 2 or 3
//       nodes: 4                  # interface nodes, ids 100, 101, ...
//       origin: [0.0, 1.0]        # first node, m
//       spacing: [0.1, 0.0]       # between nodes, m
//       velocity: [0.0, -0.5]     # prescribed (or, with mass, initial), m/s
//       area: 1.0e-4              # tributary area per node, m^2 (2D: m^2 per metre)
//       dt: 1.5e-5                # the stable step it proposes, s
//       dt_variation: 0.0         # relative: dt * (1 + a sin(window)), to exercise a varying n_sub
//       mass: 2.0                 # optional: free point masses of this mass, kg (2D: kg per metre)
//       gravity: [0.0, -9.81]     # with mass: m/s^2
//       fail_at: 0.01             # optional: the solver "fails" (a Failure) at this time, s (tests)
//       fault: {window: 5, mode: abort}   # optional, tests (see fault.hpp)
#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "fault.hpp"
#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/logging.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/coupling/participant.hpp"
#include "wavestrike/common/restart_file.hpp"
#include "wavestrike/structure/backend.hpp"

namespace {
using namespace wavestrike;

struct FakeStructure {
  int dim = 2;
  int nodes = 4;
  std::vector<double> origin, spacing, velocity;
  double area = 1e-4, dt = 1.5e-5, dt_variation = 0.0;
  double mass = 0.0;  ///< > 0: free point masses
  std::vector<double> gravity;
  double fail_at = -1.0;
  double ramp = 0.0;  ///< [s] the speed rises as (1 - cos(pi t / ramp)) / 2 to `velocity` (0: at once)
  fake::Fault fault;

  static FakeStructure load(const std::string& file) {
    const auto root = common::CaseNode::load_file(file);
    const auto s = root.map("structure").map("fake");
    s.allow_keys({"dim", "nodes", "origin", "spacing", "velocity", "ramp", "area", "dt", "dt_variation", "mass", "gravity",
                  "fail_at", "fault"});
    FakeStructure f;
    f.dim = static_cast<int>(s.integer("dim", common::Bounds::closed(2, 3)));
    f.nodes = static_cast<int>(s.integer_or("nodes", 4, common::Bounds::closed(1, 1e7)));
    f.origin = s.reals("origin", f.dim);
    f.spacing = s.reals_or("spacing", std::vector<double>(f.dim, 0.1), f.dim);
    f.velocity = s.reals_or("velocity", std::vector<double>(f.dim, 0.0), f.dim);
    f.ramp = s.real_or("ramp", 0.0, common::Bounds::non_negative());
    f.area = s.real_or("area", 1e-4, common::Bounds::positive());
    f.mass = s.real_or("mass", 0.0, common::Bounds::non_negative());
    if (s.has("mass") && !(f.mass > 0)) s.fail("mass", "must be > 0 (leave it out for prescribed motion)");
    f.gravity = s.reals_or("gravity", std::vector<double>(f.dim, 0.0), f.dim);
    if (s.has("gravity") && f.mass <= 0) s.fail("gravity", "needs `mass` (prescribed nodes ignore loads)");
    if (s.has("ramp") && f.mass > 0) s.fail("ramp", "is for prescribed motion (not with `mass`)");
    f.fail_at = s.has("fail_at") ? s.real("fail_at", common::Bounds::positive()) : -1.0;
    f.dt = s.real("dt", common::Bounds::positive());
    f.dt_variation = s.real_or("dt_variation", 0.0, common::Bounds::closed(0.0, 0.9));
    f.fault = fake::Fault::from(s);
    return f;
  }
};

class FakeBackend final : public structure::Backend {
 public:
  FakeBackend(FakeStructure f, const structure::RunContext& ctx) : f_(std::move(f)), ctx_(ctx) {
    if (ctx.rank == 0) common::make_output_dir(ctx.out_dir);
    const std::size_t n = static_cast<std::size_t>(f_.nodes) * f_.dim;
    x0_.resize(n);
    v_.resize(n);
    for (int i = 0; i < f_.nodes; ++i)
      for (int d = 0; d < f_.dim; ++d) x0_[i * f_.dim + d] = f_.origin[d] + i * f_.spacing[d];
    x_ = x0_;
    for (std::size_t i = 0; i < n; ++i) v_[i] = f_.velocity[i % f_.dim] * speed_factor(0.0);
  }

  structure::InterfaceNodes interface_nodes() override {
    structure::InterfaceNodes nodes;
    nodes.dim = f_.dim;
    for (int i = 0; i < f_.nodes; ++i) nodes.ids.push_back(100 + i);
    nodes.positions = x_;
    nodes.areas.assign(f_.nodes, f_.area);
    return nodes;
  }

  structure::Phase read_restart(const std::string& file) override {
    const auto d = common::RestartData::read(file);
    x_ = d.real_array("x");
    v_ = d.real_array("v");
    if (x_.size() != x0_.size() || v_.size() != x0_.size())
      throw std::runtime_error(file + ": " + std::to_string(x_.size() / f_.dim) + " nodes, the case has " +
                               std::to_string(f_.nodes));
    const auto& c = d.integer_array("clock");  // elapsed, phase clock, phase (1 relaxation), next window, counters
    elapsed_ticks_ = c.at(0);
    ticks_ = c.at(1);
    relaxing_ = c.at(2) == 1;
    next_window_ = c.at(3);
    outputs_ = c.at(4);
    restarts_ = c.at(5);
    const auto& r = d.real_array("totals");
    for (int k = 0; k < 3; ++k) impulse_[k] = r.at(k);
    work_ = r.at(3);
    return relaxing_ ? structure::Phase::relaxation : structure::Phase::transient;
  }
  void write_restart(const std::string& file) override {
    common::RestartData d;
    d.reals["x"] = x_;
    d.reals["v"] = v_;
    d.reals["totals"] = {impulse_[0], impulse_[1], impulse_[2], work_};
    d.integers["clock"] = {elapsed_ticks_, ticks_, relaxing_ ? 1 : 0, next_window_, outputs_, restarts_};
    d.texts["program"] = "wavestrike-fake-fe";
    d.write(file);
  }

  void set_relaxation(bool on) override {
    relaxing_ = on;
    if (!on) {
      ticks_ = 0;  // the transient's clock starts at 0
      // Free masses are held in the relaxation; the transient starts them at the case's velocity.
      if (f_.mass > 0)
        for (std::size_t i = 0; i < v_.size(); ++i) v_[i] = f_.velocity[i % f_.dim];
    }
  }

  double stable_time_step() override {
    return f_.dt * (1.0 + f_.dt_variation * std::sin(0.7 * static_cast<double>(next_window_)));
  }
  void interface_state(std::vector<double>& x, std::vector<double>& v) override {
    x = x_;
    v = v_;
  }

  void advance(const structure::Window& w, std::span<const double> force) override {
    const std::size_t n = x_.size();
    if (force.size() != n) throw std::runtime_error("forces of " + std::to_string(force.size()) + " values");
    const std::int64_t dt_fe_ticks = common::SimClock::to_ticks_floor(stable_time_step());
    if (w.sub_step_end_ticks(w.n_sub) != w.t_ticks + w.dt_ticks) throw std::runtime_error("sub-steps do not end on t + dt");
    for (int k = 0; k < w.n_sub; ++k) {
      const std::int64_t len = w.sub_step_end_ticks(k + 1) - w.sub_step_end_ticks(k);
      if (len > dt_fe_ticks || len < 1)
        throw std::runtime_error("sub-step " + std::to_string(k) + " of " + std::to_string(w.n_sub) + " is " +
                                 std::to_string(len) + " ticks, dt_fe is " + std::to_string(dt_fe_ticks) + " ticks");
      if (f_.mass > 0 && !relaxing_) {
        // Velocity Verlet (kick, drift, kick) under the held force: exact for a constant acceleration.
        const double h = common::SimClock::seconds(len);
        for (std::size_t i = 0; i < n; ++i) {
          const double a = force[i] / f_.mass + f_.gravity[i % f_.dim];
          const double v_half = v_[i] + 0.5 * h * a;
          const double x_new = x_[i] + h * v_half;
          work_ += force[i] * (x_new - x_[i]);
          impulse_[i % f_.dim] += force[i] * h;
          x_[i] = x_new;
          v_[i] = v_half + 0.5 * h * a;
        }
      }
      ticks_ = w.sub_step_end_ticks(k + 1);
      if (f_.fail_at > 0 && common::SimClock::seconds(ticks_) >= f_.fail_at && !relaxing_)
        throw structure::Failure(fmt::format("t = {:.6g} s: the fake solver failed as the case asked (fail_at)",
                                             common::SimClock::seconds(ticks_)));
    }
    elapsed_ticks_ += w.dt_ticks;
    if (f_.mass <= 0) {
      // The prescribed motion: time elapsed over all phases (counted, never accumulated).
      const double t = common::SimClock::seconds(elapsed_ticks_);
      for (std::size_t i = 0; i < n; ++i) {
        const double x_new = x0_[i] + f_.velocity[i % f_.dim] * travel(t);
        v_[i] = f_.velocity[i % f_.dim] * speed_factor(t);
        work_ += force[i] * (x_new - x_[i]);
        impulse_[i % f_.dim] += force[i] * w.dt();
        x_[i] = x_new;
      }
    }
    if (f_.fault.mode == "clock_skew" && w.index == f_.fault.window) ++ticks_;  // tests: a drifting clock
    next_window_ = w.index + 1;
    outputs_ += w.write_output;
    restarts_ += w.write_restart;
  }
  std::int64_t time_ticks() const override { return ticks_; }

  structure::Energies energies() const override {
    structure::Energies e;
    e.interface_work = work_;
    if (f_.mass > 0) {
      e.kinetic = 0;
      for (double v : v_) e.kinetic += 0.5 * f_.mass * v * v;
      e.internal = 0;
    }
    return e;
  }

  nlohmann::json summary() override {
    nlohmann::json s;
    s["program"] = "wavestrike-fake-fe";
    s["status"] = "ok";
    s["outputs"] = outputs_;
    s["restarts"] = restarts_;
    s["t_elapsed"] = common::SimClock::seconds(elapsed_ticks_);
    s["t_elapsed_ticks"] = elapsed_ticks_;
    s["ranks"] = ctx_.size;
    std::vector<common::Metric> metrics;
    metrics.push_back({"contact_work", work_, {}, {}, true, "J", "sum of F . dx over the windows, as the FE applied it"});
    metrics.push_back({"impulse_x", impulse_[0], {}, {}, true, "N s", "sum of F_x dt"});
    metrics.push_back({"impulse_y", impulse_[1], {}, {}, true, "N s", "sum of F_y dt"});
    s["metrics"] = common::metrics_to_json(metrics);
    return s;
  }

  void after_finalize(double wall_s, double cpu_s) override {
    const nlohmann::json j{{"wall_s", wall_s}, {"cpu_s", cpu_s}};
    common::write_text_atomic(ctx_.out_dir + "/finalize.json", j.dump() + "\n");
  }

  bool before_exchange(coupling::Participant& p) override { return f_.fault.due(p) && f_.fault.trigger(p, "fake fe"); }

 private:
  // The prescribed motion: speed factor and distance travelled (in units of `velocity`) at time t. A
  // smooth start keeps the water from an impulsive (acoustic) load that no explicit scheme resolves well.
  double speed_factor(double t) const { return f_.ramp > 0 && t < f_.ramp ? 0.5 * (1 - std::cos(M_PI * t / f_.ramp)) : 1.0; }
  double travel(double t) const {
    if (f_.ramp <= 0) return t;
    if (t >= f_.ramp) return t - 0.5 * f_.ramp;
    return 0.5 * t - f_.ramp / (2 * M_PI) * std::sin(M_PI * t / f_.ramp);
  }

  FakeStructure f_;
  structure::RunContext ctx_;
  std::vector<double> x0_, x_, v_;
  std::int64_t elapsed_ticks_ = 0, ticks_ = 0, next_window_ = 0, outputs_ = 0, restarts_ = 0;
  bool relaxing_ = false;
  double impulse_[3] = {0, 0, 0}, work_ = 0.0;
};
}  // namespace

int main(int argc, char** argv) {
  structure::BackendProgram program;
  program.name = "wavestrike-fake-fe";
  program.check = [](const std::string& case_file) {
    const FakeStructure f = FakeStructure::load(case_file);
    return fmt::format("fake structure ({}D): {} nodes, {}", f.dim, f.nodes, f.mass > 0 ? "free point masses" : "prescribed motion");
  };
  program.make = [](const structure::RunContext& ctx) -> std::unique_ptr<structure::Backend> {
    return std::make_unique<FakeBackend>(FakeStructure::load(ctx.case_file), ctx);
  };
  return structure::run_backend(argc, argv, program);
}
