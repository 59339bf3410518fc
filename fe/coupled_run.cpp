#include "coupled_run.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/logging.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/coupling/participant.hpp"
#include "wavestrike/fe/case_spec.hpp"
#include "wavestrike/fe/io/history.hpp"
#include "wavestrike/fe/io/probes.hpp"
#include "wavestrike/fe/solver.hpp"

namespace wavestrike::fe {

bool is_coupled_case(const std::string& case_file) {
  try {
    return common::CaseNode::load_file(case_file).has("structure");
  } catch (const std::exception&) {
    return false;
  }
}

namespace {

using coupling::Participant;

template <int D>
int run_windows(Participant& part, const CaseSpec& spec, double contact_thickness, const std::string& out_dir,
                double relaxation_damping, const std::string& restart) {
  std::optional<Solver<D>> solver;
  try {
    solver.emplace(spec);
    if (part.rank() == 0) common::make_output_dir(out_dir);
  } catch (const std::exception& e) {
    part.abort(std::string("FE set-up failed: ") + e.what());
  }
  Solver<D>& s = *solver;
  // The case's probes (history columns) and metrics, as in the stand-alone program, in the same layout;
  // made before a restart is read, so that rotations count from the case's initial orientation.
  std::vector<Probe<D>> probes;
  for (const auto& ps : spec.probes) probes.emplace_back(ps, s);
  const HistoryLayout<D> layout(s, probes, /*coupled=*/true);
  if (!restart.empty()) {
    // A transient from the relaxed state of an earlier job (wavestrike run --restart): the state at the
    // end of its relaxation, then what the uninterrupted job does when the relaxation ends. Or the
    // transient of an earlier job resumed from its periodic restart.h5 (wavestrike run --resume).
    try {
      s.read_restart(restart);
      // A relaxed state (relaxed.h5) starts the transient; a transient one (restart.h5) goes on.
      if (s.phase() == Phase::relaxation) s.end_relaxation();
    } catch (const std::exception& e) {
      part.abort(std::string("FE restart failed: ") + e.what());
    }
  }
  // Interface nodes: their contact volume is the tributary area times the contact layer thickness
  // (contact.dp_avg), the V_j of the Cranfield contact potential.
  const auto& ids_int = s.interface_nodes();
  std::vector<std::int64_t> ids(ids_int.begin(), ids_int.end());
  std::vector<double> pos, vel, volumes;
  s.positions(pos);
  for (double a : s.interface_area()) volumes.push_back(a * contact_thickness);
  if (ids.empty()) part.abort(spec.file + ": the structure has no interface nodes (a rigid body or a contact: true part)");
  part.set_interface_nodes(ids, pos, volumes, D);
  part.initialize();

  const auto& model = s.model();
  common::HistoryWriter history(out_dir + "/history.csv", layout.columns());
  std::vector<double> probe_values(probes.size());
  double max_balance_error = 0;
  std::vector<Series> series(probes.size());
  std::vector<double> relaxed(probes.size(), 0.0);
  coupling::Phase phase = part.setup().relaxation_ticks > 0 ? coupling::Phase::relaxation : coupling::Phase::transient;
  if (phase == coupling::Phase::relaxation) s.set_phase(Phase::relaxation, relaxation_damping);
  long long windows = 0;
  double sub_steps = 0;
  const double wall_start = common::wall_seconds();
  s.velocities(vel);
  double dt_fe_sent = s.stable_time_step();
  while (auto w = part.exchange_structure(pos, vel, dt_fe_sent)) {
    // Never step past the stable step this window was planned with (Window::sub_step_violation).
    if (const std::string bad = w->sub_step_violation(dt_fe_sent); !bad.empty()) part.abort(bad);
    if (w->phase != phase) {
      phase = w->phase;
      s.end_relaxation();
      s.set_phase(Phase::transient);
    }
    s.set_interface_forces(part.forces());
    try {
      for (int k = 0; k < w->n_sub; ++k) {
        const std::int64_t t0 = k == 0 ? w->t_ticks : w->sub_step_end_ticks(k);
        s.step_ticks(w->sub_step_end_ticks(k + 1) - t0);
      }
    } catch (const std::exception& e) {
      part.abort(fmt::format("t = {:.6g} s: {}", s.time(), e.what()));
    }
    ++windows;
    sub_steps += w->n_sub;
    dt_fe_sent = s.stable_time_step();
    s.positions(pos);
    s.velocities(vel);
    if (w->write_output || w->ends_phase || w->ends_run) {
      for (std::size_t k = 0; k < probes.size(); ++k) {
        const double v = probe_values[k] = probes[k].sample(s);
        if (phase == coupling::Phase::relaxation) {
          relaxed[k] = v;
        } else {
          series[k].t.push_back(s.time());
          series[k].value.push_back(v);
        }
      }
      if (phase == coupling::Phase::transient)
        max_balance_error = std::max(max_balance_error, s.energies().balance_error());
      history.row(layout.row(s, w->dt() / w->n_sub, probe_values, phase == coupling::Phase::relaxation ? 0.0 : 1.0,
                             static_cast<double>(w->n_sub)));
    }
    // At the relaxation's end (relaxed.h5 too), periodically in the transient, and at the end: restart.h5
    // is then a state the job can be resumed from (wavestrike run --resume).
    if (w->write_restart || w->ends_run) {
      s.write_restart(out_dir + "/restart.h5");
      if (w->write_restart && phase == coupling::Phase::relaxation) s.write_restart(out_dir + "/relaxed.h5");
    }
  }
  if (part.rank() == 0) {
    nlohmann::json j;
    j["case"] = spec.name;
    j["program"] = "wavestrike-fe";
    j["status"] = "ok";
    j["coupled"] = true;
    j["windows"] = windows;
    j["mean_n_sub"] = windows ? sub_steps / windows : 0.0;
    j["steps"] = s.steps();
    j["nodes"] = model.nodes();
    j["interface_nodes"] = ids.size();
    j["wall_s"] = common::wall_seconds() - wall_start;
    j["interface_work"] = s.interface_work();
    std::vector<common::Metric> metrics;
    nlohmann::json plots = nlohmann::json::array();
    for (const auto& ms : spec.metrics)
      for (std::size_t k = 0; k < probes.size(); ++k)
        if (probes[k].spec().name == ms.probe) {
          metrics.push_back(compute_metric(ms, series[k], relaxed[k]));
          if (auto p = metric_plot(ms, series[k], metrics.back(), spec.name); !p.is_null()) plots.push_back(p);
        }
    std::vector<std::string> names;
    for (const auto& pr : probes) names.push_back(pr.spec().name);
    for (const auto& ps : spec.plots) plots.push_back(case_plot(ps, names, series, spec.name));
    j["plots"] = plots;
    bool pass = true;
    for (const auto& m : metrics) pass = pass && m.pass;
    j["metrics"] = common::metrics_to_json(metrics);
    j["metrics_pass"] = pass;
    const auto& e = s.energies();
    j["energies"] = {{"kinetic_J", e.kinetic}, {"internal_J", e.internal}, {"internal_elastic_J", e.elastic()},
                     {"internal_plastic_J", e.plastic}, {"hourglass_J", e.hourglass},
                     {"external_work_J", e.external_work}, {"interface_work_J", e.interface_work},
                     {"damping_work_J", e.damping_work}, {"energy_balance_error", e.balance_error()},
                     {"max_energy_balance_error_transient", max_balance_error}};
    common::write_text_atomic(out_dir + "/summary.json", j.dump(2) + "\n");
  }
  part.finalize();
  // After finalize: the other programs need not wait for the pictures.
  if (part.rank() == 0) common::render_plots(out_dir);
  return 0;
}

}  // namespace

int run_coupled(int argc, char** argv) {
  CLI::App app{"wavestrike-fe (coupled back end)"};
  std::string case_file, out_dir;
  int threads = 0;
  std::string restart;
  app.add_option("case", case_file)->required();
  app.add_option("--restart", restart);
  app.add_option("--out", out_dir)->required();
  app.add_option("--threads", threads);
  app.allow_extras();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  common::setup_logging("wavestrike-fe");
  Participant part(coupling::Role::fe, case_file, argc, argv);
  CaseSpec spec;
  double thickness = 0, damping = 10.0;
  try {
    spec = load_structure_case(case_file);
    const auto root = common::CaseNode::load_file(case_file);
    const auto contact = root.map("contact");
    const auto num = root.map("numerics");
    thickness = contact.has("dp_avg") ? contact.real("dp_avg", common::Bounds::positive())
                                      : num.real("particle_spacing", common::Bounds::positive());
    if (spec.relaxation.enabled) damping = spec.relaxation.damping;
  } catch (const std::exception& e) {
    part.abort(e.what());
  }
  return spec.dimension == 2 ? run_windows<2>(part, spec, thickness, out_dir, damping, restart)
                             : run_windows<3>(part, spec, thickness, out_dir, damping, restart);
}

}  // namespace wavestrike::fe
