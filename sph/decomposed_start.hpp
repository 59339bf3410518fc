#pragma once
// The start of a decomposed SPH run, shared by the fluid-only loop (distributed_run.cpp) and the coupled one
// (coupled_run.cpp): every rank's solver of its own slab, from the case or a restart, and rank 0's mirror of
// the whole particle set (what the history, probes, fields and restarts are written from).

#include <optional>
#include <string>

#include "wavestrike/sph/restart_io.hpp"
#include "wavestrike/sph/solver.hpp"

namespace wavestrike::sph {

/// Builds `local` (every rank) and, on rank 0, `mirror`; returns the total particle count. The decomposed
/// solver is built first: what it throws, it throws on every rank before its first collective call, so the
/// mirror (rank 0 alone) cannot then fail where it did not.
template <int D>
double start_decomposed(const SphCase& c, const std::optional<std::string>& restart, RankLink* link,
                        bool root, std::optional<Solver<D>>& local, std::optional<Solver<D>>& mirror) {
  if (restart) {
    RestartState<D> st = read_restart_state<D>(c, *restart);
    const double total = static_cast<double>(st.particles.size());
    local.emplace(c, std::move(st.particles), /*restored=*/true, link);
    local->mutable_clock().set(st.ticks, st.step);
    local->set_initial_dt(st.initial_dt);
    local->set_previous_dt(st.dt_prev);
    if (root) mirror.emplace(read_restart<D>(c, *restart));
    return total;
  }
  ParticleSet<D> all = build_particles<D>(c);
  const double total = static_cast<double>(all.size());
  ParticleSet<D> whole;
  if (root) whole = all;
  local.emplace(c, std::move(all), /*restored=*/false, link);
  if (root) mirror.emplace(c, std::move(whole));
  return total;
}

}  // namespace wavestrike::sph
