#include "wavestrike/fe/simulation.hpp"

#include <algorithm>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "wavestrike/common/logging.hpp"
#include "wavestrike/fe/io/field_frames.hpp"

namespace wavestrike::fe {

namespace {

template <int D>
std::vector<Probe<D>> make_probes(const CaseSpec& spec, const Solver<D>& solver) {
  std::vector<Probe<D>> probes;
  for (const auto& p : spec.probes) probes.emplace_back(p, solver);
  return probes;
}

}  // namespace

template <int D>
Simulation<D>::Simulation(const CaseSpec& spec, std::string out_dir, bool coupled, double relaxed_default)
    : spec_(spec),
      solver_(spec_),
      dir_(std::move(out_dir)),
      probes_(make_probes(spec_, solver_)),
      layout_(solver_, probes_, coupled),
      wall_start_(common::wall_seconds()),
      probe_values_(probes_.size()),
      relaxed_(probes_.size(), relaxed_default),
      series_(probes_.size()) {}

template <int D>
void Simulation<D>::open_history() {
  history_.emplace(dir_ + "/history.csv", layout_.columns());
}

template <int D>
void Simulation<D>::sample_relaxed() {
  for (std::size_t i = 0; i < probes_.size(); ++i) relaxed_[i] = probes_[i].sample(solver_);
}

template <int D>
void Simulation<D>::record(double dt, bool transient, double phase, double n_sub) {
  for (std::size_t i = 0; i < probes_.size(); ++i) {
    const double v = probe_values_[i] = probes_[i].sample(solver_);
    if (transient) {
      series_[i].t.push_back(solver_.time());
      series_[i].value.push_back(v);
    } else {
      relaxed_[i] = v;
    }
  }
  if (transient) note_balance_error(solver_.energies().balance_error());
  history_->row(layout_.row(solver_, dt, probe_values_, phase, n_sub));
}

template <int D>
void Simulation<D>::write_fields() {
  if (!spec_.write_fields) return;
  if (solver_.time() < next_field_) return;
  next_field_ = solver_.time() + spec_.field_interval * (1 - 1e-9);
  const auto& m = solver_.model();
  if (m.trusses.size() + m.beams.size() > 0) {
    if (!lines_) lines_ = std::make_unique<common::FieldSeriesWriter>(dir_, "structure");
    lines_->write(line_frame(solver_));
  }
  if (m.shells.size() > 0) {
    if (!shells_) shells_ = std::make_unique<common::FieldSeriesWriter>(dir_, "shells");
    shells_->write(shell_frame(solver_));
  }
  if (!m.bodies.empty()) {
    if (!rigid_) rigid_ = std::make_unique<common::FieldSeriesWriter>(dir_, "rigid_nodes");
    rigid_->write(rigid_frame(solver_));
  }
}

template <int D>
void Simulation<D>::write_restart(const std::string& name) const {
  solver_.write_restart(dir_ + "/" + name);
}

template <int D>
nlohmann::json Simulation<D>::summary(const std::string& status, const std::string& reason) const {
  nlohmann::json s;
  int threads = 1;
#ifdef _OPENMP
  threads = omp_get_max_threads();
#endif
  const auto& model = solver_.model();
  s["case"] = spec_.name;
  s["program"] = "wavestrike-fe";
  s["dimension"] = D;
  s["threads"] = threads;
  s["nodes"] = model.nodes();
  s["elements"] = model.elements();
  s["rigid_bodies"] = model.bodies.size();
  s["interface_nodes"] = solver_.interface_nodes().size();
  s["status"] = status;
  if (!reason.empty()) s["reason"] = reason;
  const double wall = common::wall_seconds() - wall_start_;
  s["wall_s"] = wall;
  s["steps"] = solver_.steps();
  s["element_steps"] = solver_.element_steps();
  s["element_steps_per_s"] = wall > 0 ? solver_.element_steps() / wall : 0.0;
  s["t_end_s"] = solver_.time();
  const auto& e = solver_.energies();
  s["energies"] = {{"kinetic_J", e.kinetic}, {"internal_J", e.internal}, {"internal_elastic_J", e.elastic()},
                   {"internal_plastic_J", e.plastic}, {"hourglass_J", e.hourglass},
                   {"external_work_J", e.external_work}, {"interface_work_J", e.interface_work},
                   {"eroded_J", e.eroded}, {"damping_work_J", e.damping_work}, {"element_work_J", e.element_work},
                   {"energy_balance_error", e.balance_error()}};
  if (model.shells.size()) {
    double max_ep = 0;
    for (std::size_t i = 0; i < model.shells.size(); ++i) max_ep = std::max(max_ep, model.shells.max_eps_bar[i]);
    s["shells"] = {{"max_effective_plastic_strain", max_ep},
                   {"eroded", model.shells.eroded_count()},
                   {"first_erosion_time_s", solver_.first_erosion_time()}};
  }

  std::vector<common::Metric> metrics;
  nlohmann::json plots = nlohmann::json::array();
  for (const auto& ms : spec_.metrics)
    for (std::size_t k = 0; k < probes_.size(); ++k)
      if (probes_[k].spec().name == ms.probe) {
        metrics.push_back(compute_metric(ms, series_[k], relaxed_[k]));
        if (auto p = metric_plot(ms, series_[k], metrics.back(), spec_.name); !p.is_null()) plots.push_back(p);
      }
  std::vector<std::string> names;
  for (const auto& pr : probes_) names.push_back(pr.spec().name);
  for (const auto& ps : spec_.plots) plots.push_back(case_plot(ps, names, series_, spec_.name));
  // The energy balance (a conservation law, not a reference of the case): the largest relative error
  // over the outputs (and the stand-alone relaxation's steps) against a tolerance of 1 %.
  common::Metric eb;
  eb.name = "energy_balance_error";
  eb.value = max_balance_error_;
  eb.reference = 0.0;
  eb.tolerance = 0.01;
  eb.pass = max_balance_error_ <= 0.01;
  eb.unit = "-";
  eb.note = "max over outputs of |KE + IE + eroded + damping - W_ext - E0| / max(KE, IE, |W_ext|, E0)";
  metrics.push_back(eb);
  bool all_pass = true;
  for (const auto& m : metrics) all_pass = all_pass && m.pass;
  s["metrics"] = common::metrics_to_json(metrics);
  s["metrics_pass"] = all_pass;
  s["plots"] = plots;
  return s;
}

template <int D>
void Simulation<D>::write_summary(const nlohmann::json& summary) const {
  common::write_text_atomic(dir_ + "/summary.json", summary.dump(2) + "\n");
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace wavestrike::fe
