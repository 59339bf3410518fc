#include "coupled_run.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/logging.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/coupling/participant.hpp"
#include "wavestrike/fe/case_spec.hpp"
#include "wavestrike/fe/simulation.hpp"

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
  // The case's probes (history columns), metrics, fields and summary, as in the stand-alone program, in
  // the same layout (with the coupling columns); made before a restart is read, so that rotations count
  // from the case's initial orientation.
  std::optional<Simulation<D>> sim;
  try {
    sim.emplace(spec, out_dir, /*coupled=*/true, /*relaxed_default=*/0.0);
    if (part.rank() == 0) common::make_output_dir(out_dir);
  } catch (const std::exception& e) {
    part.abort(std::string("FE set-up failed: ") + e.what());
  }
  Solver<D>& s = sim->solver();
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
  // The facets as indices into the interface nodes (the SPH counts particles crossing them). A node can
  // appear twice in interface_nodes() only if two parts share it; the first entry is used.
  std::map<int, std::int32_t> index_of;
  for (std::size_t k = 0; k < ids_int.size(); ++k) index_of.emplace(ids_int[k], static_cast<std::int32_t>(k));
  std::vector<std::int32_t> facets;
  for (int n : s.interface_facets()) facets.push_back(index_of.at(n));
  part.set_interface_nodes(ids, pos, volumes, D);
  part.set_interface_facets(std::move(facets));
  part.initialize();

  sim->open_history();
  coupling::Phase phase = part.setup().relaxation_ticks > 0 ? coupling::Phase::relaxation : coupling::Phase::transient;
  if (phase == coupling::Phase::relaxation) s.set_phase(Phase::relaxation, relaxation_damping);
  long long windows = 0;
  double sub_steps = 0;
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
    const bool transient = phase == coupling::Phase::transient;
    if (w->write_output || w->ends_phase || w->ends_run) {
      sim->record(w->dt() / w->n_sub, transient, transient ? 1.0 : 0.0, static_cast<double>(w->n_sub));
      // Field frames at the transient's outputs, as the stand-alone run writes them.
      if (transient && part.rank() == 0) sim->write_fields();
    }
    // At the relaxation's end (relaxed.h5 too), periodically in the transient, and at the end: restart.h5
    // is then a state the job can be resumed from (wavestrike run --resume).
    if (w->write_restart || w->ends_run) {
      sim->write_restart("restart.h5");
      if (w->write_restart && !transient) sim->write_restart("relaxed.h5");
    }
  }
  if (part.rank() == 0) {
    nlohmann::json j = sim->summary("ok");
    j["coupled"] = true;
    j["windows"] = windows;
    j["mean_n_sub"] = windows ? sub_steps / windows : 0.0;
    j["interface_work"] = s.interface_work();
    j["energies"]["max_energy_balance_error_transient"] = sim->max_balance_error();
    sim->write_summary(j);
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
