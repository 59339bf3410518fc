#include "wavestrike/coupling/participant.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <set>

#include "wavestrike/common/case_file.hpp"
#include "wavestrike/common/sim_clock.hpp"
#include "wavestrike/coupling/mpi/access.hpp"
#include "wavestrike/coupling/mpi/job.hpp"
#include "wavestrike/coupling/mpi/link.hpp"
#include "wavestrike/coupling/protocol.hpp"

namespace wavestrike::coupling {

namespace {
// The handshake waits for the slowest program's set-up (mesh, particles) before the coupler can send
// its Welcome, and the case's window_timeout_s is not known yet: a generous fixed deadline.
constexpr double kHandshakeTimeout_s = 600.0;

// The job this process belongs to, for the terminate handler (an exception escaping main must not
// leave the other programs waiting).
const mpi::JobComms* g_job = nullptr;
std::int64_t g_window = -1;

[[noreturn]] void on_terminate() {
  std::string reason = "terminated";
  if (auto e = std::current_exception()) {
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& ex) {
      reason = std::string("uncaught exception: ") + ex.what();
    } catch (...) {
      reason = "uncaught exception of unknown type";
    }
  }
  if (g_job) mpi::abort_job(*g_job, g_window, reason);
  std::fprintf(stderr, "wavestrike-coupling: %s\n", reason.c_str());
  std::abort();
}
}  // namespace

class Participant::Impl {
 public:
  Impl(Role role, const std::string& case_file, int& argc, char**& argv) : case_file_(case_file) {
    if (role == Role::coupler) throw std::invalid_argument("Participant: the coupler is not a participant");
    comms_ = mpi::connect(role, &argc, &argv);
    link_ = mpi::Link(comms_.to_coupler, "the coupler");
    g_job = &comms_;
    std::set_terminate(on_terminate);
    case_hash_ = common::hash_file(case_file);
    if (!std::filesystem::exists(case_file)) fail(fmt::format("case file '{}' not found", case_file));
  }

  ~Impl() {
    if (g_job == &comms_) g_job = nullptr;
  }

  [[noreturn]] void fail(const std::string& reason) { mpi::abort_job(comms_, window_, reason); }
  [[noreturn]] void fail_from_coupler(const std::string& reason) {
    mpi::abort_silently(comms_, window_, reason);
  }

  bool is_leader() const { return comms_.app_rank == 0; }

  // ---- timing: compute = between calls, wait = inside calls ----------------------------------
  void enter() {
    const double now = MPI_Wtime();
    if (initialized_) compute_s_ += now - last_return_;
    entered_ = now;
  }
  void leave() {
    const double now = MPI_Wtime();
    if (initialized_) wait_s_ += now - entered_;
    last_return_ = now;
  }

  // ---- group operations with a deadline --------------------------------------------------------
  void wait_request(MPI_Request& r, const char* what) {
    const double deadline = MPI_Wtime() + timeout_s();
    mpi::Backoff backoff;
    int done = 0;
    for (;;) {
      MPI_Test(&r, &done, MPI_STATUS_IGNORE);
      if (done) return;
      if (is_leader()) link_.progress_sends();
      if (MPI_Wtime() > deadline)
        fail(fmt::format("{} inside the {} group did not complete within {:g} s", what, role_name(comms_.role),
                         timeout_s()));
      backoff.sleep();
    }
  }

  /// Rank 0's buffer to every rank of the group.
  void broadcast(Bytes& bytes) {
    if (comms_.app_size == 1) return;
    std::uint64_t n = bytes.size();
    MPI_Request r;
    MPI_Ibcast(&n, 1, MPI_UINT64_T, 0, comms_.app, &r);
    wait_request(r, "broadcast of a message size");
    bytes.resize(n);
    MPI_Ibcast(bytes.data(), static_cast<int>(n), MPI_BYTE, 0, comms_.app, &r);
    wait_request(r, "broadcast of a coupling message");
  }

  void reduce(std::span<const double> in, std::vector<double>& out, MPI_Op op) {
    out.assign(in.begin(), in.end());
    if (comms_.app_size == 1) return;
    MPI_Request r;
    MPI_Ireduce(in.data(), is_leader() ? out.data() : nullptr, static_cast<int>(in.size()), MPI_DOUBLE, op, 0,
                comms_.app, &r);
    wait_request(r, "reduction of the contact forces");
  }

  // Longer than the coupler's deadline, so that when a program hangs the coupler, which knows who is
  // late, reports it first; a participant's own timeout then only fires when the coupler is gone.
  double timeout_s() const {
    return initialized_ ? 1.5 * setup_.window_timeout_s + 2.0 : kHandshakeTimeout_s + 30.0;
  }

  /// Leader: the next message from the coupler; every rank: the same bytes.
  Bytes next_from_coupler(const std::string& waiting_for) {
    Bytes bytes;
    if (is_leader()) {
      try {
        bytes = link_.receive(timeout_s(), waiting_for);
      } catch (const mpi::RemoteAbort& e) {
        fail_from_coupler(e.what());
      } catch (const mpi::WaitTimeout& e) {
        fail(e.what());
      }
    }
    broadcast(bytes);
    return bytes;
  }

  Header header_of(const Bytes& bytes) {
    try {
      return decode_header(bytes);
    } catch (const ProtocolError& e) {
      fail(fmt::format("bad message from the coupler: {}", e.what()));
    }
  }

  void check_from_coupler(const Header& h) {
    try {
      check_window(h, window_, "the coupler");
    } catch (const ProtocolError& e) {
      fail(e.what());
    }
  }

  std::int64_t outgoing_window() {
    const std::int64_t w = window_ + skew_;
    skew_ = 0;
    return w;
  }

  void check_finite(std::span<const double> values, const char* what) {
    const int d = setup_.dim;
    for (std::size_t i = 0; i < values.size(); ++i)
      if (!std::isfinite(values[i])) {
        const std::size_t node = i / static_cast<std::size_t>(d);
        fail(fmt::format("{} of interface node {} (index {}, component {}) is {}; the {} state is unstable "
                         "(time step, material or contact parameters)",
                         what, node < setup_.node_ids.size() ? setup_.node_ids[node] : -1, node, i % d, values[i],
                         role_name(comms_.role)));
      }
  }

  void check_size(std::span<const double> values, const char* what) {
    const std::size_t want = setup_.node_ids.size() * static_cast<std::size_t>(setup_.dim);
    if (values.size() != want)
      fail(fmt::format("{} has {} values; expected node_count * dim = {} * {} = {}", what, values.size(),
                       setup_.node_ids.size(), setup_.dim, want));
  }

  void check_dt(double dt, const char* name) {
    if (!(std::isfinite(dt) && dt > 0.0))
      fail(fmt::format("{} = {} is not a positive finite time step; the {} solution is unstable or the step "
                       "criterion failed",
                       name, dt, role_name(comms_.role)));
    if (dt < common::SimClock::kTick)
      fail(fmt::format("{} = {:g} s is below the clock resolution of {:g} s; the {} solution is collapsing",
                       name, dt, common::SimClock::kTick, role_name(comms_.role)));
  }

  /// After a window: where the next window starts (phase clock restarts at 0 after a phase ends).
  void advance_past(const Window& w) {
    window_ = w.index + 1;
    g_window = window_;
    if (w.ends_phase && !w.ends_run) {
      phase_ = Phase::transient;
      t_ticks_ = 0;
    } else {
      t_ticks_ = w.t_ticks + w.dt_ticks;
    }
  }

  Window decode_command(const Bytes& bytes, std::vector<double>* forces) {
    const Header h = header_of(bytes);
    if (h.kind != MessageKind::window_command)
      fail(fmt::format("expected a WindowCommand from the coupler, got a {}", kind_name(h.kind)));
    check_from_coupler(h);
    WindowCommand m;
    try {
      m = decode_window_command(bytes);
    } catch (const ProtocolError& e) {
      fail(e.what());
    }
    const Window& w = m.window;
    if (w.phase != phase_ || w.t_ticks != t_ticks_)
      fail(fmt::format("the coupler's window starts at {} t = {} ticks; this participant is at {} t = {} ticks",
                       phase_name(w.phase), w.t_ticks, phase_name(phase_), t_ticks_));
    if (forces) {
      check_size(m.forces, "the contact forces from the coupler");
      *forces = std::move(m.forces);
    } else if (!m.forces.empty()) {
      fail("the coupler sent forces in the SPH window command");
    }
    return w;
  }

  bool is_end(const Bytes& bytes) {
    const Header h = header_of(bytes);
    if (h.kind != MessageKind::end_run) return false;
    check_from_coupler(h);
    ended_ = true;
    return true;
  }

  std::string case_file_;
  std::uint64_t case_hash_ = 0;
  mpi::JobComms comms_;
  mpi::Link link_;
  CouplingSetup setup_;
  bool have_nodes_ = false;
  Hello hello_;
  bool initialized_ = false, finalized_ = false, ended_ = false;
  std::int64_t window_ = -1;  // -1 until the handshake is done
  int skew_ = 0;
  Phase phase_ = Phase::transient;
  std::int64_t t_ticks_ = 0;
  std::vector<double> forces_;
  bool awaiting_forces_ = false;  // SPH: receive_interface() done, send_forces() due
  double compute_s_ = 0.0, wait_s_ = 0.0, entered_ = 0.0, last_return_ = 0.0;
};

MPI_Comm detail::Access::application_comm(const Participant& p) { return p.impl_->comms_.app; }
void detail::Access::skew_next_window_index(Participant& p, int offset) { p.impl_->skew_ = offset; }

Participant::Participant(Role role, const std::string& case_file, int& argc, char**& argv)
    : impl_(std::make_unique<Impl>(role, case_file, argc, argv)) {}

Participant::~Participant() {
  if (impl_ && !impl_->finalized_) {
    impl_->fail(std::uncaught_exceptions() > 0
                    ? "the coupling Participant was destroyed by an exception before finalize()"
                    : "the coupling Participant was destroyed before finalize(); call finalize() when the run "
                      "ends, or abort(reason)");
  }
}

Role Participant::role() const { return impl_->comms_.role; }
int Participant::rank() const { return impl_->comms_.app_rank; }
int Participant::size() const { return impl_->comms_.app_size; }
const CouplingSetup& Participant::setup() const { return impl_->setup_; }
std::size_t Participant::node_count() const { return impl_->setup_.node_ids.size(); }
const std::vector<double>& Participant::forces() const { return impl_->forces_; }
std::int64_t Participant::window_index() const { return impl_->window_; }
double Participant::wait_seconds() const { return impl_->wait_s_; }
double Participant::compute_seconds() const { return impl_->compute_s_; }

void Participant::set_interface_nodes(std::vector<std::int64_t> ids, std::vector<double> positions,
                                      std::vector<double> areas, int dim) {
  Impl& m = *impl_;
  if (m.comms_.role != Role::fe) m.fail("set_interface_nodes() is for the FE side (SPH receives the nodes)");
  if (m.initialized_) m.fail("set_interface_nodes() after initialize()");
  if (!m.is_leader()) return;
  if (dim != 2 && dim != 3) m.fail(fmt::format("interface dimension {} (expected 2 or 3)", dim));
  if (ids.empty()) m.fail("no interface nodes: a coupled case needs at least one node in contact with the fluid");
  if (positions.size() != ids.size() * static_cast<std::size_t>(dim) || areas.size() != ids.size())
    m.fail(fmt::format("interface nodes: {} ids, {} position values, {} areas (expected {} and {})", ids.size(),
                       positions.size(), areas.size(), ids.size() * static_cast<std::size_t>(dim), ids.size()));
  std::set<std::int64_t> seen;
  for (std::int64_t id : ids)
    if (!seen.insert(id).second) m.fail(fmt::format("interface node id {} appears twice", id));
  for (std::size_t i = 0; i < areas.size(); ++i)
    if (!(std::isfinite(areas[i]) && areas[i] > 0.0))
      m.fail(fmt::format("interface node {} has tributary area {} (must be > 0)", ids[i], areas[i]));
  m.setup_.dim = dim;
  m.setup_.node_ids = ids;
  m.check_finite(positions, "the initial position");
  m.hello_.dim = dim;
  m.hello_.node_ids = std::move(ids);
  m.hello_.positions = std::move(positions);
  m.hello_.areas = std::move(areas);
  m.have_nodes_ = true;
}

void Participant::set_interface_facets(std::vector<std::int32_t> facets) {
  Impl& m = *impl_;
  if (m.comms_.role != Role::fe) m.fail("set_interface_facets() is for the FE side (SPH receives the facets)");
  if (m.initialized_) m.fail("set_interface_facets() after initialize()");
  if (!m.is_leader()) return;
  if (!m.have_nodes_) m.fail("set_interface_facets() before set_interface_nodes()");
  const std::size_t per = m.hello_.dim == 2 ? 2 : 4;
  if (facets.size() % per != 0)
    m.fail(fmt::format("interface facets: {} indices, not a multiple of {} ({}D)", facets.size(), per, m.hello_.dim));
  for (std::size_t k = 0; k < facets.size(); ++k)
    if (facets[k] < 0 || static_cast<std::size_t>(facets[k]) >= m.hello_.node_ids.size())
      m.fail(fmt::format("interface facet {} names node index {} (there are {} interface nodes)", k / per, facets[k],
                         m.hello_.node_ids.size()));
  m.hello_.facets = std::move(facets);
}

void Participant::initialize() {
  Impl& m = *impl_;
  if (m.initialized_) m.fail("initialize() called twice");
  if (m.comms_.role == Role::fe && m.is_leader() && !m.have_nodes_)
    m.fail("the FE side must call set_interface_nodes() before initialize()");
  if (m.is_leader()) {
    m.hello_.role = m.comms_.role;
    m.hello_.case_hash = m.case_hash_;
    m.hello_.case_path = std::filesystem::absolute(m.case_file_).lexically_normal().string();
    m.hello_.group_size = m.comms_.app_size;
    m.link_.send(MessageKind::hello, encode(m.hello_));
  }
  Bytes bytes = m.next_from_coupler("Welcome (the handshake)");
  const Header h = m.header_of(bytes);
  if (h.kind != MessageKind::welcome) m.fail(fmt::format("expected a Welcome, got a {}", kind_name(h.kind)));
  Welcome w;
  try {
    w = decode_welcome(bytes);
  } catch (const ProtocolError& e) {
    m.fail(e.what());
  }
  // A rejection is bad input (wrong case file, wrong programs): exit code 2 like the coupler's, and
  // one message per program, not one per rank.
  if (!w.accepted)
    mpi::abort_silently(m.comms_, -1, "the coupler rejected this job: " + w.error, common::kExitBadInput,
                        m.is_leader());
  m.setup_ = std::move(w.setup);
  m.phase_ = m.setup_.relaxation_ticks > 0 ? Phase::relaxation : Phase::transient;
  m.t_ticks_ = m.phase_ == Phase::transient ? m.setup_.start_ticks : 0;  // a resumed transient goes on
  m.window_ = 0;
  g_window = 0;
  m.initialized_ = true;
  m.last_return_ = MPI_Wtime();
}

std::optional<InterfaceState> Participant::receive_interface() {
  Impl& m = *impl_;
  if (m.comms_.role != Role::sph) m.fail("receive_interface() is for the SPH side");
  if (!m.initialized_ || m.ended_) m.fail("receive_interface() before initialize() or after the run ended");
  if (m.awaiting_forces_) m.fail("receive_interface() twice without send_forces() in between");
  m.enter();
  Bytes bytes = m.next_from_coupler(fmt::format("InterfaceState for window {}", m.window_));
  if (m.is_end(bytes)) {
    m.leave();
    return std::nullopt;
  }
  const Header h = m.header_of(bytes);
  if (h.kind != MessageKind::interface_state)
    m.fail(fmt::format("expected an InterfaceState or EndRun from the coupler, got a {}", kind_name(h.kind)));
  m.check_from_coupler(h);
  InterfaceState s;
  try {
    s = decode_interface_state(bytes);
  } catch (const ProtocolError& e) {
    m.fail(e.what());
  }
  m.check_size(s.positions, "interface positions from the coupler");
  m.check_size(s.velocities, "interface velocities from the coupler");
  if (s.phase != m.phase_ || s.t_ticks != m.t_ticks_)
    m.fail(fmt::format("the coupler's interface state is at {} t = {} ticks; SPH is at {} t = {} ticks",
                       phase_name(s.phase), s.t_ticks, phase_name(m.phase_), m.t_ticks_));
  m.awaiting_forces_ = true;
  m.leave();
  return s;
}

Window Participant::send_forces(std::span<const double> forces, double dt_sph, double work_previous) {
  Impl& m = *impl_;
  if (m.comms_.role != Role::sph) m.fail("send_forces() is for the SPH side");
  if (!m.awaiting_forces_) m.fail("send_forces() without receive_interface() first");
  m.enter();
  m.check_size(forces, "the contact forces");
  m.check_finite(forces, "the contact force");
  m.check_dt(dt_sph, "dt_sph");
  std::vector<double> sum, dt_min, work;
  m.reduce(forces, sum, MPI_SUM);
  const double dt_in[1] = {dt_sph};
  m.reduce(dt_in, dt_min, MPI_MIN);
  const double work_in[1] = {work_previous};
  m.reduce(work_in, work, MPI_SUM);
  if (m.is_leader()) {
    FluidForces f;
    f.window = m.outgoing_window();
    f.forces = std::move(sum);
    f.dt_sph = dt_min[0];
    f.work_previous = work[0];
    f.compute_s = m.compute_s_;
    f.wait_s = m.wait_s_;
    m.link_.send(MessageKind::fluid_forces, encode(f));
  }
  Bytes bytes = m.next_from_coupler(fmt::format("WindowCommand for window {}", m.window_));
  const Window w = m.decode_command(bytes, nullptr);
  m.advance_past(w);
  m.awaiting_forces_ = false;
  m.leave();
  return w;
}

std::optional<Window> Participant::exchange_structure(std::span<const double> positions,
                                                      std::span<const double> velocities, double dt_fe,
                                                      std::span<const std::uint8_t> facet_active) {
  Impl& m = *impl_;
  if (m.comms_.role != Role::fe) m.fail("exchange_structure() is for the FE side");
  if (!m.initialized_ || m.ended_) m.fail("exchange_structure() before initialize() or after the run ended");
  m.enter();
  if (m.is_leader()) {
    m.check_size(positions, "the interface positions");
    m.check_size(velocities, "the interface velocities");
    m.check_finite(positions, "the position");
    m.check_finite(velocities, "the velocity");
    m.check_dt(dt_fe, "dt_fe");
    const std::size_t per = m.hello_.dim == 2 ? 2 : 4;
    if (!facet_active.empty() && facet_active.size() * per != m.hello_.facets.size())
      m.fail(fmt::format("the facet mask has {} entries; the interface has {} facets", facet_active.size(),
                         m.hello_.facets.size() / per));
    StructureState s;
    s.window = m.outgoing_window();
    s.phase = m.phase_;
    s.t_ticks = m.t_ticks_;
    s.positions.assign(positions.begin(), positions.end());
    s.velocities.assign(velocities.begin(), velocities.end());
    s.dt_fe = dt_fe;
    s.facet_active.assign(facet_active.begin(), facet_active.end());
    s.compute_s = m.compute_s_;
    s.wait_s = m.wait_s_;
    m.link_.send(MessageKind::structure_state, encode(s));
  }
  Bytes bytes = m.next_from_coupler(fmt::format("WindowCommand for window {}", m.window_));
  if (m.is_end(bytes)) {
    m.leave();
    return std::nullopt;
  }
  const Window w = m.decode_command(bytes, &m.forces_);
  m.advance_past(w);
  m.leave();
  return w;
}

void Participant::finalize(double work_last) {
  Impl& m = *impl_;
  if (m.finalized_) return;
  if (!m.ended_)
    m.fail("finalize() before the coupler ended the run; to stop early call abort(reason) instead");
  std::vector<double> work;
  const double work_in[1] = {work_last};
  m.reduce(work_in, work, MPI_SUM);
  if (m.is_leader()) {
    Bye b;
    b.window = m.window_;
    b.work_last = work[0];
    b.compute_s = m.compute_s_ + (MPI_Wtime() - m.last_return_);
    b.wait_s = m.wait_s_;
    m.link_.send(MessageKind::bye, encode(b));
    if (!m.link_.drain_sends(m.timeout_s())) m.fail("the Bye message to the coupler did not complete");
  }
  m.finalized_ = true;
  if (g_job == &m.comms_) g_job = nullptr;
  mpi::disconnect(m.comms_);
}

void Participant::abort(const std::string& reason) { impl_->fail(reason); }

}  // namespace wavestrike::coupling
