#include "coupled_run.hpp"

#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/field_output.hpp"
#include "wavestrike/common/logging.hpp"
#include "wavestrike/common/restart_file.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/coupling/mpi/access.hpp"
#include "wavestrike/coupling/participant.hpp"
#include "wavestrike/sph/crossing.hpp"
#include "wavestrike/sph/particle_frame.hpp"
#include "wavestrike/sph/probes.hpp"
#include "wavestrike/sph/restart_io.hpp"
#include "wavestrike/sph/simulation.hpp"
#include "wavestrike/sph/solver.hpp"
#include "wavestrike/sph/thread_tuner.hpp"
#include "decomposed_start.hpp"
#include "rank_link_mpi.hpp"

namespace wavestrike::sph {

namespace {

using coupling::Participant;
using coupling::Phase;

template <int D>
int run_windows(Participant& part, const SphCase& c, const RunOptions& opt) {
  const auto& setup = part.setup();
  if (setup.dim != D) part.abort(c.file + ": the case is " + std::to_string(D) + "D but the structure is " +
                                 std::to_string(setup.dim) + "D");
  // Several SPH ranks (issue 15): the fluid is decomposed in slabs (decomposition.hpp) over the SPH group's
  // own communicator. The coupler talks to rank 0; the client broadcasts the nodes to every rank, each rank
  // computes the interface terms of its owned particles, and the solver gathers them to rank 0, which sums
  // each node's force in the global particle order (Solver::set_interface_nodes): the forces sent are
  // bitwise those of one process. Rank 0 holds the Simulation (history, fields, restarts, summary) over a
  // mirror solver that takes the gathered state at output times, as the fluid-only loop does.
  const bool root = part.rank() == 0;
  std::optional<MpiRankLink> link;
  if (part.size() > 1) link.emplace(coupling::application_comm(part));
  const bool decomposed = link.has_value();
  if (decomposed && c.contact.enabled && c.contact.scale_with_pressure && c.interface_model == InterfaceModel::contact_potential)
    part.abort(c.file + ": contact.scaling 'pressure' is not decomposed over MPI ranks yet (its filtered pressure "
               "does not travel with the particles); run with --sph-ranks 1 or contact.scaling 'constant'");
  std::optional<Simulation<D>> sim;
  std::optional<Solver<D>> local;  // decomposed: this rank's slab (every rank)
  double total_particles = 0;      // decomposed: of the whole set, for particle_steps_per_s
  try {
    if (opt.threads > 0) omp_set_num_threads(opt.threads);
    std::optional<Solver<D>> solver;  // the one process's solver, or rank 0's mirror
    if (decomposed) {
      total_particles = start_decomposed<D>(c, opt.restart, &*link, root, local, solver);
    } else if (opt.restart) {
      solver.emplace(read_restart<D>(c, *opt.restart));
    } else {
      solver.emplace(c, build_particles<D>(c));
    }
    if (root) {
      common::make_output_dir(opt.out_dir);
      std::filesystem::remove(opt.out_dir + "/failed_state.h5");
      sim.emplace(c, std::move(*solver), opt.out_dir, opt.restart);
    }
  } catch (const std::exception& e) {
    part.abort(std::string("SPH set-up failed") + (decomposed ? fmt::format(" on rank {}", part.rank()) : "") + ": " +
               e.what());
  }
  // The solver that steps (every rank), and rank 0's whole state.
  Solver<D>* solver = decomposed ? &*local : &sim->solver();
  if (decomposed && root) {
    std::string bounds;
    for (int b : local->split().bounds) bounds += (bounds.empty() ? "" : ", ") + std::to_string(b);
    spdlog::info("the fluid over {} SPH ranks x {} threads: slabs of the cell grid along axis {} at layers [{}]",
                 part.size(), omp_get_max_threads(), local->split().axis, bounds);
  }
  // Decomposed: the whole state on rank 0 (collective; every rank calls it at the same windows).
  auto mirror_now = [&] {
    if (!decomposed) return;
    ParticleSet<D> g = local->gather_owned();
    if (root) sim->solver().adopt_state(std::move(g), local->clock().ticks(), local->clock().step(), local->previous_dt());
  };
  // The other ranks wait for rank 0 to stop the job (part.abort: MPI_Abort of the whole job), in a
  // broadcast that rank 0 never joins.
  auto wait_for_abort = [&]() {
    link->broadcast_from_root(0);
    std::exit(common::kExitRunFailed);
  };
  // A failure of the solver: one process, or every rank at the same step (Solver's collective check):
  // the state of the failed step in failed_state.h5 (gathered), and the failing rank's reason. A failure
  // that one rank finds alone (a particle that left the domain or crossed two slabs, before the step's
  // exchange) stops the job from that rank with its reason; no state is gathered then.
  auto fail_alone = [&](const SphFailure& f) {
    part.abort(fmt::format("t = {:.6g} s: {}{}{}", f.t, f.what(),
                           f.particle >= 0 ? fmt::format(" (particle {} at {})", f.particle, f.where) : "",
                           decomposed ? fmt::format(" (SPH rank {}; the last good state is {}/restart.h5)", part.rank(), opt.out_dir) : ""));
  };
  auto fail = [&](const SphFailure& f) {
    if (decomposed && !f.collective) fail_alone(f);
    std::string reason = f.elsewhere ? std::string() :
        fmt::format("t = {:.6g} s: {}{}", f.t, f.what(), f.particle >= 0 ? fmt::format(" (particle {} at {})", f.particle, f.where) : "");
    if (decomposed) {
      // Each failing rank's "order reason" line; the lowest order is one process's report.
      const std::string line = f.elsewhere ? std::string() : fmt::format("{:020d} {}\n", f.order, reason);
      std::vector<char> mine(line.begin(), line.end()), all;
      link->gather_to_root(mine, all);
      mirror_now();
      if (!root) wait_for_abort();
      std::string lowest;
      for (std::size_t at = 0; at < all.size();) {
        const std::size_t end = std::find(all.begin() + at, all.end(), '\n') - all.begin();
        const std::string l(all.begin() + at, all.begin() + end);
        if (lowest.empty() || l < lowest) lowest = l;  // fixed-width order first: string order is numeric
        at = end + 1;
      }
      reason = lowest.substr(21);
    }
    sim->write_restart("failed");
    part.abort(reason + " (" + opt.out_dir + "/failed_state.h5: the state of the failed step)");
  };

  const std::size_t nn = part.node_count();
  InterfaceNodes<D> nodes;
  nodes.x.assign(nn, Vec<D>::Zero());
  nodes.v.assign(nn, Vec<D>::Zero());
  // The contact volume V_j of each node: its tributary area times the contact layer thickness dp_avg
  // (the fluid's length, so the SPH, not the back end, makes it).
  nodes.volume.resize(nn);
  for (std::size_t i = 0; i < nn; ++i) nodes.volume[i] = setup.node_areas[i] * c.contact.dp_avg;
  // Particles through the structure (crossing.hpp): each window is checked when the nodes of its end
  // arrive, at the start of the next; the last one against the nodes of its start (none come after it).
  // Decomposed: every rank tests its owned particles; the counts are summed and the crossing of the
  // lowest particle id is taken over the ranks (the same as one process's).
  CrossingMonitor<D> crossing;
  try {
    crossing = CrossingMonitor<D>(setup.facets);
  } catch (const std::exception& e) {
    part.abort(std::string("SPH set-up failed: ") + e.what());
  }
  std::int64_t crossings_total = 0, crossings_openings = 0;
  std::optional<StructureCrossing<D>> crossing_first, crossing_last;
  if (root && !crossing.active())
    spdlog::info("the structure sent no interface facets: particles through the structure are not counted");
  // Failed (eroded) facets leave the interface (issue 12): a node's contact volume is its tributary area's
  // share of the facets that still stand, area x (standing facets / facets) at the node (equal for the
  // equal quads of a shell mesh), so the nodes of a torn-out panel stop holding the fluid.
  std::vector<int> facets_at_node(nn, 0), standing_at_node(nn, 0);
  for (std::int32_t k : setup.facets) ++facets_at_node[static_cast<std::size_t>(k)];
  std::size_t failed_facets = 0;
  double first_failure_t = -1;
  auto apply_facet_mask = [&](const std::vector<std::uint8_t>& active, double t) {
    if (active.empty() && failed_facets == 0) return;  // every facet stands, as before
    crossing.set_active(active);
    const int nv = CrossingMonitor<D>::kFacetVertices;
    std::fill(standing_at_node.begin(), standing_at_node.end(), 0);
    std::size_t failed = 0;
    for (std::size_t f = 0; f * nv < setup.facets.size(); ++f) {
      const bool stands = active.empty() || active[f];
      failed += !stands;
      if (stands)
        for (int k = 0; k < nv; ++k) ++standing_at_node[static_cast<std::size_t>(setup.facets[f * nv + k])];
    }
    if (failed > failed_facets && root)
      spdlog::info("t = {:.6g} s: {} interface facet{} failed (eroded): out of the interface", t, failed,
                   failed > 1 ? "s have" : " has");
    if (failed > 0 && first_failure_t < 0) first_failure_t = t;
    failed_facets = failed;
    for (std::size_t i = 0; i < nn; ++i)
      if (facets_at_node[i] > 0)
        nodes.volume[i] = setup.node_areas[i] * c.contact.dp_avg * standing_at_node[i] / facets_at_node[i];
  };
  // The window's crossings over all ranks (collective where decomposed): count; crossing_last is set.
  auto end_crossing_window = [&](const std::vector<Vec<D>>& nodes_now) -> std::int64_t {
    const std::int64_t openings_before = crossing.through_openings();
    std::int64_t n = static_cast<std::int64_t>(
        crossing.end_window(solver->particles(), nodes_now, decomposed ? &solver->owned_mask() : nullptr));
    std::int64_t openings = crossing.through_openings() - openings_before;
    std::optional<StructureCrossing<D>> last = n > 0 ? crossing.last() : std::nullopt;
    if (decomposed) {
      // Counts below 2^53: exact as doubles. The lowest particle id wins, as in one process's threads.
      const auto ns = link->all_gather(static_cast<double>(n)), os = link->all_gather(static_cast<double>(openings));
      n = 0;
      openings = 0;
      for (int r = 0; r < link->size(); ++r) {
        n += static_cast<std::int64_t>(ns[r]);
        openings += static_cast<std::int64_t>(os[r]);
      }
      if (n > 0) {
        const auto ids = link->all_gather(last ? static_cast<double>(last->particle) : 1e300);
        const int winner = static_cast<int>(std::min_element(ids.begin(), ids.end()) - ids.begin());
        StructureCrossing<D> x;
        auto from_winner = [&](double v) { return link->all_gather(v)[winner]; };
        x.particle = static_cast<std::int64_t>(ids[winner]);
        x.facet = static_cast<int>(from_winner(last ? last->facet : 0));
        for (int d = 0; d < D; ++d) x.where[d] = from_winner(last ? last->where[d] : 0.0);
        x.tau = from_winner(last ? last->tau : 0.0);
        last = x;
      }
    }
    crossings_total += n;
    crossings_openings += openings;
    if (n > 0) {
      crossing_last = last;
      if (!crossing_first) crossing_first = last;
    }
    return n;
  };
  bool spacing_checked = false;
  double max_facet_edge = 0;
  double crossing_t0 = 0, crossing_dt = 0;
  std::int64_t crossing_window = 0, crossing_windows_warned = 0;
  auto check_crossings = [&](const std::vector<Vec<D>>& nodes_now) {
    const std::int64_t n = end_crossing_window(nodes_now);
    if (n == 0) return;
    const auto& x = *crossing_last;
    const std::int32_t* v = &crossing.facets()[static_cast<std::size_t>(x.facet) * CrossingMonitor<D>::kFacetVertices];
    std::string node_ids;
    for (int k = 0; k < CrossingMonitor<D>::kFacetVertices; ++k)
      node_ids += fmt::format("{}{}", k ? ", " : "", setup.node_ids[v[k]]);
    std::string where;
    for (int d = 0; d < D; ++d) where += fmt::format("{}{:.6g}", d ? ", " : "", x.where[d]);
    const std::string what = fmt::format(
        "t = {:.6g} s (window {}): fluid particle {} crossed the structure at ({}) m through the facet of FE nodes {} "
        "({} particle{} in this window, {} in the run)",
        crossing_t0 + x.tau * crossing_dt, crossing_window, x.particle, where, node_ids, n, n > 1 ? "s" : "",
        crossings_total);
    if (c.checks.structure_crossing_fatal) {
      mirror_now();
      if (!root) wait_for_abort();
      sim->write_restart("failed");
      const bool kept = std::filesystem::exists(opt.out_dir + "/restart.h5");
      part.abort(what + "; checks.structure_crossing is 'fatal' (" + opt.out_dir + "/failed_state.h5: the state after it" +
                 (kept ? "; " + opt.out_dir + "/restart.h5: the last good state written before it)" : "; no restart was written before it)"));
    }
    if (root && crossing_windows_warned < 5)
      spdlog::warn("{}{}", what, crossing_windows_warned == 4 ? "; further crossings are counted without a message" : "");
    ++crossing_windows_warned;
  };
  solver->set_interface_nodes(&nodes);
  if (root && c.contact.stiffness_from_gap())
    spdlog::info("contact: K = {:.6g} Pa (n = {:g}, dp_avg = {:g} m) holds a particle {:g} dp from a flat wall at {:g} Pa",
                 c.contact.stiffness, c.contact.exponent, c.contact.dp_avg, c.contact.gap, c.contact.design_pressure);

  // history.csv: the shared columns of the Simulation (t, kinetic_energy, ..., the probes), then the
  // coupled run's own. Probes sample the transient only (the clock restarts at 0 after the relaxation):
  // they are bound when it starts, and read NaN in the relaxation's rows.
  if (root) {
    sim->open_history({{"phase", "0 relaxation 1 transient"},
                       {"contact_force_x", D == 2 ? "N/m" : "N"},
                       {"contact_force_y", D == 2 ? "N/m" : "N"},
                       {"contact_force_z", D == 2 ? "N/m" : "N"},
                       {"contact_work_fluid", D == 2 ? "J/m" : "J"},
                       {"fluid_momentum_x", D == 2 ? "kg/s" : "kg m/s"},
                       {"fluid_momentum_y", D == 2 ? "kg/s" : "kg m/s"},
                       {"fluid_momentum_z", D == 2 ? "kg/s" : "kg m/s"},
                       {"particles_through_structure", "particles"},
                       {"particles_through_openings", "particles"}});
    sim->write_fields();
  }

  // time.fields_interval: the particle fields at the first output window at or after each of its multiples,
  // and at each phase's end (both phases' clocks start at 0). Every output window wrote them before, 5-50x the
  // key in every coupled case (cases/calm_buoy: 17.7 MB every 0.1 s; docs/notes/issue-13.md, Session 5).
  const std::int64_t fields_ticks = std::max<std::int64_t>(1, common::SimClock::to_ticks_nearest(c.fields_interval));
  auto next_fields_after = [&](std::int64_t t) { return (t / fields_ticks + 1) * fields_ticks; };
  std::int64_t next_fields = next_fields_after(solver->clock().ticks());  // every rank's clock is the same; rank 0 writes
  ThreadTuner tuner(omp_get_max_threads(), opt.threads_min > 0 ? opt.threads_min : omp_get_max_threads());
  Phase phase = setup.relaxation_ticks > 0 && !opt.restart ? Phase::relaxation : Phase::transient;
  if (phase == Phase::relaxation) solver->set_damping(c.relaxation.damping);
  if (opt.restart && setup.relaxation_ticks == 0) {
    solver->set_interface_nodes(nullptr);  // the nodes arrive with the first window: no contact before
    try {
      if (common::RestartData::read(*opt.restart).text("phase") == "relaxed")
        solver->reset_after_relaxation();  // what the uninterrupted job does when its relaxation ends
      else
        // A resumed transient: the stored accelerations hold the contact of the nodes of the last window's
        // start, which update_contact() cannot take out (it knows only what it added itself), and the cell
        // list is not built. Computing the rates again from the restored state gives the same fluid rates
        // (the particles are stored in cell order, so the sort keeps it) with the contact bookkeeping.
        solver->refresh_rates();
    } catch (const SphFailure& f) {
      fail(f);
    }
    solver->set_interface_nodes(&nodes);
  }
  double work_previous = 0, work_total = 0;
  std::vector<double> forces(nn * D, 0.0);
  // A history row is completed in the next window: its contact force needs the nodes at the row's time.
  // The force computed inside step() pairs the moved particles with the nodes of the window's start; with
  // the steep potential (n = 12) one window of motion changes it a lot (the rising cylinder's rows read
  // 10-30 % above the force the FE received; the free-block test 1.6 % below): it is never reported.
  struct PendingRow {
    std::vector<double> shared;   // the Simulation's columns (kinetic energy: [1]), at the row's time
    std::array<double, 10> extra;  // phase, contact force (filled in the next window), work, momentum, crossings, openings
    bool ends_relaxation;  // the relaxation's last row: its force and energy are the relaxed state's
  };
  std::optional<PendingRow> pending_row;
  // The contact layer's measured gap (Solver::contact_gap_statistics) over the output times of each
  // phase: the spread of the stand-off a user reads to judge the potential (issue 11).
  struct GapRange {
    std::size_t samples = 0;
    double p05_min = 1e300, p95_max = 0, median_sum = 0, min = 1e300, max = 0;
  };
  std::array<GapRange, 2> gap_range{};  // relaxation, transient
  const bool report_gap = c.contact.enabled && c.interface_model == InterfaceModel::contact_potential;
  Vec<D> sent_total = Vec<D>::Zero();  // total force sent in the last window (the final row's force)
  // The relaxation's end state, reported so that a user sees whether it converged: the fluid's kinetic
  // energy against its largest value in the relaxation, and the contact force on the (held) structure.
  double relaxation_peak_ke = 0;
  std::optional<std::pair<double, Vec<D>>> relaxation_end;  // kinetic energy, contact force
  auto write_row = [&](const PendingRow& pending, const Vec<D>& total) {
    std::array<double, 10> row = pending.extra;
    const double ke = pending.shared[1];
    if (row[0] == 0.0) relaxation_peak_ke = std::max(relaxation_peak_ke, ke);
    if (pending.ends_relaxation) {
      relaxation_end.emplace(ke, total);
      spdlog::info("relaxation ended: fluid kinetic energy {:.3g} {} ({:.2g} of its largest in the relaxation), "
                   "contact force on the structure ({:.6g}, {:.6g}{}) {}",
                   ke, D == 2 ? "J/m" : "J", relaxation_peak_ke > 0 ? ke / relaxation_peak_ke : 0.0,
                   total[0], total[1], D == 3 ? fmt::format(", {:.6g}", total[D - 1]) : std::string(),
                   D == 2 ? "N/m" : "N");
      // 1 %: the rising cylinder's 0.5 s relaxation ended at 1.6 % with the held body at 90 % of its
      // buoyancy; its 2 s relaxation at 0.3 % with 100.4 %.
      if (relaxation_peak_ke > 0 && ke > 0.01 * relaxation_peak_ke)
        spdlog::warn("the fluid was still moving when the relaxation ended (kinetic energy {:.2g} of its largest): "
                     "the transient starts from an unsettled state; a longer coupling.relaxation.duration settles it",
                     ke / relaxation_peak_ke);
    }
    row[1] = total[0];
    row[2] = total[1];
    row[3] = D == 3 ? total[D - 1] : 0.0;
    row[8] = static_cast<double>(crossings_total);  // through the row's window: checked before the row is written
    row[9] = static_cast<double>(crossings_openings);
    sim->write_history_row(pending.shared, std::vector<double>(row.begin(), row.end()));
  };
  // Decomposed: the probes sample rank 0's mirror at the first window end at or after their due time
  // (as Simulation::step does in one process); rank 0 tells every rank the next due time.
  bool probe_every_step = false;
  for (const auto& p : c.probes) probe_every_step = probe_every_step || p.every_step;
  std::int64_t probe_due = std::numeric_limits<std::int64_t>::max();
  bool transient_begun = false;
  long long windows_stepped = 0;
  double step_cpu = 0;
  while (auto st = part.receive_interface()) {
    if (st->phase != phase) {  // relaxation ended: the fluid starts the transient at rest, at t = 0
      phase = st->phase;
      try {
        solver->reset_after_relaxation();
      } catch (const SphFailure& f) {
        fail(f);
      }
      next_fields = fields_ticks;
      tuner.remeasure();
    }
    {
      const bool was_tuning = tuner.tuning();
      const int threads = tuner.on_window(common::wall_seconds());
      if (threads != omp_get_max_threads()) omp_set_num_threads(threads);
      if (root && was_tuning && !tuner.tuning()) {
        std::string timed;
        for (auto it = tuner.trials().end() - std::min<std::ptrdiff_t>(tuner.trials().size(), 2); it != tuner.trials().end(); ++it)
          timed += fmt::format("{}{} threads {:.3g} ms/window", timed.empty() ? "" : ", ", it->threads,
                               1e3 * it->seconds_per_window);
        spdlog::info("SPH threads: {} ({})", threads, timed);
      }
    }
    std::fill(forces.begin(), forces.end(), 0.0);
    if (st->t_ticks != solver->clock().ticks())
      part.abort("window " + std::to_string(st->window) + ": the coupler's time " + std::to_string(st->t_ticks) +
                 " ticks differs from the SPH time " + std::to_string(solver->clock().ticks()) + " ticks");
    for (std::size_t j = 0; j < nn; ++j)
      for (int d = 0; d < D; ++d) {
        nodes.x[j][d] = st->positions[j * D + d];
        nodes.v[j][d] = st->velocities[j * D + d];
      }
    try {
      apply_facet_mask(st->facet_active, st->t());
    } catch (const std::exception& e) {
      part.abort(fmt::format("window {}: {}", st->window, e.what()));
    }
    if (crossing.window_open()) check_crossings(nodes.x);
    if (root && !spacing_checked && crossing.active()) {
      // Interface spacing (issue 12): the contact potential acts from the nodes only, so a facet edge longer
      // than the particle spacing leaves room for a particle to pass between its nodes (2D beams and 3D shells
      // alike; the paper's and this project's cases use dp/2).
      spacing_checked = true;
      const int nv = CrossingMonitor<D>::kFacetVertices;
      for (std::size_t f = 0; f < crossing.facet_count(); ++f)
        for (int k = 0; k < nv; ++k) {
          const auto a = crossing.facets()[f * nv + k], b = crossing.facets()[f * nv + (k + 1) % nv];
          max_facet_edge = std::max(max_facet_edge, static_cast<double>((nodes.x[a] - nodes.x[b]).norm()));
        }
      if (max_facet_edge > c.dp * (1 + 1e-9))
        spdlog::warn("the interface mesh is too coarse for the particles: facet edges up to {:.4g} m = {:.3g} dp "
                     "(dp = {:g} m): a particle fits between the nodes, where the contact does not hold it; use a "
                     "node spacing of at most dp (dp/2 recommended)",
                     max_facet_edge, max_facet_edge / c.dp, c.dp);
    }
    try {
      solver->update_contact();  // decomposed: the node forces on rank 0, zero on the others
    } catch (const SphFailure& f) {
      fail(f);
    }
    sent_total.setZero();
    for (std::size_t j = 0; j < nn; ++j) {
      for (int d = 0; d < D; ++d) forces[j * D + d] = nodes.force[j][d];
      sent_total += nodes.force[j];
    }
    if (root && pending_row) write_row(*pending_row, sent_total);
    pending_row.reset();
    const double dt_sph = solver->stable_time_step();  // the same on every rank (a maximum over them)
    if (phase == Phase::transient && !transient_begun) {
      transient_begun = true;
      mirror_now();
      if (root && !sim->in_transient()) sim->begin_transient();
      if (decomposed) probe_due = link->broadcast_from_root(root ? sim->probes()->next_due_ticks() : 0);
    }
    const coupling::Window w = part.send_forces(forces, dt_sph, work_previous);
    work_previous = solver->contact_work(w.dt());  // decomposed: on rank 0, 0 on the others
    work_total += work_previous;
    // One window is one SPH step. The coupler owns the schedule: a probe samples at the first window end
    // at or after its due time (Simulation::step).
    crossing_t0 = solver->clock().time();
    crossing_dt = w.dt();
    crossing_window = w.index;
    crossing.begin_window(solver->particles(), nodes.x);
    try {
      if (decomposed) {
        const double c0 = cpu_seconds();
        try {
          local->step(w.dt_ticks);
        } catch (const SphFailure& f) {
          if (!f.collective) fail_alone(f);  // thrown by one rank before the step's collective check
          throw;
        }
        step_cpu += cpu_seconds() - c0;
        ++windows_stepped;
        if (root) sim->count_steps(1, total_particles + static_cast<double>(local->boundary_particle_count()));
        const bool probe = transient_begun && (probe_every_step || local->clock().ticks() >= probe_due);
        if (w.write_output || w.write_restart || w.ends_run || w.ends_phase || probe) mirror_now();
        if (probe) {
          if (root) sim->probes()->sample(sim->solver());
          probe_due = link->broadcast_from_root(root ? sim->probes()->next_due_ticks() : 0);
        }
      } else {
        sim->step(w.dt_ticks);
      }
    } catch (const SphFailure& f) {
      fail(f);
    }
    if (root) {
      if (w.write_output && (w.ends_phase || solver->clock().ticks() >= next_fields)) {
        sim->write_fields();
        next_fields = next_fields_after(solver->clock().ticks());
      }
      if (w.write_restart && phase == Phase::relaxation) {
        sim->write_restart("relaxed");  // relaxed.h5 and restart.h5
      } else if (w.write_restart) {  // periodic, in the transient: a resumable state (wavestrike run --resume)
        sim->write_restart("transient");
      }
      if (w.ends_run) sim->write_restart("transient");
    }
    if (!(w.write_output || w.ends_phase || w.ends_run)) continue;  // history rows at output times
    std::optional<typename Solver<D>::ContactGapStatistics> gap;
    if (report_gap) gap = solver->contact_gap_statistics();  // decomposed: collective, the result on rank 0
    if (!root) continue;
    Vec<D> momentum = Vec<D>::Zero();
    const auto& pp = sim->solver().particles();
    for (std::size_t i = 0; i < pp.size(); ++i)
      if (pp.is_fluid(i)) momentum += pp.mass[i] * pp.v[i];
    if (gap && gap->particles > 0) {
      const auto& g = *gap;
      GapRange& r = gap_range[phase == Phase::relaxation ? 0 : 1];
      ++r.samples;
      r.p05_min = std::min<double>(r.p05_min, g.p05);
      r.p95_max = std::max<double>(r.p95_max, g.p95);
      r.median_sum += g.median;
      r.min = std::min<double>(r.min, g.min);
      r.max = std::max<double>(r.max, g.max);
    }
    pending_row = PendingRow{sim->history_values(),
                             {phase == Phase::relaxation ? 0.0 : 1.0, 0.0, 0.0, 0.0, work_total, momentum[0],
                              momentum[1], D == 3 ? momentum[D - 1] : 0.0, 0.0, 0.0},
                             phase == Phase::relaxation && w.ends_phase};
  }
  bool render = false;
  // The last window: no nodes come after the end; checked against the nodes of its start.
  if (crossing.window_open()) check_crossings(nodes.x);
  // The last row: no nodes come after the end, so it takes the force of the last window's start.
  if (root && pending_row) write_row(*pending_row, sent_total);
  // Decomposed: per rank, the load and the time in the halo exchange and the interface gathers.
  nlohmann::json decomposition;
  if (decomposed) {
    const auto owned = link->all_gather(static_cast<double>(local->owned_fluid_count()));
    const auto held = link->all_gather(static_cast<double>(local->particles().size()));
    const auto step_s = link->all_gather(local->step_seconds());
    const auto exch_s = link->all_gather(local->exchange_seconds());
    const auto iface_s = link->all_gather(local->interface_seconds());
    const auto iface_n = link->all_gather(static_cast<double>(local->interface_terms_sent()));
    const auto migrated = link->all_gather(static_cast<double>(local->migrated()));
    const auto ghosts = link->all_gather(static_cast<double>(local->ghosts_sent()));
    const auto neighbour_s = link->all_gather(link->neighbour_seconds());
    const auto allreduce_s = link->all_gather(link->allreduce_seconds());
    const auto step_cpu_s = link->all_gather(step_cpu);
    const auto mpi_cpu_s = link->all_gather(link->mpi_cpu_seconds());
    nlohmann::json ranks = nlohmann::json::array();
    const SlabSplit& split = local->split();
    for (int r = 0; r < link->size(); ++r)
      ranks.push_back({{"rank", r},
                       {"slab_layers", {split.bounds[r], split.bounds[r + 1]}},
                       {"owned_fluid", owned[r]},
                       {"held_particles", held[r]},
                       {"step_s", step_s[r]},
                       {"exchange_s", exch_s[r]},
                       {"interface_gather_s", iface_s[r]},
                       {"interface_terms_sent", iface_n[r]},
                       {"neighbour_messages_s", neighbour_s[r]},
                       {"allreduce_s", allreduce_s[r]},
                       {"migrated", migrated[r]},
                       {"ghosts_sent", ghosts[r]},
                       {"step_cpu_s", step_cpu_s[r]},
                       {"mpi_cpu_s", mpi_cpu_s[r]}});
    decomposition = {{"ranks", link->size()}, {"threads_per_rank", omp_get_max_threads()}, {"axis", split.axis},
                     {"halo_layers", SlabSplit::kHaloLayers}, {"windows", windows_stepped}, {"per_rank", ranks}};
  }
  if (root) {
    // The shared keys (Simulation::summary, with the probe and case-analysis metrics), then the coupled
    // run's own.
    nlohmann::json s = sim->summary("ok");
    s["coupled"] = true;
    if (decomposed) s["decomposition"] = decomposition;
    if (!tuner.trials().empty()) {
      nlohmann::json trials = nlohmann::json::array();
      for (const auto& t : tuner.trials())
        trials.push_back({{"threads", t.threads}, {"windows", t.windows}, {"ms_per_window", 1e3 * t.seconds_per_window}});
      s["thread_trials"] = trials;
    }
    s["interface_nodes"] = nn;
    s["windows"] = sim->steps();
    s["wait_s"] = part.wait_seconds();
    s["compute_s"] = part.compute_seconds();
    s["contact_work_fluid"] = work_total;
    s["contact_stiffness"] = c.contact.stiffness;
    if (report_gap) {
      nlohmann::json gaps;
      for (int k = 0; k < 2; ++k) {
        const GapRange& r = gap_range[k];
        if (r.samples == 0) continue;
        gaps[k == 0 ? "relaxation" : "transient"] = {
            {"samples", r.samples}, {"p05_min", r.p05_min}, {"median_mean", r.median_sum / r.samples},
            {"p95_max", r.p95_max}, {"min", r.min}, {"max", r.max}};
        spdlog::info("contact gap ({}; particles within {} dp of a node): nearest node at {:.3g}-{:.3g} dp (5-95 %), "
                     "median {:.3g} dp, over {} output times",
                     k == 0 ? "relaxation" : "transient", Solver<D>::ContactGapStatistics::kFirstLayer, r.p05_min,
                     r.p95_max, r.median_sum / r.samples, r.samples);
      }
      gaps["unit"] = "dp";
      gaps["scaling"] = c.contact.scale_with_pressure ? "pressure" : "constant";
      s["contact_gap"] = gaps;
    }
    if (crossing.active()) {
      // Issue 12: no particle may pass through a structure (0 is the reference, exactly).
      const auto n = crossings_total;
      s["metrics"]["particles_through_structure"] = {
          {"value", n}, {"reference", 0}, {"tolerance", 0}, {"pass", n == 0}, {"unit", "particles"},
          {"note", "fluid particles whose path crossed an interface facet (continuous segment/triangle test per window)"}};
      s["metrics_pass"] = s.value("metrics_pass", true) && n == 0;
      nlohmann::json first = nullptr;
      if (crossing_first) {
        const auto& f = *crossing_first;
        first = {{"particle", f.particle}, {"facet", f.facet}, {"where", std::vector<double>(f.where.data(), f.where.data() + D)}};
      }
      s["interface_spacing"] = {{"max_facet_edge_m", max_facet_edge},
                                {"over_dp", max_facet_edge / c.dp},
                                {"too_coarse", max_facet_edge > c.dp * (1 + 1e-9)}};
      s["structure_crossing"] = {{"facets", crossing.facet_count()},
                                 {"mode", c.checks.structure_crossing_fatal ? "fatal" : "count"},
                                 {"first", first},
                                 {"failed_facets", failed_facets},
                                 {"first_facet_failure_s", first_failure_t >= 0 ? nlohmann::json(first_failure_t) : nlohmann::json(nullptr)},
                                 {"particles_through_openings", crossings_openings}};
    }
    if (relaxation_end) {
      nlohmann::json f = nlohmann::json::array();
      for (int d = 0; d < D; ++d) f.push_back(relaxation_end->second[d]);
      s["relaxation_end"] = {{"kinetic_energy", relaxation_end->first},
                             {"kinetic_energy_over_peak", relaxation_peak_ke > 0 ? relaxation_end->first / relaxation_peak_ke : 0.0},
                             {"contact_force", f}};
    }
    sim->write_summary(s);
    render = opt.plots && !s["plots"].empty();
  }
  part.finalize(work_previous);
  // After finalize: the other programs need not wait for the pictures.
  if (render) common::render_plots(opt.out_dir);
  return 0;
}

}  // namespace

int run_coupled(const std::string& case_file, RunOptions options, int& argc, char**& argv) {
  // Join the job first (the handshake is collective), then read the case: an error aborts the job.
  Participant part(coupling::Role::sph, case_file, argc, argv);
  SphCase c;
  try {
    c = load_sph_case(case_file);
  } catch (const common::CaseError& e) {
    part.abort(e.what());
  }
  part.initialize();
  return c.dim == 2 ? run_windows<2>(part, c, options) : run_windows<3>(part, c, options);
}

}  // namespace wavestrike::sph
