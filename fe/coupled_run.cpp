#include "coupled_run.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/logging.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/fe/case_spec.hpp"
#include "wavestrike/fe/simulation.hpp"
#include "wavestrike/structure/backend.hpp"

namespace wavestrike::fe {

bool is_coupled_case(const std::string& case_file) {
  try {
    return common::CaseNode::load_file(case_file).has("structure");
  } catch (const std::exception&) {
    return false;
  }
}

namespace {

/// wavestrike-fe behind the structure back-end seam (adapters/structure/backend.hpp): the case's
/// Simulation (probes as history columns, metrics, fields, summary, in the stand-alone program's layout
/// with the coupling columns) advanced by the coupler's windows.
template <int D>
class FeBackend final : public structure::Backend {
 public:
  FeBackend(const CaseSpec& spec, const std::string& out_dir, double relaxation_damping, bool root)
      : damping_(relaxation_damping), root_(root) {
    // Made before a restart is read, so that rotations count from the case's initial orientation.
    try {
      sim_.emplace(spec, out_dir, /*coupled=*/true, /*relaxed_default=*/0.0);
      if (root) common::make_output_dir(out_dir);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("FE set-up failed: ") + e.what());
    }
  }

  structure::InterfaceNodes interface_nodes() override {
    Solver<D>& s = sim_->solver();
    structure::InterfaceNodes n;
    n.dim = D;
    n.ids.assign(s.interface_nodes().begin(), s.interface_nodes().end());
    if (n.ids.empty())
      throw std::runtime_error(sim_->spec().file +
                               ": the structure has no interface nodes (a rigid body or a contact: true part)");
    s.positions(n.positions);
    n.areas.assign(s.interface_area().begin(), s.interface_area().end());
    // The facets as indices into the interface nodes (the SPH counts particles crossing them). A node can
    // appear twice in interface_nodes() only if two parts share it; the first entry is used.
    std::map<int, std::int32_t> index_of;
    for (std::size_t k = 0; k < s.interface_nodes().size(); ++k)
      index_of.emplace(s.interface_nodes()[k], static_cast<std::int32_t>(k));
    for (int node : s.interface_facets()) n.facets.push_back(index_of.at(node));
    return n;
  }

  structure::Phase read_restart(const std::string& file) override {
    Solver<D>& s = sim_->solver();
    s.read_restart(file);
    return s.phase() == Phase::relaxation ? structure::Phase::relaxation : structure::Phase::transient;
  }
  void write_restart(const std::string& file) override { sim_->solver().write_restart(file); }

  void set_relaxation(bool on) override {
    if (on)
      sim_->solver().set_phase(Phase::relaxation, damping_);
    else
      sim_->solver().end_relaxation();
  }

  double stable_time_step() override { return sim_->solver().stable_time_step(); }
  void interface_state(std::vector<double>& x, std::vector<double>& v) override {
    sim_->solver().positions(x);
    sim_->solver().velocities(v);
  }
  void facet_mask(std::vector<std::uint8_t>& active) override { sim_->solver().facet_mask(active); }

  void advance(const structure::Window& w, std::span<const double> forces) override {
    Solver<D>& s = sim_->solver();
    forces_.assign(forces.begin(), forces.end());
    s.set_interface_forces(forces_);
    try {
      for (int k = 0; k < w.n_sub; ++k) {
        const std::int64_t t0 = k == 0 ? w.t_ticks : w.sub_step_end_ticks(k);
        const std::int64_t len = w.sub_step_end_ticks(k + 1) - t0;
        // The window's n_sub comes from the stable step at its start, which can fall within the window: the
        // sub-steps above the stable step of the moment are counted (summary.json sub_steps_over_stable; the
        // sub-floor at dp 0.05: 92 of 10 284, at most 0.7 % above it, below the critical step)
        const double ratio = common::SimClock::seconds(len) / s.stable_time_step();
        max_over_stable_ = std::max(max_over_stable_, ratio);
        if (ratio > 1.0) ++steps_over_stable_;
        s.step_ticks(len);
      }
    } catch (const std::exception& e) {
      throw structure::Failure(fmt::format("t = {:.6g} s: {}", s.time(), e.what()));
    }
  }
  std::int64_t time_ticks() const override { return sim_->solver().time_ticks(); }

  structure::Energies energies() const override {
    const auto& e = sim_->solver().energies();
    structure::Energies out;
    out.kinetic = e.kinetic;
    out.internal = e.internal;
    out.external_work = e.external_work;
    out.interface_work = e.interface_work;
    return out;
  }

  void start() override { sim_->open_history(); }

  void output(const structure::Window& w) override {
    const bool transient = w.phase == structure::Phase::transient;
    sim_->record(w.dt() / w.n_sub, transient, transient ? 1.0 : 0.0, static_cast<double>(w.n_sub));
    // Field frames at the transient's outputs, as the stand-alone run writes them.
    if (transient && root_) sim_->write_fields();
  }

  nlohmann::json summary() override {
    nlohmann::json j = sim_->summary("ok");
    j["energies"]["max_energy_balance_error_transient"] = sim_->max_balance_error();
    j["sub_steps_over_stable"] = {{"count", steps_over_stable_}, {"max_ratio", max_over_stable_}};
    return j;
  }

  // After finalize: the other programs need not wait for the pictures.
  void after_finalize(double, double) override { common::render_plots(sim_->out_dir()); }

 private:
  std::optional<Simulation<D>> sim_;
  double damping_;
  bool root_;
  std::vector<double> forces_;
  long long steps_over_stable_ = 0;
  double max_over_stable_ = 0;
};

/// The structure section of a coupled case, and the relaxation damping of the FE model.
CaseSpec load_coupled(const std::string& case_file, double& damping) {
  CaseSpec spec = load_structure_case(case_file);
  damping = spec.relaxation.enabled ? spec.relaxation.damping : 10.0;
  return spec;
}

}  // namespace

int run_coupled(int argc, char** argv) {
  common::setup_logging("wavestrike-fe");
  structure::BackendProgram program;
  program.name = "wavestrike-fe";
  program.check = [](const std::string& case_file) {
    double damping = 0;
    const CaseSpec spec = load_coupled(case_file, damping);
    return fmt::format("structure '{}' ({}D): {} parts, {} probes, {} metrics", spec.name, spec.dimension,
                       spec.parts.size(), spec.probes.size(), spec.metrics.size());
  };
  program.make = [](const structure::RunContext& ctx) -> std::unique_ptr<structure::Backend> {
    double damping = 0;
    const CaseSpec spec = load_coupled(ctx.case_file, damping);
    if (spec.dimension == 2) return std::make_unique<FeBackend<2>>(spec, ctx.out_dir, damping, ctx.rank == 0);
    return std::make_unique<FeBackend<3>>(spec, ctx.out_dir, damping, ctx.rank == 0);
  };
  return structure::run_backend(argc, argv, program);
}

}  // namespace wavestrike::fe
