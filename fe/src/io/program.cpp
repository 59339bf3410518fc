#include "wavestrike/fe/io/program.hpp"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/field_output.hpp"
#include "wavestrike/common/logging.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/fe/io/history.hpp"
#include "wavestrike/fe/io/probes.hpp"
#include "wavestrike/fe/solver.hpp"

namespace wavestrike::fe {

namespace {

struct Options {
  std::string case_file, out_dir, restart;
  int threads = 0;
  bool check = false;
};

/// Points of the frame (the given nodes, in order) and their displacement and velocity fields.
template <int D>
std::pair<common::Field, common::Field> node_fields(const Model<D>& m, const std::vector<int>& ids,
                                                     common::FieldFrame& f) {
  common::Field disp{"displacement", 3, {}}, vel{"velocity", 3, {}};
  for (int n : ids) {
    for (int k = 0; k < D; ++k) f.points.push_back(m.x[n][k]);
    for (int k = 0; k < 3; ++k) {
      disp.values.push_back(k < D ? m.x[n][k] - m.x0[n][k] : 0.0);
      vel.values.push_back(k < D ? m.v[n][k] : 0.0);
    }
  }
  return {disp, vel};
}

/// The nodes a frame's cells use, numbered compactly in first-use order (frame point k is model node ids[k]).
struct CompactNodes {
  explicit CompactNodes(std::size_t model_nodes) : map(model_nodes, -1) {}
  long use(int n) {
    if (map[n] < 0) {
      map[n] = static_cast<long>(ids.size());
      ids.push_back(n);
    }
    return map[n];
  }
  std::vector<long> map;
  std::vector<int> ids;
};

template <int D>
common::FieldFrame line_frame(const Solver<D>& s) {
  const auto& m = s.model();
  common::FieldFrame f;
  f.dim = D;
  f.time = s.time();
  f.topology = "Polyline";
  f.nodes_per_cell = 2;
  // points: all deformable-element nodes, numbered compactly
  CompactNodes nodes(m.nodes());
  for (const auto& e : m.trusses.nodes)
    for (int k : e) f.connectivity.push_back(nodes.use(k));
  for (const auto& e : m.beams.nodes)
    for (int k : e) f.connectivity.push_back(nodes.use(k));
  auto [disp, vel] = node_fields(m, nodes.ids, f);
  common::Field axial{"axial_force", 1, {}}, stress{"stress", 1, {}}, eps{"effective_plastic_strain", 1, {}};
  for (std::size_t e = 0; e < m.trusses.size(); ++e) {
    axial.values.push_back(m.trusses.axial_force[e]);
    stress.values.push_back(0.0);
    eps.values.push_back(0.0);
  }
  for (std::size_t e = 0; e < m.beams.size(); ++e) {
    axial.values.push_back(m.beams.axial_force[e]);
    stress.values.push_back(m.beams.max_stress[e]);
    eps.values.push_back(m.beams.max_eps_bar[e]);
  }
  f.point_fields = {disp, vel};
  f.cell_fields = {axial, stress, eps};
  return f;
}

template <int D>
common::FieldFrame shell_frame(const Solver<D>& s) {
  const auto& m = s.model();
  common::FieldFrame f;
  f.dim = D;
  f.time = s.time();
  f.topology = "Quadrilateral";
  f.nodes_per_cell = 4;
  CompactNodes nodes(m.nodes());
  for (const auto& e : m.shells.nodes)
    for (int k : e) f.connectivity.push_back(nodes.use(k));
  auto [disp, vel] = node_fields(m, nodes.ids, f);
  common::Field vm{"von_mises_stress", 1, m.shells.max_von_mises},
      eps{"effective_plastic_strain", 1, m.shells.max_eps_bar};
  f.point_fields = {disp, vel};
  f.cell_fields = {vm, eps};
  return f;
}

template <int D>
common::FieldFrame rigid_frame(const Solver<D>& s) {
  const auto& m = s.model();
  common::FieldFrame f;
  f.dim = D;
  f.time = s.time();
  f.topology = "Polyvertex";
  std::vector<int> ids;
  for (const auto& b : m.bodies) ids.insert(ids.end(), b.nodes.begin(), b.nodes.end());
  auto [disp, vel] = node_fields(m, ids, f);
  f.point_fields = {disp, vel};
  return f;
}

template <int D>
int run_case(const CaseSpec& spec, const Options& opt) {
  const double wall0 = common::wall_seconds();
  Solver<D> solver(spec);  // may throw CaseError (mesh-level references): nothing written yet
  std::vector<Probe<D>> probes;
  for (const auto& p : spec.probes) probes.emplace_back(p, solver);
  // Made before a restart or a relaxation: rotations in history.csv count from the case's orientation.
  const HistoryLayout<D> layout(solver, probes, /*coupled=*/false);
  if (opt.check) {
    std::cout << spec.file << ": ok (" << solver.model().nodes() << " nodes, " << solver.model().elements()
              << " elements, " << solver.model().bodies.size() << " rigid bodies, stable step "
              << solver.stable_time_step() << " s)\n";
    return 0;
  }
  if (!opt.restart.empty() && !std::filesystem::exists(opt.restart)) {
    spdlog::error("--restart {}: no such file", opt.restart);
    return common::kExitBadInput;
  }
  common::make_output_dir(opt.out_dir);
  const std::string dir = opt.out_dir;
  int threads = 1;
#ifdef _OPENMP
  threads = omp_get_max_threads();
#endif
  nlohmann::json summary;
  summary["case"] = spec.name;
  summary["program"] = "wavestrike-fe";
  summary["dimension"] = D;
  summary["threads"] = threads;
  summary["nodes"] = solver.model().nodes();
  summary["elements"] = solver.model().elements();
  summary["rigid_bodies"] = solver.model().bodies.size();
  summary["interface_nodes"] = solver.interface_nodes().size();
  std::string status = "ok", reason;
  int exit_code = 0;

  std::vector<double> relaxed(probes.size(), std::nan(""));
  std::vector<Series> series(probes.size());
  double max_balance_error = 0, relax_balance_error = 0;
  std::unique_ptr<common::FieldSeriesWriter> lines, rigid, shells;
  const bool has_lines = solver.model().trusses.size() + solver.model().beams.size() > 0,
             has_rigid = !solver.model().bodies.empty(), has_shells = solver.model().shells.size() > 0;
  double next_field = -1;
  auto write_fields = [&] {
    if (!spec.write_fields) return;
    if (solver.time() < next_field) return;
    next_field = solver.time() + spec.field_interval * (1 - 1e-9);
    if (has_lines) {
      if (!lines) lines = std::make_unique<common::FieldSeriesWriter>(dir, "structure");
      lines->write(line_frame(solver));
    }
    if (has_shells) {
      if (!shells) shells = std::make_unique<common::FieldSeriesWriter>(dir, "shells");
      shells->write(shell_frame(solver));
    }
    if (has_rigid) {
      if (!rigid) rigid = std::make_unique<common::FieldSeriesWriter>(dir, "rigid_nodes");
      rigid->write(rigid_frame(solver));
    }
  };
  try {
    if (!opt.restart.empty()) {
      solver.read_restart(opt.restart);
      spdlog::info("restarted from {} at t = {} s", opt.restart, solver.time());
    } else if (spec.relaxation.enabled) {
      common::HistoryWriter relax_hist(dir + "/relaxation.csv",
                                       {{"pseudo_time", "s"}, {"step", "-"}, {"kinetic", "J"}, {"internal", "J"},
                                        {"external_work", "J"}, {"damping_work", "J"}, {"energy_balance_error", "-"}});
      common::ProgressLine progress(spec.relaxation.max_time);
      const std::int64_t every = 100;
      const auto r = solver.relax(spec.relaxation, [&](double t, std::int64_t k, Real ke) {
        const auto& e = solver.energies();
        if (k % every == 0) relax_hist.row({t, double(k), ke, e.internal, e.external_work, e.damping_work, e.balance_error()});
        if (k > 10) relax_balance_error = std::max(relax_balance_error, e.balance_error());
        progress.update(t, k, "relaxation");
      });
      max_balance_error = std::max(max_balance_error, relax_balance_error);
      summary["relaxation"] = {{"converged", r.converged}, {"energy_balance_error", relax_balance_error}, {"pseudo_time_s", r.pseudo_time}, {"steps", r.steps},
                               {"peak_kinetic_J", r.peak_kinetic}, {"final_kinetic_J", r.final_kinetic}};
      solver.write_restart(dir + "/restart.h5");
      for (std::size_t i = 0; i < probes.size(); ++i) relaxed[i] = probes[i].sample(solver);
      if (!r.converged) {
        status = "failed";
        reason = "dynamic relaxation did not converge in " + std::to_string(spec.relaxation.max_time) +
                 " s (KE " + std::to_string(r.final_kinetic) + " J, peak " + std::to_string(r.peak_kinetic) + " J)";
        exit_code = common::kExitRunFailed;
      }
      spdlog::info("relaxation: {} after {} steps, pseudo-time {} s", r.converged ? "converged" : "NOT converged",
                   r.steps, r.pseudo_time);
    }
    // ---- transient ----
    common::HistoryWriter hist(dir + "/history.csv", layout.columns());
    std::vector<double> probe_values(probes.size());
    auto output = [&](double dt) {
      const auto& e = solver.energies();
      for (std::size_t i = 0; i < probes.size(); ++i) {
        probe_values[i] = probes[i].sample(solver);
        series[i].t.push_back(solver.time());
        series[i].value.push_back(probe_values[i]);
      }
      hist.row(layout.row(solver, dt, probe_values));
      max_balance_error = std::max(max_balance_error, e.balance_error());
      write_fields();
    };
    if (exit_code == 0) {
      const std::int64_t out_ticks = common::SimClock::to_ticks_nearest(spec.output_interval);
      const std::int64_t end_ticks = common::SimClock::to_ticks_nearest(spec.end_time) + solver.time_ticks();
      std::int64_t next_out = solver.time_ticks();
      common::ProgressLine progress(common::SimClock::seconds(end_ticks));
      double dt_last = solver.stable_time_step();
      output(dt_last);
      next_out += out_ticks;
      while (solver.time_ticks() < end_ticks) {
        // Equal steps up to the next output time instead of one clipped step: the central difference with a
        // long-short-long step sequence near the critical step is unstable (seen on the cantilever at a
        // safety factor of 0.8), so the interval is cut into n = ceil(remaining / dt_stable) equal steps.
        const std::int64_t stable = solver.stable_step_ticks();
        const std::int64_t remaining = std::min(next_out, end_ticks) - solver.time_ticks();
        const std::int64_t n_left = (remaining + stable - 1) / stable;
        std::int64_t dt = (remaining + n_left - 1) / n_left;
        if (dt > stable) dt = remaining / (n_left + 1) + 1;
        dt = std::min(dt, remaining);
        solver.step_ticks(dt);
        dt_last = common::SimClock::seconds(dt);
        if (solver.time_ticks() >= next_out || solver.time_ticks() >= end_ticks) {
          output(dt_last);
          while (next_out <= solver.time_ticks()) next_out += out_ticks;
        }
        progress.update(solver.time(), solver.steps());
      }
      progress.finish(solver.time(), solver.steps());
      solver.write_restart(dir + "/final_state.h5");
    }
  } catch (const SolverFailure& f) {
    status = "failed";
    reason = f.what();
    summary["failure"] = {{"kind", f.kind}, {"id", f.id}, {"time_s", f.time}, {"reason", f.reason}};
    exit_code = common::kExitRunFailed;
    spdlog::error("run stopped: {} (the last good output frame is on disk)", f.what());
  } catch (const common::CaseError&) {
    throw;  // bad input found late (restart of another case): exit 2 from run_program
  } catch (const std::exception& f) {
    status = "failed";
    reason = f.what();
    exit_code = common::kExitRunFailed;
    spdlog::error("run stopped: {}", f.what());
  }
  const double wall = common::wall_seconds() - wall0;
  std::vector<common::Metric> metrics;
  for (const auto& ms : spec.metrics) {
    std::size_t i = 0;
    while (spec.probes[i].name != ms.probe) ++i;
    metrics.push_back(compute_metric(ms, series[i], relaxed[i]));
  }
  common::Metric eb;
  eb.name = "energy_balance_error";
  eb.value = max_balance_error;
  eb.reference = 0.0;
  eb.tolerance = 0.01;
  eb.pass = max_balance_error <= 0.01;
  eb.unit = "-";
  eb.note = "max over outputs of |KE + IE + damping - W_ext - E0| / max(KE, IE, |W_ext|, E0)";
  metrics.push_back(eb);
  summary["status"] = status;
  if (!reason.empty()) summary["reason"] = reason;
  summary["wall_s"] = wall;
  summary["steps"] = solver.steps();
  summary["element_steps"] = solver.element_steps();
  summary["element_steps_per_s"] = wall > 0 ? solver.element_steps() / wall : 0.0;
  summary["t_end_s"] = solver.time();
  const auto& e = solver.energies();
  summary["energies"] = {{"kinetic_J", e.kinetic}, {"internal_J", e.internal}, {"internal_elastic_J", e.elastic()},
                         {"internal_plastic_J", e.plastic}, {"hourglass_J", e.hourglass},
                         {"external_work_J", e.external_work}, {"interface_work_J", e.interface_work},
                         {"damping_work_J", e.damping_work}, {"energy_balance_error", e.balance_error()}};
  summary["metrics"] = common::metrics_to_json(metrics);
  bool all_pass = true;
  for (const auto& m : metrics) all_pass = all_pass && m.pass;
  summary["metrics_pass"] = all_pass;
  common::write_text_atomic(dir + "/summary.json", summary.dump(2) + "\n");
  spdlog::info("{}: {} in {:.2f} s, {} steps; metrics {}", spec.name, status, wall, solver.steps(),
               all_pass ? "pass" : "FAIL");
  return exit_code;
}

}  // namespace

int run_program(int argc, char** argv) {
  CLI::App app{"wavestrike-fe: explicit finite elements (rigid bodies, cables, beams) for water-impact structures"};
  Options opt;
  app.add_option("case", opt.case_file, "case file (YAML)")->required();
  app.add_option("--out", opt.out_dir, "output folder (summary.json, history.csv, *.h5/*.xdmf, restart.h5)");
  app.add_option("--threads", opt.threads, "OpenMP threads (default: OMP_NUM_THREADS)")->check(CLI::PositiveNumber);
  app.add_option("--restart", opt.restart, "start the transient from this restart file (skips relaxation)");
  app.add_flag("--check", opt.check, "validate the case and exit");
  try {
    app.parse(argc, argv);
    if (!opt.check && opt.out_dir.empty()) throw CLI::RequiredError("--out");
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : common::kExitBadInput;
  }
  common::setup_logging("wavestrike-fe");
#ifdef _OPENMP
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
#endif
  try {
    const CaseSpec spec = load_case(opt.case_file);
    return spec.dimension == 2 ? run_case<2>(spec, opt) : run_case<3>(spec, opt);
  } catch (const common::CaseError& e) {
    std::cerr << e.what() << "\n";
    return common::kExitBadInput;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return common::kExitRunFailed;
  }
}

}  // namespace wavestrike::fe
