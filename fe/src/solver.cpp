#include "wavestrike/fe/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "wavestrike/common/restart_file.hpp"
#include "wavestrike/common/sim_clock.hpp"

namespace wavestrike::fe {

using common::SimClock;

Real Energies::balance_error() const {
  const Real imbalance = kinetic + internal + hourglass + eroded + damping_work - external_work - initial;
  const Real scale = std::max({std::abs(kinetic), std::abs(internal), std::abs(external_work), std::abs(initial),
                               std::abs(damping_work), std::abs(hourglass), std::abs(eroded)});
  return scale > 1e-300 ? std::abs(imbalance) / scale : 0.0;
}

SolverFailure::SolverFailure(const std::string& what_kind, long long id_, double time_, const std::string& reason_)
    : std::runtime_error(what_kind + " " + std::to_string(id_) + " at t = " + std::to_string(time_) + " s: " + reason_),
      kind(what_kind),
      id(id_),
      time(time_),
      reason(reason_) {}

namespace {
/// Sums over [0, n) that do not depend on the number of threads: body(i, acc) adds item i into the K
/// accumulators of its chunk; the chunks are kSumChunk items (a constant, not the thread count) summed in
/// item order, then the chunk sums are added in chunk order. One chunk (n <= kSumChunk) is the plain serial
/// sum. `scratch` must hold at least chunks(n) entries (allocated once, not per step).
constexpr long kSumChunk = 1024;
constexpr long sum_chunks(long n) { return (n + kSumChunk - 1) / kSumChunk; }
template <int K, class Body>
std::array<Real, K> chunked_sum(long n, std::vector<std::array<Real, 8>>& scratch, Body&& body) {
  static_assert(K <= 8);
  const long chunks = sum_chunks(n);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (long c = 0; c < chunks; ++c) {
    std::array<Real, K> acc{};
    const long end = std::min(n, (c + 1) * kSumChunk);
    for (long i = c * kSumChunk; i < end; ++i) body(i, acc);
    for (int k = 0; k < K; ++k) scratch[c][k] = acc[k];
  }
  std::array<Real, K> total{};
  for (long c = 0; c < chunks; ++c)
    for (int k = 0; k < K; ++k) total[k] += scratch[c][k];
  return total;
}
}  // namespace

template <int D>
Solver<D>::Solver(const CaseSpec& spec) : spec_(spec), model_(build_model<D>(spec)) {
  body_force_prev_.assign(model_.bodies.size(), Model_::V::Zero());
  body_torque_prev_.assign(model_.bodies.size(), Model_::W::Zero());
  v_prescribed_.assign(model_.nodes(), Model_::V::Zero());
  driven_.assign(model_.nodes(), 0u);
  damp_prev_.assign(model_.nodes(), Model_::V::Zero());
  damp_rot_prev_.assign(model_.nodes(), Model_::W::Zero());
  body_damp_prev_.assign(model_.bodies.size(), Model_::V::Zero());
  body_damp_rot_prev_.assign(model_.bodies.size(), Model_::W::Zero());
  for (const auto& p : model_.prescribed) driven_[p.node] |= p.dofs;
  sum_scratch_.assign(sum_chunks(static_cast<long>(std::max(model_.nodes(), model_.elements()))) + 1, {});
  update_slaved_nodes();
  compute_forces(0.0);  // element lengths, stable steps
  update_stable_step();
  dt_initial_ = dt_stable_;
  ke_half_ = kinetic_energy_half();
  reset_energy_baseline();
}

template <int D>
double Solver<D>::time() const {
  return SimClock::seconds(ticks_);
}

template <int D>
Real Solver<D>::kinetic_energy_half() const {
  const auto& m = model_;
  Real ke = 0;
  for (std::size_t n = 0; n < m.nodes(); ++n) {
    if (m.body[n] >= 0) continue;
    ke += 0.5 * m.mass[n] * m.v[n].squaredNorm();
    if (m.has_rotation[n]) ke += 0.5 * m.rot_inertia[n] * m.omega[n].squaredNorm();
  }
  for (const auto& b : m.bodies) ke += 0.5 * b.mass * b.v_cg.squaredNorm() + b.rotational_energy();
  return ke;
}

template <int D>
void Solver<D>::reset_energy_baseline() {
  auto& e = energies_;
  Real internal = 0, plastic = 0, hourglass = 0, eroded = 0;
  for (std::size_t i = 0; i < model_.trusses.size(); ++i) internal += model_.trusses.strain_energy[i];
  for (std::size_t i = 0; i < model_.shells.size(); ++i) {
    if (model_.shells.eroded[i]) {
      eroded += model_.shells.strain_energy[i] + model_.shells.hourglass_energy[i];
      continue;
    }
    internal += model_.shells.strain_energy[i];
    plastic += model_.shells.plastic_work[i];
    hourglass += model_.shells.hourglass_energy[i];
  }
  for (std::size_t i = 0; i < model_.beams.size(); ++i) {
    internal += model_.beams.strain_energy[i];
    plastic += model_.beams.plastic_work[i];
  }
  for (const auto& s : model_.springs) internal += s.energy;
  internal += model_.seabed.energy;
  e.kinetic = ke_half_;
  e.internal = internal;
  e.plastic = plastic;
  e.hourglass = hourglass;
  e.eroded = eroded;
  e.external_work = e.interface_work = e.damping_work = e.element_work = 0;
  e.initial = e.kinetic + e.internal + e.hourglass + e.eroded;
  damping_acc_ = 0;
  damper_baseline_ = 0;
  for (const auto& s : model_.springs) damper_baseline_ += s.damper_work;
  for (std::size_t i = 0; i < model_.trusses.size(); ++i) damper_baseline_ += model_.trusses.damper_work[i];
  damper_baseline_ += model_.seabed.dissipated;
}

template <int D>
void Solver<D>::update_slaved_nodes() {
  auto& m = model_;
  for (auto& b : m.bodies) {
    const auto rot = b.rotation();
    const auto w = b.angular_velocity();
    for (std::size_t k = 0; k < b.nodes.size(); ++k) {
      const int n = b.nodes[k];
      const typename Model_::V r = rot * b.offsets[k];
      m.x[n] = b.x_cg + r;
      if constexpr (D == 2)
        m.v[n] = b.v_cg + w[0] * Vec<2>(-r[1], r[0]);
      else
        m.v[n] = b.v_cg + w.cross(r);
    }
  }
}

template <int D>
void Solver<D>::compute_forces(double t) {
  auto& m = model_;
  m.trusses.compute(m.x, m.v);
  if constexpr (D == 2) m.beams.compute(m.x, m.rot);
  if constexpr (D == 3) m.shells.compute(m.x, m.v, m.omega, dt_prev_);
  // Gather element forces per node in the fixed adjacency order: the result does not depend on threads.
  const long nn = static_cast<long>(m.nodes());
#pragma omp parallel for schedule(static) if (nn > kParallelMin)
  for (long n = 0; n < nn; ++n) {
    typename Model_::V f = Model_::V::Zero();
    typename Model_::W mo = Model_::W::Zero();
    for (int k = m.adjacency_start[n]; k < m.adjacency_start[n + 1]; ++k) {
      const int code = m.adjacency[k], e = code >> 4, end = (code >> 2) & 3, kind = code & 3;
      if (kind == 0) {
        f += end ? m.trusses.force_b[e] : typename Model_::V(-m.trusses.force_b[e]);
      } else if constexpr (D == 2) {
        const auto& fe = m.beams.force[e];
        f += Vec<2>(fe[3 * end], fe[3 * end + 1]);
        mo[0] += fe[3 * end + 2];
      } else {
        const auto& fe = m.shells.force[e];
        f += Vec<3>(fe[6 * end], fe[6 * end + 1], fe[6 * end + 2]);
        mo += Vec<3>(fe[6 * end + 3], fe[6 * end + 4], fe[6 * end + 5]);
      }
    }
    m.f_int[n] = f;
    m.m_int[n] = mo;
    m.f_ext[n] = m.mass[n] * m.gravity + m.f_interface[n];
    m.m_ext[n].setZero();
  }
  // Discrete springs and dampers (few; serial). The damper uses the half-step velocity (explicit).
  for (auto& s : m.springs) {
    const auto xb = s.b >= 0 ? m.x[s.b] : s.anchor;
    const typename Model_::V vb = s.b >= 0 ? m.v[s.b] : Model_::V::Zero();
    const typename Model_::V d = xb - m.x[s.a];
    typename Model_::V f;
    if (s.axial) {
      const Real l = d.norm();
      const typename Model_::V e = d / l;
      const Real fe = s.stiffness * (l - s.rest), fd = s.damping * (vb - m.v[s.a]).dot(e);
      if (s.started) {
        s.energy += 0.5 * (s.elastic_force + fe) * (l - s.length);
        s.damper_work += 0.5 * (s.damper_force + fd) * (l - s.length);
      }
      s.length = l;
      s.elastic_force = fe;
      s.damper_force = fd;
      f = (fe + fd) * e;
    } else {
      const typename Model_::V delta = d - s.offset0;
      const typename Model_::V fe = s.stiffness * delta, fd = s.damping * (vb - m.v[s.a]);
      if (s.started) {
        s.energy += 0.5 * (s.elastic_vec + fe).dot(delta - s.delta);
        s.damper_work += 0.5 * (s.damper_vec + fd).dot(delta - s.delta);
      }
      s.delta = delta;
      s.elastic_vec = fe;
      s.damper_vec = fd;
      f = fe + fd;
    }
    s.started = true;
    m.f_int[s.a] -= f;
    if (s.b >= 0) m.f_int[s.b] += f;
  }
  // The seabed under the mooring lines (penalty, booked as an internal force like the springs). The step
  // about to be taken is the last one (the stable step changes slowly); 0 at a start: no friction then.
  m.seabed.compute(m.x, m.v, m.mass, dt_prev_, m.f_int);
  for (const auto& l : m.loads) {
    if ((l.phase == 1 && phase_ != Phase::relaxation) || (l.phase == 2 && phase_ == Phase::relaxation)) continue;
    const Real scale = l.curve >= 0 ? m.curves[l.curve].at(t) : 1.0;
    m.f_ext[l.node] += scale * l.force;
    m.m_ext[l.node] += scale * l.moment;
  }
}

template <int D>
void Solver<D>::update_stable_step() {
  const auto& m = model_;
  Real dt = std::numeric_limits<Real>::infinity();
  int elem = -1;
  std::string kind = "max_step";
  for (std::size_t e = 0; e < m.trusses.size(); ++e)
    if (m.trusses.stable_dt[e] < dt) {
      dt = m.trusses.stable_dt[e];
      elem = static_cast<int>(e);
      kind = "truss";
    }
  for (std::size_t e = 0; e < m.beams.size(); ++e)
    if (m.beams.stable_dt[e] < dt) {
      dt = m.beams.stable_dt[e];
      elem = static_cast<int>(e);
      kind = "beam";
    }
  {
    // the smallest shell step and the first shell that has it, as the serial scan finds them: per fixed
    // chunk in parallel, then the chunks in order with the same strict comparison
    const long ns = static_cast<long>(m.shells.size()), chunks = sum_chunks(ns);
#pragma omp parallel for schedule(static) if (ns > kParallelMin)
    for (long c = 0; c < chunks; ++c) {
      Real best = std::numeric_limits<Real>::infinity();
      long at = -1;
      const long end = std::min(ns, (c + 1) * kSumChunk);
      for (long e = c * kSumChunk; e < end; ++e)
        if (m.shells.stable_dt[e] < best) {
          best = m.shells.stable_dt[e];
          at = e;
        }
      sum_scratch_[c][0] = best;
      sum_scratch_[c][1] = static_cast<Real>(at);
    }
    for (long c = 0; c < chunks; ++c)
      if (sum_scratch_[c][0] < dt) {
        dt = sum_scratch_[c][0];
        elem = static_cast<int>(sum_scratch_[c][1]);
        kind = "shell";
      }
  }
  auto node_mass = [&](int n) { return m.body[n] >= 0 ? m.bodies[m.body[n]].mass : m.mass[n]; };
  for (std::size_t i = 0; i < m.springs.size(); ++i) {
    const auto& s = m.springs[i];
    const Real inv_m = 1.0 / node_mass(s.a) + (s.b >= 0 ? 1.0 / node_mass(s.b) : 0.0);
    // spring: omega^2 = k (1/ma + 1/mb), critical step 2/omega; damper: c dt / m_eff <= 1
    Real d = s.stiffness > 0 ? 2.0 / std::sqrt(s.stiffness * inv_m) : std::numeric_limits<Real>::infinity();
    if (s.damping > 0) d = std::min(d, 1.0 / (s.damping * inv_m));
    if (d < dt) {
      dt = d;
      elem = static_cast<int>(i);
      kind = "spring";
    }
  }
  if (m.seabed.enabled && kind == "truss") {
    // a seabed node adds its penalty spring k = ratio m (2/dt_e)^2 to its fastest truss mode: omega^2 grows by
    // (1 + ratio), and its dashpot (ratio zeta_s of the critical at that frequency) shortens the step as a
    // damped oscillator's does, (2/omega)(sqrt(1 + z^2) - z)
    const Real r = m.seabed.stiffness_ratio;
    const Real z = m.seabed.damping_ratio * std::sqrt(r / (1 + r));
    dt *= (std::sqrt(1 + z * z) - z) / std::sqrt(1 + r);
  }
  dt *= spec_.safety_factor;
  if (spec_.max_step && *spec_.max_step < dt) {
    dt = *spec_.max_step;
    kind = "max_step";
    elem = -1;
  }
  dt_stable_ = dt;
  dt_element_ = elem;
  dt_kind_ = kind;
}

template <int D>
Real Solver<D>::stable_time_step() const {
  return dt_stable_;
}

template <int D>
std::int64_t Solver<D>::stable_step_ticks() const {
  if (std::isinf(dt_stable_))
    throw SolverFailure("step", -1, time(), "no element limits the step: give time.max_step");
  if (!(dt_stable_ > 0) || !std::isfinite(dt_stable_) || dt_stable_ > 1e6)
    throw SolverFailure(dt_kind_, dt_element_, time(),
                        "the stable step is not a positive number below 1e6 s (a degenerate, inverted or exploded element)");
  return std::max<std::int64_t>(1, SimClock::to_ticks_floor(dt_stable_));
}

template <int D>
void Solver<D>::step_ticks(std::int64_t dt_ticks) {
  auto& m = model_;
  constexpr int R = Model_::R;
  using V = typename Model_::V;
  using W = typename Model_::W;
  const double t = time();
  const Real dt = SimClock::seconds(dt_ticks);
  compute_forces(t);

  // failure checks on the elements (NaN, collapsed)
  for (std::size_t e = 0; e < m.trusses.size(); ++e)
    if (!std::isfinite(m.trusses.axial_force[e])) throw SolverFailure("truss", e, t, "non-finite axial force");
  {
    // The first bad shell, found in parallel (a min reduction is exact, so the same shell is reported on
    // any number of threads).
    const long ns = static_cast<long>(m.shells.size());
    long bad = ns;
#pragma omp parallel for schedule(static) reduction(min : bad) if (ns > kParallelMin)
    for (long e = 0; e < ns; ++e)
      if (m.shells.status[e] || !std::isfinite(m.shells.force[e][0]) || !std::isfinite(m.shells.force[e][3]))
        bad = std::min(bad, e);
    if (bad < ns) {
      if (m.shells.status[bad]) throw SolverFailure("shell", bad, t, "inverted or degenerate element (area <= 0)");
      throw SolverFailure("shell", bad, t, "non-finite internal force");
    }
  }
  for (std::size_t e = 0; e < m.beams.size(); ++e) {
    if (!std::isfinite(m.beams.axial_force[e]) || !std::isfinite(m.beams.force[e][2]))
      throw SolverFailure("beam", e, t, "non-finite internal force");
    const auto& nd = m.beams.nodes[e];
    if ((m.x[nd[1]] - m.x[nd[0]]).norm() < 1e-3 * m.beams.rest_length[e])
      throw SolverFailure("beam", e, t, "element collapsed (length < 1e-3 of its rest length)");
  }

  const Real dt_avg = 0.5 * (dt_prev_ + dt);
  const bool relaxing = phase_ == Phase::relaxation;
  const Real c = relaxing ? damping_ : 0.0;
  // damped central difference: m (v+ - v-) = dt (f - c m (v+ + v-)/2)
  const Real d_minus = 1 - 0.5 * c * dt_avg, d_plus = 1 + 0.5 * c * dt_avg;
  const double t_half = t + 0.5 * dt;
  Real w_ext = 0, w_if = 0, w_damp = 0, ke_new = 0, ke_cross = 0;  // set by the node pass
  const bool starting = dt_prev_ == 0;  // first step from rest or from a relaxed state

  // ---- deformable nodes ----
  // One pass: velocity update, reactions, energy bookkeeping and drift. Per-node results only, and the sums
  // in fixed chunks (chunked_sum), so the state and the energies are bitwise the same on any thread count.
  // The prescribed velocities at t^{n+1/2} first (few entries, in list order: a later entry wins).
  for (const auto& p : m.prescribed) {
    const Real scale = relaxing ? 0.0 : (p.curve >= 0 ? m.curves[p.curve].at(t_half) : 1.0);
    for (int k = 0; k < D; ++k)
      if (p.dofs >> k & 1u) v_prescribed_[p.node][k] = scale * p.velocity[k];
  }
  const long n_nodes = static_cast<long>(m.nodes());
  // Undamped, and the damping forces of the last step were zero: every damping term is exactly 0, so the pass
  // leaves damp_prev_ / damp_rot_prev_ alone (two arrays fewer to stream through).
  const bool damped = !(c == 0 && nodal_damping_zero_);
  const auto node_sums = chunked_sum<7>(n_nodes, sum_scratch_, [&](long n, std::array<Real, 7>& acc)
                                                                     __attribute__((always_inline)) {
    Real& w_ext = acc[0];
    Real& w_if = acc[1];
    Real& w_damp = acc[2];
    Real& ke_new = acc[3];
    Real& ke_cross = acc[4];
    if (m.body[n] >= 0) return;
    const V f = m.f_ext[n] - m.f_int[n];
    const V v_old = m.v[n];
    const unsigned fx = m.fixed[n], driven = driven_[n];
    V v_new;
    for (int k = 0; k < D; ++k)
      v_new[k] = (driven >> k & 1u) ? v_prescribed_[n][k]
                 : (fx >> k & 1u)   ? 0.0
                                    : (d_minus * v_old[k] + dt_avg * f[k] / m.mass[n]) / d_plus;
    m.v[n] = v_new;
    const V v_bar = 0.5 * (v_old + v_new);
    // reaction of the constrained (fixed or prescribed) dofs: what the support adds so that m dv/dt = f + R
    const unsigned constrained = fx | driven;
    V reaction = V::Zero(), damp = V::Zero();
    for (int k = 0; k < D; ++k) {
      if (constrained >> k & 1u)
        reaction[k] = m.mass[n] * (v_new[k] - v_old[k]) / dt_avg - f[k];
      else
        damp[k] = c * m.mass[n] * v_bar[k];
    }
    // dissipated by the relaxation damping force c m v_bar, booked like the external work (trapezoidal over
    // x^n - x^{n-1}), which is what the central difference's energy identity asks for
    if (damped) {
      w_damp += 0.5 * (damp_prev_[n] + damp).dot(dt_prev_ * v_old);
      damp_prev_[n] = damp;
    }
    m.reaction[n] = reaction;
    const V f_work = m.f_ext[n] + reaction;
    // external work, trapezoidal over x^n - x^{n-1} = dt^{n-1/2} v^{n-1/2}
    w_ext += 0.5 * (m.f_work_prev[n] + f_work).dot(dt_prev_ * v_old);
    m.f_work_prev[n] = f_work;
    w_if += m.f_interface[n].dot(v_bar) * dt_avg;
    acc[6] += 0.5 * m.f_int[n].dot(dt * v_new + dt_prev_ * v_old);
    ke_new += 0.5 * m.mass[n] * v_new.squaredNorm();
    // at a start the leapfrog's v^{-1/2} is v0 - a dt/2 = 2 v0 - v^{1/2} (see the baseline note below)
    ke_cross += 0.5 * m.mass[n] * v_new.dot(starting ? V(2 * v_old - v_new) : v_old);
    // drift: x^{n+1} = x^n + dt v^{n+1/2}
    m.x[n] += dt * v_new;
    if (!m.x[n].allFinite()) acc[5] += 1;
    if (m.has_rotation[n]) {
      const W mo = m.m_ext[n] - m.m_int[n];
      const W w_old = m.omega[n];
      W w_new;
      for (int k = 0; k < R; ++k)
        w_new[k] = (fx >> (D + k) & 1u) ? 0.0 : (d_minus * w_old[k] + dt_avg * mo[k] / m.rot_inertia[n]) / d_plus;
      m.omega[n] = w_new;
      acc[6] += 0.5 * m.m_int[n].dot(dt * w_new + dt_prev_ * w_old);
      const W w_bar = 0.5 * (w_old + w_new);
      W mr = W::Zero(), damp_r = W::Zero();
      for (int k = 0; k < R; ++k) {
        if (fx >> (D + k) & 1u)
          mr[k] = m.rot_inertia[n] * (w_new[k] - w_old[k]) / dt_avg - mo[k];
        else
          damp_r[k] = c * m.rot_inertia[n] * w_bar[k];
      }
      if (damped) {
        w_damp += 0.5 * (damp_rot_prev_[n] + damp_r).dot(dt_prev_ * w_old);
        damp_rot_prev_[n] = damp_r;
      }
      const W m_work = m.m_ext[n] + mr;
      w_ext += 0.5 * (m.m_work_prev[n] + m_work).dot(dt_prev_ * w_old);
      m.m_work_prev[n] = m_work;
      ke_new += 0.5 * m.rot_inertia[n] * w_new.squaredNorm();
      ke_cross += 0.5 * m.rot_inertia[n] * w_new.dot(starting ? W(2 * w_old - w_new) : w_old);
      m.rot[n] += dt * w_new;
    }
  });
  w_ext = node_sums[0];
  w_if = node_sums[1];
  w_damp = node_sums[2];
  ke_new = node_sums[3];
  ke_cross = node_sums[4];
  const bool non_finite_node = node_sums[5] > 0;
  Real w_elem = node_sums[6];
  nodal_damping_zero_ = c == 0;  // (damp_prev_ now holds the zeros of this step, or kept those of the last)

  // ---- rigid bodies ----
  for (std::size_t bi = 0; bi < m.bodies.size(); ++bi) {
    auto& b = m.bodies[bi];
    V f_ext = b.mass * m.gravity, f = f_ext;
    W tau_ext = W::Zero(), tau = W::Zero();
    for (int n : b.nodes) {
      const V r = m.x[n] - b.x_cg;
      const V fe = m.f_ext[n], fi = m.f_ext[n] - m.f_int[n];
      f_ext += fe;
      f += fi;
      tau_ext += RigidBody<D>::moment(r, fe);
      tau += RigidBody<D>::moment(r, fi);
      w_if += m.f_interface[n].dot(m.v[n]) * dt_avg;  // slaved-node velocity at n-1/2 (rigid motion)
    }
    const unsigned fx = b.fixed_always | (relaxing ? b.fixed_relaxation : 0u);
    const V v_old = b.v_cg;
    const W l_old = b.angular_momentum, w_old = b.angular_velocity();
    V v_new;
    for (int k = 0; k < D; ++k) {
      if (b.prescribed)
        v_new[k] = relaxing ? 0.0
                            : b.prescribed_velocity[k] *
                                  (b.prescribed_curve >= 0 ? m.curves[b.prescribed_curve].at(t_half) : 1.0);
      else if (fx >> k & 1u)
        v_new[k] = 0.0;
      else
        v_new[k] = (d_minus * v_old[k] + dt_avg * f[k] / b.mass) / d_plus;
    }
    b.acceleration = (v_new - v_old) / dt_avg;
    for (int n : b.nodes) w_elem += 0.5 * m.f_int[n].dot(dt * v_new + dt_prev_ * v_old);  // rotations fixed (tie)
    b.v_cg = v_new;
    const unsigned rot_bits = b.prescribed ? ((1u << R) - 1u) : (fx >> D);
    b.angular_momentum = (d_minus * l_old + dt_avg * tau) / d_plus;
    if (rot_bits) {
      W w = b.angular_velocity();
      for (int k = 0; k < R; ++k)
        if (rot_bits >> k & 1u) w[k] = 0;
      b.set_angular_velocity(w);
    }
    const W w_new = b.angular_velocity();
    const V v_bar = 0.5 * (v_old + v_new);
    const W w_bar = 0.5 * (w_old + w_new);
    V reaction = b.mass * (v_new - v_old) / dt_avg - f + c * b.mass * v_bar;
    for (int k = 0; k < D; ++k)
      if (!(b.prescribed || (fx >> k & 1u))) reaction[k] = 0;
    W torque_reaction = W::Zero();
    if (rot_bits) torque_reaction = (b.angular_momentum - l_old) / dt_avg - tau + c * 0.5 * (l_old + b.angular_momentum);
    const V f_work = f_ext + reaction;
    const W tau_work = tau_ext + torque_reaction;
    w_ext += 0.5 * (body_force_prev_[bi] + f_work).dot(dt_prev_ * v_old);
    w_ext += 0.5 * (body_torque_prev_[bi] + tau_work).dot(dt_prev_ * w_old);
    body_force_prev_[bi] = f_work;
    body_torque_prev_[bi] = tau_work;
    V damp = V::Zero();
    for (int k = 0; k < D; ++k)
      if (!(b.prescribed || (fx >> k & 1u))) damp[k] = c * b.mass * v_bar[k];
    const W damp_r = rot_bits ? W::Zero() : W(c * 0.5 * (l_old + b.angular_momentum));
    w_damp += 0.5 * (body_damp_prev_[bi] + damp).dot(dt_prev_ * v_old);
    w_damp += 0.5 * (body_damp_rot_prev_[bi] + damp_r).dot(dt_prev_ * w_old);
    body_damp_prev_[bi] = damp;
    body_damp_rot_prev_[bi] = damp_r;
    (void)w_bar;
    const Real rot_new = b.rotational_energy();
    ke_new += 0.5 * b.mass * v_new.squaredNorm() + rot_new;
    ke_cross += 0.5 * b.mass * v_new.dot(starting ? V(2 * v_old - v_new) : v_old) +
                0.5 * (starting ? W(2 * w_old - w_new) : w_old).dot(b.angular_momentum);
  }

  // ---- energies at t^n ----
  Real internal = 0, plastic = 0, damper = 0, hourglass = 0;
  for (std::size_t i = 0; i < m.trusses.size(); ++i) internal += m.trusses.strain_energy[i];
  {
    const auto sh = chunked_sum<5>(static_cast<long>(m.shells.size()), sum_scratch_,
                                   [&](long i, std::array<Real, 5>& acc) {
                                     if (m.shells.eroded[i]) {
                                       acc[3] += m.shells.strain_energy[i] + m.shells.hourglass_energy[i];
                                       acc[4] += 1;
                                       return;
                                     }
                                     acc[0] += m.shells.strain_energy[i];
                                     acc[1] += m.shells.plastic_work[i];
                                     acc[2] += m.shells.hourglass_energy[i];
                                   });
    internal += sh[0];
    plastic += sh[1];
    hourglass += sh[2];
    energies_.eroded = sh[3];
    const auto eroded_now = static_cast<std::size_t>(sh[4]);
    if (eroded_now > eroded_count_ && first_erosion_time_ < 0) first_erosion_time_ = t;
    eroded_count_ = eroded_now;
  }
  for (std::size_t i = 0; i < m.beams.size(); ++i) {
    internal += m.beams.strain_energy[i];
    plastic += m.beams.plastic_work[i];
  }
  for (const auto& s : m.springs) {
    internal += s.energy;
    damper += s.damper_work;
  }
  for (std::size_t i = 0; i < m.trusses.size(); ++i) damper += m.trusses.damper_work[i];
  internal += m.seabed.energy;
  damper += m.seabed.dissipated;
  // KE^n = 1/2 v^{n-1/2} M v^{n+1/2}: with U(x^n) this is the energy the central difference conserves
  // exactly for a linear system (the modified energy of the Stormer-Verlet scheme), so the balance measures
  // the elements' and loads' errors rather than the O(dt^2) oscillation of 1/2 M v^2.
  energies_.kinetic = ke_cross;
  // Baseline of the modified energy: at t0 it is 1/2 v^{-1/2} M v^{1/2}, not 1/2 v0 M v0; without this a load
  // applied at t0 leaves a constant offset of order (omega_max dt)^2 / 8 of the energy of the loaded nodes.
  if (starting) energies_.initial += ke_cross - ke_half_;
  energies_.internal = internal;
  energies_.plastic = plastic;
  energies_.hourglass = hourglass;
  energies_.external_work += w_ext;
  energies_.interface_work += w_if;
  energies_.element_work += w_elem;
  damping_acc_ += w_damp;
  energies_.damping_work = damping_acc_ + damper - damper_baseline_;
  ke_half_ = ke_new;

  // ---- drift ----
  // (deformable nodes moved in the pass above)
  for (auto& b : m.bodies) {
    b.x_cg += dt * b.v_cg;
    b.drift_rotation(dt);
  }
  update_slaved_nodes();
  long first_bad = n_nodes;  // the first non-finite node (a min reduction: the same node on any thread count)
  if (non_finite_node || !m.bodies.empty()) {
#pragma omp parallel for schedule(static) reduction(min : first_bad) if (n_nodes > kParallelMin)
    for (long n = 0; n < n_nodes; ++n)
      if (!m.x[n].allFinite()) first_bad = std::min(first_bad, n);
  }
  if (first_bad < n_nodes) {
    const long n = first_bad;
    int elem = -1;
    if (m.adjacency_start[n + 1] > m.adjacency_start[n]) elem = m.adjacency[m.adjacency_start[n]] >> 4;
    throw SolverFailure("node", static_cast<long long>(n), t,
                        "non-finite position (first attached element " + std::to_string(elem) + ")");
  }
  for (std::size_t bi = 0; bi < m.bodies.size(); ++bi)
    if (!m.bodies[bi].x_cg.allFinite() || !m.bodies[bi].angular_momentum.allFinite())
      throw SolverFailure("body", static_cast<long long>(bi), t, "non-finite rigid-body state");

  ticks_ += dt_ticks;
  ++steps_;
  element_steps_ += static_cast<std::int64_t>(m.elements());
  dt_prev_ = dt;
  update_stable_step();
  if (!(dt_stable_ > 0) || !std::isfinite(dt_stable_) || dt_stable_ > 1e6)
    throw SolverFailure(dt_kind_, dt_element_, time(),
                        "the stable step is not a positive number below 1e6 s (a degenerate, inverted or exploded element)");
  if (dt_stable_ < spec_.min_step_ratio * dt_initial_)
    throw SolverFailure(dt_kind_, dt_element_, time(),
                        "the stable step collapsed to " + std::to_string(dt_stable_) + " s (initial " +
                            std::to_string(dt_initial_) + " s)");
}

template <int D>
void Solver<D>::positions(std::vector<Real>& out) const {
  out.resize(model_.interface_nodes.size() * D);
  for (std::size_t i = 0; i < model_.interface_nodes.size(); ++i)
    for (int k = 0; k < D; ++k) out[i * D + k] = model_.x[model_.interface_nodes[i]][k];
}

template <int D>
void Solver<D>::velocities(std::vector<Real>& out) const {
  out.resize(model_.interface_nodes.size() * D);
  for (std::size_t i = 0; i < model_.interface_nodes.size(); ++i)
    for (int k = 0; k < D; ++k) out[i * D + k] = model_.v[model_.interface_nodes[i]][k];
}

template <int D>
void Solver<D>::set_interface_forces(const std::vector<Real>& forces) {
  const auto& ids = model_.interface_nodes;
  if (forces.size() != ids.size() * D)
    throw std::invalid_argument("set_interface_forces: expected " + std::to_string(ids.size() * D) +
                                " values (D per interface node), got " + std::to_string(forces.size()));
  for (std::size_t i = 0; i < ids.size(); ++i)
    for (int k = 0; k < D; ++k) model_.f_interface[ids[i]][k] = forces[i * D + k];
}

template <int D>
void Solver<D>::advance(Real dt_sub, std::int64_t n_sub) {
  const std::int64_t ticks = SimClock::to_ticks_floor(dt_sub);
  if (ticks <= 0 || n_sub < 0) throw std::invalid_argument("advance: dt_sub must be >= 1e-12 s and n_sub >= 0");
  for (std::int64_t i = 0; i < n_sub; ++i) {
    // the caller's sub-step must not exceed the critical step (stable step without the safety factor)
    if (SimClock::seconds(ticks) > dt_stable_ / spec_.safety_factor * (1 + 1e-12))
      throw SolverFailure("step", dt_element_, time(),
                          "sub-step " + std::to_string(dt_sub) + " s exceeds the critical step " +
                              std::to_string(dt_stable_ / spec_.safety_factor) + " s");
    step_ticks(ticks);
  }
}

template <int D>
void Solver<D>::set_phase(Phase phase, Real damping) {
  phase_ = phase;
  damping_ = phase == Phase::relaxation ? damping : 0.0;
}

template <int D>
void Solver<D>::apply_initial_velocities() {
  for (std::size_t n = 0; n < model_.nodes(); ++n)
    if (model_.body[n] < 0) model_.v[n] = model_.v_initial[n];
  for (std::size_t bi = 0; bi < model_.bodies.size(); ++bi) {
    const auto& p = *std::find_if(spec_.parts.begin(), spec_.parts.end(),
                                  [&](const PartSpec& s) { return s.name == model_.bodies[bi].name; });
    auto& b = model_.bodies[bi];
    for (int k = 0; k < D; ++k) b.v_cg[k] = p.velocity[k];
    typename Model_::W w;
    if constexpr (D == 2)
      w[0] = p.angular_velocity[2];
    else
      w = Eigen::Vector3d(p.angular_velocity[0], p.angular_velocity[1], p.angular_velocity[2]);
    b.set_angular_velocity(w);
  }
}

template <int D>
void Solver<D>::end_relaxation() {
  auto& m = model_;
  for (std::size_t n = 0; n < m.nodes(); ++n) {
    m.v[n].setZero();
    m.omega[n].setZero();
    m.f_work_prev[n].setZero();
    m.m_work_prev[n].setZero();
  }
  for (auto& b : m.bodies) {
    b.v_cg.setZero();
    b.angular_momentum.setZero();
  }
  for (std::size_t bi = 0; bi < m.bodies.size(); ++bi) {
    body_force_prev_[bi].setZero();
    body_torque_prev_[bi].setZero();
    body_damp_prev_[bi].setZero();
    body_damp_rot_prev_[bi].setZero();
  }
  for (std::size_t n = 0; n < m.nodes(); ++n) {
    damp_prev_[n].setZero();
    damp_rot_prev_[n].setZero();
  }
  apply_initial_velocities();
  update_slaved_nodes();
  set_phase(Phase::transient);
  ticks_ = 0;
  dt_prev_ = 0;
  ke_half_ = kinetic_energy_half();
  reset_energy_baseline();
}

template <int D>
RelaxationResult Solver<D>::relax(const RelaxationSpec& spec,
                                  const std::function<void(double, std::int64_t, Real)>& on_step) {
  RelaxationResult r;
  set_phase(Phase::relaxation, spec.damping);
  ticks_ = 0;
  int below = 0;
  const std::int64_t max_ticks = SimClock::to_ticks_floor(spec.max_time);
  while (ticks_ < max_ticks) {
    step_ticks(std::min(stable_step_ticks(), max_ticks - ticks_));
    ++r.steps;
    const Real ke = energies_.kinetic;
    r.peak_kinetic = std::max(r.peak_kinetic, ke);
    below = (ke <= spec.tolerance * r.peak_kinetic) ? below + 1 : 0;
    if (on_step) on_step(time(), r.steps, ke);
    if (below >= spec.hold_steps && time() >= spec.min_time) {
      r.converged = true;
      break;
    }
  }
  r.pseudo_time = time();
  r.final_kinetic = energies_.kinetic;
  end_relaxation();
  return r;
}

template <int D>
void Solver<D>::write_restart(const std::string& path) const {
  const auto& m = model_;
  common::RestartData d;
  auto flat = [](const auto& vecs) {
    std::vector<double> out;
    for (const auto& v : vecs)
      for (int k = 0; k < v.size(); ++k) out.push_back(v[k]);
    return out;
  };
  d.texts["case"] = spec_.name;
  d.texts["program"] = "wavestrike-fe";
  d.integers["dimension"] = {D};
  d.integers["counts"] = {static_cast<std::int64_t>(m.nodes()), static_cast<std::int64_t>(m.trusses.size()),
                          static_cast<std::int64_t>(m.beams.size()), static_cast<std::int64_t>(m.bodies.size()),
                          static_cast<std::int64_t>(m.springs.size()), static_cast<std::int64_t>(m.shells.size())};
  d.integers["clock"] = {ticks_, steps_, element_steps_, phase_ == Phase::relaxation ? 1 : 0};
  d.reals["scalars"] = {dt_prev_, ke_half_, damping_, energies_.kinetic, energies_.internal, energies_.plastic,
                        energies_.hourglass, energies_.external_work, energies_.interface_work,
                        energies_.damping_work, energies_.initial, dt_initial_, damping_acc_, damper_baseline_,
                        energies_.element_work};
  d.reals["x"] = flat(m.x);
  d.reals["v"] = flat(m.v);
  d.reals["rot"] = flat(m.rot);
  d.reals["omega"] = flat(m.omega);
  d.reals["f_work_prev"] = flat(m.f_work_prev);
  d.reals["m_work_prev"] = flat(m.m_work_prev);
  d.reals["f_interface"] = flat(m.f_interface);
  d.reals["truss"] = {};
  for (std::size_t e = 0; e < m.trusses.size(); ++e)
    for (double v : {m.trusses.length[e], m.trusses.axial_force[e], m.trusses.strain_energy[e],
                     m.trusses.damper_force[e], m.trusses.damper_work[e]})
      d.reals["truss"].push_back(v);
  d.reals["beam"] = {};
  for (std::size_t e = 0; e < m.beams.size(); ++e)
    for (double v : {m.beams.chord_rotation[e], m.beams.strain_energy[e], m.beams.plastic_work[e]})
      d.reals["beam"].push_back(v);
  d.reals["beam_fibre"] = {};
  for (const auto* a : {&m.beams.fibre_stress, &m.beams.fibre_strain, &m.beams.fibre_plastic, &m.beams.fibre_eps_bar})
    d.reals["beam_fibre"].insert(d.reals["beam_fibre"].end(), a->begin(), a->end());
  d.reals["shell"] = {};
  for (std::size_t e = 0; e < m.shells.size(); ++e) {
    auto& o = d.reals["shell"];
    o.push_back(m.shells.strain_energy[e]);
    o.push_back(m.shells.plastic_work[e]);
    o.push_back(m.shells.hourglass_energy[e]);
    for (double q : m.shells.hourglass_force[e]) o.push_back(q);
  }
  m.shells.padded_state(d.reals["shell_stress"], d.reals["shell_eps_bar"]);
  d.integers["shell_eroded"] = std::vector<std::int64_t>(m.shells.eroded.begin(), m.shells.eroded.end());
  d.reals["erosion"] = {energies_.eroded, first_erosion_time_};
  d.reals["body"] = {};
  for (std::size_t bi = 0; bi < m.bodies.size(); ++bi) {
    const auto& b = m.bodies[bi];
    auto& o = d.reals["body"];
    for (int k = 0; k < D; ++k) o.push_back(b.x_cg[k]);
    for (int k = 0; k < D; ++k) o.push_back(b.v_cg[k]);
    o.push_back(b.angle);
    for (double q : {b.orientation.w(), b.orientation.x(), b.orientation.y(), b.orientation.z()}) o.push_back(q);
    for (int k = 0; k < Model_::R; ++k) o.push_back(b.angular_momentum[k]);
    for (int k = 0; k < D; ++k) o.push_back(body_force_prev_[bi][k]);
    for (int k = 0; k < Model_::R; ++k) o.push_back(body_torque_prev_[bi][k]);
  }
  d.reals["spring"] = {};
  for (const auto& s : m.springs) {
    auto& o = d.reals["spring"];
    for (double v : {s.length, s.elastic_force, s.damper_force, s.energy, s.damper_work, s.started ? 1.0 : 0.0})
      o.push_back(v);
    for (int k = 0; k < D; ++k) o.push_back(s.elastic_vec[k]);
    for (int k = 0; k < D; ++k) o.push_back(s.damper_vec[k]);
    for (int k = 0; k < D; ++k) o.push_back(s.delta[k]);
  }
  if (m.seabed.enabled) {
    auto& o = d.reals["seabed"];
    o = {m.seabed.energy, m.seabed.dissipated};
    for (std::size_t i = 0; i < m.seabed.nodes.size(); ++i) {
      o.push_back(m.seabed.normal_force[i]);
      o.push_back(m.seabed.started[i]);
      for (int k = 0; k < D; ++k) o.push_back(m.seabed.dissipative[i][k]);
      for (int k = 0; k < D; ++k) o.push_back(m.seabed.x_last[i][k]);
    }
  }
  d.write(path);
}

template <int D>
void Solver<D>::read_restart(const std::string& path) {
  auto& m = model_;
  const auto d = common::RestartData::read(path);
  auto fail = [&](const std::string& why) { throw std::runtime_error(path + ": " + why); };
  if (d.text("program") != "wavestrike-fe") fail("not a wavestrike-fe restart file");
  if (d.integer_array("dimension").at(0) != D) fail("written by a " + std::to_string(d.integer_array("dimension")[0]) + "D case");
  const std::vector<std::int64_t> counts{static_cast<std::int64_t>(m.nodes()), static_cast<std::int64_t>(m.trusses.size()),
                                         static_cast<std::int64_t>(m.beams.size()), static_cast<std::int64_t>(m.bodies.size()),
                                         static_cast<std::int64_t>(m.springs.size()), static_cast<std::int64_t>(m.shells.size())};
  if (d.integer_array("counts") != counts)
    fail("its mesh (nodes, trusses, beams, bodies, springs) does not match this case '" + spec_.name +
         "' (restart written for case '" + d.text("case") + "')");
  const auto& clock = d.integer_array("clock");
  ticks_ = clock.at(0);
  steps_ = clock.at(1);
  element_steps_ = clock.at(2);
  const auto& sc = d.real_array("scalars");
  dt_prev_ = sc.at(0);
  ke_half_ = sc.at(1);
  set_phase(clock.at(3) ? Phase::relaxation : Phase::transient, sc.at(2));
  energies_.kinetic = sc.at(3);
  energies_.internal = sc.at(4);
  energies_.plastic = sc.at(5);
  energies_.hourglass = sc.at(6);
  energies_.external_work = sc.at(7);
  energies_.interface_work = sc.at(8);
  energies_.damping_work = sc.at(9);
  energies_.initial = sc.at(10);
  dt_initial_ = sc.at(11);
  damping_acc_ = sc.at(12);
  damper_baseline_ = sc.at(13);
  energies_.element_work = sc.size() > 14 ? sc[14] : 0.0;
  auto unflat = [&](const std::string& name, auto& vecs) {
    const auto& a = d.real_array(name);
    std::size_t i = 0;
    for (auto& v : vecs)
      for (int k = 0; k < v.size(); ++k) v[k] = a.at(i++);
    if (i != a.size()) fail("array '" + name + "' has the wrong size");
  };
  unflat("x", m.x);
  unflat("v", m.v);
  unflat("rot", m.rot);
  unflat("omega", m.omega);
  unflat("f_work_prev", m.f_work_prev);
  unflat("m_work_prev", m.m_work_prev);
  unflat("f_interface", m.f_interface);
  const auto& tr = d.real_array("truss");
  for (std::size_t e = 0; e < m.trusses.size(); ++e) {
    m.trusses.length[e] = tr.at(5 * e);
    m.trusses.axial_force[e] = tr.at(5 * e + 1);
    m.trusses.strain_energy[e] = tr.at(5 * e + 2);
    m.trusses.damper_force[e] = tr.at(5 * e + 3);
    m.trusses.damper_work[e] = tr.at(5 * e + 4);
  }
  const auto& be = d.real_array("beam");
  for (std::size_t e = 0; e < m.beams.size(); ++e) {
    m.beams.chord_rotation[e] = be.at(3 * e);
    m.beams.strain_energy[e] = be.at(3 * e + 1);
    m.beams.plastic_work[e] = be.at(3 * e + 2);
  }
  const auto& bf = d.real_array("beam_fibre");
  std::size_t i = 0;
  for (auto* a : {&m.beams.fibre_stress, &m.beams.fibre_strain, &m.beams.fibre_plastic, &m.beams.fibre_eps_bar})
    for (auto& v : *a) v = bf.at(i++);
  const auto& sh = d.real_array("shell");
  if (sh.size() != 8 * m.shells.size()) fail("shell state has the wrong size");
  for (std::size_t e = 0; e < m.shells.size(); ++e) {
    m.shells.strain_energy[e] = sh[8 * e];
    m.shells.plastic_work[e] = sh[8 * e + 1];
    m.shells.hourglass_energy[e] = sh[8 * e + 2];
    for (int j = 0; j < 5; ++j) m.shells.hourglass_force[e][j] = sh[8 * e + 3 + j];
  }
  try {
    m.shells.set_padded_state(d.real_array("shell_stress"), d.real_array("shell_eps_bar"));
  } catch (const std::runtime_error& e) {
    fail(e.what());
  }
  {
    const auto& er = d.integer_array("shell_eroded");
    if (er.size() != m.shells.size()) fail("shell erosion state has the wrong size");
    eroded_count_ = 0;
    for (std::size_t e = 0; e < m.shells.size(); ++e) {
      m.shells.eroded[e] = er[e] ? 1 : 0;
      eroded_count_ += m.shells.eroded[e];
      if (er[e]) m.shells.force[e].fill(0.0);
    }
    const auto& es = d.real_array("erosion");
    energies_.eroded = es.at(0);
    first_erosion_time_ = es.at(1);
  }
  const auto& bo = d.real_array("body");
  i = 0;
  for (std::size_t bi = 0; bi < m.bodies.size(); ++bi) {
    auto& b = m.bodies[bi];
    for (int k = 0; k < D; ++k) b.x_cg[k] = bo.at(i++);
    for (int k = 0; k < D; ++k) b.v_cg[k] = bo.at(i++);
    b.angle = bo.at(i++);
    const double qw = bo.at(i), qx = bo.at(i + 1), qy = bo.at(i + 2), qz = bo.at(i + 3);
    i += 4;
    b.orientation = Eigen::Quaterniond(qw, qx, qy, qz);
    for (int k = 0; k < Model_::R; ++k) b.angular_momentum[k] = bo.at(i++);
    for (int k = 0; k < D; ++k) body_force_prev_[bi][k] = bo.at(i++);
    for (int k = 0; k < Model_::R; ++k) body_torque_prev_[bi][k] = bo.at(i++);
  }
  const auto& sp = d.real_array("spring");
  i = 0;
  for (auto& s : m.springs) {
    s.length = sp.at(i++);
    s.elastic_force = sp.at(i++);
    s.damper_force = sp.at(i++);
    s.energy = sp.at(i++);
    s.damper_work = sp.at(i++);
    s.started = sp.at(i++) != 0;
    for (int k = 0; k < D; ++k) s.elastic_vec[k] = sp.at(i++);
    for (int k = 0; k < D; ++k) s.damper_vec[k] = sp.at(i++);
    for (int k = 0; k < D; ++k) s.delta[k] = sp.at(i++);
  }
  if (m.seabed.enabled) {
    const auto& o = d.real_array("seabed");
    if (o.size() != 2 + m.seabed.nodes.size() * (2 + 2 * D)) fail("seabed state has the wrong size");
    m.seabed.energy = o[0];
    m.seabed.dissipated = o[1];
    i = 2;
    for (std::size_t j = 0; j < m.seabed.nodes.size(); ++j) {
      m.seabed.normal_force[j] = o[i++];
      m.seabed.started[j] = o[i++] != 0;
      for (int k = 0; k < D; ++k) m.seabed.dissipative[j][k] = o[i++];
      for (int k = 0; k < D; ++k) m.seabed.x_last[j][k] = o[i++];
    }
  }
  update_slaved_nodes();
  update_stable_step();
}

template class Solver<2>;
template class Solver<3>;

}  // namespace wavestrike::fe
