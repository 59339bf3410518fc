#include "distributed_run.hpp"

#include <mpi.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/logging.hpp"
#include "wavestrike/common/run_output.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/sph/decomposition.hpp"
#include "wavestrike/sph/relaxation.hpp"
#include "wavestrike/sph/restart_io.hpp"
#include "wavestrike/sph/simulation.hpp"
#include "wavestrike/sph/solver.hpp"
#include "decomposed_start.hpp"
#include "rank_link_mpi.hpp"

namespace wavestrike::sph {

namespace {

using common::SimClock;
using nlohmann::json;

/// What is not decomposed yet: each a clear refusal at start (issue 15) rather than a wrong run.
std::vector<std::string> not_decomposed(const SphCase& c) {
  std::vector<std::string> r;
  const std::string tail = " is not decomposed over MPI ranks yet; run with --sph-ranks 1";
  if (c.coupled) r.push_back("the coupled interface (structure:)" + tail);
  if (!c.symmetry_planes.empty()) r.push_back("the mirror wall (geometry.symmetry_planes)" + tail);
  return r;
}

template <int D>
int run_dim(const SphCase& c, const RunOptions& opt, MpiRankLink& link) {
  const bool root = link.rank() == 0;
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();

  // Every rank reads or builds the whole particle set (the same on all), keeps its slab of it; rank 0
  // also holds a single-process solver that mirrors the whole state at the output times.
  std::optional<Solver<D>> local, mirror;
  double total_particles = 0;  // of the whole set, for particle_steps_per_s
  try {
    total_particles = start_decomposed<D>(c, opt.restart, &link, root, local, mirror);
  } catch (const SphFailure& f) {
    if (root) spdlog::error("{}: {} (particle {} at {})", c.file, f.what(), f.particle, f.where);
    return common::kExitBadInput;
  } catch (const std::exception& e) {
    if (root) spdlog::error("{}: {}", c.file, e.what());
    return common::kExitBadInput;
  }
  Solver<D>& s = *local;
  const std::int64_t end_ticks = SimClock::to_ticks_nearest(c.t_end);
  if (s.clock().ticks() >= end_ticks) {
    if (root) spdlog::error("{}: the restart time {} s is not before time.end = {} s", c.file, s.clock().time(), c.t_end);
    return common::kExitBadInput;
  }
  const SlabSplit& split = s.split();
  if (root) {
    std::string bounds;
    for (int b : split.bounds) bounds += (bounds.empty() ? "" : ", ") + std::to_string(b);
    spdlog::info("case '{}' ({}D) over {} ranks x {} threads: slabs of the cell grid along axis {} at layers [{}]",
                 c.name, D, link.size(), threads, split.axis, bounds);
  }
  if (opt.check_only) return 0;

  std::optional<Simulation<D>> sim;
  if (root) {
    common::make_output_dir(opt.out_dir);
    std::filesystem::remove(opt.out_dir + "/failed_state.h5");
    sim.emplace(c, std::move(*mirror), opt.out_dir, opt.restart);
    mirror.reset();
  }
  // The whole state on rank 0 (collective).
  auto mirror_now = [&] {
    ParticleSet<D> g = s.gather_owned();
    if (root) sim->solver().adopt_state(std::move(g), s.clock().ticks(), s.clock().step(), s.previous_dt());
  };
  const double wall0 = MPI_Wtime();
  const double cpu0 = static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
  double particle_steps = 0, step_cpu = 0;  // step_cpu: CPU seconds in the transient's steps
  long long steps = 0;
  json extra = json::object();
  try {
    // ---- dynamic relaxation, as run.cpp: the kinetic energy is summed on rank 0 over the whole state in
    // the global order (gathered every 20 steps), and rank 0 decides when it ends ----
    if (c.relaxation.enabled && !opt.restart) {
      const auto& rx = c.relaxation;
      s.set_damping(rx.damping);
      double ke_scale = 1, ke_ratio = 0;
      if (root) ke_scale = relaxation_energy_scale(sim->solver().particles(), c);
      const std::int64_t relax_end = SimClock::to_ticks_nearest(rx.max_time);
      while (s.clock().ticks() < relax_end) {
        const std::int64_t dt = std::min(SimClock::to_ticks_floor(s.stable_time_step()), relax_end - s.clock().ticks());
        s.step(dt);
        ++steps;
        particle_steps += total_particles;
        if (s.clock().step() % 20 == 0) {
          mirror_now();
          std::int64_t stop = 0;
          if (root) {
            ke_ratio = sim->solver().kinetic_energy() / ke_scale;
            stop = relaxation_converged(rx, ke_ratio, sim->solver().clock().time());
          }
          if (link.broadcast_from_root(stop)) break;
        }
      }
      mirror_now();
      if (root) {
        ke_ratio = sim->solver().kinetic_energy() / ke_scale;
        extra["relaxation"] = relaxation_report(rx, s.clock().time(), s.clock().step(), ke_ratio);
      }
      s.reset_after_relaxation();
      mirror_now();
      if (root) sim->write_restart("relaxed");
    }
    if (root) {
      sim->begin_transient();
      sim->open_history();
    }
    const std::int64_t out_ticks = SimClock::to_ticks_nearest(c.output_interval);
    const std::int64_t fields_ticks = SimClock::to_ticks_nearest(c.fields_interval);
    const std::int64_t restart_ticks = SimClock::to_ticks_nearest(c.restart_interval);
    auto next_multiple = [](std::int64_t t, std::int64_t every) { return (t / every + 1) * every; };
    std::optional<common::ProgressLine> progress;
    if (root) progress.emplace(c.t_end);
    if (root) {
      sim->record_history();
      sim->write_fields();
      if (!std::filesystem::exists(opt.out_dir + "/restart.h5") || opt.restart) sim->write_restart("transient");
    }
    std::int64_t next_out = next_multiple(s.clock().ticks(), out_ticks);
    std::int64_t next_fields = next_multiple(s.clock().ticks(), fields_ticks);
    std::int64_t next_restart = next_multiple(s.clock().ticks(), restart_ticks);
    // Probes sample the whole state on rank 0 (gathered at their due times); every rank lands its steps
    // on rank 0's next due time, as run.cpp does.
    bool probe_every_step = false;
    for (const auto& p : c.probes) probe_every_step = probe_every_step || p.every_step;
    std::int64_t probe_due = link.broadcast_from_root(root ? sim->probes()->next_due_ticks() : 0);
    const long long first_step = s.clock().step();
    while (s.clock().ticks() < end_ticks) {
      if (opt.max_steps >= 0 && s.clock().step() - first_step >= opt.max_steps) break;
      const std::int64_t t = s.clock().ticks();
      std::int64_t dt = SimClock::to_ticks_floor(s.stable_time_step());
      dt = std::min({dt, next_out - t, end_ticks - t, probe_due - t});  // as run.cpp
      const double c0 = cpu_seconds();
      s.step(dt);
      step_cpu += cpu_seconds() - c0;
      ++steps;
      particle_steps += total_particles;
      const std::int64_t now = s.clock().ticks();
      const bool out = now >= next_out || now >= end_ticks, fields = now >= next_fields || now >= end_ticks,
                 restart = now >= next_restart || now >= end_ticks;
      const bool probe = probe_every_step || now >= probe_due;
      if (out || fields || restart || probe) mirror_now();
      if (probe) {
        if (root) sim->probes()->sample(sim->solver());
        probe_due = link.broadcast_from_root(root ? sim->probes()->next_due_ticks() : 0);
      }
      if (out) next_out = next_multiple(now, out_ticks);
      if (fields) next_fields = next_multiple(now, fields_ticks);
      if (restart) next_restart = next_multiple(now, restart_ticks);
      if (root) {
        if (out) sim->record_history();
        if (fields) sim->write_fields();
        if (restart) sim->write_restart("transient");
        progress->update(s.clock().time(), s.clock().step());
      }
    }
    mirror_now();
    const double wall = MPI_Wtime() - wall0;
    const double cpu = static_cast<double>(std::clock()) / CLOCKS_PER_SEC - cpu0;
    // Per rank: owned fluid, the step and exchange times (the load balance and the halo's share).
    const auto owned = link.all_gather(static_cast<double>(s.owned_fluid_count()));
    const auto held = link.all_gather(static_cast<double>(s.particles().size()));
    const auto step_s = link.all_gather(s.step_seconds());
    const auto exch_s = link.all_gather(s.exchange_seconds());
    const auto cpu_s = link.all_gather(cpu);
    const auto migrated = link.all_gather(static_cast<double>(s.migrated()));
    const auto ghosts = link.all_gather(static_cast<double>(s.ghosts_sent()));
    const auto neighbour_s = link.all_gather(link.neighbour_seconds());
    const auto allreduce_s = link.all_gather(link.allreduce_seconds());
    const auto step_cpu_s = link.all_gather(step_cpu);
    const auto mpi_cpu_s = link.all_gather(link.mpi_cpu_seconds());
    if (!root) return 0;
    progress->finish(s.clock().time(), s.clock().step());
    sim->write_restart("transient");
    sim->count_steps(steps, particle_steps);
    json summary = sim->summary("ok");
    summary.update(extra);
    json ranks = json::array();
    for (int r = 0; r < link.size(); ++r)
      ranks.push_back({{"rank", r},
                       {"slab_layers", {split.bounds[r], split.bounds[r + 1]}},
                       {"owned_fluid", owned[r]},
                       {"held_particles", held[r]},
                       {"step_s", step_s[r]},
                       {"exchange_s", exch_s[r]},
                       {"neighbour_messages_s", neighbour_s[r]},
                       {"allreduce_s", allreduce_s[r]},
                       {"migrated", migrated[r]},
                       {"ghosts_sent", ghosts[r]},
                       {"cpu_s", cpu_s[r]},
                       {"step_cpu_s", step_cpu_s[r]},
                       {"mpi_cpu_s", mpi_cpu_s[r]}});
    summary["decomposition"] = {{"ranks", link.size()},  {"threads_per_rank", threads}, {"axis", split.axis},
                                {"halo_layers", SlabSplit::kHaloLayers}, {"loop_wall_s", wall}, {"per_rank", ranks}};
    sim->write_summary(summary);
    for (const auto& m : sim->metrics())
      spdlog::info("metric {} = {:.4g} (reference {}, tolerance {}): {}", m.name, m.value,
                   m.reference ? fmt::format("{:.4g}", *m.reference) : "-",
                   m.tolerance ? fmt::format("{:.4g}", *m.tolerance) : "-", m.pass ? "pass" : "FAIL");
    spdlog::info("wall {:.2f} s, {} steps, {:.3g} particle-steps/s on {} ranks x {} threads",
                 summary["wall_s"].get<double>(), steps, summary["particle_steps_per_s"].get<double>(), link.size(),
                 threads);
    if (opt.plots && !summary["plots"].empty()) common::render_plots(opt.out_dir);
    return 0;
  } catch (const SphFailure& f) {
    if (f.collective) {
      // Every rank stopped in the same step's check (Solver::check_state_and_update_dt): gather the
      // failing rank's reason and the state of the failed step to rank 0, as run.cpp writes them.
      // The failing rank's failure as run.cpp reports it (one JSON line), gathered to rank 0.
      std::string mine_s;
      if (!f.elsewhere)
        mine_s = json{{"reason", f.what()}, {"particle", f.particle}, {"position", f.where}, {"t", f.t},
                      {"step", f.step}, {"rank", link.rank()}, {"order", f.order}}.dump() + "\n";
      std::vector<char> mine(mine_s.begin(), mine_s.end()), all;
      link.gather_to_root(mine, all);
      mirror_now();
      if (root) {
        // Of several failing ranks, the lowest global order is the particle one process reports.
        json failure;
        const std::string lines(all.begin(), all.end());
        for (std::size_t at = 0; at < lines.size();) {
          const std::size_t end = lines.find('\n', at);
          const json one = json::parse(lines.substr(at, end - at));
          if (failure.is_null() || one["order"].get<std::uint64_t>() < failure["order"].get<std::uint64_t>()) failure = one;
          at = end + 1;
        }
        failure.erase("order");
        const std::int64_t particle = failure["particle"].get<std::int64_t>();
        spdlog::error("rank {}: run stopped at t = {:.6g} s (step {}): {}{}", failure["rank"].get<int>(),
                      failure["t"].get<double>(), failure["step"].get<std::int64_t>(), failure["reason"].get<std::string>(),
                      particle >= 0 ? fmt::format(" (particle {} at {})", particle, failure["position"].get<std::string>()) : "");
        spdlog::error("the last good state is {}/restart.h5; the failed state is {}/failed_state.h5", opt.out_dir,
                      opt.out_dir);
        sim->write_restart("failed");
        json summary = sim->summary("failed");
        summary.update(extra);
        summary["failure"] = failure;
        sim->write_summary(summary);
      }
      return common::kExitRunFailed;
    }
    // One rank alone (before the step's exchange): the other ranks wait in the next exchange, so stop the
    // whole job (the state of the failing step is spread over the ranks; the last good state is the
    // last restart.h5).
    spdlog::error("rank {}: run stopped at t = {:.6g} s (step {}): {}{}", link.rank(), f.t, f.step, f.what(),
                  f.particle >= 0 ? fmt::format(" (particle {} at {})", f.particle, f.where) : "");
    spdlog::error("the last good state is {}/restart.h5", opt.out_dir);
    MPI_Abort(MPI_COMM_WORLD, common::kExitRunFailed);
    return common::kExitRunFailed;
  }
}

}  // namespace

int run_distributed(const SphCase& c, const RunOptions& opt, int& argc, char**& argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rc = 0;
  {
    MpiRankLink link(MPI_COMM_WORLD);
    const auto refused = not_decomposed(c);
    if (!refused.empty()) {
      if (link.rank() == 0)
        for (const auto& r : refused) spdlog::error("{}: {} ({} ranks)", c.file, r, link.size());
      rc = common::kExitBadInput;
    } else if (!opt.check_only && opt.out_dir.empty()) {
      rc = common::kExitBadInput;
    } else {
      try {
        rc = c.dim == 2 ? run_dim<2>(c, opt, link) : run_dim<3>(c, opt, link);
      } catch (const std::exception& e) {
        spdlog::error("rank {}: {}", link.rank(), e.what());
        MPI_Abort(MPI_COMM_WORLD, 1);
      }
    }
  }
  MPI_Finalize();
  return rc;
}

}  // namespace wavestrike::sph
